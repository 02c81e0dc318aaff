#include "measure/configuration_check.hpp"

#include <cmath>
#include <sstream>

#include "measure/measure_set.hpp"

namespace millsim::measure {
namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

std::vector<std::string> configuration_mismatches(const nlohmann::json& a, const nlohmann::json& b,
                                                  const std::string& name_a, const std::string& name_b) {
  std::vector<std::string> out;
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& ca = a.contains("configuration") ? a["configuration"] : none;
  const nlohmann::json& cb = b.contains("configuration") ? b["configuration"] : none;
  auto both = [&](const char* k) { return ca.contains(k) && cb.contains(k) && !ca[k].is_null() && !cb[k].is_null(); };
  auto number = [&](const char* k, double rel, const std::string& what, const std::string& unit) {
    if (!both(k)) return;
    const double x = ca[k].get<double>(), y = cb[k].get<double>();
    if (std::abs(x - y) > rel * std::max(std::abs(x), std::abs(y)))
      out.push_back(what + " differs: " + name_a + " " + fmt(x) + unit + ", " + name_b + " " + fmt(y) + unit);
  };
  number("speed_percent_critical", 0.02, "mill speed", " % critical");
  number("mill_radius_m", 0.01, "mill radius", " m");
  number("mill_length_m", 0.05, "mill length", " m");
  number("body_diameter_m", 0.05, "body diameter", " m");
  if (both("lifters") && ca["lifters"] != cb["lifters"])
    out.push_back("lifter count differs: " + name_a + " " + ca["lifters"].dump() + ", " + name_b + " " + cb["lifters"].dump());
  if (both("body_shape") && ca["body_shape"] != cb["body_shape"])
    out.push_back("body shape differs: " + name_a + " " + ca["body_shape"].get<std::string>() + ", " + name_b + " " +
                  cb["body_shape"].get<std::string>());
  if (both("planar") && ca["planar"] != cb["planar"])
    out.push_back(std::string("configuration differs: ") + name_a + (ca["planar"].get<bool>() ? " planar (2D)" : " free 3D") +
                  ", " + name_b + (cb["planar"].get<bool>() ? " planar (2D)" : " free 3D"));
  // The body's mass is always known: more than a factor 1.5 apart is another body.
  if (a.contains("body_mass_kg") && b.contains("body_mass_kg")) {
    const double x = a["body_mass_kg"].get<double>(), y = b["body_mass_kg"].get<double>();
    if (x > 0 && y > 0 && std::max(x, y) > 1.5 * std::min(x, y))
      out.push_back("instrumented body mass differs: " + name_a + " " + fmt(x) + " kg, " + name_b + " " + fmt(y) + " kg");
  }
  for (const auto& [side, j] : {std::pair<std::string, const nlohmann::json*>{name_a, &a}, {name_b, &b}})
    if (j->contains("window_revolutions") && (*j)["window_revolutions"].get<double>() < kMinRevolutions)
      out.push_back("window too short: " + side + " holds " + fmt((*j)["window_revolutions"].get<double>()) +
                    " revolutions (want >= " + fmt(kMinRevolutions) + ")");
  return out;
}

}  // namespace millsim::measure
