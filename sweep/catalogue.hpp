#pragma once
// The sweep catalogue: DIR/catalogue.sqlite, one row per run (docs/sweep-format.md,
// The catalogue). Only the process that owns it (the pool, or MPI rank 0) writes.
// Every change is its own transaction, so a killed sweep leaves the rows as they
// were at the last completed change.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/plan.hpp"

struct sqlite3;

namespace millsim::sweep {

struct RunRow {
  std::int64_t run = 0, point = 0, seed = 0;
  std::string status;  // pending | running | done | failed
  std::vector<std::string> overrides;
  std::string scene_hash, started, error, worker;
  double wall_s = 0;
  int attempts = 0;
  nlohmann::json measure, verdict;  // null until done
};

struct PointRow {
  std::int64_t point = 0;
  std::string origin;  // design | proposed
  std::vector<nlohmann::json> values;
  std::vector<double> unit;
};

class Catalogue {
 public:
  // Creates DIR/catalogue.sqlite for this plan, or opens it and refuses (InputError)
  // a plan whose identity (plan.canonical) differs from the one it was made with.
  Catalogue(const std::string& dir, const SweepPlan& plan, const std::string& kind);
  ~Catalogue();
  Catalogue(const Catalogue&) = delete;
  Catalogue& operator=(const Catalogue&) = delete;

  // Read-only, for reports: no plan check.
  static std::unique_ptr<Catalogue> open_existing(const std::string& dir);

  // Adds the points and their runs (one per seed) that are not there yet, in order;
  // refuses (InputError) when a catalogued design point is not among `points`, so a
  // changed plan cannot silently mix two sweeps. Proposed points are not checked.
  // `seeds` replaces the plan's seeds for these points (calibrate's replicates).
  void add_points(const SweepPlan& plan, const std::vector<Point>& points, const std::string& origin,
                  const std::vector<std::int64_t>& seeds = {});

  std::vector<RunRow> runs() const;
  std::vector<PointRow> points() const;
  nlohmann::json meta(const std::string& key) const;

  void mark_running(std::int64_t run, const std::string& worker, const std::string& started);
  void mark_pending(std::int64_t run);
  void record(const RunRow& finished);  // done or failed, with its measure and verdict

  const std::string& path() const { return path_; }

 private:
  Catalogue() = default;
  void exec(const std::string& sql) const;
  void set_meta(const std::string& key, const nlohmann::json& v);
  void make_views(const std::vector<std::string>& factor_keys);
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace millsim::sweep
