#pragma once
// A sweep plan (docs/sweep-format.md): a base scene, factors over scene keys, a
// design that picks points in the factors' space, seeds per point, what to measure
// and what to keep. Parsed and checked before any run starts.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace millsim::sweep {

// One factor: a scene key (any `--set` key) and the values it may take, either a
// list (numbers or strings) or a numeric range mapped from the unit interval.
struct Factor {
  std::string key;
  std::vector<nlohmann::json> values;  // a list; empty for a range
  double lo = 0, hi = 0;               // a range
  bool log = false;                    // range mapped on a log scale
  bool integer = false;                // range values rounded to whole numbers
  int levels = 0;                      // grid levels of a range
  bool is_range() const { return values.empty(); }
  // u in [0, 1] -> a value; a list is cut into equal bins.
  nlohmann::json at(double u) const;
  // The inverse for ranges: a value -> u (calibration works in the unit box).
  double unit(double value) const;
};

enum class DesignKind { Grid, Sobol, Lhs, Table };

struct Design {
  DesignKind kind = DesignKind::Grid;
  int points = 0;          // Sobol, LHS
  std::uint64_t seed = 1;  // LHS
  std::string table;       // Table: CSV path, header = factor keys
};

enum class Keep { Run, Reduced, None };

struct MeasureSpec {
  std::string body;                 // "" = the run's first instrumented body
  std::optional<double> from, to;   // s; default the scene's measure.from and the run's end
  std::string target;               // LAB folder, measure JSON or FILE.json#section; "" = none
  std::vector<std::string> measurands;  // "E_p.mean", ...; default the eight moments
};

struct SweepPlan {
  std::string source;                 // the plan file, for messages
  std::string scene;                  // base scene, absolute or relative to the working directory
  std::vector<std::string> sets;      // fixed overrides of every run
  std::vector<Factor> factors;
  Design design;
  std::vector<std::int64_t> seeds;
  MeasureSpec measure;
  Keep keep = Keep::None;
  nlohmann::json canonical;           // what identifies the plan's runs (catalogue meta)
};

// Reads and checks the plan; throws InputError "PLAN: key: what" (no run starts).
SweepPlan load_plan(const std::string& path);
SweepPlan load_plan_text(const std::string& text, const std::string& source, const std::string& base_dir);

// A point: one value per factor, in the factors' order; `unit` its place in the
// unit box (ranges only; lists give the bin centre).
struct Point {
  std::vector<nlohmann::json> values;
  std::vector<double> unit;
};

// The design's points, in a fixed order (grids vary the last factor fastest).
std::vector<Point> design_points(const SweepPlan& plan);
Point point_at(const SweepPlan& plan, const std::vector<double>& unit);

// A value as the TOML text `--set` reads ("0.35", "\"scaled\"", "12").
std::string toml_text(const nlohmann::json& v);

// Every override of one run, in a fixed order: the plan's sets, the factors, the seed.
std::vector<std::string> run_overrides(const SweepPlan& plan, const Point& p, std::int64_t seed);

}  // namespace millsim::sweep
