#include "degradation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace millsim::render {

bool Degradation::any() const {
  return blur_s > 0 || gain != 1 || white_balance != std::array<double, 3>{1, 1, 1} || noise > 0 || crf != 18;
}

namespace {

double number(const std::string& item, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream m;
    m << "--degrade " << item << ": expected a number in [" << lo << ", " << hi << "]";
    throw InputError(m.str());
  }
  return v;
}

}  // namespace

Degradation parse_degradations(const std::string& spec) {
  Degradation d;
  if (spec.empty() || spec == "none") return d;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const std::size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    const bool has = eq != std::string::npos;
    const std::string val = has ? item.substr(eq + 1) : std::string();
    if (name == "blur") {
      d.blur_s = has ? number(item, val, 0, 1) : 1.0 / 60;
    } else if (name == "exposure") {
      d.gain = has ? number(item, val, 0.05, 20) : 0.7;
    } else if (name == "white") {
      if (!has) {
        d.white_balance = {1.08, 1.0, 0.88};
      } else {
        std::stringstream vs(val);
        std::string c;
        std::vector<double> g;
        while (std::getline(vs, c, ':')) g.push_back(number(item, c, 0.05, 20));
        if (g.size() != 3) throw InputError("--degrade " + item + ": expected white=R:G:B");
        d.white_balance = {g[0], g[1], g[2]};
      }
    } else if (name == "noise") {
      d.noise = has ? number(item, val, 0, 100) : 4.0;
    } else if (name == "compress") {
      d.crf = has ? static_cast<int>(number(item, val, 0, 51)) : 32;
    } else if (name == "shadows") {
      // always on
    } else {
      throw InputError("--degrade " + item + ": unknown; expected blur, exposure, white, noise, compress or none");
    }
  }
  return d;
}

void apply_sensor(tracker::Image& img, const Degradation& d, int frame) {
  const bool tone = d.gain != 1 || d.white_balance != std::array<double, 3>{1, 1, 1};
  if (!tone && d.noise <= 0) return;
  // One generator a frame, seeded from (seed, frame): frames can be made in any
  // order, or again, and come out the same.
  std::seed_seq seq{static_cast<std::uint32_t>(d.seed), static_cast<std::uint32_t>(d.seed >> 32),
                    static_cast<std::uint32_t>(frame)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double g[3] = {d.gain * d.white_balance[0], d.gain * d.white_balance[1], d.gain * d.white_balance[2]};
  for (std::size_t i = 0; i < img.rgb.size(); ++i) {
    double v = img.rgb[i] * g[i % 3];
    if (d.noise > 0) v += d.noise * gauss(rng);
    img.rgb[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
}

}  // namespace millsim::render
