#include "diagnose/features.hpp"

#include <cmath>

namespace millsim::diagnose {

namespace {

bool number(const nlohmann::json& j, const char* key) { return j.contains(key) && j[key].is_number(); }

}  // namespace

std::vector<Feature> features(const nlohmann::json& m) {
  std::vector<Feature> out;
  auto add = [&](const std::string& name, const char* group, double v) {
    if (std::isfinite(v)) out.push_back({name, group, v});
  };
  for (const char* e : {"E_p", "E_k", "E_r", "p_W_per_kg"}) {
    if (!m.contains(e) || !m[e].is_object()) continue;
    const auto& s = m[e];
    const std::string b = e;
    if (number(s, "mean")) add(b + ".mean", "energy", s["mean"].get<double>());
    if (number(s, "sd")) add(b + ".sd", "energy", s["sd"].get<double>());
    if (number(s, "skewness")) add(b + ".skewness", "energy", s["skewness"].get<double>());
    if (number(s, "kurtosis") && s["kurtosis"].get<double>() > 0)
      add(b + ".log_kurtosis", "energy", std::log(s["kurtosis"].get<double>()));
    const char* qk = "quantiles_0_to_1_by_0.01";
    if (s.contains(qk) && s[qk].is_array() && s[qk].size() == 101)
      for (int q : {10, 50, 90}) add(b + ".q" + std::to_string(q), "energy", s[qk][q].get<double>());
  }
  if (m.contains("zones") && m["zones"].contains("fractions"))
    for (const auto& [k, v] : m["zones"]["fractions"].items())
      if (v.is_number()) add("zones." + k, "zones", v.get<double>());
  // track_profile's r_outer_m sees the body's size, which no energy does. A disk that
  // rides a layer in for a whole minute gives it a tail far from Gaussian; the library
  // clip and the piece rule (robust.hpp) keep that tail out of the noise and the level.
  if (m.contains("track_profile"))
    for (const char* k : {"toe_deg", "shoulder_deg", "x_mean_m", "y_mean_m", "r_outer_m"})
      if (number(m["track_profile"], k)) add(std::string("track.") + k, "track", m["track_profile"][k].get<double>());
  if (m.contains("gyro_clip") && number(m["gyro_clip"], "fraction_any_axis"))
    add("gyro.clip_fraction", "gyro", m["gyro_clip"]["fraction_any_axis"].get<double>());
  // Two measurands that see how rolling is braked at low relative spin, which the
  // energies do not (docs/diagnosis.md, The rolling laws told apart).
  if (m.contains("carried") && number(m["carried"], "fraction"))
    add("track.carried_fraction", "track", m["carried"]["fraction"].get<double>());
  if (m.contains("gyro_off_axis") && number(m["gyro_off_axis"], "rms_rad_s"))
    add("gyro.off_axis_rms", "gyro", m["gyro_off_axis"]["rms_rad_s"].get<double>());
  // The gyro's zero across the accelerometers' baseline, per body axis (docs/measurands.md).
  if (m.contains("gyro_accel_bias") && m["gyro_accel_bias"].contains("bias_rad_s")) {
    const auto& b = m["gyro_accel_bias"]["bias_rad_s"];
    for (int a = 0; a < 3 && a < static_cast<int>(b.size()); ++a)
      if (b[a].is_number()) add(std::string("gyro.accel_bias_") + "xyz"[a], "gyro", b[a].get<double>());
  }
  if (m.contains("drive_torque") && number(m["drive_torque"], "mean_Nm")) {
    add("torque.mean_Nm", "torque", m["drive_torque"]["mean_Nm"].get<double>());
    if (m["drive_torque"].contains("shares"))
      for (const auto& [k, v] : m["drive_torque"]["shares"].items())
        if (v.is_number()) add("torque.share_" + k, "torque", v.get<double>());
  }
  if (m.contains("drive_torque_spectrum") && !m["drive_torque_spectrum"].contains("error"))
    for (const char* k : {"amplitude_at_1_Nm", "amplitude_at_2_Nm", "amplitude_at_lifters_Nm"})
      if (number(m["drive_torque_spectrum"], k))
        add(std::string("torque.spectrum_") + k, "torque", m["drive_torque_spectrum"][k].get<double>());
  // A record measured in pieces (lab_pieces): each measurand is the pieces' mean,
  // and one the pieces lack is left out.
  if (m.contains("pieces") && m["pieces"].contains("features")) {
    const auto& pf = m["pieces"]["features"];
    std::vector<Feature> kept;
    for (Feature f : out)
      if (pf.contains(f.name) && pf[f.name].is_number()) {
        f.value = pf[f.name].get<double>();
        kept.push_back(f);
      }
    out = std::move(kept);
  }
  return out;
}

std::map<std::string, double> feature_map(const nlohmann::json& m) {
  std::map<std::string, double> f;
  for (const auto& x : features(m)) f[x.name] = x.value;
  return f;
}

bool is_thesis_moment(const std::string& n) {
  for (const char* e : {"E_p.", "E_k.", "E_r.", "p_W_per_kg."})
    for (const char* s : {"mean", "sd"})
      if (n == std::string(e) + s) return true;
  return false;
}

void add_pieces(nlohmann::json& m, const std::vector<nlohmann::json>& pieces, double from, double length) {
  std::map<std::string, double> sum;
  std::map<std::string, int> n;
  for (const auto& p : pieces)
    for (const auto& f : features(p)) {
      sum[f.name] += f.value;
      ++n[f.name];
    }
  nlohmann::json means = nlohmann::json::object();
  for (const auto& [k, v] : sum)
    if (n[k] == static_cast<int>(pieces.size())) means[k] = v / n[k];
  nlohmann::json each = nlohmann::json::array();
  for (const auto& p : pieces) {
    nlohmann::json e = nlohmann::json::object();
    for (const auto& f : features(p))
      if (means.contains(f.name)) e[f.name] = f.value;
    each.push_back(e);
  }
  m["pieces"] = {{"length_s", length}, {"count", static_cast<int>(pieces.size())}, {"from_s", from}, {"features", means},
                 {"per_piece", each}};
}

std::vector<std::map<std::string, double>> per_piece(const nlohmann::json& m) {
  std::vector<std::map<std::string, double>> out;
  if (!m.contains("pieces") || !m["pieces"].contains("per_piece") || !m["pieces"].contains("features")) return out;
  for (const auto& p : m["pieces"]["per_piece"]) {
    std::map<std::string, double> f;
    for (const auto& [k, v] : m["pieces"]["features"].items()) {
      if (!p.contains(k) || !p[k].is_number()) return {};  // a piece without a measurand the means hold: not from add_pieces
      f[k] = p[k].get<double>();
    }
    out.push_back(std::move(f));
  }
  return out;
}

double window_length(const nlohmann::json& m) {
  if (m.contains("pieces") && m["pieces"].contains("count"))
    return m["pieces"]["count"].get<int>() * m["pieces"]["length_s"].get<double>();
  if (m.contains("window_s") && m["window_s"].is_array() && m["window_s"].size() == 2)
    return m["window_s"][1].get<double>() - m["window_s"][0].get<double>();
  return NAN;
}

}  // namespace millsim::diagnose
