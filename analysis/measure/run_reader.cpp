#include "measure/run_reader.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/h5file.hpp"

namespace millsim::measure {
namespace {

TimeSeries3 series(const io::H5Reader& f, const std::string& t_path, const std::string& v_path, int width) {
  TimeSeries3 s;
  s.t = f.read(t_path);
  const std::vector<double> v = f.read(v_path);
  for (std::size_t k = 0; k < s.t.size(); ++k)
    s.v.emplace_back(v[width * k], v[width * k + 1], width > 2 ? v[width * k + 2] : 0.0);
  return s;
}

}  // namespace

std::vector<std::string> instrumented_bodies(const std::string& path) {
  io::H5Reader f(path);
  std::vector<std::string> names;
  const std::string prefix = "/instruments/";
  for (const auto& d : f.datasets()) {
    if (d.rfind(prefix, 0) != 0) continue;
    const std::string name = d.substr(prefix.size(), d.find('/', prefix.size()) - prefix.size());
    if (names.empty() || names.back() != name) names.push_back(name);
  }
  return names;
}

BodySeries read_run(const std::string& path, const std::string& body) {
  std::vector<std::string> names;
  try {
    names = instrumented_bodies(path);
  } catch (const std::exception& e) {
    throw InputError(path + ": not a readable millsim run (" + e.what() + ")");
  }
  if (names.empty()) throw InputError(path + ": the run has no instrumented body with instruments");
  const std::string name = body.empty() ? names.front() : body;
  bool found = false;
  for (const auto& n : names) found |= n == name;
  if (!found) throw InputError(path + ": --body " + name + ": no such instrumented body in the run");
  io::H5Reader f(path);
  io::require_complete_run(f, path);
  const std::string g = "/instruments/" + name;
  if (!f.has(g + "/gyro/measured") || !f.has(g + "/camera/position"))
    throw InputError(path + ": " + g + ": needs both a gyro and a camera");
  BodySeries b;
  b.source = path;
  b.body = name;
  const auto idx = static_cast<std::size_t>(f.attr_int(g, "body_index"));
  b.mass = f.read("/bodies/mass")[idx];
  const auto I = f.read("/bodies/inertia");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) b.inertia(r, c) = I[9 * idx + 3 * r + c];
  b.mill_radius = f.read("/mill/radius")[0];
  b.mill_speed_percent = f.attr_double("/mill", "speed_percent_critical");
  b.lifters = static_cast<int>(f.attr_int("/mill", "lifters"));
  b.gyro = series(f, g + "/gyro/time", g + "/gyro/measured", 3);
  // The writer records range 0 when the gyro does not saturate: then there is no range
  // to clip at. Files from before the attribute have none either.
  try {
    const double range = f.attr_double(g + "/gyro", "range");
    if (range > 0) {
      b.gyro_range = range;
      b.gyro_range_source = "scene";
    }
  } catch (const std::exception&) {
  }
  b.track = series(f, g + "/camera/time", g + "/camera/position", 2);
  const std::string truth = "/instrumented/" + name;
  if (f.has(truth + "/angular_velocity_body"))
    b.gyro_truth = series(f, truth + "/time", truth + "/angular_velocity_body", 3);
  if (b.track.t.size() > 1) b.camera_rate = (b.track.t.size() - 1) / (b.track.t.back() - b.track.t.front());
  if (f.has(g + "/accelerometers/measured")) {
    TimeSeries3 a1, a2;
    a1.t = a2.t = f.read(g + "/accelerometers/time");
    const auto v = f.read(g + "/accelerometers/measured");
    for (std::size_t k = 0; k < a1.t.size(); ++k) {
      a1.v.emplace_back(v[6 * k], v[6 * k + 1], v[6 * k + 2]);
      a2.v.emplace_back(v[6 * k + 3], v[6 * k + 4], v[6 * k + 5]);
    }
    b.accel_1 = a1;
    b.accel_2 = a2;
    if (f.has(g + "/accelerometers/offsets")) {
      const auto o = f.read(g + "/accelerometers/offsets");
      if (o.size() == 6) b.accel_offsets = std::array<Vec3, 2>{Vec3(o[0], o[1], o[2]), Vec3(o[3], o[4], o[5])};
    }
  }
  if (f.has(g + "/temperature/kelvin")) {
    b.temperature_t = f.read(g + "/temperature/time");
    b.temperature = f.read(g + "/temperature/kelvin");
  }
  if (f.has("/mill/torque")) {
    DriveTorque d;
    d.source = "run";
    d.t = f.read("/time");
    d.torque = f.read("/mill/torque");
    if (d.torque.size() != d.t.size()) throw InputError(path + ": /mill/torque and /time differ in length");
    if (f.has("/mill/parts"))
      for (const auto& p : f.read_strings("/mill/parts")) {
        const std::string ds = "/mill/part_loads/" + p + "/torque";
        if (!f.has(ds)) continue;  // runs from before the part loads
        d.part_names.push_back(p);
        d.part_torque.push_back(f.read(ds));
        if (d.part_torque.back().size() != d.t.size()) throw InputError(path + ": " + ds + " and /time differ in length");
      }
    b.drive_torque = std::move(d);
  }
  return b;
}

}  // namespace millsim::measure
