#pragma once
// Hands a sweep's runs to whoever is free: local worker threads, each waiting on
// its own child processes, and, under mpirun, the other MPI ranks (dynamic
// scheduling: a rank gets its next run when it returns the last). Rank 0 owns the
// catalogue; the other ranks only execute jobs (serve()).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "sweep/job.hpp"

namespace millsim::sweep {

struct World {
  int rank = 0, size = 1;
  bool mpi = false;
};

// MPI only when a launcher started this process (mpirun, srun with PMI/PMIx), so a
// plain `millsim sweep` never touches MPI.
World init_world();
void finalize_world(const World& w);

// The loop of ranks > 0 until rank 0 releases them.
void serve(const World& w, const std::atomic<bool>* stop);

// What `sweep` and `calibrate` share: starts MPI when launched under it, runs
// `coordinator` on rank 0 and serve() on the others, lets the other ranks go
// however rank 0 ends (an error before any run included), and finalizes MPI.
int run_world(const std::atomic<bool>* stop, const std::function<int(const World&)>& coordinator);

struct Counts {
  int done = 0, failed = 0, total = 0;
};

class Scheduler {
 public:
  Scheduler(const World& w, int local_slots, const std::atomic<bool>* stop, bool quiet);
  ~Scheduler();
  // Runs every job; `started` and `finished` are called on this thread (the
  // catalogue's), in completion order. `base` counts the runs already finished.
  void run(const std::vector<JobSpec>& jobs, Counts base, const std::function<void(const JobSpec&, const std::string&)>& started,
           const std::function<void(const JobResult&)>& finished);
  void release();  // tells the other ranks to exit
  int slots() const { return local_ + (w_.mpi ? w_.size - 1 : 0); }

 private:
  World w_;
  int local_;
  const std::atomic<bool>* stop_;
  bool quiet_;
};

std::string worker_name(const World& w, int slot);
std::string now_iso8601();

}  // namespace millsim::sweep
