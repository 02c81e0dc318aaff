// Fuzz target: the scene reader, TOML text plus --set overrides (docs/fuzzing.md).
//
// Input: TOML text; a line that is exactly "#--set" (a TOML comment, so a seed stays
// a valid scene) ends it, and every later non-empty line is one override "key=value",
// as `millsim run --set` passes it. Mesh and start-file paths resolve against the
// repository's scenes/ folder, as for the scenes there.
//
// The only accepted failure is millsim::InputError (one line); anything else thrown,
// a crash, a sanitizer report or a hang is a finding.
//
// One class of input is not loaded: a charge of more than 1e5 bodies, up to the
// reader's own limit of 1e8. Those are legitimate, bounded jobs, whose cost when read
// (a BodyModel of about 280 bytes and a 3x3 eigen-decomposition per body: 28 GB at
// 1e8) is the work they ask for, and they run the same code as small charges. A
// charge above 1e8 is loaded: the reader must refuse it before allocating anything.
#include <toml++/toml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "scene/load_scene.hpp"
#include "scene/table_reader.hpp"

namespace {

constexpr double kMaxFuzzBodies = 1e5;     // above this, up to the reader's limit: skipped
constexpr double kReaderMaxBodies = 1e8;   // load_scene.cpp's limit of charge.count

// The charge bodies the scene asks for once its overrides are applied: charge.count,
// or the count charge.fill_fraction gives (load_scene.cpp's formula); 0 when the scene
// does not say or is malformed (the reader then refuses it or has no charge).
double requested_bodies(const std::string& text, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    millsim::parse_toml(text, "fuzz.toml", root);
    millsim::SceneContext ctx;
    ctx.source = "fuzz.toml";
    for (const auto& o : overrides) millsim::apply_override(root, o, ctx);
  } catch (const millsim::InputError&) {
    return 0;
  }
  auto num = [&](std::string_view path, double fallback) {
    const toml::node_view<toml::node> n = root.at_path(path);
    if (const auto d = n.value_exact<double>()) return *d;
    if (const auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    return fallback;
  };
  if (const auto c = root.at_path("charge.count").value_exact<std::int64_t>()) return static_cast<double>(*c);
  if (!root.at_path("charge.fill_fraction")) return 0;
  const double J = num("charge.fill_fraction", 0), R = num("mill.radius", 0), L = num("mill.length", 0);
  const double r = 0.5 * num("charge.diameter", 0), len = num("charge.length", 0);
  const bool planar = root.at_path("simulation.planar").value_exact<bool>().value_or(false);
  const bool cylinder = root.at_path("charge.shape").value_exact<std::string>().value_or("sphere") == "cylinder";
  if (!(J > 0 && R > 0 && L > 0 && r > 0)) return 0;
  if (planar) return J * R * R * num("charge.packing", 0.82) / (r * r);
  const double vbody = cylinder ? M_PI * r * r * len : 4.0 / 3.0 * M_PI * r * r * r;
  return J * M_PI * R * R * L * num("charge.packing", 0.6) / vbody;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::string toml;
  std::vector<std::string> overrides;
  bool in_overrides = false;
  for (std::size_t pos = 0; pos < in.size();) {
    const std::size_t nl = in.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? in.size() : nl + 1;
    std::string_view line = in.substr(pos, end - pos);
    pos = end;
    if (in_overrides) {
      while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
      if (!line.empty()) overrides.emplace_back(line);
    } else if (line == "#--set\n" || line == "#--set\r\n" || line == "#--set") {
      in_overrides = true;
    } else {
      toml.append(line);
    }
  }
  const double n = requested_bodies(toml, overrides);
  if (n > kMaxFuzzBodies && n <= kReaderMaxBodies) return 0;
  try {
    millsim::load_scene_text(toml, "fuzz.toml", MILLSIM_SOURCE_DIR "/scenes", overrides);
  } catch (const millsim::InputError& e) {
    millsim::fuzz::note(e.what());
  }
  return 0;
}
