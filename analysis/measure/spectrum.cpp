#include "measure/spectrum.hpp"

#include <fftw3.h>

#include <cmath>

#include "core/error.hpp"
#include "io/h5file.hpp"

namespace millsim::measure {

Spectrum torque_spectrum(const std::string& run, double from) {
  io::H5Reader f(run);
  return torque_spectrum(f.read("/time"), f.read("/mill/torque"), f.attr_double("/mill", "omega_steady") / (2 * M_PI),
                         static_cast<int>(f.attr_int("/mill", "lifters")), from, run);
}

Spectrum torque_spectrum(const std::vector<double>& t, const std::vector<double>& tau, double f_mill, int lifters,
                         double from, const std::string& source, double to) {
  Spectrum s;
  s.f_mill = f_mill;
  s.lifters = lifters;
  std::vector<double> x;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= from && t[k] <= to) x.push_back(tau[k]);
  if (x.size() < 64 || s.f_mill <= 0) throw InputError(source + ": too little driven time for a torque spectrum");
  const double dt = (t.back() - t.front()) / (t.size() - 1);
  // Welch: Hann-windowed segments of 8 mill revolutions, half overlapping, periodograms
  // averaged -- a raw periodogram of a granular torque is too noisy to show its peaks.
  const std::size_t seg = std::min<std::size_t>(x.size(), static_cast<std::size_t>(8.0 / (s.f_mill * dt)));
  if (seg < 64) throw InputError(source + ": the output rate is too low for a torque spectrum");
  std::vector<double> w(seg), buf(seg), power(seg / 2 + 1, 0.0);
  double wsum = 0;
  for (std::size_t k = 0; k < seg; ++k) {
    w[k] = 0.5 - 0.5 * std::cos(2 * M_PI * k / (seg - 1));
    wsum += w[k];
  }
  std::vector<fftw_complex> out(seg / 2 + 1);
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(seg), buf.data(), out.data(), FFTW_ESTIMATE);
  int segments = 0;
  for (std::size_t start = 0; start + seg <= x.size(); start += seg / 2) {
    double mean = 0;
    for (std::size_t k = 0; k < seg; ++k) mean += x[start + k] / seg;
    for (std::size_t k = 0; k < seg; ++k) buf[k] = (x[start + k] - mean) * w[k];
    fftw_execute(plan);
    for (std::size_t k = 0; k <= seg / 2; ++k) power[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
    ++segments;
  }
  fftw_destroy_plan(plan);
  s.segments = segments;
  for (std::size_t k = 0; k <= seg / 2; ++k) {
    s.f_over_fmill.push_back(k / (seg * dt) / s.f_mill);
    s.amplitude.push_back(2 * std::sqrt(power[k] / segments) / wsum);  // rms amplitude per bin
  }
  auto peak = [&](double h) {
    double best = 0;
    for (std::size_t k = 1; k < s.f_over_fmill.size(); ++k)
      if (std::abs(s.f_over_fmill[k] - h) <= 0.1 * h) best = std::max(best, s.amplitude[k]);
    return best;
  };
  s.a1 = peak(1);
  s.a2 = peak(2);
  s.a_lifters = s.lifters > 0 ? peak(s.lifters) : 0;
  return s;
}

nlohmann::json to_json(const Spectrum& s) {
  return {{"f_mill_Hz", s.f_mill},
          {"resolution_f_over_fmill", s.f_over_fmill.size() > 1 ? s.f_over_fmill[1] : 0.0},
          {"amplitude_at_1_Nm", s.a1},
          {"amplitude_at_2_Nm", s.a2},
          {"amplitude_at_lifters_Nm", s.a_lifters},
          {"lifters", s.lifters},
          {"welch_segments", s.segments},
          {"ratio_2_to_1", s.a1 > 0 ? s.a2 / s.a1 : 0.0},
          {"ratio_lifters_to_1", s.a1 > 0 ? s.a_lifters / s.a1 : 0.0}};
}

}  // namespace millsim::measure
