#include "measure/charge_series.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/h5file.hpp"

namespace millsim::measure {

ChargeSeries read_charge_series(const std::string& run) {
  io::H5Reader f(run);
  if (!f.has("/bodies/position") || !f.has("/bodies/velocity"))
    throw InputError(run + ": the run has no per-body series (written with output.charge = \"none\"); charge motion needs them");
  ChargeSeries c;
  c.source = run;
  // /bodies/time is the per-body series' own clock (output.charge_rate); older runs share /time.
  c.t = f.read(f.has("/bodies/time") ? "/bodies/time" : "/time");
  c.x = f.read("/bodies/position");
  c.v = f.read("/bodies/velocity");
  if (f.has("/bodies/angular_velocity")) c.w = f.read("/bodies/angular_velocity");
  if (f.has("/bodies/orientation")) c.q = f.read("/bodies/orientation");
  c.radius = f.read("/bodies/radius");
  c.instrumented = f.read("/bodies/instrumented");
  c.n = c.radius.size();
  if (f.has("/bodies/mass")) c.mass = f.read("/bodies/mass");
  if (f.has("/bodies/inertia")) {
    const std::vector<double> in = f.read("/bodies/inertia");
    for (std::size_t i = 0; i < c.n && 9 * i + 8 < in.size(); ++i) {
      Mat3 m;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) m(r, k) = in[9 * i + 3 * r + k];
      c.inertia.push_back(m);
    }
  }
  c.mill_radius = f.read("/mill/radius")[0];
  if (f.has_attr("/", "gravity_y")) c.gravity_y = f.attr_double("/", "gravity_y");
  if (f.has_attr("/", "planar")) c.planar = f.attr_int("/", "planar") != 0;
  c.mill_t = f.read("/time");
  if (f.has("/mill/omega")) c.mill_omega = f.read("/mill/omega");
  if (f.has("/mill/torque")) c.mill_torque = f.read("/mill/torque");
  if (f.has("/mill/angle")) {
    // The per-body samples fall on output samples (charge_stride); match them by time.
    const std::vector<double> a = f.read("/mill/angle");
    std::size_t j = 0;
    for (double tk : c.t) {
      while (j + 1 < c.mill_t.size() && c.mill_t[j + 1] <= tk + 1e-9) ++j;
      c.mill_angle.push_back(a[j]);
    }
  }
  return c;
}

}  // namespace millsim::measure
