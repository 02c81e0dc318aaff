// Fuzz target: the tracker's corrections file (`millsim track --corrections`,
// docs/tracker.md) and its check against the frame size (docs/fuzzing.md).
//
// Input: the bytes of the CSV (columns frame, x_px, y_px), written to FOLDER/corr.csv;
// the corrections read are then checked against a 320 x 240 px frame.
//
// The only accepted failure is millsim::InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <map>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "tracker/colour_tracker.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = millsim::fuzz::scratch_dir("corrections") / "corr.csv";
  millsim::fuzz::write_bytes(path, reinterpret_cast<const char*>(data), size);
  try {
    std::map<int, int> line_of;
    const auto c = millsim::tracker::read_corrections(path.string(), &line_of);
    millsim::tracker::check_corrections_in_frame(c, line_of, path.string(), 320, 240);
  } catch (const millsim::InputError& e) {
    millsim::fuzz::note(e.what());
  }
  return 0;
}
