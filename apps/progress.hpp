#pragma once
// Progress reporting: a one-line bar redrawn on a terminal, plain lines otherwise.
#include <string>

#include "sim/simulation.hpp"

namespace millsim::apps {

class ProgressReporter {
 public:
  explicit ProgressReporter(std::string label);
  void update(const Progress& p);
  void done();

 private:
  std::string label_;
  bool tty_;
  double last_plain_ = -1e9;
};

// Progress through a known count of items (frames): a bar with the rate and the
// ETA on a terminal, a plain line every 10 s otherwise.
class CountProgress {
 public:
  CountProgress(std::string label, double total, std::string unit);
  void update(double done, double t);  // t: the item's time in s, shown
  void done();

 private:
  std::string label_, unit_;
  double total_;
  bool tty_;
  double start_, last_ = -1e9;
};

}  // namespace millsim::apps
