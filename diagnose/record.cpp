#include "diagnose/record.hpp"

#include <cmath>
#include <vector>

#include "diagnose/features.hpp"

namespace millsim::diagnose {

measure::MeasureSet measure_record(const std::string& spec, double piece, bool pieces, const std::string& body,
                                   std::vector<nlohmann::json>* each) {
  measure::LoadOptions whole;
  whole.body = body;
  measure::MeasureSet m = measure::load_measure_set(spec, whole);
  const double w = window_length(m.summary);
  if (!m.series || !pieces || !std::isfinite(piece) || piece <= 0 || !std::isfinite(w) || w < 2 * piece) return m;
  const int n = static_cast<int>(std::floor(w / piece + 1e-9));
  const double t0 = m.summary["window_s"][0].get<double>();
  std::vector<nlohmann::json> parts;
  for (int k = 0; k < n; ++k) {
    measure::LoadOptions lo = whole;
    lo.from = t0 + k * piece;
    lo.to = t0 + (k + 1) * piece;
    parts.push_back(measure::load_measure_set(spec, lo).summary);
  }
  add_pieces(m.summary, parts, t0, piece);
  if (each) *each = std::move(parts);
  return m;
}

}  // namespace millsim::diagnose
