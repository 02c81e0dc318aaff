#include "sweep/scheduler.hpp"

#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

namespace millsim::sweep {
namespace {

enum Tag { kJob = 1, kResult = 2, kStop = 3 };

// Once per process: a second STOP would wait for a rank that has already left.
bool g_released = false;

void release_ranks(const World& w) {
  if (g_released || !w.mpi) return;
  g_released = true;
  for (int r = 1; r < w.size; ++r) MPI_Send("", 0, MPI_CHAR, r, kStop, MPI_COMM_WORLD);
}

void send(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag, MPI_Status* st) {
  MPI_Status probe;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &probe);
  int n = 0;
  MPI_Get_count(&probe, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, st);
  return text;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string hostname() {
  char b[256] = {0};
  ::gethostname(b, sizeof b - 1);
  return b;
}

std::string duration_text(double s) {
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else if (s >= 60) std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(b, sizeof b, "%ds", static_cast<int>(s));
  return b;
}

}  // namespace

World init_world() {
  World w;
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return w;
  int provided = 0;
  // Only this thread calls MPI; worker threads wait on child processes.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  w.mpi = true;
  return w;
}

void finalize_world(const World& w) {
  if (w.mpi) MPI_Finalize();
}

std::string worker_name(const World& w, int slot) {
  return hostname() + (w.mpi ? ":rank" + std::to_string(w.rank) : std::string()) + ":" + std::to_string(slot);
}

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

void serve(const World& w, const std::atomic<bool>* stop) {
  const std::string me = worker_name(w, 0);
  while (true) {
    MPI_Status st;
    MPI_Status probe;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &probe);
    if (probe.MPI_TAG == kStop) {
      (void)receive(0, kStop, &st);
      return;
    }
    const JobSpec job = job_from_json(nlohmann::json::parse(receive(0, kJob, &st)));
    send(to_json(execute(job, me, stop)).dump(), 0, kResult);
  }
}

Scheduler::Scheduler(const World& w, int local_slots, const std::atomic<bool>* stop, bool quiet)
    : w_(w), local_(local_slots), stop_(stop), quiet_(quiet) {}

Scheduler::~Scheduler() { release(); }

void Scheduler::release() { release_ranks(w_); }

int run_world(const std::atomic<bool>* stop, const std::function<int(const World&)>& coordinator) {
  const World w = init_world();
  struct Finalize {
    World w;
    ~Finalize() {
      release_ranks(w);
      finalize_world(w);
    }
  } fin{w};
  if (w.rank > 0) {
    serve(w, stop);
    return 0;
  }
  return coordinator(w);
}

void Scheduler::run(const std::vector<JobSpec>& jobs, Counts base,
                    const std::function<void(const JobSpec&, const std::string&)>& started,
                    const std::function<void(const JobResult&)>& finished) {
  std::deque<const JobSpec*> todo;
  for (const auto& j : jobs) todo.push_back(&j);
  std::mutex mu;
  std::deque<JobResult> results;
  std::map<int, std::thread> threads;  // local slot -> its thread
  std::vector<int> free_local;
  for (int s = local_ - 1; s >= 0; --s) free_local.push_back(s);
  std::vector<int> free_ranks;
  if (w_.mpi)
    for (int r = w_.size - 1; r >= 1; --r) free_ranks.push_back(r);
  std::map<std::int64_t, int> local_slot_of;  // run -> slot
  int running = 0;
  Counts c = base;
  const double t0 = now_s();
  double walls = 0, last_line = -1e9;
  int timed = 0;
  const bool tty = ::isatty(2);

  auto line = [&](bool force) {
    if (quiet_) return;
    const double t = now_s();
    if (!force && t - last_line < (tty ? 1.0 : 10.0)) return;
    last_line = t;
    const int left = c.total - c.done - c.failed;
    const int active = std::max(1, slots());
    std::string eta = "?";
    if (timed > 0) eta = duration_text(std::max(0.0, (left * walls / timed) / active));
    std::fprintf(stderr, "%ssweep: %d of %d done, %d failed, %d running, %zu waiting, %s elapsed, ETA %s%s",
                 tty ? "\r" : "", c.done, c.total, c.failed, running, todo.size(), duration_text(t - t0).c_str(),
                 eta.c_str(), tty ? "   " : "\n");
    std::fflush(stderr);
  };

  auto take = [&](const JobResult& r) {
    --running;
    if (r.status == "done") ++c.done;
    if (r.status == "failed") ++c.failed;
    if (r.status != "interrupted") {
      walls += r.wall_s;
      ++timed;
    }
    finished(r);
    line(false);
  };

  while (true) {
    const bool stopping = stop_ && stop_->load();
    while (!stopping && !todo.empty() && !free_local.empty()) {
      const JobSpec* j = todo.front();
      todo.pop_front();
      const int slot = free_local.back();
      free_local.pop_back();
      const std::string who = worker_name(w_, slot);
      started(*j, who);
      ++running;
      local_slot_of[j->run] = slot;
      if (threads.count(slot)) threads[slot].join();
      threads[slot] = std::thread([&, j, who] {
        JobResult r = execute(*j, who, stop_);
        std::lock_guard<std::mutex> g(mu);
        results.push_back(std::move(r));
      });
    }
    while (!stopping && !todo.empty() && !free_ranks.empty()) {
      const JobSpec* j = todo.front();
      todo.pop_front();
      const int rank = free_ranks.back();
      free_ranks.pop_back();
      started(*j, "rank" + std::to_string(rank));
      ++running;
      send(to_json(*j).dump(), rank, kJob);
    }
    if (running == 0 && (todo.empty() || stopping)) break;
    {
      std::deque<JobResult> got;
      {
        std::lock_guard<std::mutex> g(mu);
        got.swap(results);
      }
      for (const JobResult& r : got) {
        free_local.push_back(local_slot_of.at(r.run));
        local_slot_of.erase(r.run);
        take(r);
      }
    }
    if (w_.mpi) {
      int flag = 1;
      while (flag) {
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
        if (!flag) break;
        const JobResult r = result_from_json(nlohmann::json::parse(receive(st.MPI_SOURCE, kResult, &st)));
        free_ranks.push_back(st.MPI_SOURCE);
        take(r);
      }
    }
    line(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& [slot, t] : threads) t.join();
  line(true);
  if (!quiet_ && tty) std::fprintf(stderr, "\n");
}

}  // namespace millsim::sweep
