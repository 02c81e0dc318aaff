#include "tracker/colour_tracker.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "lab/csv_table.hpp"

namespace millsim::tracker {
namespace {

// ---- config ----------------------------------------------------------------

constexpr const char* kKeys[] = {"hue_range", "min_saturation", "min_value", "min_area",
                                 "max_area",  "max_aspect",     "gate",      "calibration"};
constexpr const char* kKeyList =
    "hue_range, min_saturation, min_value, min_area, max_area, max_aspect, gate, calibration";

struct ConfigReader {
  std::string file;
  toml::table root;

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    const int line = n ? static_cast<int>(n->source().begin.line) : 0;
    throw InputError(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + key + ": " + what);
  }
  const toml::node* get(const char* key) const { return root.get(key); }
  bool number(const char* key, double& out, double lo, double hi, const std::string& range) const {
    const toml::node* n = get(key);
    if (!n) return false;
    const auto v = n->value<double>();  // accepts integers too
    if (!n->is_number() || !v || !std::isfinite(*v)) fail(n, key, "must be a number, " + range);
    if (*v < lo || *v > hi) fail(n, key, "must be " + range + " (got " + std::to_string(*v) + ")");
    out = *v;
    return true;
  }
  bool integer(const char* key, int& out, long lo, const std::string& range) const {
    const toml::node* n = get(key);
    if (!n) return false;
    const auto v = n->value_exact<int64_t>();
    if (!v) fail(n, key, "must be a whole number, " + range);
    if (*v < lo || *v > 1'000'000'000) fail(n, key, "must be " + range + " (got " + std::to_string(*v) + ")");
    out = static_cast<int>(*v);
    return true;
  }
};

// ---- pixels ----------------------------------------------------------------

struct Hsv {
  double h, s, v, chroma;  // h in degrees (-1 when grey), s, v, chroma in 0..1
};

Hsv hsv(const std::uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
  double h = -1;
  if (c > 0) {
    if (mx == r)
      h = 60.0 * std::fmod((g - b) / double(c) + 6.0, 6.0);
    else if (mx == g)
      h = 60.0 * ((b - r) / double(c) + 2.0);
    else
      h = 60.0 * ((r - g) / double(c) + 4.0);
  }
  return {h, mx > 0 ? c / double(mx) : 0.0, mx / 255.0, c / 255.0};
}

bool hue_in(double h, double lo, double hi) {
  if (h < 0) return false;
  return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
}

struct UnionFind {
  std::vector<int> parent;
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // lowest index as root: raster order
  }
};

struct Moments {
  long n = 0;
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

}  // namespace

TrackerConfig read_tracker_config(const std::string& file) {
  ConfigReader r{file, {}};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file + ": no such file");
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    r.root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& [k, v] : r.root) {
    // Named outside the lambda: clang before 16 cannot capture a structured binding.
    const std::string_view key = k.str();
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* s) { return key == s; }) == std::end(kKeys))
      r.fail(&v, std::string(key), std::string("unknown key (a tracker config has ") + kKeyList + ")");
  }

  TrackerConfig c;
  if (const toml::node* n = r.get("hue_range")) {
    const toml::array* a = n->as_array();
    const std::string shape = "[min, max] in degrees, each in 0..360 (min > max wraps through 0)";
    if (!a || a->size() != 2) r.fail(n, "hue_range", "must be " + shape);
    double h[2];
    for (int i = 0; i < 2; ++i) {
      const auto v = a->get(i)->value<double>();
      if (!a->get(i)->is_number() || !v || !(*v >= 0 && *v <= 360)) r.fail(n, "hue_range", "must be " + shape);
      h[i] = *v;
    }
    c.hue_min = h[0], c.hue_max = h[1];
  }
  r.number("min_saturation", c.min_saturation, 0, 1, "in 0..1");
  r.number("min_value", c.min_value, 0, 1, "in 0..1");
  r.integer("min_area", c.min_area, 1, "px, >= 1");
  r.integer("max_area", c.max_area, 1, "px, >= 1");
  if (c.max_area < c.min_area)
    r.fail(r.get("max_area") ? r.get("max_area") : r.get("min_area"), r.get("max_area") ? "max_area" : "min_area",
           "max_area (" + std::to_string(c.max_area) + ") is below min_area (" + std::to_string(c.min_area) + ")");
  r.number("max_aspect", c.max_aspect, 1, 1e9, ">= 1");
  r.number("gate", c.gate, 1e-9, 1e9, "px, > 0");
  if (c.gate <= 0) r.fail(r.get("gate"), "gate", "must be > 0 px");
  if (const toml::node* n = r.get("calibration")) {
    const std::string shape = "[[a, b, c], [d, e, f]]: x = a u + b v + c, y = d u + e v + f (m from px)";
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2) r.fail(n, "calibration", "must be " + shape);
    for (int i = 0; i < 2; ++i) {
      const toml::array* row = a->get(i)->as_array();
      if (!row || row->size() != 3) r.fail(n, "calibration", "must be " + shape);
      for (int j = 0; j < 3; ++j) {
        const auto v = row->get(j)->value<double>();
        if (!row->get(j)->is_number() || !v || !std::isfinite(*v)) r.fail(n, "calibration", "must be " + shape);
        c.calibration[i][j] = *v;
      }
    }
    const auto& m = c.calibration;
    const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const double scale = std::max({std::abs(m[0][0]), std::abs(m[0][1]), std::abs(m[1][0]), std::abs(m[1][1])});
    if (!(std::abs(det) > 1e-12 * scale * scale))
      r.fail(n, "calibration", "is singular (its 2x2 part maps the image onto a line)");
  }
  return c;
}

std::vector<Blob> detect_blobs(const Image& img, const TrackerConfig& cfg) {
  const int W = img.width, H = img.height;
  const int N = W * H;
  std::vector<int> label(N, -1);
  UnionFind uf;
  uf.parent.reserve(1024);
  // Saturation and value are tested on integers first: most pixels of a mill
  // frame are grey or dark, and the hue is worked out only for the others.
  const double min_mx = cfg.min_value * 255;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int i = y * W + x;
      const std::uint8_t* px = img.at(x, y);
      const int mx = std::max({px[0], px[1], px[2]}), c = mx - std::min({px[0], px[1], px[2]});
      if (mx < min_mx || c == 0 || c < cfg.min_saturation * mx) continue;
      const Hsv p = hsv(px);
      if (!(hue_in(p.h, cfg.hue_min, cfg.hue_max) && p.s >= cfg.min_saturation && p.v >= cfg.min_value)) continue;
      // Provisional labels from the already visited 8-neighbours (W, NW, N, NE).
      int l = -1;
      const int nb[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
      for (const auto& d : nb) {
        const int xx = x + d[0], yy = y + d[1];
        if (xx < 0 || xx >= W || yy < 0) continue;
        const int ln = label[yy * W + xx];
        if (ln < 0) continue;
        if (l < 0)
          l = ln;
        else
          uf.unite(l, ln);
      }
      if (l < 0) {
        l = static_cast<int>(uf.parent.size());
        uf.parent.push_back(l);
      }
      label[i] = l;
    }

  std::vector<Moments> mom(uf.parent.size());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      int& l = label[y * W + x];
      if (l < 0) continue;
      l = uf.find(l);
      Moments& m = mom[l];
      ++m.n;
      m.su += x, m.sv += y, m.suu += double(x) * x, m.svv += double(y) * y, m.suv += double(x) * y;
      m.x0 = std::min(m.x0, x), m.x1 = std::max(m.x1, x), m.y0 = std::min(m.y0, y), m.y1 = std::max(m.y1, y);
    }

  // Pixels just outside the mask still hold part of the marker (the anti-aliased
  // rim); they join the centroid when close to the blob and not of another hue.
  constexpr int kRim = 2;
  constexpr double kHueSlack = 30;      // degrees around the window for rim pixels
  constexpr double kGreyChroma = 0.10;  // below this a rim pixel's hue is noise: keep it
  std::vector<Blob> out;
  for (std::size_t l = 0; l < mom.size(); ++l) {
    const Moments& m = mom[l];
    if (m.n == 0 || m.n < cfg.min_area || m.n > cfg.max_area) continue;
    const double mu = m.su / m.n, mv = m.sv / m.n;
    // + 1/12: a pixel is a unit square, not a point, so a 1-px-wide line keeps a finite aspect.
    const double cuu = m.suu / m.n - mu * mu + 1.0 / 12, cvv = m.svv / m.n - mv * mv + 1.0 / 12;
    const double cuv = m.suv / m.n - mu * mv;
    const double tr = cuu + cvv, disc = std::sqrt(std::max(0.0, (cuu - cvv) * (cuu - cvv) / 4 + cuv * cuv));
    const double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
    const double aspect = l2 > 0 ? std::sqrt(l1 / l2) : INFINITY;
    if (aspect > cfg.max_aspect) continue;

    const int bx0 = std::max(0, m.x0 - kRim), bx1 = std::min(W - 1, m.x1 + kRim);
    const int by0 = std::max(0, m.y0 - kRim), by1 = std::min(H - 1, m.y1 + kRim);
    const int bw = bx1 - bx0 + 1, bh = by1 - by0 + 1;
    // Distance (Chebyshev, capped) from the blob, by kRim passes of 3x3 dilation.
    std::vector<std::uint8_t> near(static_cast<std::size_t>(bw) * bh, 0), tmp;
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x)
        if (label[y * W + x] == static_cast<int>(l)) near[(y - by0) * bw + (x - bx0)] = 1;
    for (int pass = 0; pass < kRim; ++pass) {
      tmp = near;
      for (int y = 0; y < bh; ++y)
        for (int x = 0; x < bw; ++x) {
          if (tmp[y * bw + x]) continue;
          for (int dy = -1; dy <= 1 && !near[y * bw + x]; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int xx = x + dx, yy = y + dy;
              if (xx >= 0 && xx < bw && yy >= 0 && yy < bh && tmp[yy * bw + xx]) {
                near[y * bw + x] = 1;
                break;
              }
            }
        }
    }
    const double hlo = std::fmod(cfg.hue_min - kHueSlack + 360, 360), hhi = std::fmod(cfg.hue_max + kHueSlack, 360);
    const bool all_hues = (cfg.hue_min <= cfg.hue_max ? cfg.hue_max - cfg.hue_min : 360 - cfg.hue_min + cfg.hue_max) +
                              2 * kHueSlack >= 360;
    double sw = 0, swu = 0, swv = 0;
    bool edge = m.x0 == 0 || m.y0 == 0 || m.x1 == W - 1 || m.y1 == H - 1;
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x) {
        if (!near[(y - by0) * bw + (x - bx0)]) continue;
        const int i = y * W + x;
        const int li = label[i];
        if (li >= 0 && li != static_cast<int>(l)) continue;  // another blob's pixel
        // Chroma (= saturation x value) is linear in a pixel's coverage by the
        // marker when the background is grey, so it is the soft membership that
        // makes the centroid of an anti-aliased edge come out sub-pixel accurate.
        const Hsv p = hsv(img.at(x, y));
        if (li < 0 && p.chroma >= kGreyChroma && !all_hues && !hue_in(p.h, hlo, hhi)) continue;
        const double w = p.chroma;
        sw += w, swu += w * x, swv += w * y;
      }
    Blob b;
    b.area = static_cast<int>(m.n);
    b.aspect = aspect;
    b.touches_edge = edge;
    b.u = sw > 0 ? swu / sw : mu;
    b.v = sw > 0 ? swv / sw : mv;
    out.push_back(b);
  }
  return out;
}

const char* status_name(Status s) {
  switch (s) {
    case Status::found: return "found";
    case Status::lost: return "lost";
    case Status::ambiguous: return "ambiguous";
    case Status::corrected: return "corrected";
  }
  return "?";
}

Corrections read_corrections(const std::string& file, std::map<int, int>* line_of) {
  const lab::CsvTable t = lab::read_csv(file, {"frame", "x_px", "y_px"});
  Corrections c;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double f = t.rows[i][0];
    if (f < 0 || f != std::floor(f) || f > 1e9)
      lab::fail_at(file, t.line[i], "column 'frame': must be a whole frame number >= 0 (got " + std::to_string(f) + ")");
    const int k = static_cast<int>(f);
    if (!c.emplace(k, std::array<double, 2>{t.rows[i][1], t.rows[i][2]}).second)
      lab::fail_at(file, t.line[i], "frame " + std::to_string(k) + " is corrected twice");
    if (line_of) (*line_of)[k] = t.line[i];
  }
  return c;
}

void check_corrections_in_frame(const Corrections& c, const std::map<int, int>& line_of, const std::string& file,
                                int width, int height) {
  for (const auto& [k, uv] : c) {
    if (uv[0] >= 0 && uv[0] < width && uv[1] >= 0 && uv[1] < height) continue;
    const auto it = line_of.find(k);
    std::ostringstream s;
    s << "correction (" << uv[0] << ", " << uv[1] << ") px of frame " << k << " is outside the " << width << " x "
      << height << " px frame (x in [0, " << width << "), y in [0, " << height << "))";
    lab::fail_at(file, it == line_of.end() ? 0 : it->second, s.str());
  }
}

ColourTracker::ColourTracker(TrackerConfig cfg, Corrections corrections)
    : cfg_(std::move(cfg)), corr_(std::move(corrections)) {}

FrameResult ColourTracker::process(const Image& img, double t) {
  FrameResult r;
  r.frame = frame_++;
  r.t = t;
  if (const auto it = corr_.find(r.frame); it != corr_.end()) {
    // A hand correction also re-seeds the association, which is what it is for.
    r.status = Status::corrected;
    r.u = it->second[0], r.v = it->second[1];
    have_prev_ = true, pu_ = r.u, pv_ = r.v;
    return r;
  }
  const std::vector<Blob> blobs = detect_blobs(img, cfg_);
  r.candidates = static_cast<int>(blobs.size());
  std::vector<const Blob*> pick;
  for (const Blob& b : blobs)
    if (!have_prev_ || std::hypot(b.u - pu_, b.v - pv_) <= cfg_.gate) pick.push_back(&b);
  if (pick.size() == 1) {
    r.status = Status::found;
    r.u = pick[0]->u, r.v = pick[0]->v, r.at_edge = pick[0]->touches_edge;
    have_prev_ = true, pu_ = r.u, pv_ = r.v;
  } else {
    r.status = pick.empty() ? Status::lost : Status::ambiguous;
    have_prev_ = false;
  }
  return r;
}

std::vector<FrameResult> track(FrameSource& src, const TrackerConfig& cfg, const Corrections& corrections) {
  ColourTracker tr(cfg, corrections);
  std::vector<FrameResult> out;
  Image img;
  double t = 0;
  while (src.next(img, t)) {
    if (out.empty()) check_corrections_in_frame(corrections, {}, "corrections", img.width, img.height);
    out.push_back(tr.process(img, t));
  }
  if (!corrections.empty() && corrections.rbegin()->first >= static_cast<int>(out.size()))
    throw InputError("corrections: frame " + std::to_string(corrections.rbegin()->first) +
                     " is beyond the last frame (" + std::to_string(static_cast<int>(out.size()) - 1) + ")");
  return out;
}

}  // namespace millsim::tracker
