#include "sweep/catalogue.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "core/error.hpp"

namespace millsim::sweep {
namespace {

constexpr int kFormat = 1;

// One prepared statement; binds by position, steps, finalises on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("catalogue: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(s_, i, v)); }
  Stmt& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
  Stmt& bind(int i, const std::string& v) { return check(sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT)); }
  Stmt& bind_null(int i) { return check(sqlite3_bind_null(s_, i)); }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("catalogue: ") + sqlite3_errmsg(db_));
  }
  std::int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  double f64(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  bool null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }

 private:
  Stmt& check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(std::string("catalogue: ") + sqlite3_errmsg(db_));
    return *this;
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

nlohmann::json parse_or_null(const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json::parse(s); }

std::string values_key(const std::vector<nlohmann::json>& v) { return nlohmann::json(v).dump(); }

// The first key where two plan identities differ, for the refusal line.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b[k] != v) return k;
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) return k;
  return "?";
}

const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS points(
  point INTEGER PRIMARY KEY, origin TEXT NOT NULL, vals TEXT NOT NULL UNIQUE, unit TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs(
  run INTEGER PRIMARY KEY, point INTEGER NOT NULL REFERENCES points(point), seed INTEGER NOT NULL,
  status TEXT NOT NULL CHECK(status IN ('pending','running','done','failed')),
  overrides TEXT NOT NULL, scene_hash TEXT, started TEXT, wall_s REAL, error TEXT, worker TEXT,
  attempts INTEGER NOT NULL DEFAULT 0, measure TEXT, verdict TEXT, model_order INTEGER, overlaps INTEGER,
  objective REAL, UNIQUE(point, seed));
)";

}  // namespace

void Catalogue::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + msg);
  }
}

std::unique_ptr<Catalogue> Catalogue::open_existing(const std::string& dir) {
  std::unique_ptr<Catalogue> c(new Catalogue());
  c->path_ = (std::filesystem::path(dir) / "catalogue.sqlite").string();
  if (!std::filesystem::is_regular_file(c->path_)) throw InputError(dir + ": no sweep catalogue (catalogue.sqlite)");
  if (sqlite3_open_v2(c->path_.c_str(), &c->db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    throw InputError(c->path_ + ": cannot open: " + sqlite3_errmsg(c->db_));
  sqlite3_busy_timeout(c->db_, 10000);
  return c;
}

Catalogue::Catalogue(const std::string& dir, const SweepPlan& plan, const std::string& kind) {
  std::filesystem::create_directories(std::filesystem::path(dir) / "runs");
  path_ = (std::filesystem::path(dir) / "catalogue.sqlite").string();
  const bool existed = std::filesystem::exists(path_);
  if (sqlite3_open(path_.c_str(), &db_) != SQLITE_OK) throw InputError(path_ + ": cannot open: " + sqlite3_errmsg(db_));
  sqlite3_busy_timeout(db_, 10000);
  // A rollback journal, not WAL: WAL needs shared memory, which cluster file systems lack.
  exec("PRAGMA journal_mode=DELETE; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  exec(kSchema);
  if (existed && !meta("plan").is_null()) {
    const nlohmann::json old = meta("plan");
    if (old != plan.canonical)
      throw InputError(plan.source + ": differs from the plan " + dir + " was started with (in '" +
                       first_difference(old, plan.canonical) + "'); use a new --out, or change only the design or seeds");
    if (meta("kind").get<std::string>() != kind)
      throw InputError(dir + ": holds a " + meta("kind").get<std::string>() + ", not a " + kind);
    return;
  }
  exec("BEGIN");
  set_meta("format", kFormat);
  set_meta("kind", kind);
  set_meta("plan", plan.canonical);
  set_meta("target", plan.measure.target);  // resolved, so reports read it from anywhere
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& f : plan.factors) keys.push_back(f.key);
  set_meta("factor_keys", keys);
  exec("COMMIT");
  std::vector<std::string> k;
  for (const auto& f : plan.factors) k.push_back(f.key);
  make_views(k);
}

Catalogue::~Catalogue() {
  if (db_) sqlite3_close(db_);
}

void Catalogue::set_meta(const std::string& key, const nlohmann::json& v) {
  Stmt(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)").bind(1, key).bind(2, v.dump()).step();
}

nlohmann::json Catalogue::meta(const std::string& key) const {
  Stmt s(db_, "SELECT value FROM meta WHERE key = ?");
  s.bind(1, key);
  return s.step() ? nlohmann::json::parse(s.text(0)) : nlohmann::json();
}

void Catalogue::make_views(const std::vector<std::string>& factor_keys) {
  // One column per factor and per moment, so `SELECT * FROM runs_wide` reads as a table in pandas.
  auto quote = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string sql = "CREATE VIEW IF NOT EXISTS runs_wide AS SELECT r.run, r.point, r.seed, r.status, p.origin";
  for (std::size_t i = 0; i < factor_keys.size(); ++i)
    sql += ", json_extract(p.vals, '$[" + std::to_string(i) + "]') AS " + quote(factor_keys[i]);
  for (const char* q : {"E_p", "E_k", "E_r", "p_W_per_kg"})
    for (const char* m : {"mean", "sd"})
      sql += std::string(", json_extract(r.measure, '$.") + q + "." + m + "') AS " + quote(std::string(q) + "." + m);
  sql += ", r.model_order, r.overlaps, r.objective, r.wall_s, r.scene_hash, r.error FROM runs r JOIN points p USING(point)";
  exec(sql);
}

void Catalogue::add_points(const SweepPlan& plan, const std::vector<Point>& pts, const std::string& origin,
                           const std::vector<std::int64_t>& seeds_for) {
  const std::vector<std::int64_t>& seeds = seeds_for.empty() ? plan.seeds : seeds_for;
  std::map<std::string, std::int64_t> known;
  std::set<std::string> wanted;
  for (const auto& p : pts) wanted.insert(values_key(p.values));
  for (const PointRow& r : points()) {
    known[values_key(r.values)] = r.point;
    if (origin == "design" && r.origin == "design" && !wanted.count(values_key(r.values)))
      throw InputError(plan.source + ": the catalogue holds design point " + std::to_string(r.point) + " " +
                       values_key(r.values) + " that this plan's design does not; a plan may only add points");
  }
  std::set<std::pair<std::int64_t, std::int64_t>> have;
  for (const RunRow& r : runs()) have.insert({r.point, r.seed});
  exec("BEGIN");
  try {
    for (const Point& p : pts) {
      const std::string key = values_key(p.values);
      std::int64_t id;
      if (auto it = known.find(key); it != known.end()) {
        id = it->second;
      } else {
        Stmt s(db_, "INSERT INTO points(origin, vals, unit) VALUES(?, ?, ?)");
        s.bind(1, origin).bind(2, key).bind(3, nlohmann::json(p.unit).dump()).step();
        id = sqlite3_last_insert_rowid(db_);
        known[key] = id;
      }
      for (const std::int64_t seed : seeds) {
        if (have.count({id, seed})) continue;
        Stmt s(db_, "INSERT INTO runs(point, seed, status, overrides) VALUES(?, ?, 'pending', ?)");
        s.bind(1, id).bind(2, seed).bind(3, nlohmann::json(run_overrides(plan, p, seed)).dump()).step();
        have.insert({id, seed});
      }
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::vector<RunRow> Catalogue::runs() const {
  Stmt s(db_, "SELECT run, point, seed, status, overrides, scene_hash, started, error, worker, wall_s, attempts, "
              "measure, verdict FROM runs ORDER BY run");
  std::vector<RunRow> out;
  while (s.step()) {
    RunRow r;
    r.run = s.i64(0);
    r.point = s.i64(1);
    r.seed = s.i64(2);
    r.status = s.text(3);
    r.overrides = nlohmann::json::parse(s.text(4)).get<std::vector<std::string>>();
    r.scene_hash = s.text(5);
    r.started = s.text(6);
    r.error = s.text(7);
    r.worker = s.text(8);
    r.wall_s = s.f64(9);
    r.attempts = static_cast<int>(s.i64(10));
    r.measure = parse_or_null(s.text(11));
    r.verdict = parse_or_null(s.text(12));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<PointRow> Catalogue::points() const {
  Stmt s(db_, "SELECT point, origin, vals, unit FROM points ORDER BY point");
  std::vector<PointRow> out;
  while (s.step()) {
    PointRow p;
    p.point = s.i64(0);
    p.origin = s.text(1);
    p.values = nlohmann::json::parse(s.text(2)).get<std::vector<nlohmann::json>>();
    for (const auto& u : nlohmann::json::parse(s.text(3))) p.unit.push_back(u.is_number() ? u.get<double>() : NAN);
    out.push_back(std::move(p));
  }
  return out;
}

void Catalogue::mark_running(std::int64_t run, const std::string& worker, const std::string& started) {
  Stmt(db_, "UPDATE runs SET status = 'running', worker = ?, started = ?, attempts = attempts + 1 WHERE run = ?")
      .bind(1, worker).bind(2, started).bind(3, run).step();
}

void Catalogue::mark_pending(std::int64_t run) {
  Stmt(db_, "UPDATE runs SET status = 'pending' WHERE run = ?").bind(1, run).step();
}

void Catalogue::record(const RunRow& r) {
  Stmt s(db_, "UPDATE runs SET status = ?, scene_hash = ?, wall_s = ?, error = ?, measure = ?, verdict = ?, "
              "model_order = ?, overlaps = ?, objective = ?, worker = COALESCE(?, worker) WHERE run = ?");
  s.bind(1, r.status).bind(2, r.scene_hash).bind(3, r.wall_s);
  if (r.error.empty()) s.bind_null(4); else s.bind(4, r.error);
  if (r.measure.is_null()) s.bind_null(5); else s.bind(5, r.measure.dump());
  if (r.verdict.is_null()) {
    s.bind_null(6).bind_null(7).bind_null(8).bind_null(9);
  } else {
    s.bind(6, r.verdict.dump());
    s.bind(7, r.verdict.value("model_order", std::int64_t{0}));
    s.bind(8, r.verdict.value("overlaps", std::int64_t{0}));
    s.bind(9, r.verdict.value("objective", 0.0));
  }
  if (r.worker.empty()) s.bind_null(10); else s.bind(10, r.worker);
  s.bind(11, r.run).step();
}

}  // namespace millsim::sweep
