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

}  // namespace millsim::apps
