#pragma once
// A sweep directory being worked on: the plan, its catalogue and the scheduler.
// `sweep` runs the design once; `calibrate` adds proposed points batch by batch.
// Resuming is the same code as starting: whatever the catalogue lacks is run.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "sweep/catalogue.hpp"
#include "sweep/scheduler.hpp"
#include "sweep/verdict.hpp"

namespace millsim::sweep {

struct SessionOptions {
  std::string dir;
  int workers = 0;  // local slots; < 0: the default (cores, or 0 on an MPI rank 0 with other ranks)
  bool retry_failed = false;
  bool quiet = false;
};

class Session {
 public:
  // Rank 0 only. Reads nothing but what the plan names; throws InputError before any run.
  Session(const World& w, SweepPlan plan, const SessionOptions& o, const std::string& kind,
          const std::atomic<bool>* stop);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  // Adds the points (and their seeds' runs) and runs every run not finished yet. With
  // `only_these`, the points are already in the catalogue (each with its own seeds) and
  // only their runs are run: a diagnosis's confirmation must not run what an
  // interrupted one left pending.
  Counts run_points(const std::vector<Point>& points, const std::string& origin,
                    const std::vector<std::int64_t>& seeds = {}, bool only_these = false);
  Catalogue& catalogue() { return *cat_; }
  const SweepPlan& plan() const { return plan_; }
  const std::optional<Target>& target() const { return target_; }
  Scheduler& scheduler() { return *sched_; }
  bool stopped() const { return stop_ && stop_->load(); }

 private:
  RunRow row_of(const JobResult& r) const;
  World w_;
  SweepPlan plan_;
  SessionOptions opt_;
  std::optional<Target> target_;
  std::unique_ptr<Catalogue> cat_;
  std::unique_ptr<Scheduler> sched_;
  const std::atomic<bool>* stop_;
  int lock_fd_ = -1;
};

}  // namespace millsim::sweep
