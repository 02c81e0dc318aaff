#pragma once
// `millsim sweep-report DIR`: the catalogue as CSV for pandas, and PNG figures of
// each moment against each factor (every run with its 95 % interval, the target's
// band where the sweep has one) and of the model order (docs/sweep-format.md, Reports).
#include <string>

namespace millsim::sweep {

struct ReportSummary {
  int runs = 0, done = 0, failed = 0, figures = 0;
  std::string runs_csv, points_csv;
};

ReportSummary write_report(const std::string& dir, const std::string& out_dir);

}  // namespace millsim::sweep
