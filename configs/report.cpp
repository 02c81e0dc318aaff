#include "configs/report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "configs/curves.hpp"
#include "configs/transition.hpp"
#include "io/atomic_text.hpp"
#include "measure/json_file.hpp"
#include "plots/gnuplot.hpp"

namespace millsim::configs {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void write_text(const std::string& path, const std::string& text) { io::write_text_atomically(path, text); }

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(8);
  o << v;
  return o.str();
}
nlohmann::json jnum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The transitions read from the curves: hinge breakpoints of the thesis's three curves,
// and the speed at which half the charge centrifuges.
struct Reading {
  std::string key, curve, label;
  bool crossing = false;
  double level = 0;
};
const std::vector<Reading>& readings() {
  static const std::vector<Reading> r = {
      {"entropy", "E_entropy", "entropy S/k (hinge)", false, 0},
      {"mean_energy", "E_mean", "mean energy mu_E (hinge)", false, 0},
      {"fluctuation", "E_sd", "fluctuation sigma_E (hinge)", false, 0},
      {"half_centrifuged", "centrifuged", "half the charge centrifuged", true, 0.5},
  };
  return r;
}

plots::ErrorPoints series_of(const Curve& c, const std::string& title) {
  plots::ErrorPoints e;
  e.title = title;
  for (const CurvePoint& p : c) {
    e.x.push_back(p.speed);
    e.y.push_back(p.mean);
    e.lo.push_back(std::isfinite(p.lo) ? p.lo : p.mean);
    e.hi.push_back(std::isfinite(p.hi) ? p.hi : p.mean);
  }
  return e;
}

// The occupancy grid of one run, scaled to its own peak (configurations hold 37 or 1,476
// bodies: the shape of the charge is what compares).
plots::Grid grid_of(const nlohmann::json& occ) {
  plots::Grid g;
  if (!occ.is_object() || !occ.contains("mean_bodies")) return g;
  g.nx = g.ny = occ["bins"].get<int>();
  g.x0 = g.y0 = occ["extent_m"][0].get<double>();
  g.x1 = g.y1 = occ["extent_m"][1].get<double>();
  double peak = 0;
  for (const auto& v : occ["mean_bodies"]) {
    const double x = v.is_number() ? v.get<double>() : kNaN;
    g.v.push_back(x);
    if (x > peak) peak = x;
  }
  for (double& v : g.v)
    if (std::isfinite(v) && peak > 0) v /= peak;
  return g;
}

}  // namespace

nlohmann::json write_report(const ComparePlan& plan, const std::map<std::string, std::vector<RunValues>>& runs,
                            const std::string& out_dir) {
  fs::create_directories(out_dir);
  std::map<std::string, std::map<std::string, Curve>> curves;
  for (const Config& c : plan.configs) curves[c.name] = curves_of(runs.count(c.name) ? runs.at(c.name) : std::vector<RunValues>{});

  // runs.csv and points.csv: one row per run, and per configuration and speed.
  std::ostringstream rc, pc;
  rc << "config,speed_percent,seed";
  pc << "config,speed_percent,seeds";
  for (const Quantity& q : quantities()) {
    rc << "," << q.key;
    pc << "," << q.key << "," << q.key << ".lo," << q.key << ".hi";
  }
  rc << "\n";
  pc << "\n";
  for (const Config& c : plan.configs) {
    if (runs.count(c.name))
      for (const RunValues& r : runs.at(c.name)) {
        rc << c.name << "," << num(r.speed) << "," << r.seed;
        for (const Quantity& q : quantities()) rc << "," << num(r.v.at(q.key));
        rc << "\n";
      }
    for (double s : plan.speeds) {
      int n = 0;
      std::ostringstream row;
      for (const Quantity& q : quantities()) {
        const CurvePoint* p = nullptr;
        if (curves[c.name].count(q.key))
          for (const CurvePoint& x : curves[c.name][q.key])
            if (x.speed == s) p = &x;
        if (p) n = std::max(n, p->n);
        row << "," << (p ? num(p->mean) : "") << "," << (p ? num(p->lo) : "") << "," << (p ? num(p->hi) : "");
      }
      if (n > 0) pc << c.name << "," << num(s) << "," << n << row.str() << "\n";
    }
  }
  write_text(out_dir + "/runs.csv", rc.str());
  write_text(out_dir + "/points.csv", pc.str());

  // Transitions, per configuration.
  nlohmann::json j;
  j["plan"] = plan.source;
  j["speeds_percent"] = plan.speeds;
  j["reference_speeds_percent"] = plan.reference_speeds;
  std::ostringstream tc;
  tc << "config,reading,speed_percent,lo,hi,slope_below,slope_above\n";
  std::vector<plots::CategorySeries> tseries(readings().size());
  for (std::size_t k = 0; k < readings().size(); ++k) tseries[k].title = readings()[k].label;
  for (const Config& c : plan.configs) {
    nlohmann::json cj;
    cj["name"] = c.name;
    cj["label"] = c.label;
    cj["scene"] = c.scene;
    cj["set"] = c.sets;
    cj["runs"] = runs.count(c.name) ? runs.at(c.name).size() : 0;
    // As the runs record it (the slowest speed's first seed; speed itself varies).
    if (runs.count(c.name) && !runs.at(c.name).empty()) {
      nlohmann::json cfg = runs.at(c.name).front().configuration;
      cfg.erase("speed_percent_critical");
      cj["configuration"] = cfg;
    }
    for (std::size_t k = 0; k < readings().size(); ++k) {
      const Reading& r = readings()[k];
      Transition t;
      t.speed = t.lo = t.hi = t.slope_below = t.slope_above = kNaN;
      if (curves[c.name].count(r.curve)) {
        const Curve& cu = curves[c.name][r.curve];
        t = r.crossing ? crossing_of(cu, r.level, 1 + k) : transition_of(cu, 1 + k);
        if (r.crossing) t.slope_below = t.slope_above = kNaN;
      }
      cj["transitions"][r.key] = {{"speed_percent", jnum(t.speed)}, {"ci95", {jnum(t.lo), jnum(t.hi)}},
                                  {"slope_below", jnum(t.slope_below)}, {"slope_above", jnum(t.slope_above)},
                                  {"reading", r.label}};
      tc << c.name << "," << r.key << "," << num(t.speed) << "," << num(t.lo) << "," << num(t.hi) << ","
         << num(t.slope_below) << "," << num(t.slope_above) << "\n";
      tseries[k].y.push_back(t.speed);
      tseries[k].lo.push_back(std::isfinite(t.lo) ? t.lo : t.speed);
      tseries[k].hi.push_back(std::isfinite(t.hi) ? t.hi : t.speed);
    }
    for (const Quantity& q : quantities()) {
      nlohmann::json pts = nlohmann::json::array();
      if (curves[c.name].count(q.key))
        for (const CurvePoint& p : curves[c.name][q.key])
          pts.push_back({{"speed_percent", p.speed}, {"mean", p.mean}, {"ci95", {jnum(p.lo), jnum(p.hi)}}, {"seeds", p.n}});
      cj["curves"][q.key] = pts;
    }
    j["configs"].push_back(cj);
  }
  write_text(out_dir + "/transitions.csv", tc.str());
  nlohmann::json qj = nlohmann::json::array();
  for (const Quantity& q : quantities()) qj.push_back({{"key", q.key}, {"unit", q.unit}, {"meaning", q.meaning}});
  j["quantities"] = qj;

  // Figures.
  std::vector<plots::VLine> refs;
  for (const auto& [name, s] : plan.reference_speeds) refs.push_back({s, name + " " + num(s)});
  auto panel = [&](const std::string& key, const std::string& ylabel) {
    plots::Panel p;
    p.ylabel = ylabel;
    for (const Config& c : plan.configs)
      p.series.push_back(series_of(curves[c.name].count(key) ? curves[c.name][key] : Curve{}, c.label));
    return p;
  };
  const std::string xlabel = "mill speed [% of critical, N_c = sqrt(g/R)]";
  plots::error_panels(out_dir + "/curves.png",
                      "Entropy, mean energy and energy fluctuation of a charge body against speed (thesis Fig. 5-6), 95 % over seeds",
                      xlabel,
                      {panel("E_entropy", "entropy of E [nats, J/kg]"), panel("E_mean", "mean E = E_p + E_k [J/kg]"),
                       panel("E_sd", "sd of E [J/kg]")},
                      refs);
  plots::error_panels(out_dir + "/charge.png", "The charge against speed, 95 % over seeds", xlabel,
                      {panel("centrifuged", "fraction centrifuging"), panel("power_W_per_kg", "drive power [W/kg]"),
                       panel("shoulder_deg", "shoulder [deg from bottom]"), panel("toe_deg", "toe [deg from bottom]"),
                       panel("Er_mean", "mean E_r [J/kg]")},
                      refs);
  std::vector<std::string> names;
  for (const Config& c : plan.configs) names.push_back(c.name);
  plots::interval_chart(out_dir + "/transitions.png", "Transition speeds read from the curves, 95 % bootstrap over seeds",
                        "mill speed [% of critical]", names, tseries, refs);
  if (!plan.profile_speeds.empty()) {
    std::vector<std::string> cols;
    for (double s : plan.profile_speeds) cols.push_back(num(s) + " %");
    std::vector<std::vector<plots::Grid>> grids;
    for (const Config& c : plan.configs) {
      grids.emplace_back();
      for (double s : plan.profile_speeds) {
        // The lowest seed's run: a profile, not an average of profiles.
        const RunValues* best = nullptr;
        if (runs.count(c.name))
          for (const RunValues& r : runs.at(c.name))
            if (r.speed == s && (!best || r.seed < best->seed)) best = &r;
        grids.back().push_back(best ? grid_of(best->occupancy) : plots::Grid{});
      }
    }
    double R = 0;
    for (const auto& row : grids)
      for (const auto& g : row)
        if (!g.v.empty()) R = g.x1;
    for (auto& row : grids)
      for (auto& g : row)
        if (g.v.empty()) g.x0 = g.y0 = -R, g.x1 = g.y1 = R;  // not run yet: the mill's outline alone
    plots::heat_map_table(out_dir + "/profiles.png", "Time-averaged charge occupancy (each map scaled to its peak; +x the lifted side)", "",
                          names, cols, grids, R);
  }
  measure::write_json(out_dir + "/report.json", j);
  return j;
}

}  // namespace millsim::configs
