#pragma once
// Lab data (logger and camera-tracker exports) into the same BodySeries a
// simulated run gives, so both go through one analysis. The folder layout, units
// and every check are in docs/lab-data-format.md.
//
// Bad data is refused, never repaired: no resampling, no gap filling, no
// averaging, no unit guessing. A value whose size says "wrong unit" (pixels,
// millimetres, Celsius) is an error that says so, because converting it silently
// would hide the one mistake that shifts every energy by orders of magnitude.
// Every error is an InputError whose message is one line naming the file and,
// where there is one, the line ("FOLDER/gyro.csv:57: ...").
#include <string>

#include "measure/body_series.hpp"

namespace millsim::lab {

struct ImportOptions {
  // Longest allowed time between two consecutive samples of gyro.csv, track.csv
  // and accel.csv (s). A dropout longer than this would turn into one long
  // forward difference (Eq. 3.1) and a wrong power; set to infinity to turn off.
  double max_gap_s = 0.5;
  // The same for temperature.csv, which loggers often write far slower (1 Hz)
  // and which changes slowly enough for a longer step to be harmless.
  double max_temperature_gap_s = 10.0;
};

// Reads FOLDER/meta.toml, gyro.csv, track.csv and, if present, accel.csv,
// temperature.csv and torque.csv. Throws InputError on anything it cannot take as it is;
// std::invalid_argument if an option is not > 0.
measure::BodySeries import_lab(const std::string& folder, const ImportOptions& opt = {});

}  // namespace millsim::lab
