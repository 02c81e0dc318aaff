#pragma once
// One run of a sweep, as a worker executes it: `millsim run` and `millsim measure`
// as child processes in the sweep directory, so a crash or a bad point costs that
// run only. The result is written to runs/rNNNNNN.json (temporary name, renamed
// when complete) before it is reported, so a sweep killed in between adopts it on
// restart instead of running it again.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/plan.hpp"

namespace millsim::sweep {

struct JobSpec {
  std::int64_t run = 0;
  std::string dir;    // the sweep directory (absolute)
  std::string scene;  // the base scene (absolute)
  std::vector<std::string> overrides;
  MeasureSpec measure;
  Keep keep = Keep::None;
};

struct JobResult {
  std::int64_t run = 0;
  std::string status;  // done | failed | interrupted
  std::string error, scene_hash, worker;
  double wall_s = 0;
  nlohmann::json measure;
};

nlohmann::json to_json(const JobSpec& j);
JobSpec job_from_json(const nlohmann::json& j);
nlohmann::json to_json(const JobResult& r);
JobResult result_from_json(const nlohmann::json& j);

std::string run_stem(std::int64_t run);  // "runs/r000012", relative to the sweep directory

// Runs the job to its end (or to `stop`); never throws for a failing run.
JobResult execute(const JobSpec& job, const std::string& worker, const std::atomic<bool>* stop);

// The result file a finished job left, if complete; null otherwise.
nlohmann::json read_result_file(const std::string& dir, std::int64_t run);

// This executable, for the children.
std::string self_exe();

}  // namespace millsim::sweep
