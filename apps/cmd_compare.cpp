// millsim compare A B [C ...] [--json OUT] [--plots DIR]
// A and B: a run, a lab folder, a `measure` JSON, or FILE.json#section.
// With more than two inputs, A is the reference (the lab) and the rest are runs:
// the count of valid runs against the number of measurands, and the model order
// (thesis Eq. 5.3, Fig. 4-22).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "output_path.hpp"
#include "core/error.hpp"
#include "measure/compare.hpp"
#include "measure/configuration_check.hpp"
#include "measure/json_file.hpp"
#include "measure/measure_set.hpp"
#include "plots/gnuplot.hpp"
#include "stats/distributions.hpp"

namespace millsim::apps {
using measure::compare_pair;
using measure::kMoments;

namespace {

struct CompareArgs {
  std::vector<std::string> inputs;
  std::string json, plots;
  measure::LoadOptions opt;
};

int compare_main(CompareArgs& a) {
  if (a.inputs.size() < 2) throw InputError("compare: needs two inputs (A B) or a reference and runs");
  std::vector<std::string> files;  // FILE#section names FILE
  for (const auto& in : a.inputs) files.push_back(in.substr(0, in.find('#')));
  if (!a.json.empty()) check_output_path("--json", a.json, files);
  std::vector<measure::MeasureSet> sets;
  for (const auto& in : a.inputs) sets.push_back(measure::load_measure_set(in, a.opt));
  nlohmann::json result;
  // Said before any number: a comparison across configurations is rarely what was meant.
  std::vector<std::vector<std::string>> mismatch(sets.size());
  for (std::size_t r = 1; r < sets.size(); ++r) {
    mismatch[r] = measure::configuration_mismatches(sets[0].summary, sets[r].summary, sets[0].label, sets[r].label);
    for (const auto& m : mismatch[r]) std::fprintf(stderr, "warning: compare: %s\n", m.c_str());
  }
  if (sets.size() == 2) {
    result = compare_pair(sets[0], sets[1]);
    result["configuration_warnings"] = mismatch[1];
    std::printf("%-18s %12s %-22s %12s %-22s %8s %8s\n", "moment", "A", "95% A", "B", "95% B", "overlap", "z");
    for (const auto& mq : kMoments) {
      const std::string key = std::string(mq[0]) + "." + mq[1];
      const auto& e = result[key];
      auto iv = [](const nlohmann::json& s) {
        const auto& c = s.contains("ci95_correlated") ? s["ci95_correlated"] : s["ci95"];
        char b[64];
        std::snprintf(b, sizeof b, "[%.4g, %.4g]", c[0].get<double>(), c[1].get<double>());
        return std::string(b);
      };
      std::printf("%-18s %12.5g %-22s %12.5g %-22s %8s %8.2f\n", key.c_str(), e["a"]["value"].get<double>(),
                  iv(e["a"]).c_str(), e["b"]["value"].get<double>(), iv(e["b"]).c_str(),
                  e["overlap"].get<bool>() ? "yes" : "no", e["standardized_difference"].get<double>());
    }
    for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"})
      if (result.contains("distance." + std::string(k))) {
        const auto& d = result["distance." + std::string(k)];
        std::printf("%-18s Wasserstein %.4g%s\n", k, d["wasserstein"].get<double>(),
                    d.contains("ks_d") ? (" KS D " + std::to_string(d["ks_d"].get<double>())).c_str() : "");
      }
  } else {
    // Valid runs: every one of the first k moments overlaps the reference's.
    std::vector<int> valid(9, 0);
    nlohmann::json runs = nlohmann::json::array();
    for (std::size_t r = 1; r < sets.size(); ++r) {
      const nlohmann::json c = compare_pair(sets[0], sets[r]);
      const int k = measure::consecutive_overlaps(c);
      for (int j = 1; j <= k; ++j) ++valid[j];
      runs.push_back({{"input", sets[r].label}, {"consecutive_overlaps", k}, {"comparison", c}, {"configuration_warnings", mismatch[r]}});
    }
    int order = 0;
    for (int j = 1; j <= 8; ++j)
      if (valid[j] > 0) order = j;
    std::printf("%-12s %s\n", "measurands", "valid runs");
    for (int j = 1; j <= 8; ++j) std::printf("%-12d %d of %zu\n", j, valid[j], sets.size() - 1);
    std::printf("model order: %d\n", order);
    result = {{"reference", sets[0].label},
              {"measurand_order", nlohmann::json::array()},
              {"valid_runs", std::vector<int>(valid.begin() + 1, valid.end())},
              {"model_order", order},
              {"runs", runs}};
    for (const auto& mq : kMoments) result["measurand_order"].push_back(std::string(mq[0]) + "." + mq[1]);
    if (!a.plots.empty()) {
      std::filesystem::create_directories(a.plots);
      plots::Curve c{"valid runs", {}, {}, "linespoints lw 2 pt 7"};
      for (int j = 1; j <= 8; ++j) {
        c.x.push_back(j);
        c.y.push_back(valid[j]);
      }
      plots::line_plot(a.plots + "/model_order.png", "Valid runs against the number of measurands", "measurands",
                       "valid runs", {c});
    }
  }
  if (sets.size() == 2 && !a.plots.empty()) {
    std::filesystem::create_directories(a.plots);
    for (const char* k : {"E_p", "E_k", "E_r"}) {
      std::vector<plots::Curve> curves;
      std::vector<plots::Marker> marks;
      for (const auto& s : sets) {
        if (s.samples.count(k)) curves.push_back(plots::cdf_curve(s.samples.at(k), s.label));
      }
      for (const auto& s : sets) {
        const auto& j = s.summary[k];
        const auto& ci = j.contains("correlated") ? j["correlated"]["mean_ci95"] : j["mean_ci95"];
        marks.push_back({j["mean"].get<double>(), ci[0].get<double>(), ci[1].get<double>(), s.label});
      }
      if (!curves.empty())
        plots::line_plot(a.plots + "/cdf_" + std::string(k) + ".png", std::string("CDF of ") + k + ": A and B",
                         std::string(k) + " [J]", "F", curves, marks);
    }
  }
  if (!a.json.empty()) measure::write_json(a.json, result);
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare measurand sets: runs, lab folders, measure JSON, FILE#section");
  cmd->add_option("inputs", a->inputs, "A B, or a reference followed by runs (model order)")->required();
  cmd->add_option("--json", a->json, "Write the comparison as JSON");
  cmd->add_option("--plots", a->plots, "Folder for PNG figures");
  cmd->add_option("--body", a->opt.body, "Instrumented body in runs (default: the first)");
  cmd->callback([a] { compare_main(*a); });
}

}  // namespace millsim::apps
