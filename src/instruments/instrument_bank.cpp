#include "instruments/instrument_bank.hpp"

#include <algorithm>
#include <cmath>

namespace millsim {
namespace {

std::int64_t stride(double rate, double dt) { return std::max<std::int64_t>(1, std::llround(1.0 / (rate * dt))); }

Vec3 clip(const Vec3& v, double range) { return v.cwiseMax(Vec3::Constant(-range)).cwiseMin(Vec3::Constant(range)); }

Vec3 gaussian(std::mt19937_64& rng, double sd) {
  std::normal_distribution<double> n(0.0, sd);
  const double x = n(rng), y = n(rng), z = n(rng);
  return Vec3(x, y, z);
}

}  // namespace

InstrumentBank::InstrumentBank(const MillModel& m) {
  for (std::size_t k = 0; k < m.instruments.size(); ++k) {
    const InstrumentSpec& spec = m.instruments[k];
    Live l;
    // One noise stream per instrumented body, fixed by the run's seed.
    l.rng.seed(m.seed * 0x9E3779B97F4A7C15ull + 1000003ull * (spec.body + 1));
    if (spec.gyro) l.gyro_stride = stride(spec.gyro->rate, m.dt);
    if (spec.accel) l.accel_stride = stride(spec.accel->rate, m.dt);
    if (spec.thermal) {
      l.thermal_stride = stride(spec.thermal->rate, m.dt);
      l.temperature = spec.thermal->ambient;
    }
    if (spec.camera) l.camera_stride = stride(spec.camera->rate, m.dt);
    live_.push_back(l);
  }
}

void InstrumentBank::step(const MillModel& m, const MillState& s, const Workspace& ws, std::int64_t n,
                          InstrumentSink& out) {
  if (live_.empty()) return;
  for (std::size_t k = 0; k < m.instruments.size(); ++k) {
    const InstrumentSpec& spec = m.instruments[k];
    Live& l = live_[k];
    const int i = spec.body;
    const BodyModel& b = m.bodies[i];
    const Mat3 Rp = s.q[i].toRotationMatrix();  // principal -> world
    const Mat3 Rb = Rp * b.R_bp.transpose();    // body -> world
    if (spec.gyro && n % l.gyro_stride == 0) {
      const GyroSpec& g = *spec.gyro;
      const Vec3 clean = Rb.transpose() * s.w[i];
      Vec3 meas = clean + g.bias;
      if (g.noise) meas += gaussian(l.rng, g.noise_sd);
      if (g.saturate) meas = clip(meas, g.range);
      out.gyro(static_cast<int>(k), s.time, clean, meas);
    }
    if (spec.accel && n % l.accel_stride == 0) {
      const AccelSpec& a = *spec.accel;
      // Specific force (what an accelerometer reads: gravity included, as its absence):
      // f = F_contact/m + alpha x r + w x (w x r), alpha from Euler's equations this step.
      const Vec3 f_cm = (ws.force[i]) / b.mass;
      const Mat3 Iw = Rp * b.principal.asDiagonal() * Rp.transpose();
      const Vec3& w = s.w[i];
      const Vec3 moment = ws.moment[i];
      const Vec3 alpha = Iw.ldlt().solve(moment - w.cross(Iw * w));
      Vec3 clean[2], meas[2];
      for (int j = 0; j < 2; ++j) {
        const Vec3 r = Rb * a.offsets[j];
        clean[j] = Rb.transpose() * (f_cm + alpha.cross(r) + w.cross(w.cross(r)));
        meas[j] = clean[j];
        if (a.noise) meas[j] += gaussian(l.rng, a.noise_sd);
        if (a.saturate) meas[j] = clip(meas[j], a.range);
      }
      out.accel(static_cast<int>(k), s.time, clean, meas);
    }
    if (spec.thermal) {
      const ThermalSpec& th = *spec.thermal;
      if (n > 0) {
        // Lumped body: C dT/dt = share * P_contacts - loss (T - T_ambient), explicit in time.
        const double q_in = th.share * ws.power[i] * m.dt;
        l.heat_in += q_in;
        l.temperature += (q_in - th.loss * (l.temperature - th.ambient) * m.dt) / th.heat_capacity;
      }
      if (n % l.thermal_stride == 0) out.temperature(static_cast<int>(k), s.time, l.temperature, l.heat_in);
    }
    if (spec.camera && n % l.camera_stride == 0) {
      Vec3 p = s.x[i];
      if (spec.camera->noise_sd > 0) p += gaussian(l.rng, spec.camera->noise_sd);
      out.camera(static_cast<int>(k), s.time, p.x(), p.y());
    }
  }
}

}  // namespace millsim
