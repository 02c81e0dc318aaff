#include "measure/measure_set.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/h5file.hpp"
#include "lab/lab_import.hpp"
#include "measure/carried.hpp"
#include "measure/centrifuging.hpp"
#include "measure/charge_energy.hpp"
#include "measure/charge_motion.hpp"
#include "measure/drive_torque.hpp"
#include "measure/gyro_accel_bias.hpp"
#include "measure/gyro_clip.hpp"
#include "measure/gyro_off_axis.hpp"
#include "measure/run_reader.hpp"
#include "measure/spectrum.hpp"
#include "measure/summary.hpp"
#include "measure/track_zones.hpp"

namespace millsim::measure {

namespace {

// A run's configuration from its file: the measured body's shape and size, the charge,
// the mill's length and whether the run was planar.
nlohmann::json run_configuration(const io::H5Reader& f, const std::string& body) {
  nlohmann::json c;
  const std::vector<std::string> names = f.read_strings("/bodies/name"), shapes = f.read_strings("/bodies/shape");
  const std::vector<double> radius = f.read("/bodies/radius"), length = f.read("/bodies/length"),
                            instrumented = f.read("/bodies/instrumented");
  int charge = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    charge += instrumented[i] == 0;
    if (names[i] == body) {
      c["body_shape"] = shapes[i];
      c["body_diameter_m"] = 2 * radius[i];
      if (shapes[i] == "cylinder") c["body_length_m"] = length[i];
    }
  }
  c["charge_bodies"] = charge;
  c["mill_length_m"] = f.read("/mill/length")[0];
  c["planar"] = f.has_attr("/", "planar") && f.attr_int("/", "planar") != 0;
  return c;
}

}  // namespace
namespace fs = std::filesystem;

namespace {

// Intervals from a window of a few revolutions describe the window, not the mill:
// say so on stderr, with the numbers (docs/measurands.md, How long a run must be).

void warn_short_window(const std::string& file, nlohmann::json& meta, double omega, std::size_t samples) {
  const double a = meta["window_s"][0].get<double>(), b = meta["window_s"][1].get<double>();
  const double revs = omega > 0 ? (b - a) * omega / (2 * M_PI) : -1;
  meta["window_samples"] = samples;
  if (revs >= 0) meta["window_revolutions"] = revs;
  if ((revs >= 0 && revs < kMinRevolutions) || samples < kMinSamples) {
    std::fprintf(stderr,
                 "warning: %s: the window %.3g..%.3g s holds %zu samples%s; its intervals are not the mill's "
                 "(want >= %.0f revolutions and >= %.0f samples; docs/measurands.md)\n",
                 file.c_str(), a, b, samples,
                 revs >= 0 ? (" and " + std::to_string(revs).substr(0, 5) + " revolutions").c_str() : "",
                 kMinRevolutions, kMinSamples);
  }
}

}  // namespace

MeasureSet load_measure_set(const std::string& spec, const LoadOptions& opt) {
  MeasureSet set;
  set.label = spec;
  const auto hash = spec.find('#');
  const std::string file = spec.substr(0, hash);
  if (hash != std::string::npos || (file.size() > 5 && file.substr(file.size() - 5) == ".json")) {
    std::ifstream in(file);
    if (!in) throw InputError(file + ": cannot open");
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      throw InputError(file + ": not valid JSON (" + std::string(e.what()) + ")");
    }
    if (hash != std::string::npos) {
      const std::string section = spec.substr(hash + 1);
      if (!j.contains(section)) throw InputError(file + ": no section '" + section + "'");
      j = j[section];
    }
    for (const char* k : {"E_p", "E_k", "E_r", "p_W_per_kg"})
      if (!j.contains(k) || !j[k].contains("mean") || !j[k].contains("sd"))
        throw InputError(spec + ": " + k + ": missing (needs mean, mean_ci95, sd, sd_ci95)");
    set.summary = j;
    return set;
  }
  MeasureOptions mo;
  double omega = 0;  // rad/s, the run's steady speed (0 for lab data: none is recorded)
  mo.to = opt.to;
  mo.y0_lowest_shell = opt.y0_lowest_shell;
  nlohmann::json meta;
  if (fs::is_directory(file)) {
    set.series = lab::import_lab(file);
    mo.from = opt.from.value_or(0.0);
    meta["kind"] = "lab";
  } else {
    set.series = read_run(file, opt.body);
    io::H5Reader f(file);
    // The scene's measurement window (measure.from), or the spin-up and 2 s for older files.
    double from = 0;
    try {
      from = f.attr_double("/", "measure_from");
    } catch (const std::exception&) {
      from = f.attr_double("/mill", "ramp_time") + 2.0;
    }
    mo.from = opt.from.value_or(from);
    omega = f.attr_double("/mill", "omega_steady");
    meta["kind"] = "run";
    meta["seed"] = f.attr_int("/", "seed");
    meta["configuration"] = run_configuration(f, set.series->body);
  }
  meta["source"] = file;
  meta["body"] = set.series->body;
  meta["body_mass_kg"] = set.series->mass;
  // What `compare` checks before it sets two sides against each other.
  nlohmann::json& cfg = meta["configuration"];
  cfg["mill_radius_m"] = set.series->mill_radius;
  cfg["speed_percent_critical"] = set.series->mill_speed_percent;
  cfg["lifters"] = set.series->lifters;
  // The window the samples span, not the one asked for: a lab record that starts at
  // t = 3 s has 3 s less data than "from 0" says, and the diagnosis scales noise by it.
  const auto& tt = set.series->track.t;
  meta["window_s"] = {tt.empty() ? mo.from : std::max(mo.from, tt.front()),
                      std::min(mo.to, tt.empty() ? 0.0 : tt.back())};
  meta["E_p_reference"] = mo.y0_lowest_shell ? "lowest point of the shell (y0 = -R)" : "mill axis (y0 = 0)";
  set.measurands = compute_measurands(*set.series, mo);
  warn_short_window(file, meta, omega, set.measurands.empty() ? 0 : set.measurands[0].x.size());
  std::vector<Summary> sums;
  for (const auto& m : set.measurands) {
    sums.push_back(summarize(m, opt.seed));
    set.samples[m.name] = m.x;
  }
  set.summary = to_json(sums, meta);
  if (set.series->gyro_truth) {
    // E_r as the gyro would report it without clipping or noise, over the same window.
    Samples er{"E_r_unclipped", "J", {}, {}};
    const TimeSeries3& w = *set.series->gyro_truth;
    for (std::size_t k = 0; k < w.t.size(); ++k) {
      if (w.t[k] < mo.from || w.t[k] > mo.to) continue;
      er.t.push_back(w.t[k]);
      er.x.push_back(0.5 * w.v[k].dot(set.series->inertia * w.v[k]));
    }
    if (er.x.size() >= 10) {
      set.summary["E_r_unclipped"] = to_json({summarize(er, opt.seed)}, nlohmann::json::object())["E_r_unclipped"];
      set.summary["E_r_unclipped"]["note"] =
          "from /instrumented/BODY/angular_velocity_body: the body's own spin, without the gyro's noise and range";
    }
  }
  // Features of the track, the gyro and the drive torque: computed from the BodySeries
  // alone, so a run and its export as a lab folder give the same numbers.
  const BodySeries& b = *set.series;
  set.summary["zones"] = to_json(track_zones(b, mo.from, mo.to, mo.g));
  set.summary["track_profile"] = to_json(track_profile(b, mo.from, mo.to));
  set.summary["gyro_clip"] = to_json(gyro_clip(b, mo.from, mo.to));
  set.summary["carried"] = to_json(carried(b, mo.from, mo.to, mo.g));
  set.summary["gyro_off_axis"] = to_json(gyro_off_axis(b, mo.from, mo.to));
  set.summary["gyro_accel_bias"] = to_json(gyro_accel_bias(b, mo.from, mo.to));
  const bool is_run = meta["kind"] == "run";
  if (!b.drive_torque) {
    const char* missing = is_run ? "no /mill/torque" : "no torque.csv";
    set.summary["drive_torque"] = {{"error", missing}};
    set.summary["drive_torque_spectrum"] = {{"error", missing}};
  } else {
    try {
      set.summary["drive_torque"] = to_json(drive_torque_mean(b, mo.from, mo.to));
    } catch (const InputError& e) {
      set.summary["drive_torque"] = {{"error", e.what()}};
    }
    // A run records its steady speed; a lab folder has only the speed in percent of N_c.
    const double f_mill = (is_run ? omega : b.mill_speed_percent / 100.0 * std::sqrt(mo.g / b.mill_radius)) / (2 * M_PI);
    try {
      set.summary["drive_torque_spectrum"] =
          to_json(torque_spectrum(b.drive_torque->t, b.drive_torque->torque, f_mill, b.lifters, mo.from,
                                  is_run ? file : (fs::path(file) / "torque.csv").string(), mo.to));
    } catch (const InputError& e) {
      set.summary["drive_torque_spectrum"] = {{"error", e.what()}};
    }
  }
  if (is_run) {
    try {
      // The whole charge: read once, shared by its three sections.
      const ChargeSeries cs = read_charge_series(file);
      set.summary["charge_motion"] = to_json(charge_motion(cs, mo.from, 30, mo.to));
      try {
        set.summary["charge_energy"] = to_json(charge_energy(cs, mo.from, mo.to));
      } catch (const InputError& e) {
        set.summary["charge_energy"] = {{"error", e.what()}};
      }
      try {
        set.summary["centrifuging"] = to_json(centrifuging(cs, mo.from, mo.to));
      } catch (const InputError& e) {
        set.summary["centrifuging"] = {{"error", e.what()}};
      }
    } catch (const InputError& e) {
      set.summary["charge_motion"] = {{"error", e.what()}};
    }
  }
  return set;
}

}  // namespace millsim::measure
