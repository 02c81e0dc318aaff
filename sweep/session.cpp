#include "sweep/session.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <thread>

#include "core/error.hpp"

namespace millsim::sweep {

Session::Session(const World& w, SweepPlan plan, const SessionOptions& o, const std::string& kind,
                 const std::atomic<bool>* stop)
    : w_(w), plan_(std::move(plan)), opt_(o), stop_(stop) {
  opt_.dir = std::filesystem::absolute(o.dir).lexically_normal().string();
  plan_.scene = std::filesystem::absolute(plan_.scene).lexically_normal().string();
  // Absolute, so workers, reports and a resumed sweep read it from any directory.
  if (!plan_.measure.target.empty()) {
    const auto hash = plan_.measure.target.find('#');
    const std::string file = plan_.measure.target.substr(0, hash);
    plan_.measure.target = std::filesystem::absolute(file).lexically_normal().string() +
                           (hash == std::string::npos ? "" : plan_.measure.target.substr(hash));
  }
  target_ = load_target(plan_);
  int local = o.workers;
  if (local < 0) local = w.mpi && w.size > 1 ? 0 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (local == 0 && !(w.mpi && w.size > 1)) local = 1;
  sched_ = std::make_unique<Scheduler>(w, local, stop, o.quiet);
  std::filesystem::create_directories(opt_.dir);
  // Two sweeps in one directory would run the same runs and race on the catalogue.
  const std::string lock = opt_.dir + "/sweep.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw InputError(lock + ": cannot open");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw InputError(opt_.dir + ": another sweep or calibration is working in this directory");
  cat_ = std::make_unique<Catalogue>(opt_.dir, plan_, kind);
}

Session::~Session() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

RunRow Session::row_of(const JobResult& r) const {
  RunRow row;
  row.run = r.run;
  row.status = r.status;
  row.error = r.error;
  row.scene_hash = r.scene_hash;
  row.wall_s = r.wall_s;
  row.worker = r.worker;
  row.measure = r.measure;
  if (r.status == "done" && target_) {
    try {
      row.verdict = verdict(*target_, r.measure);
    } catch (const std::exception& e) {
      row.status = "failed";
      row.error = std::string("verdict: ") + e.what();
    }
  }
  return row;
}

Counts Session::run_points(const std::vector<Point>& points, const std::string& origin,
                           const std::vector<std::int64_t>& seeds, bool only_these) {
  if (!only_these) cat_->add_points(plan_, points, origin, seeds);
  std::set<std::int64_t> wanted;
  if (only_these) {
    std::set<std::string> keys;
    for (const auto& p : points) keys.insert(nlohmann::json(p.values).dump());
    for (const auto& p : cat_->points())
      if (keys.count(nlohmann::json(p.values).dump())) wanted.insert(p.point);
  }
  std::vector<JobSpec> todo;
  Counts c;
  for (const RunRow& r : cat_->runs()) {
    if (only_these && !wanted.count(r.point)) continue;
    ++c.total;
    if (r.status == "done") {
      ++c.done;
      continue;
    }
    if (r.status == "failed" && !opt_.retry_failed) {
      ++c.failed;
      continue;
    }
    if (r.status != "failed") {
      // A sweep killed after a run's result was renamed complete but before the row
      // said so: the run counts, it is not repeated.
      const nlohmann::json left = read_result_file(opt_.dir, r.run);
      if (!left.is_null() && (left["status"] == "done" || left["status"] == "failed")) {
        const RunRow row = row_of(result_from_json(left));
        cat_->record(row);
        ++(row.status == "done" ? c.done : c.failed);
        continue;
      }
    }
    JobSpec j;
    j.run = r.run;
    j.dir = opt_.dir;
    j.scene = plan_.scene;
    j.overrides = r.overrides;
    j.measure = plan_.measure;
    j.keep = plan_.keep;
    todo.push_back(std::move(j));
  }
  if (todo.empty() || stopped()) return c;
  Counts base = c;
  sched_->run(
      todo, base, [&](const JobSpec& j, const std::string& who) { cat_->mark_running(j.run, who, now_iso8601()); },
      [&](const JobResult& r) {
        if (r.status == "interrupted") {
          cat_->mark_pending(r.run);
          return;
        }
        const RunRow row = row_of(r);
        cat_->record(row);
        ++(row.status == "done" ? c.done : c.failed);
      });
  return c;
}

}  // namespace millsim::sweep
