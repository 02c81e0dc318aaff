#include "measure/measurands.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace millsim::measure {
namespace {

Samples rate_of(const Samples& e, const std::string& name) {
  Samples r{name, "W", {}, {}};
  r.t.reserve(e.t.size());
  r.x.reserve(e.t.size());
  for (std::size_t k = 0; k + 1 < e.t.size(); ++k) {
    r.t.push_back(e.t[k]);
    r.x.push_back((e.x[k + 1] - e.x[k]) / (e.t[k + 1] - e.t[k]));
  }
  return r;
}

}  // namespace

std::vector<Samples> compute_measurands(const BodySeries& b, const MeasureOptions& opt) {
  auto in_window = [&](double t) { return t >= opt.from && t <= opt.to; };
  Samples ek{"E_k", "J", {}, {}}, ep{"E_p", "J", {}, {}}, er{"E_r", "J", {}, {}}, p{"p_W_per_kg", "W/kg", {}, {}};
  const double y0 = opt.y0_lowest_shell ? -b.mill_radius : 0.0;
  const double nc = std::sqrt(opt.g / b.mill_radius);
  const auto& tr = b.track;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    if (!in_window(tr.t[k])) continue;
    ep.t.push_back(tr.t[k]);
    ep.x.push_back(b.mass * opt.g * (tr.v[k].y() - y0));
    p.t.push_back(tr.t[k]);
    p.x.push_back(opt.g * tr.v[k].x() * b.mill_speed_percent / 100.0 * nc);
    if (k + 1 < tr.t.size() && in_window(tr.t[k + 1])) {
      const double tau = tr.t[k + 1] - tr.t[k];
      const Vec3 v = (tr.v[k + 1] - tr.v[k]) / tau;
      ek.t.push_back(tr.t[k]);
      ek.x.push_back(0.5 * b.mass * (v.x() * v.x() + v.y() * v.y()));
    }
  }
  er.t.reserve(b.gyro.t.size());
  er.x.reserve(b.gyro.t.size());
  for (std::size_t k = 0; k < b.gyro.t.size(); ++k) {
    if (!in_window(b.gyro.t[k])) continue;
    const Vec3& w = b.gyro.v[k];
    er.t.push_back(b.gyro.t[k]);
    er.x.push_back(0.5 * w.dot(b.inertia * w));
  }
  if (ek.x.size() < 10 || er.x.size() < 10)
  {
    char w[96];
    if (opt.to < 1e299)
      std::snprintf(w, sizeof w, "[%.6g, %.6g] s", opt.from, opt.to);
    else
      std::snprintf(w, sizeof w, "from %.6g s to the end", opt.from);
    throw InputError(b.source + ": fewer than 10 samples in the window " + w);
  }
  Samples dek = rate_of(ek, "dEk_dt"), der = rate_of(er, "dEr_dt"), dep = rate_of(ep, "dEp_dt");
  // Moved, not copied: a lab file's E_r is a million samples.
  std::vector<Samples> out;
  out.reserve(7);
  for (Samples* s : {&ep, &ek, &er, &p, &dek, &der, &dep}) out.push_back(std::move(*s));
  return out;
}

}  // namespace millsim::measure
