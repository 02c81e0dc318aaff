#include "measure/measure_set.hpp"

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/h5file.hpp"
#include "lab/lab_import.hpp"
#include "measure/charge_motion.hpp"
#include "measure/run_reader.hpp"
#include "measure/spectrum.hpp"
#include "measure/summary.hpp"

namespace millsim::measure {
namespace fs = std::filesystem;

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
    mo.from = opt.from.value_or(f.attr_double("/mill", "ramp_time") + 2.0);
    meta["kind"] = "run";
    meta["seed"] = f.attr_int("/", "seed");
  }
  meta["source"] = file;
  meta["body"] = set.series->body;
  meta["window_s"] = {mo.from, std::min(mo.to, set.series->track.t.empty() ? 0.0 : set.series->track.t.back())};
  meta["E_p_reference"] = mo.y0_lowest_shell ? "lowest point of the shell (y0 = -R)" : "mill axis (y0 = 0)";
  set.measurands = compute_measurands(*set.series, mo);
  std::vector<Summary> sums;
  for (const auto& m : set.measurands) {
    sums.push_back(summarize(m, opt.seed));
    set.samples[m.name] = m.x;
  }
  set.summary = to_json(sums, meta);
  if (meta["kind"] == "run") {
    try {
      set.summary["drive_torque_spectrum"] = to_json(torque_spectrum(file, mo.from));
    } catch (const InputError& e) {
      set.summary["drive_torque_spectrum"] = {{"error", e.what()}};
    }
    try {
      set.summary["charge_motion"] = to_json(charge_motion(file, mo.from));
    } catch (const InputError& e) {
      set.summary["charge_motion"] = {{"error", e.what()}};
    }
  }
  return set;
}

}  // namespace millsim::measure
