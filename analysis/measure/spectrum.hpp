#pragma once
// The spectrum of the mill's drive torque (thesis section 5.1: the shell-force
// spectrum against the microphone's, with peaks at f/f_mill = 1, 2 and the lifter
// count), as candidate measurands: the amplitudes there and their ratios.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::measure {

struct Spectrum {
  double f_mill = 0;                    // Hz
  std::vector<double> f_over_fmill, amplitude;  // one-sided amplitude spectrum, N m
  double a1 = 0, a2 = 0, a_lifters = 0; // peak amplitudes near 1, 2 and L x f_mill
  int lifters = 0;
  int segments = 0;                     // Welch segments averaged
};

// From a drive-torque series (a run's /mill/torque, a lab's torque.csv) at a steady
// sampling step, for from <= t <= to; f_mill in Hz. Welch (8-revolution Hann segments, half
// overlap) with FFTW; peaks are the largest bin within +-10 % of each harmonic.
// `source` names the data in the InputError when there is too little of it.
Spectrum torque_spectrum(const std::vector<double>& t, const std::vector<double>& torque, double f_mill, int lifters,
                         double from, const std::string& source, double to = 1e300);

// The same from a run file: /time, /mill/torque and the /mill attributes.
Spectrum torque_spectrum(const std::string& run, double from);

nlohmann::json to_json(const Spectrum& s);

}  // namespace millsim::measure
