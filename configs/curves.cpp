#include "configs/curves.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace millsim::configs {

std::map<std::string, Curve> curves_of(const std::vector<RunValues>& runs) {
  std::map<std::string, std::map<double, std::vector<double>>> by;
  for (const RunValues& r : runs)
    for (const auto& [k, v] : r.v)
      if (std::isfinite(v)) by[k][r.speed].push_back(v);
  std::map<std::string, Curve> out;
  for (const auto& [k, speeds] : by)
    for (const auto& [s, vals] : speeds) {
      CurvePoint p;
      p.speed = s;
      p.values = vals;
      p.n = static_cast<int>(vals.size());
      double sum = 0;
      for (double v : vals) sum += v;
      p.mean = sum / p.n;
      p.lo = p.hi = std::numeric_limits<double>::quiet_NaN();
      if (p.n >= 2) {
        double ss = 0;
        for (double v : vals) ss += (v - p.mean) * (v - p.mean);
        const double se = std::sqrt(ss / (p.n - 1) / p.n);
        const double t = boost::math::quantile(boost::math::students_t(p.n - 1), 0.975);
        p.lo = p.mean - t * se;
        p.hi = p.mean + t * se;
      }
      out[k].push_back(p);
    }
  return out;
}

}  // namespace millsim::configs
