#include "scene/start_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/h5file.hpp"

namespace millsim {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (;;) {
    const auto comma = line.find(',', from);
    out.push_back(trim(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) return out;
    from = comma + 1;
  }
}

// from_chars, not strtod: no locale decides the decimal point.
bool parse_number(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, out);
  return b != e && r.ec == std::errc() && r.ptr == e;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// Column groups of a start CSV, in the order a row is stored.
const char* const kColumns[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "qw", "qx", "qy", "qz"};
constexpr int kGroupStart[] = {0, 3, 6, 9}, kGroupSize[] = {3, 3, 3, 4};

// A body given by a unit quaternion at float precision is still that body; a
// norm far from 1 is a wrong column, not rounding.
Quat checked_quat(double w, double x, double y, double z, const std::string& where) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (std::abs(norm - 1) > 1e-3)
    throw InputError(where + ": orientation (qw, qx, qy, qz) has norm " + fmt(norm) + ", must be 1");
  return Quat(w / norm, x / norm, y / norm, z / norm);
}

std::string describe(const std::string& shape, double radius, double length) {
  return shape == "cylinder" ? "a cylinder of radius " + fmt(radius) + " m and length " + fmt(length) + " m"
                             : "a " + shape + " of radius " + fmt(radius) + " m";
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

// Run-file body k against the scene's body; names the first thing that differs.
void check_body(const RunStart& r, std::size_t k, const BodyModel& b, const std::string& scene_name) {
  const std::string shape = b.shape == Shape::Sphere ? "sphere" : b.shape == Shape::Cylinder ? "cylinder" : "hull";
  const bool ok = r.shape[k] == shape && same(r.radius[k], b.radius) && (shape != "cylinder" || same(r.length[k], b.length));
  if (!ok)
    throw InputError(r.state.where(k) + ": " + describe(r.shape[k], r.radius[k], r.length[k]) + ", the scene's " +
                     scene_name + " is " + describe(shape, b.radius, b.length));
}

// A run's bodies lie in its own mill, pressed into it and into each other by
// its contacts; in the same mill they need no geometric check (CSV files do).
void check_mill(const RunStart& r, const MillModel& m) {
  if (!same(r.mill_radius, m.mill_radius) || !same(r.mill_length, m.mill_length))
    throw InputError(r.state.source + ": the run's mill is radius " + fmt(r.mill_radius) + " m, length " +
                     fmt(r.mill_length) + " m; the scene's is radius " + fmt(m.mill_radius) + " m, length " +
                     fmt(m.mill_length) + " m (mill.radius, mill.length)");
}

}  // namespace

StartState read_start_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the start file");
  StartState s;
  s.source = path;
  s.csv = true;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty, expected a header line (x,y,z,...)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // the byte-order mark spreadsheets write
  const std::vector<std::string> header = split(line);
  std::vector<int> slot(header.size(), -1);  // column -> index into kColumns
  bool present[13] = {};
  for (std::size_t c = 0; c < header.size(); ++c) {
    for (int k = 0; k < 13; ++k)
      if (header[c] == kColumns[k]) slot[c] = k;
    if (slot[c] < 0)
      throw InputError(path + ": header: unknown column \"" + header[c] +
                       "\" (columns: x,y,z and optionally vx,vy,vz, wx,wy,wz, qw,qx,qy,qz)");
    if (present[slot[c]]) throw InputError(path + ": header: column " + header[c] + " given twice");
    present[slot[c]] = true;
  }
  bool group[4] = {};
  for (int g = 0; g < 4; ++g) {
    int n = 0;
    for (int k = kGroupStart[g]; k < kGroupStart[g] + kGroupSize[g]; ++k) n += present[k];
    if (g == 0 && n != 3) throw InputError(path + ": header: columns x,y,z are required");
    if (n != 0 && n != kGroupSize[g]) {
      std::string names;
      for (int k = kGroupStart[g]; k < kGroupStart[g] + kGroupSize[g]; ++k)
        names += (names.empty() ? "" : ",") + std::string(kColumns[k]);
      throw InputError(path + ": header: the columns " + names + " come together");
    }
    group[g] = n > 0;
  }

  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    rows.push_back(line);
  }
  while (!rows.empty() && trim(rows.back()).empty()) rows.pop_back();  // a final newline or two
  double v[13] = {};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string where = path + ": row " + std::to_string(r + 1);
    const std::vector<std::string> f = split(rows[r]);
    if (f.size() != header.size())
      throw InputError(where + ": " + std::to_string(f.size()) + (f.size() == 1 ? " column" : " columns") +
                       ", the header has " + std::to_string(header.size()));
    for (std::size_t c = 0; c < f.size(); ++c) {
      double& out = v[slot[c]];
      if (!parse_number(f[c], out))
        throw InputError(where + ", column " + header[c] + ": \"" + f[c] + "\" is not a number");
      if (!std::isfinite(out)) throw InputError(where + ", column " + header[c] + ": " + f[c] + " is not a finite number");
    }
    s.x.emplace_back(v[0], v[1], v[2]);
    if (group[1]) s.v.emplace_back(v[3], v[4], v[5]);
    if (group[2]) s.w.emplace_back(v[6], v[7], v[8]);
    if (group[3]) s.q.push_back(checked_quat(v[9], v[10], v[11], v[12], where));
  }
  if (s.x.empty()) throw InputError(path + ": no rows after the header");
  return s;
}

RunStart read_run_start(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": cannot open the run file");
  RunStart r;
  StartState& s = r.state;
  s.source = path;
  s.csv = false;
  try {
    const io::H5Reader f(path);
    // A run killed mid-write has a consistent prefix but no end state to restart from.
    io::require_complete_run(f, path);
    for (const char* d : {"/bodies/position", "/bodies/velocity", "/bodies/angular_velocity", "/bodies/orientation",
                          "/bodies/shape", "/bodies/radius", "/bodies/length", "/bodies/instrumented", "/time",
                          "/mill/angle", "/mill/radius", "/mill/length"})
      if (!f.has(d)) throw InputError(path + ": not a millsim run file (no " + std::string(d) + ")");
    const auto dims = f.dims("/bodies/position");
    if (dims.size() != 3 || dims[2] != 3) throw InputError(path + ": /bodies/position is not [samples, bodies, 3]");
    const std::size_t rows = dims[0], n = dims[1];
    if (rows == 0) throw InputError(path + ": /bodies/position holds no output sample");
    // Whole datasets: H5Reader reads no slices yet (a long run costs its size in memory once).
    auto last = [&](const char* name, std::size_t width) {
      const auto d = f.dims(name);
      if (d.size() != 3 || d[0] != rows || d[1] != n || d[2] != width)
        throw InputError(path + ": " + name + " does not match /bodies/position's shape");
      std::vector<double> all = f.read(name);
      return std::vector<double>(all.end() - static_cast<std::ptrdiff_t>(n * width), all.end());
    };
    const auto x = last("/bodies/position", 3), v = last("/bodies/velocity", 3),
               w = last("/bodies/angular_velocity", 3), q = last("/bodies/orientation", 4);
    r.shape = f.read_strings("/bodies/shape");
    r.radius = f.read("/bodies/radius");
    r.length = f.read("/bodies/length");
    const auto inst = f.read("/bodies/instrumented");
    if (r.shape.size() != n || r.radius.size() != n || r.length.size() != n || inst.size() != n)
      throw InputError(path + ": /bodies/shape, radius, length or instrumented do not have one entry per body");
    for (double i : inst) r.instrumented.push_back(i != 0);
    r.time = f.read("/time").at(rows - 1);
    r.mill_angle = f.read("/mill/angle").at(rows - 1);
    r.mill_radius = f.read("/mill/radius").at(0);
    r.mill_length = f.read("/mill/length").at(0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t c = 0; c < 3; ++c)
        if (!std::isfinite(x[3 * k + c]) || !std::isfinite(v[3 * k + c]) || !std::isfinite(w[3 * k + c]))
          throw InputError(s.where(k) + ": position, velocity or spin is not finite in the last sample");
      s.x.emplace_back(x[3 * k], x[3 * k + 1], x[3 * k + 2]);
      s.v.emplace_back(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
      s.w.emplace_back(w[3 * k], w[3 * k + 1], w[3 * k + 2]);
      s.q.push_back(checked_quat(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3], s.where(k)));
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the run file (" + std::string(e.what()) + ")");
  }
  return r;
}

StartState read_charge_start(const std::string& path, const MillModel& m, const BodyModel& charge, int count) {
  if (std::filesystem::path(path).extension() != ".h5") {
    StartState s = read_start_csv(path);
    if (static_cast<int>(s.size()) != count)
      throw InputError(path + ": " + std::to_string(s.size()) + " rows, the charge has " + std::to_string(count) +
                       " bodies (charge.count)");
    return s;
  }
  RunStart r = read_run_start(path);
  check_mill(r, m);
  // A millsim run file lists the charge first, then the instrumented bodies.
  int nc = 0;
  while (nc < static_cast<int>(r.instrumented.size()) && !r.instrumented[nc]) ++nc;
  if (nc != count)
    throw InputError(path + ": " + std::to_string(nc) + " charge bodies, the charge has " + std::to_string(count) +
                     " (charge.count)");
  for (int k = 0; k < nc; ++k) check_body(r, k, charge, "charge");
  StartState& s = r.state;
  s.x.resize(nc);
  s.v.resize(nc);
  s.w.resize(nc);
  s.q.resize(nc);
  return s;
}

RunStart restart_from(const std::string& path, MillModel& m) {
  if (!m.start.empty())
    throw InputError("--restart " + path + ": the scene also gives charge.start_file (" + m.start.source +
                     "); use one of them");
  RunStart r = read_run_start(path);
  check_mill(r, m);
  if (static_cast<int>(r.shape.size()) != m.body_count())
    throw InputError(path + ": " + std::to_string(r.shape.size()) + " bodies, the scene has " +
                     std::to_string(m.body_count()) + " (" + std::to_string(m.charge_count) + " charge)");
  for (int k = 0; k < m.body_count(); ++k) {
    const BodyModel& b = m.bodies[k];
    if (r.instrumented[k] != b.instrumented)
      throw InputError(r.state.where(k) + ": " + (b.instrumented ? "a charge body in the file, instrumented." + b.name
                                                                  : std::string("instrumented in the file, a charge body")) +
                       " in the scene");
    check_body(r, k, b, b.instrumented ? "instrumented." + b.name : "charge body " + std::to_string(k));
  }
  m.start = r.state;
  m.start.first = 0;
  return r;
}

}  // namespace millsim
