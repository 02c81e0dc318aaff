#include "diagnose/slow_noise.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "diagnose/features.hpp"
#include "diagnose/library.hpp"
#include "diagnose/record.hpp"
#include "measure/json_file.hpp"

namespace millsim::diagnose {

namespace fs = std::filesystem;

std::string pieces_path(const std::string& library_dir, std::int64_t seed) {
  return library_dir + "/long/pieces-" + std::to_string(seed) + ".json";
}

SlowNoise build_slow_noise(const sweep::World& w, const std::string& scene, const EffectsFile& fx,
                           const sweep::SessionOptions& library, const std::atomic<bool>* stop, double piece) {
  SlowNoise out;
  if (fx.long_seeds <= 0) return out;
  if (!std::isfinite(piece) || piece <= 0) throw InputError(fx.source + ": library.long_seeds: the library has no run window to cut pieces of");
  const EffectsFile lf = with_run_length(fx, fx.long_duration);
  sweep::SessionOptions o = library;
  o.dir = library.dir + "/long";
  Library lib(w, scene, lf, o, stop, sweep::Keep::Run);
  std::vector<std::int64_t> seeds;
  for (int k = 0; k < fx.long_seeds; ++k) seeds.push_back(kLongSeed0 + k);
  if (!library.quiet) std::fprintf(stderr, "millsim diagnose: %d long base runs of %g s in %s\n", fx.long_seeds, fx.long_duration, o.dir.c_str());
  const auto made = lib.run(Setting{}, seeds, "long");
  for (const auto& f : made) {
    const std::string cache = pieces_path(library.dir, f.seed);
    nlohmann::json c;
    if (fs::exists(cache)) {
      std::ifstream in(cache);
      c = nlohmann::json::parse(in);
      if (std::abs(c.at("piece_s").get<double>() - piece) > 1e-9 * piece) {
        if (!fs::exists(f.file))
          throw InputError(cache + ": piece_s: measured in pieces of " + c["piece_s"].dump() + " s (the library's window is now " +
                           float_text(piece) + " s), and the run file is gone: delete " + o.dir +
                           " to rebuild the long runs");
        c = nlohmann::json();
      }
    }
    if (c.is_null()) {
      std::vector<nlohmann::json> each;
      const measure::MeasureSet m = measure_record(f.file, piece, true, fx.body, &each);
      if (!m.summary.contains("pieces")) continue;  // shorter than two pieces: says nothing about a slow part
      nlohmann::json per = nlohmann::json::array();
      for (const auto& e : each) per.push_back(feature_map(e));
      c = {{"seed", f.seed}, {"piece_s", piece}, {"pieces", m.summary["pieces"]["count"]},
           {"features", m.summary["pieces"]["features"]}, {"per_piece", per}};
      measure::write_json(cache, c);
      std::error_code ec;
      for (const char* ext : {".h5", ".xmf"}) fs::remove(fs::path(f.file).replace_extension(ext), ec);
    }
    out.pieces = c.at("pieces").get<int>();
    out.runs.push_back(c.at("features").get<std::map<std::string, double>>());
    if (c.contains("per_piece")) out.per_piece.push_back(c["per_piece"].get<std::vector<std::map<std::string, double>>>());
  }
  return out;
}

}  // namespace millsim::diagnose
