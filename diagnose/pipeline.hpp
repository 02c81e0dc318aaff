#pragma once
// One lab record diagnosed against a built library: the fit, the confirmation runs
// of the best effect on fresh seeds, and the report (docs/diagnosis.md). `diagnose`
// runs it once; `diagnose-blind` once per case, against one shared library.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "diagnose/fit.hpp"
#include "diagnose/library.hpp"

namespace millsim::diagnose {

struct PipelineOptions {
  int confirm_seeds = 4;              // fresh seeds for the before/after check; 0 = none
  std::int64_t confirm_seed0 = 2000001;  // the first of them (library seeds stay below 1000000)
  bool html = true;                   // report.html and its figures; false: report.json only
  bool pieces = true;                 // a long record measured in library-length pieces (add_pieces)
  DiagnoseOptions fit;
};

// The runs the confirmation will start (for a budget check before anything runs).
int confirmation_runs(const PipelineOptions& o);

// Diagnoses `lab` (a lab folder, a run file, a measure JSON or FILE.json#section)
// and writes OUT/report.json (and OUT/report.html with its PNGs). Returns report.json's content.
// `slow`: the long base runs' piece means (slow_noise.hpp), or null.
nlohmann::json diagnose_lab(Library& lib, const std::string& lab, const std::string& out, const PipelineOptions& o,
                            const SlowNoise* slow = nullptr);

}  // namespace millsim::diagnose
