#pragma once
// Where in the cross-section the body spends its time and what energy it has
// there (thesis Figs. 4-7 to 4-9): occupancy and bin means on a square grid.
#include "measure/measurands.hpp"
#include "plots/gnuplot.hpp"

namespace millsim::measure {

struct SpatialMaps {
  plots::Grid occupancy;  // fraction of the camera samples
  plots::Grid e_k, e_r, e_p;  // J, bin means (NaN where never visited)
};

SpatialMaps spatial_maps(const BodySeries& b, const std::vector<Samples>& m, int bins = 40);

}  // namespace millsim::measure
