// millsim measure RUN.h5|LABDIR [--body NAME] [--json OUT] [--plots DIR]
#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "core/error.hpp"
#include "output_path.hpp"
#include "measure/measure_set.hpp"
#include "measure/charge_motion.hpp"
#include "measure/json_file.hpp"
#include "measure/spatial_map.hpp"
#include "measure/spectrum.hpp"
#include "plots/gnuplot.hpp"
#include "stats/distributions.hpp"

namespace millsim::apps {
namespace {

struct MeasureArgs {
  std::string input, json, plots;
  measure::LoadOptions opt;
  std::optional<double> from;
  std::string y0 = "shell";
};

void print_table(const nlohmann::json& j) {
  std::printf("%-12s %7s %7s  %11s  %-24s %-24s %11s  %-24s %8s\n", "measurand", "n", "n_eff", "mean",
              "95% (independent)", "95% (correlated)", "sd", "95% (correlated)", "skew");
  auto row = [](const std::string& name, const nlohmann::json& s) {
    auto iv = [](const nlohmann::json& a) {
      char b[64];
      std::snprintf(b, sizeof b, "[%.4g, %.4g]", a[0].get<double>(), a[1].get<double>());
      return std::string(b);
    };
    std::printf("%-12s %7d %7.0f  %11.5g  %-24s %-24s %11.5g  %-24s %8.3f\n", name.c_str(), s["n"].get<int>(),
                s["correlated"]["n_eff"].get<double>(), s["mean"].get<double>(), iv(s["mean_ci95"]).c_str(),
                iv(s["correlated"]["mean_ci95"]).c_str(), s["sd"].get<double>(),
                iv(s["correlated"]["sd_ci95"]).c_str(), s["skewness"].get<double>());
  };
  for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"}) row(k, j[k]);
  for (const auto& [k, v] : j["rates_W"].items()) row(k, v);
}

int measure_main(MeasureArgs& a) {
  // A NaN window bound compares false with every time and would silently select nothing or everything.
  auto number = [](const char* option, double v) {
    if (std::isnan(v)) throw InputError(std::string(option) + " nan: must be a number");
  };
  if (a.from) {
    number("--from", *a.from);
    if (!std::isfinite(*a.from)) throw InputError("--from " + std::to_string(*a.from) + ": must be finite");
    a.opt.from = *a.from;
  }
  number("--to", a.opt.to);
  if (a.y0 != "shell" && a.y0 != "axis") throw InputError("--y0 " + a.y0 + ": must be 'shell' or 'axis'");
  a.opt.y0_lowest_shell = a.y0 != "axis";
  if (!a.json.empty()) check_output_path("--json", a.json, {a.input});
  if (!a.plots.empty()) check_output_path("--plots", a.plots, {a.input}, OutputKind::Folder);
  const measure::MeasureSet set = measure::load_measure_set(a.input, a.opt);
  print_table(set.summary);
  if (!a.json.empty()) measure::write_json(a.json, set.summary);
  if (!a.plots.empty()) {
    std::filesystem::create_directories(a.plots);
    const std::string label = set.summary["kind"].get<std::string>() + " " + set.summary["body"].get<std::string>();
    for (const char* k : {"E_p", "E_k", "E_r"}) {
      const std::vector<plots::Curve> curves = {plots::cdf_curve(set.samples.at(k), label)};
      const auto& s = set.summary[k];
      std::vector<plots::Marker> marks = {{s["mean"].get<double>(), s["correlated"]["mean_ci95"][0].get<double>(),
                                           s["correlated"]["mean_ci95"][1].get<double>(), "mean"}};
      plots::line_plot(a.plots + "/cdf_" + k + ".png", std::string("Cumulative distribution of ") + k + " (" + label + ")",
                       std::string(k) + " [J]", "F", curves, marks);
    }
    const measure::SpatialMaps maps = measure::spatial_maps(*set.series, set.measurands);
    const double R = set.series->mill_radius;
    plots::heat_map(a.plots + "/map_occupancy.png", "Occupancy (" + label + ")", "fraction of samples", maps.occupancy, R);
    plots::heat_map(a.plots + "/map_E_k.png", "Mean translational kinetic energy (" + label + ")", "E_k [J]", maps.e_k, R);
    plots::heat_map(a.plots + "/map_E_r.png", "Mean rotational kinetic energy (" + label + ")", "E_r [J]", maps.e_r, R);
    plots::heat_map(a.plots + "/map_E_p.png", "Mean potential energy (" + label + ")", "E_p [J]", maps.e_p, R);
    if (set.summary["kind"] == "run" && !set.summary["charge_motion"].contains("error")) {
      const measure::ChargeMotion cm = measure::charge_motion(a.input, set.summary["window_s"][0].get<double>(), 30,
                                                               set.summary["window_s"][1].get<double>());
      plots::heat_map(a.plots + "/charge_mean_speed.png", "Charge: time-averaged speed (eye = centre of circulation)",
                      "|<v>| [m/s]", cm.mean_speed, R);
      plots::heat_map(a.plots + "/charge_occupancy.png", "Charge: mean bodies per bin", "bodies", cm.occupancy, R);
    }
    if (set.series->drive_torque && !set.summary["drive_torque_spectrum"].contains("error")) {
      const measure::DriveTorque& d = *set.series->drive_torque;
      const measure::Spectrum sp =
          measure::torque_spectrum(d.t, d.torque, set.summary["drive_torque_spectrum"]["f_mill_Hz"].get<double>(),
                                   set.series->lifters, set.summary["window_s"][0].get<double>(), a.input,
                                   set.summary["window_s"][1].get<double>());
      plots::Curve c{"drive torque", {}, {}, "lines lw 1.5"};
      for (std::size_t k = 1; k < sp.f_over_fmill.size() && sp.f_over_fmill[k] <= 3.0 * std::max(sp.lifters, 2); ++k) {
        c.x.push_back(sp.f_over_fmill[k]);
        c.y.push_back(sp.amplitude[k]);
      }
      plots::line_plot(a.plots + "/spectrum_torque.png", "Drive torque spectrum (peaks expected at 1, 2 and the lifter count)",
                       "f / f_{mill}", "amplitude [N m]", {c});
    }
  }
  return 0;
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto a = std::make_shared<MeasureArgs>();
  CLI::App* cmd = app.add_subcommand("measure", "The thesis's energy measurands of one instrumented body, with intervals");
  cmd->add_option("input", a->input, "A run file (RUN.h5) or a lab folder (docs/lab-data-format.md)")->required();
  cmd->add_option("--body", a->opt.body, "Instrumented body in a run (default: the first)");
  cmd->add_option("--json", a->json, "Write the measurands as JSON (shape of thesis-data.json sections)");
  cmd->add_option("--plots", a->plots, "Folder for PNG figures: CDFs and cross-section maps");
  cmd->add_option("--from", a->from, "Start of the window [s] (default: runs skip ramp + 2 s, lab data none)");
  cmd->add_option("--to", a->opt.to, "End of the window [s]");
  cmd->add_option("--y0", a->y0, "E_p reference: 'shell' (lowest shell point, default) or 'axis'");
  cmd->add_option("--seed", a->opt.seed, "Seed of the block bootstrap");
  cmd->callback([a] { measure_main(*a); });
}

}  // namespace millsim::apps
