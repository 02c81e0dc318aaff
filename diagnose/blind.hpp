#pragma once
// The diagnosis checked blind (docs/diagnosis.md, The blind check): cases whose
// cause is drawn from the effects' priors (or none), made into lab folders by runs
// at seeds the library never uses, through the virtual instruments and the lab
// exporter, then diagnosed without the draw and scored against it.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "diagnose/pipeline.hpp"

namespace millsim::diagnose {

struct BlindOptions {
  int cases = 30;
  std::uint64_t seed = 1;
  double p_none = -1;  // chance a case has no effect; < 0: 1 / (effects + 1), as likely as any one effect
  double lab_duration = 0;  // reported only: the labs' run length when it is not the library's
  PipelineOptions pipeline;
};

struct BlindCase {
  int index = 0;
  std::string truth = "none";  // effect name or "none"
  double strength = NAN;
};

// The draws, in order, from the seed alone (the library and the labs do not enter).
std::vector<BlindCase> draw_cases(const EffectsFile& fx, const BlindOptions& o);

// Runs the cases (labs in `labs`, a library that keeps run files) and writes
// OUT/blind.json, OUT/cases.csv, OUT/confusion.csv and OUT/confusion.png.
nlohmann::json run_blind(Library& lib, Library& labs, const std::string& out, const BlindOptions& o,
                         const SlowNoise* slow = nullptr);

// One case's score from its report: {"top1", "top3", "interval_holds", "none_right", ...}.
// `truth`: the drawn effect (nullptr for none), to place its strength against the
// report's weakest detectable strength.
nlohmann::json score_case(const BlindCase& c, const nlohmann::json& report, const Effect* truth = nullptr);

}  // namespace millsim::diagnose
