#pragma once
// Writes a BodySeries as a lab folder (docs/lab-data-format.md): a run's virtual
// instruments exported exactly as a lab would export its logger and tracker, so
// `measure` on the folder and on the run must agree -- the one-code-path check.
#include <string>

#include "measure/body_series.hpp"

namespace millsim::lab {

struct ExportOptions {
  // Write the gyro's range to meta.toml as gyro_range. Off by default: a lab that does
  // not know its range is the usual case, and measure then estimates it from the data.
  // On, the run's gyro must have a range (it saturates); InputError otherwise.
  bool gyro_range_known = false;
};

// Writes into `folder` (created; written under a temporary name and renamed when
// complete): meta.toml, gyro.csv, track.csv, and accel.csv, temperature.csv and
// torque.csv (with a torque_PART column per mill part) where the series has them.
void export_lab(const measure::BodySeries& b, const std::string& folder, const ExportOptions& opt = {});

// Drops every sample before `from` (s): a lab records the mill turning steadily, so a
// run's settling and spin-up are not part of the record it stands in for.
void keep_from(measure::BodySeries& b, double from);

}  // namespace millsim::lab
