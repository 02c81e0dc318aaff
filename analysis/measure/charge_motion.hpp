#pragma once
// Charge-motion features from a run's whole charge (thesis section 1.3.4, after
// Powell and McBride): toe and shoulder angles and the centre of circulation.
#include <string>

#include <nlohmann/json.hpp>

#include "measure/charge_series.hpp"
#include "plots/gnuplot.hpp"

namespace millsim::measure {

struct ChargeMotion {
  // Angles in degrees from the lowest point of the shell, positive towards the
  // lifted (+x) side: the toe is negative (where the cascade lands), the shoulder positive.
  double toe_deg = 0, shoulder_deg = 0;
  double coc_x = 0, coc_y = 0;   // m, centre of circulation in the cross-section
  plots::Grid mean_speed;        // m/s, time-averaged speed per bin (NaN: empty)
  plots::Grid occupancy;         // mean bodies per bin
  int samples = 0;
};

// From /bodies/position and /bodies/velocity for t >= from. The band next to the
// shell (within 1.5 body diameters) is occupied from the toe to the shoulder:
// its ends are where the time-averaged occupancy falls below half its peak (lifter-carried balls above the bed stay out).
// The centre of circulation is the well-occupied bin (above half the median
// occupancy) whose mean velocity is smallest: the eye the charge turns around.
ChargeMotion charge_motion(const std::string& run, double from, int bins = 30, double to = 1e300);
ChargeMotion charge_motion(const ChargeSeries& c, double from, int bins = 30, double to = 1e300);

nlohmann::json to_json(const ChargeMotion& c);

}  // namespace millsim::measure
