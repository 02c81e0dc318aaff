#include "lab/lab_import.hpp"

#include <toml++/toml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/error.hpp"
#include "lab/csv_table.hpp"

namespace millsim::lab {

namespace fs = std::filesystem;

namespace {

// Plausibility limits: a value beyond them is a unit mistake, not a measurement.
constexpr double kMaxRate = 100;           // rad/s; the thesis's gyro saturates at 5.23
constexpr double kMaxTrackRadius = 1.2;    // times mill_radius; the body is inside the shell
constexpr double kMaxSpecificForce = 2000; // m/s^2; impacts in a lab mill stay well below
constexpr double kMinKelvin = 200, kMaxKelvin = 400;

// Shortest text that reads back to the same double: two distinct times that
// printed alike would make a "time goes back" message unreadable.
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Four significant figures, for values the importer derived (a distance, a gap):
// enough to judge by, without the round-off digits of the arithmetic.
std::string approx(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, r.ptr);
}

// ---- meta.toml ------------------------------------------------------------

const char* const kMetaKeys[] = {"body", "mass", "inertia", "mill_radius", "mill_speed_percent", "lifters",
                                 "camera_rate", "gyro_range", "accel_offsets"};

struct Meta {
  std::string file;
  toml::table root;

  int line_of(const toml::node& n) const { return static_cast<int>(n.source().begin.line); }
  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& what) const {
    fail_at(file, n ? line_of(*n) : 0, key + ": " + what);
  }
  const toml::node& need(const std::string& key, const std::string& expected) const {
    const toml::node* n = root.get(key);
    if (!n) fail(nullptr, key, "missing (" + expected + ")");
    return *n;
  }
  static std::optional<double> as_number(const toml::node& n) {
    if (auto d = n.value_exact<double>()) return *d;
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    return std::nullopt;
  }
  // A number in the open interval (lo, hi); TOML integers are taken as numbers.
  double number(const std::string& key, const std::string& expected, double lo,
                double hi = std::numeric_limits<double>::infinity()) const {
    const toml::node& n = need(key, expected);
    const auto v = as_number(n);
    if (!v || !std::isfinite(*v)) fail(&n, key, "must be a finite number (" + expected + ")");
    if (!(*v > lo && *v < hi)) fail(&n, key, "must be " + expected + " (got " + num(*v) + ")");
    return *v;
  }
};

Meta read_meta_file(const std::string& file) {
  Meta m;
  m.file = file;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail_at(file, 0, "no such file (every lab folder needs one)");
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    m.root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    fail_at(file, static_cast<int>(e.source().begin.line), std::string(e.description()));
  }
  return m;
}

void read_meta(const Meta& m, measure::BodySeries& s) {
  // Unknown keys first: a misspelt "mas" is better reported as itself than as
  // "mass missing". The table is sorted by name, so report the first in the file.
  const toml::node* unknown = nullptr;
  std::string unknown_key;
  for (const auto& [k, v] : m.root) {
    if (std::find(std::begin(kMetaKeys), std::end(kMetaKeys), k.str()) != std::end(kMetaKeys)) continue;
    if (!unknown || m.line_of(v) < m.line_of(*unknown)) {
      unknown = &v;
      unknown_key = std::string(k.str());
    }
  }
  if (unknown)
    m.fail(unknown, unknown_key,
           "unknown key (meta.toml has body, mass, inertia, mill_radius, mill_speed_percent, lifters, camera_rate; "
           "optional: gyro_range, accel_offsets)");

  {
    const toml::node& n = m.need("body", "a string, the body's name");
    const auto v = n.value_exact<std::string>();
    if (!v || v->empty()) m.fail(&n, "body", "must be a non-empty string");
    s.body = *v;
  }
  s.mass = m.number("mass", "kg, > 0", 0);
  {
    const std::string shape = "a 3x3 array [[Ixx, Ixy, Ixz], [Iyx, Iyy, Iyz], [Izx, Izy, Izz]] in kg m^2";
    const toml::node& n = m.need("inertia", shape);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3) m.fail(&n, "inertia", "must be " + shape);
    Mat3 I;
    for (int r = 0; r < 3; ++r) {
      const toml::array* row = a->get(r)->as_array();
      if (!row || row->size() != 3) m.fail(&n, "inertia", "must be " + shape);
      for (int c = 0; c < 3; ++c) {
        const auto v = Meta::as_number(*row->get(c));
        if (!v || !std::isfinite(*v)) m.fail(&n, "inertia", "row " + std::to_string(r + 1) + " must hold 3 finite numbers");
        I(r, c) = *v;
      }
    }
    // Symmetric to rounding: a mismatch beyond that is a typing error, not noise.
    const double scale = I.cwiseAbs().maxCoeff();
    for (int r = 0; r < 3; ++r)
      for (int c = r + 1; c < 3; ++c)
        if (std::abs(I(r, c) - I(c, r)) > 1e-9 * scale)
          m.fail(&n, "inertia",
                 "not symmetric: row " + std::to_string(r + 1) + " column " + std::to_string(c + 1) + " is " +
                     num(I(r, c)) + " but row " + std::to_string(c + 1) + " column " + std::to_string(r + 1) +
                     " is " + num(I(c, r)));
    I = (0.5 * (I + I.transpose())).eval();
    const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
    if (!(principal.minCoeff() > 0))
      m.fail(&n, "inertia",
             "not positive definite (principal moments " + approx(principal[0]) + ", " + approx(principal[1]) + ", " +
                 approx(principal[2]) + " kg m^2; all must be > 0)");
    s.inertia = I;
  }
  s.mill_radius = m.number("mill_radius", "m, > 0, the shell's inner radius", 0);
  s.mill_speed_percent = m.number("mill_speed_percent", "> 0 and < 300, percent of critical speed", 0, 300);
  {
    const toml::node& n = m.need("lifters", "an integer >= 0");
    const auto v = n.value_exact<std::int64_t>();
    if (!v || *v < 0 || *v > std::numeric_limits<int>::max()) m.fail(&n, "lifters", "must be an integer >= 0");
    s.lifters = static_cast<int>(*v);
  }
  s.camera_rate = m.number("camera_rate", "Hz, > 0, the tracker's frame rate", 0);
  // The one optional key: a lab that does not know its gyro's range says nothing, and
  // the clip fraction is then estimated from the data (measure/gyro_clip.hpp).
  if (m.root.get("gyro_range")) {
    s.gyro_range = m.number("gyro_range", "rad/s, > 0, the gyro's range per axis", 0);
    s.gyro_range_source = "meta";
  }
  // Where the two accelerometers sit (m, body frame, from the centre of mass): optional,
  // for the gyro's bias check against them (measure/gyro_accel_bias.hpp).
  if (const toml::node* n = m.root.get("accel_offsets")) {
    const std::string shape = "a 2x3 array [[x1, y1, z1], [x2, y2, z2]] in m, body frame";
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2) m.fail(n, "accel_offsets", "must be " + shape);
    std::array<Vec3, 2> o;
    for (int r = 0; r < 2; ++r) {
      const toml::array* row = a->get(r)->as_array();
      if (!row || row->size() != 3) m.fail(n, "accel_offsets", "must be " + shape);
      for (int c = 0; c < 3; ++c) {
        const auto v = Meta::as_number(*row->get(c));
        if (!v || !std::isfinite(*v))
          m.fail(n, "accel_offsets", "row " + std::to_string(r + 1) + " must hold 3 finite numbers (m)");
        o[r][c] = *v;
      }
    }
    if (!((o[1] - o[0]).norm() > 0)) m.fail(n, "accel_offsets", "the two accelerometers sit at the same point");
    s.accel_offsets = o;
  }
}

// ---- the CSV files ----------------------------------------------------------

// Time checks and value checks in one pass over the rows, so the error reported
// is the first bad line of the file whichever kind it is.
void check_rows(const std::string& file, const CsvTable& t, double max_gap,
                const std::function<void(std::size_t row, int line)>& check_values) {
  const std::size_t n = t.rows.size();
  if (n < 2) fail_at(file, 0, std::to_string(n) + " data row" + (n == 1 ? "" : "s") + " (at least 2 are needed)");
  // A typical step beyond the gap limit means the whole column is on the wrong
  // scale (ms, frame numbers), not that one sample is missing: say so.
  std::vector<double> steps(n - 1);
  for (std::size_t i = 1; i < n; ++i) steps[i - 1] = std::abs(t.rows[i][0] - t.rows[i - 1][0]);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const bool wrong_scale = steps[steps.size() / 2] > max_gap;

  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const double t0 = t.rows[i - 1][0], t1 = t.rows[i][0];
      if (!(t1 > t0))
        fail_at(file, t.line[i],
                "time does not increase: t = " + num(t1) + " s after t = " + num(t0) + " s on line " +
                    std::to_string(t.line[i - 1]));
      if (t1 - t0 > max_gap)
        fail_at(file, t.line[i],
                "gap of " + approx(t1 - t0) + " s after t = " + num(t0) + " s on line " + std::to_string(t.line[i - 1]) +
                    " (more than max_gap_s = " + num(max_gap) + " s" +
                    (wrong_scale ? "; time in milliseconds or frame numbers instead of seconds?)" : ")"));
    }
    check_values(i, t.line[i]);
  }
}

Vec3 vec(std::span<const double> row, std::size_t first) { return Vec3(row[first], row[first + 1], row[first + 2]); }

// Where one of our files is absent but a file named like it is there (Accel.csv,
// temperature.txt), the data would otherwise be skipped as "absent" without a word.
// Where the exact name exists, look-alikes (gyro.xlsx kept beside it) are left alone.
void reject_near_misses(const fs::path& folder) {
  static const char* const known[] = {"meta.toml", "gyro.csv", "track.csv", "accel.csv", "temperature.csv", "torque.csv"};
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  std::error_code ec;
  for (const char* k : known) {
    if (fs::exists(folder / k, ec)) continue;
    const std::string k_stem = fs::path(k).stem().string();
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (!entry.is_regular_file(ec)) continue;
      const fs::path& p = entry.path();
      if (lower(p.filename().string()) == k || lower(p.stem().string()) == k_stem)
        fail_at(p.string(), 0, std::string("not read: the importer looks for exactly '") + k + "'");
    }
  }
}

}  // namespace

measure::BodySeries import_lab(const std::string& folder, const ImportOptions& opt) {
  if (!(opt.max_gap_s > 0) || !(opt.max_temperature_gap_s > 0))
    throw std::invalid_argument("import_lab: max_gap_s and max_temperature_gap_s must be > 0");
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(folder + ": no such folder");
  reject_near_misses(dir);
  auto file = [&](const char* name) { return (dir / name).string(); };

  measure::BodySeries s;
  s.source = folder;
  read_meta(read_meta_file(file("meta.toml")), s);

  {
    const std::string f = file("gyro.csv");
    const CsvTable t = read_csv(f, {"t", "wx", "wy", "wz"});
    s.gyro.t.reserve(t.rows.size());
    s.gyro.v.reserve(t.rows.size());
    check_rows(f, t, opt.max_gap_s, [&](std::size_t i, int line) {
      const Vec3 w = vec(t.rows[i], 1);
      if (w.norm() > kMaxRate)
        fail_at(f, line,
                "|w| = " + approx(w.norm()) + " rad/s is above " + num(kMaxRate) +
                    " rad/s (degrees/s or rpm instead of rad/s?)");
      s.gyro.t.push_back(t.rows[i][0]);
      s.gyro.v.push_back(w);
    });
  }
  {
    const std::string f = file("track.csv");
    const CsvTable t = read_csv(f, {"t", "x", "y"});
    const double r_max = kMaxTrackRadius * s.mill_radius;
    check_rows(f, t, opt.max_gap_s, [&](std::size_t i, int line) {
      const double x = t.rows[i][1], y = t.rows[i][2], r = std::hypot(x, y);
      if (r > r_max)
        fail_at(f, line,
                "point (" + num(x) + ", " + num(y) + ") is " + approx(r) + " m from the mill axis, beyond 1.2 * mill_radius = " +
                    approx(r_max) + " m (millimetres or pixels instead of metres? origin not on the mill axis?)");
      s.track.t.push_back(t.rows[i][0]);
      s.track.v.push_back(Vec3(x, y, 0));
    });
  }
  if (fs::exists(file("accel.csv"), ec)) {
    const std::string f = file("accel.csv");
    const CsvTable t = read_csv(f, {"t", "ax1", "ay1", "az1", "ax2", "ay2", "az2"});
    measure::TimeSeries3 a1, a2;
    check_rows(f, t, opt.max_gap_s, [&](std::size_t i, int line) {
      const Vec3 v1 = vec(t.rows[i], 1), v2 = vec(t.rows[i], 4);
      for (const auto& [v, k] : {std::pair{&v1, 1}, std::pair{&v2, 2}})
        if (v->norm() > kMaxSpecificForce)
          fail_at(f, line,
                  "accelerometer " + std::to_string(k) + ": |a| = " + approx(v->norm()) + " m/s^2 is above " +
                      num(kMaxSpecificForce) + " m/s^2 (mm/s^2 or raw counts instead of m/s^2?)");
      a1.t.push_back(t.rows[i][0]);
      a1.v.push_back(v1);
      a2.v.push_back(v2);
    });
    a2.t = a1.t;
    s.accel_1 = std::move(a1);
    s.accel_2 = std::move(a2);
  }
  if (fs::exists(file("temperature.csv"), ec)) {
    const std::string f = file("temperature.csv");
    const CsvTable t = read_csv(f, {"t", "T"});
    std::vector<double> tt, T;
    check_rows(f, t, opt.max_temperature_gap_s, [&](std::size_t i, int line) {
      const double v = t.rows[i][1];
      if (v < kMinKelvin)
        fail_at(f, line, "T = " + num(v) + " K is below " + num(kMinKelvin) + " K (degrees Celsius instead of kelvin?)");
      if (v > kMaxKelvin) fail_at(f, line, "T = " + num(v) + " K is above " + num(kMaxKelvin) + " K (not kelvin?)");
      tt.push_back(t.rows[i][0]);
      T.push_back(v);
    });
    s.temperature_t = std::move(tt);
    s.temperature = std::move(T);
  }
  if (fs::exists(file("torque.csv"), ec)) {
    const std::string f = file("torque.csv");
    const std::string prefix = "torque_";
    const CsvTable t = read_csv(f, {"t", "torque"}, prefix);
    measure::DriveTorque d;
    d.source = "torque.csv";
    for (std::size_t j = 2; j < t.columns.size(); ++j) {
      d.part_names.push_back(t.columns[j].substr(prefix.size()));
      if (d.part_names.back().empty())
        fail_at(f, 0, "column 'torque_' names no part (per-part columns are torque_PART, e.g. torque_shell)");
    }
    d.part_torque.resize(d.part_names.size());
    check_rows(f, t, opt.max_gap_s, [&](std::size_t i, int) {
      d.t.push_back(t.rows[i][0]);
      d.torque.push_back(t.rows[i][1]);
      for (std::size_t p = 0; p < d.part_names.size(); ++p) d.part_torque[p].push_back(t.rows[i][2 + p]);
    });
    s.drive_torque = std::move(d);
  }
  return s;
}

}  // namespace millsim::lab
