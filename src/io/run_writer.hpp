#pragma once
// Writes one run to HDF5 (schema: docs/output-format.md). The file is written
// under a temporary name and only renamed to its final name by finish(), so a
// file with the final name is always complete.
#include <memory>
#include <string>

#include "instruments/instrument_bank.hpp"
#include "sim/simulation.hpp"

namespace millsim::io {

class RunWriter final : public RunObserver {
 public:
  RunWriter(const std::string& final_path, const MillModel& m);
  ~RunWriter() override;  // removes the temporary file unless finish() ran

  void on_output(const MillModel& m, const MillState& s, const IntervalMeans& means) override;
  void on_instrumented(const MillModel& m, const MillState& s) override;
  void on_step(const MillModel& m, const MillState& s, const Workspace& ws, std::int64_t step_index) override;
  // Adds the run's summary attributes, closes and renames to the final path.
  void finish(const MillModel& m, const MillState& s, const RunResult& r);
  void abandon();  // closes and deletes the temporary file
  const std::string& temp_path() const { return tmp_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string final_, tmp_;
  bool done_ = false;
};

}  // namespace millsim::io
