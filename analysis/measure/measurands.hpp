#pragma once
// The thesis's measurands (section 3.5.1, Eq. 3.1-3.7) from one BodySeries,
// the same code for a simulated run and a lab recording.
//   E_k = 1/2 m |v|^2, v_n = (x_{n+1} - x_n) / tau    (camera track, Eq. 3.1, 3.3)
//   E_r = 1/2 w^T I w                                   (gyro, body frame, Eq. 3.4)
//   E_p = m g (y - y0), y0 = -R the lowest shell point  (Eq. 3.5; y0 an option)
//   p   = g X (N/100) N_c, X the body's horizontal position per sample  (Eq. 3.7, W/kg)
//   dE/dt by forward differences of each series         (Eq. 3.6)
#include <string>
#include <vector>

#include "measure/body_series.hpp"

namespace millsim::measure {

struct Samples {
  std::string name;        // "E_k", "E_r", "E_p", "p_W_per_kg", "dEk_dt", ...
  std::string unit;        // "J", "W/kg", "W"
  std::vector<double> t;   // s
  std::vector<double> x;
};

struct MeasureOptions {
  double from = 0;         // s, samples before this time are left out (spin-up)
  double to = 1e300;       // s
  double g = 9.81;         // m/s^2
  bool y0_lowest_shell = true;  // false: y0 = 0, the mill axis
};

std::vector<Samples> compute_measurands(const BodySeries& b, const MeasureOptions& opt);

}  // namespace millsim::measure
