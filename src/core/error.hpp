#pragma once
// One error type for bad input: the message is the one line the user sees
// ("FILE: key: what is wrong"), so callers must put the file and key in it.
#include <stdexcept>
#include <string>

namespace millsim {
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace millsim
