#include "sweep/report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.hpp"
#include "measure/compare.hpp"
#include "plots/gnuplot.hpp"
#include "sweep/catalogue.hpp"
#include "sweep/verdict.hpp"

namespace millsim::sweep {
namespace fs = std::filesystem;
namespace {

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  if (v.is_number_float()) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v.get<double>());
    return b;
  }
  return v.dump();
}

std::vector<std::string> moments() {
  std::vector<std::string> m;
  for (const auto& q : measure::kMoments) m.push_back(std::string(q[0]) + "." + q[1]);
  return m;
}

// Written under a temporary name and renamed, as every output.
class CsvOut {
 public:
  explicit CsvOut(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp"), out_(tmp_) {}
  void row(const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << cells[i];
    out_ << "\n";
  }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error(tmp_ + ": cannot write");
    fs::rename(tmp_, path_);
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
};

std::string safe_name(const std::string& key) {
  std::string s;
  for (char c : key) s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_';
  return s;
}

}  // namespace

ReportSummary write_report(const std::string& dir, const std::string& out_dir) {
  const auto cat = Catalogue::open_existing(dir);
  const std::vector<std::string> keys = cat->meta("factor_keys").get<std::vector<std::string>>();
  const nlohmann::json plan = cat->meta("plan");
  std::map<std::int64_t, PointRow> points;
  for (auto& p : cat->points()) points[p.point] = p;
  const std::vector<RunRow> runs = cat->runs();
  fs::create_directories(out_dir);
  ReportSummary s;
  s.runs_csv = (fs::path(out_dir) / "runs.csv").string();
  s.points_csv = (fs::path(out_dir) / "points.csv").string();
  const std::vector<std::string> ms = moments();

  {
    CsvOut csv(s.runs_csv);
    std::vector<std::string> head = {"run", "point", "seed", "status"};
    for (const auto& k : keys) head.push_back(csv_cell(k));
    for (const auto& m : ms) head.insert(head.end(), {m, m + ".lo", m + ".hi"});
    head.insert(head.end(), {"model_order", "overlaps", "objective", "wall_s", "scene_hash", "worker", "error"});
    csv.row(head);
    for (const RunRow& r : runs) {
      ++s.runs;
      s.done += r.status == "done";
      s.failed += r.status == "failed";
      std::vector<std::string> c = {std::to_string(r.run), std::to_string(r.point), std::to_string(r.seed), r.status};
      for (const auto& v : points.at(r.point).values) c.push_back(csv_cell(v));
      for (const auto& m : ms) {
        if (r.measure.is_null()) {
          c.insert(c.end(), {"", "", ""});
          continue;
        }
        const Moment mo = moment(r.measure, m);
        c.insert(c.end(), {csv_cell(mo.value), csv_cell(mo.lo), csv_cell(mo.hi)});
      }
      const bool v = !r.verdict.is_null();
      c.push_back(v ? csv_cell(r.verdict["model_order"]) : "");
      c.push_back(v ? csv_cell(r.verdict["overlaps"]) : "");
      c.push_back(v ? csv_cell(r.verdict["objective"]) : "");
      c.push_back(r.status == "done" || r.status == "failed" ? csv_cell(r.wall_s) : "");
      c.insert(c.end(), {r.scene_hash, csv_cell(r.worker), csv_cell(r.error)});
      csv.row(c);
    }
    csv.close();
  }

  // Per point: the seeds' mean of each moment and their spread, and the best verdict.
  {
    CsvOut csv(s.points_csv);
    std::vector<std::string> head = {"point", "origin", "runs_done"};
    for (const auto& k : keys) head.push_back(csv_cell(k));
    for (const auto& m : ms) head.insert(head.end(), {m, m + ".seed_sd"});
    head.insert(head.end(), {"model_order_max", "model_order_mean"});
    csv.row(head);
    for (const auto& [id, p] : points) {
      std::vector<std::vector<double>> vals(ms.size());
      std::vector<int> orders;
      for (const RunRow& r : runs) {
        if (r.point != id || r.status != "done") continue;
        for (std::size_t k = 0; k < ms.size(); ++k) vals[k].push_back(moment(r.measure, ms[k]).value);
        if (!r.verdict.is_null()) orders.push_back(r.verdict["model_order"].get<int>());
      }
      std::vector<std::string> c = {std::to_string(id), p.origin, std::to_string(vals[0].size())};
      for (const auto& v : p.values) c.push_back(csv_cell(v));
      for (const auto& v : vals) {
        double mean = 0, var = 0;
        for (double x : v) mean += x / v.size();
        for (double x : v) var += (x - mean) * (x - mean) / std::max<std::size_t>(1, v.size() - 1);
        c.push_back(v.empty() ? "" : csv_cell(mean));
        c.push_back(v.size() < 2 ? "" : csv_cell(std::sqrt(var)));
      }
      int mx = 0;
      double mean = 0;
      for (int o : orders) {
        mx = std::max(mx, o);
        mean += static_cast<double>(o) / orders.size();
      }
      c.push_back(orders.empty() ? "" : std::to_string(mx));
      c.push_back(orders.empty() ? "" : csv_cell(mean));
      csv.row(c);
    }
    csv.close();
  }

  // The target's band, when the sweep was judged against one.
  std::optional<measure::MeasureSet> target;
  const nlohmann::json resolved = cat->meta("target");
  const std::string target_spec = resolved.is_string() ? resolved.get<std::string>() : "";
  std::string target_path;
  for (const RunRow& r : runs)
    if (!r.verdict.is_null()) {
      target_path = target_spec;
      break;
    }
  if (!target_path.empty()) {
    // A target moved since the sweep only loses its band.
    try {
      target = measure::load_measure_set(target_path, measure::LoadOptions{});
    } catch (const std::exception&) {
    }
  }
  for (std::size_t f = 0; f < keys.size(); ++f) {
    for (const auto& m : ms) {
      plots::ErrorPoints e{"runs (95 % interval)", {}, {}, {}, {}};
      bool numeric = true;
      for (const RunRow& r : runs) {
        if (r.status != "done") continue;
        const nlohmann::json& v = points.at(r.point).values[f];
        if (!v.is_number()) {
          numeric = false;
          break;
        }
        const Moment mo = moment(r.measure, m);
        e.x.push_back(v.get<double>());
        e.y.push_back(mo.value);
        e.lo.push_back(mo.lo);
        e.hi.push_back(mo.hi);
      }
      if (!numeric || e.x.empty()) continue;
      std::optional<plots::Band> band;
      if (target) {
        const Moment t = moment(target->summary, m);
        band = plots::Band{t.value, t.lo, t.hi, "target and its 95 % interval"};
      }
      const std::string png = (fs::path(out_dir) / (safe_name(m) + "_vs_" + safe_name(keys[f]) + ".png")).string();
      plots::error_plot(png, m + " against " + keys[f], keys[f], m, {e}, band ? &*band : nullptr);
      ++s.figures;
    }
  }
  // The thesis's Fig. 4-22/5-1: runs valid for the first k measurands, and for any k at once.
  std::vector<double> k_axis, leading(8, 0), any(8, 0);
  bool judged = false;
  for (const RunRow& r : runs) {
    if (r.verdict.is_null()) continue;
    judged = true;
    const int o = r.verdict["model_order"].get<int>(), n = r.verdict["overlaps"].get<int>();
    for (int k = 1; k <= 8; ++k) {
      leading[k - 1] += o >= k;
      any[k - 1] += n >= k;
    }
  }
  if (judged) {
    plots::Curve a{"runs valid for the first k measurands (thesis order)", {}, leading, "linespoints lw 2 pt 7"};
    plots::Curve b{"runs with any k measurands valid", {}, any, "linespoints lw 2 pt 5"};
    for (int k = 1; k <= 8; ++k) {
      a.x.push_back(k);
      b.x.push_back(k);
    }
    plots::line_plot((fs::path(out_dir) / "model_order.png").string(), "Valid runs against the number of measurands",
                     "measurands k", "runs", {a, b});
    ++s.figures;
  }
  return s;
}

}  // namespace millsim::sweep
