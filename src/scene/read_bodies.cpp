#include "scene/read_bodies.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "geometry/mesh_inertia.hpp"
#include "geometry/mesh_loader.hpp"
#include "model/compile_model.hpp"
#include "scene/start_file.hpp"

namespace millsim {
namespace {

Shape read_shape(const TableReader& t) {
  const std::string s = t.string("shape", "sphere");
  if (s == "sphere") return Shape::Sphere;
  if (s == "cylinder") return Shape::Cylinder;
  if (s == "hull") return Shape::Hull;
  t.fail("shape", "must be \"sphere\", \"cylinder\" or \"hull\" (got \"" + s + "\")");
}

// shape = "hull": the convex hull of a mesh file's vertices, at uniform density.
void read_hull(const TableReader& t, const std::filesystem::path& base, const std::string& source, BodyModel& b) {
  const std::filesystem::path file = t.string("mesh");
  const std::string full = (file.is_absolute() ? file : base / file).string();
  const std::string what = source + ": " + t.path("mesh");
  if (!std::filesystem::is_regular_file(full)) t.fail("mesh", "cannot open " + full);
  const TriangleMesh mesh = load_mesh(full, t.positive("scale", 1.0), what);
  const MeshMass mm = mesh_mass(mesh, what);
  auto points = std::make_shared<std::vector<Vec3>>();
  double r = 0;
  for (const Vec3& v : mesh.vertices) {
    points->push_back(v - mm.centroid);
    r = std::max(r, points->back().norm());
  }
  b.hull = std::move(points);
  b.hull_mesh = full;
  b.hull_volume = mm.volume;
  b.radius = r;
  b.inertia = mm.inertia * (b.mass / mm.volume);
}

BodyModel read_body(const TableReader& t, Materials& mats, const std::filesystem::path& base, const std::string& source) {
  BodyModel b;
  b.shape = read_shape(t);
  b.mass = t.positive("mass");
  if (b.shape == Shape::Hull) {
    if (t.has("diameter")) t.fail("diameter", "a hull's size is its mesh's (scale it with scale)");
    read_hull(t, base, source, b);
  } else {
    b.radius = 0.5 * t.positive("diameter");
  }
  if (b.shape == Shape::Cylinder) b.length = t.positive("length");
  if (t.has("inertia")) b.inertia = t.mat3("inertia");
  else if (b.shape != Shape::Hull) b.inertia = solid_inertia(b.shape, b.mass, b.radius, b.length);
  b.material = mats.index(t.string("material"));
  return b;
}

// What a gyro and an accelerometer share: white noise (on or off, its sd) and the
// range at which the reading saturates (on or off).
template <class Sensor>
void read_noise_and_range(const TableReader& t, Sensor& s) {
  s.noise = t.number("noise", 1.0) != 0;
  s.noise_sd = t.in_range("noise_sd", 0.0, 100.0, s.noise_sd);
  s.saturate = t.number("saturate", 1.0) != 0;
  s.range = t.positive("range", s.range);
}

// Sub-tables gyro, accelerometers, temperature, camera switch the instruments on.
InstrumentSpec read_instruments(const TableReader& t) {
  InstrumentSpec spec;
  if (t.has("gyro")) {
    const TableReader g = t.table("gyro");
    GyroSpec s;
    s.rate = g.in_range("rate", 1.0, 1e5, s.rate);
    read_noise_and_range(g, s);
    s.bias = g.vec3("bias", s.bias);
    spec.gyro = s;
  }
  if (t.has("accelerometers")) {
    const TableReader a = t.table("accelerometers");
    AccelSpec s;
    s.rate = a.in_range("rate", 1.0, 1e5, s.rate);
    s.offsets[0] = a.vec3("offset_1", s.offsets[0]);
    s.offsets[1] = a.vec3("offset_2", s.offsets[1]);
    read_noise_and_range(a, s);
    spec.accel = s;
  }
  if (t.has("temperature")) {
    const TableReader h = t.table("temperature");
    ThermalSpec s;
    s.rate = h.in_range("rate", 0.01, 1e5, s.rate);
    s.heat_capacity = h.positive("heat_capacity", s.heat_capacity);
    s.loss = h.in_range("loss", 0.0, 1e6, s.loss);
    s.ambient = h.in_range("ambient", 200.0, 400.0, s.ambient);
    s.share = h.in_range("share", 0.0, 1.0, s.share);
    spec.thermal = s;
  }
  if (t.has("camera")) {
    const TableReader c = t.table("camera");
    CameraSpec s;
    s.rate = c.in_range("rate", 0.1, 1e4, s.rate);
    s.noise_sd = c.in_range("noise_sd", 0.0, 1.0, s.noise_sd);
    spec.camera = s;
  }
  return spec;
}

// The charge's body count: given, or what fill_fraction of the mill holds at the
// packing. Refused before anything is allocated when the mill cannot hold it.
int read_count(const TableReader& charge, const MillModel& m, const BodyModel& b) {
  const bool has_count = charge.has("count"), has_fill = charge.has("fill_fraction");
  if (has_count == has_fill) charge.fail("count", "give exactly one of count and fill_fraction");
  if (has_count) {
    const std::int64_t c = charge.integer("count");
    if (c < 0) charge.fail("count", "must be >= 0");
    // Before anything is allocated: a count the mill cannot hold at the densest
    // packing is a typo, not a run (10 million balls once took 5 GB to find out).
    if (m.mill_radius > 0 && m.mill_length > 0) {
      const double vbody = b.volume();
      const double room = 0.7405 * M_PI * m.mill_radius * m.mill_radius * m.mill_length / vbody;
      if (static_cast<double>(c) > room)
        charge.fail("count", std::to_string(c) + " bodies do not fit in the mill (room for at most " +
                                 std::to_string(static_cast<long long>(room)) + " at the densest packing)");
    }
    if (c > 100000000) charge.fail("count", "must be <= 100,000,000");
    return static_cast<int>(c);
  }
  const double J = charge.in_range("fill_fraction", 0.0, 0.6, 0.3);
  if (!(m.mill_radius > 0 && m.mill_length > 0)) charge.fail("fill_fraction", "needs mill.radius and mill.length");
  double n = 0;
  if (m.planar) {
    // One layer: the fill is of the cross-section's area, packed as disks (hexagonal: 0.907).
    const double packing = charge.in_range("packing", 0.1, 0.9069, 0.82);
    n = J * m.mill_radius * m.mill_radius * packing / (b.radius * b.radius);
  } else {
    const double packing = charge.in_range("packing", 0.1, 0.74, 0.6);
    const double vbody = b.volume();
    n = J * M_PI * m.mill_radius * m.mill_radius * m.mill_length * packing / vbody;
  }
  // The limit of charge.count, checked before the int conversion and before anything
  // is allocated (a diameter 1000 times too small asks for 1e9 times the bodies).
  if (!(n <= 100000000)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "gives %.3g bodies of this size, more than 100,000,000 (check charge.diameter)", n);
    charge.fail("fill_fraction", msg);
  }
  return static_cast<int>(std::lround(n));
}

}  // namespace

void read_charge(const TableReader& charge, MillModel& m, Materials& mats, const std::filesystem::path& base,
                 const std::string& source) {
  if (!charge.has("shape") && !charge.has("count") && !charge.has("fill_fraction")) return;
  BodyModel b = read_body(charge, mats, base, source);
  const int count = read_count(charge, m, b);
  const std::string placement = charge.string("placement", "lattice");
  if (placement != "lattice" && placement != "random") charge.fail("placement", "must be \"lattice\" or \"random\"");
  m.placement.random = placement == "random";
  m.bodies.assign(count, b);
  m.charge_count = count;
  if (charge.has("start_file")) {
    const std::filesystem::path file = charge.string("start_file");
    const std::string full = (file.is_absolute() ? file : base / file).string();
    if (!std::filesystem::is_regular_file(full)) charge.fail("start_file", "cannot open " + full);
    m.start = read_charge_start(full, m, b, count);
    if (m.start.csv) m.start.overlap_max = charge.in_range("start_overlap_max", 0.0, 1.0, 0.05);
    else if (charge.has("start_overlap_max"))
      charge.fail("start_overlap_max", "applies to CSV start files; a run file's overlaps are its run's contacts");
  }
}

void read_instrumented(const TableReader& top, MillModel& m, Materials& mats, const std::filesystem::path& base,
                       const std::string& source) {
  for (const TableReader& t : top.tables("instrumented")) {
    BodyModel b = read_body(t, mats, base, source);
    b.name = t.string("name");
    for (const auto& other : m.bodies)
      if (other.instrumented && other.name == b.name)
        t.fail("name", "\"" + b.name + "\" names another [[instrumented]] body already (names must be unique)");
    b.instrumented = true;
    if (t.has("position")) {
      b.start = t.vec3("position");
      // Placed as lying bodies are (a cylinder along the axis), it must fit inside the mill.
      const double across = b.radius, along = b.shape == Shape::Cylinder ? 0.5 * b.length : b.radius;
      const Vec3& x = *b.start;
      char msg[240];
      if (m.mill_radius > 0 && std::hypot(x.x(), x.y()) + across > m.mill_radius) {
        std::snprintf(msg, sizeof msg, "body outside the mill: %.4g m from the axis plus its radius %.4g m > mill.radius %.4g m",
                      std::hypot(x.x(), x.y()), across, m.mill_radius);
        t.fail("position", msg);
      }
      if (m.mill_length > 0 && (x.z() - along < 0 || x.z() + along > m.mill_length)) {
        std::snprintf(msg, sizeof msg, "body outside the mill: it spans z = %.4g..%.4g m, mill.length is %.4g m",
                      x.z() - along, x.z() + along, m.mill_length);
        t.fail("position", msg);
      }
    }
    m.bodies.push_back(b);
    InstrumentSpec spec = read_instruments(t);
    spec.body = m.body_count() - 1;
    if (spec.gyro || spec.accel || spec.thermal || spec.camera) m.instruments.push_back(spec);
  }
}

}  // namespace millsim
