#include "scene/load_scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "contact/contact_law.hpp"
#include "contact/registry.hpp"
#include "core/error.hpp"
#include "geometry/mesh_inertia.hpp"
#include "geometry/mesh_loader.hpp"
#include "model/compile_model.hpp"
#include "scene/mill_parts.hpp"
#include "scene/start_file.hpp"
#include "scene/table_reader.hpp"

namespace millsim {
namespace {

struct Materials {
  std::vector<std::string> names;
  int index(const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    names.push_back(n);
    return static_cast<int>(names.size()) - 1;
  }
};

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

// Sub-tables gyro, accelerometers, temperature, camera switch the instruments on.
InstrumentSpec read_instruments(const TableReader& t) {
  InstrumentSpec spec;
  if (t.has("gyro")) {
    const TableReader g = t.table("gyro");
    GyroSpec s;
    s.rate = g.in_range("rate", 1.0, 1e5, s.rate);
    s.noise = g.number("noise", 1.0) != 0;
    s.noise_sd = g.in_range("noise_sd", 0.0, 100.0, s.noise_sd);
    s.bias = g.vec3("bias", s.bias);
    s.saturate = g.number("saturate", 1.0) != 0;
    s.range = g.positive("range", s.range);
    spec.gyro = s;
  }
  if (t.has("accelerometers")) {
    const TableReader a = t.table("accelerometers");
    AccelSpec s;
    s.rate = a.in_range("rate", 1.0, 1e5, s.rate);
    s.offsets[0] = a.vec3("offset_1", s.offsets[0]);
    s.offsets[1] = a.vec3("offset_2", s.offsets[1]);
    s.noise = a.number("noise", 1.0) != 0;
    s.noise_sd = a.in_range("noise_sd", 0.0, 100.0, s.noise_sd);
    s.saturate = a.number("saturate", 1.0) != 0;
    s.range = a.positive("range", s.range);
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

// "read by the rolling models 'constant', 'cdt' only, but contact.rolling = "none"".
std::string not_read_by(const std::string& selected, const std::string& kind, const std::string& key) {
  std::string who;
  for (const auto& n : model_names<RollingModel>()) {
    const auto keys = pair_keys<RollingModel>(n);
    if (kind == "rolling" && std::find(keys.begin(), keys.end(), key) != keys.end())
      who += (who.empty() ? "'" : ", '") + n + "'";
  }
  return "read by the " + kind + " model" + (who.find(',') != std::string::npos ? "s " : " ") + who +
         " only, but contact." + kind + " = \"" + selected + "\"";
}

// A contact.<key> that only a model the scene did not select reads is an error
// naming the key and the models, not a number that silently does nothing.
void reject_unread_model_keys(const TableReader& contact, const ContactLawNames& names) {
  const auto used = contact_param_keys(names);
  for (const auto& key : contact_param_keys()) {
    if (!contact.has(key) || std::find(used.begin(), used.end(), key) != used.end()) continue;
    std::string who;
    for (const auto& r : contact_key_readers(key)) who += (who.empty() ? "" : ", ") + r;
    contact.fail(key, "read by the " + who + " only, which the scene does not select (contact.normal = \"" +
                          names.normal + "\", tangential = \"" + names.tangential + "\", torque = \"" + names.torque +
                          "\", rolling = \"" + names.rolling + "\")");
  }
}

MillModel build(toml::table& root, SceneContext& ctx, const std::filesystem::path& base) {
  MillModel m;
  Materials mats;
  TableReader top(&root, "", &ctx);

  const TableReader sim = top.table("simulation");
  m.duration = sim.number("duration", 10.0);
  if (m.duration < 0) sim.fail("duration", "must be >= 0");
  m.settle_time = sim.number("settle_time", 1.0);
  if (m.settle_time < 0) sim.fail("settle_time", "must be >= 0");
  StepChoice step;
  step.dt = sim.number("dt", 0.0);
  if (step.dt < 0) sim.fail("dt", "must be >= 0 (0 chooses dt_fraction * t_c)");
  step.dt_fraction = sim.in_range("dt_fraction", 1e-4, 0.1, 0.02);
  const std::int64_t seed = sim.integer("seed", 1);
  if (seed < 0) sim.fail("seed", "must be >= 0");
  m.seed = static_cast<std::uint64_t>(seed);
  m.threads = sim.int32("threads", 1);
  if (m.threads < 1 || m.threads > 1024) sim.fail("threads", "must be between 1 and 1024");
  if (sim.has("neighbour_skin")) {
    m.neighbour_skin = sim.number("neighbour_skin", 0.0);
    if (!(m.neighbour_skin >= 0)) sim.fail("neighbour_skin", "must be >= 0 (0 rebuilds the neighbour list every step)");
  }
  m.gravity = sim.vec3("gravity", Vec3(0, -9.81, 0));
  m.planar = sim.boolean("planar", false);
  const std::string gyro = sim.string("gyroscopic", "splitting");
  if (gyro != "splitting" && gyro != "bullet") sim.fail("gyroscopic", "must be \"splitting\" or \"bullet\"");
  m.gyroscopic = gyro == "bullet" ? GyroscopicStep::BulletImplicit : GyroscopicStep::Splitting;
  if (m.planar && m.gravity.z() != 0)
    sim.fail("planar", "needs gravity in the x-y plane (simulation.gravity[2] = 0): z is held fixed");
  const std::string backend = sim.string("collision", "auto");
  if (backend != "auto" && backend != "bullet" && backend != "analytic")
    sim.fail("collision", "must be \"auto\", \"analytic\" or \"bullet\"");

  const TableReader out = top.table("output");
  m.output.rate = out.positive("rate", 100.0);
  m.output.instrumented_rate = out.positive("instrumented_rate", 1000.0);
  const std::string charge_out = out.string("charge", "full");
  if (charge_out != "full" && charge_out != "none") out.fail("charge", "must be \"full\" or \"none\"");
  m.output.charge = charge_out == "full" ? ChargeOutput::Full : ChargeOutput::None;
  if (m.output.charge == ChargeOutput::Full) {
    m.output.charge_rate = out.positive("charge_rate", m.output.rate);
    // Charge samples must fall on output samples, so readers can pair them with /mill/angle.
    const double ratio = m.output.rate / m.output.charge_rate;
    if (ratio < 1 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      std::ostringstream rate;
      rate << m.output.rate;
      out.fail("charge_rate", "must be output.rate divided by a whole number (output.rate = " + rate.str() + " Hz)");
    }
  } else if (out.has("charge_rate")) {
    out.fail("charge_rate", "has no effect with output.charge = \"none\"");
  }
  const std::string precision = out.string("precision", "float64");
  if (precision != "float64" && precision != "float32") out.fail("precision", "must be \"float64\" or \"float32\"");
  m.output.precision = precision == "float32" ? OutputPrecision::Float32 : OutputPrecision::Float64;

  const TableReader mill = top.table("mill");
  m.mill_radius = mill.number("radius", 0.0);
  m.mill_length = mill.number("length", 0.0);
  if (m.mill_radius < 0) mill.fail("radius", "must be >= 0");
  if (m.mill_length < 0) mill.fail("length", "must be >= 0");
  m.placement.clearance = mill.number("clearance", 0.05);
  const std::int64_t lifters = mill.integer("lifters", 12);
  if (lifters < 0) mill.fail("lifters", "must be >= 0");
  // Checked before the int cast, as mill.profile.segments is: 1e7 generated lifters
  // took minutes and gigabytes, and 2^32 + 12 read as 12.
  if (lifters > 100000) mill.fail("lifters", "must be at most 100000 (got " + std::to_string(lifters) + ")");
  m.lifters = static_cast<int>(lifters);
  m.parts = read_mill_parts(mill, MillSize{m.mill_radius, m.mill_length, m.lifters}, base,
                            [&mats](const std::string& name) { return mats.index(name); });
  m.pe_origin = Vec3(0, -m.mill_radius, 0);  // the lowest point of the shell

  const TableReader drive = top.table("drive");
  const bool has_pct = drive.has("speed_percent_critical"), has_omega = drive.has("omega");
  if (has_pct && has_omega) drive.fail("omega", "give either speed_percent_critical or omega, not both");
  if (has_omega) {
    m.drive.omega = drive.number("omega");
  } else {
    const double pct = drive.number("speed_percent_critical", 0.0);
    if (pct != 0 && !(m.mill_radius > 0)) drive.fail("speed_percent_critical", "needs mill.radius");
    // N_c = sqrt(g/R) rad/s (thesis Eq. 1.6/1.7, Davis).
    m.drive.omega = pct == 0 ? 0.0 : pct / 100.0 * std::sqrt(m.gravity.norm() / m.mill_radius);
  }
  m.drive.ramp_time = drive.number("ramp_time", 1.0);
  if (m.drive.ramp_time < 0) drive.fail("ramp_time", "must be >= 0");

  // The measurement window: what the run's summary and `measure` average over.
  const TableReader measure = top.table("measure");
  if (measure.has("from") && measure.has("after_revolutions"))
    measure.fail("after_revolutions", "give either from or after_revolutions, not both");
  if (measure.has("after_revolutions")) {
    const double n = measure.in_range("after_revolutions", 0.0, 1e6);
    if (!(m.drive.omega > 0)) measure.fail("after_revolutions", "needs a turning mill (drive.omega > 0)");
    // The ramp turns the mill through half the revolutions a steady drive would.
    const double ramp_rev = 0.5 * m.drive.omega * m.drive.ramp_time / (2 * M_PI);
    m.measure_from = n <= ramp_rev ? m.drive.ramp_time * std::sqrt(n / std::max(ramp_rev, 1e-300))
                                   : m.drive.ramp_time + (n - ramp_rev) * 2 * M_PI / m.drive.omega;
  } else {
    m.measure_from = measure.in_range("from", 0.0, 1e9, m.drive.ramp_time + 2.0);
  }

  const TableReader contact = top.table("contact");
  ContactLawNames names;
  names.normal = contact.string("normal", names.normal);
  names.tangential = contact.string("tangential", names.tangential);
  names.torque = contact.string("torque", names.torque);
  names.rolling = contact.string("rolling", names.rolling);
  const double merge_deg = contact.in_range("merge_angle_deg", 0.0, 45.0, 5.0);
  m.merge_cos = std::cos(merge_deg * M_PI / 180);
  const ParamFn param = [&contact](const std::string& key, double fallback) { return contact.number(key, fallback); };
  try {
    m.law = std::make_shared<ContactLaw>(names, param);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const auto colon = msg.find(':');
    ctx.fail(msg.substr(0, colon), msg.substr(colon + 2));
  }
  reject_unread_model_keys(contact, names);
  const std::vector<std::string> roll_keys = pair_keys<RollingModel>(names.rolling);

  const TableReader charge = top.table("charge");
  if (charge.has("shape") || charge.has("count") || charge.has("fill_fraction")) {
    BodyModel b = read_body(charge, mats, base, ctx.source);
    const bool has_count = charge.has("count"), has_fill = charge.has("fill_fraction");
    if (has_count == has_fill) charge.fail("count", "give exactly one of count and fill_fraction");
    int count = 0;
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
      count = static_cast<int>(c);
    } else {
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
      count = static_cast<int>(std::lround(n));
    }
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
  for (const TableReader& t : top.tables("instrumented")) {
    BodyModel b = read_body(t, mats, base, ctx.source);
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
  if (m.bodies.empty()) top.fail("charge", "the scene has no bodies (charge.count or [[instrumented]])");

  // Pair parameters: every pair of materials that can touch must be given.
  m.materials = mats.names;
  const std::size_t nm = m.materials.size();
  m.pairs.assign(nm * nm, PairParams{});
  std::vector<bool> given(nm * nm, false);
  for (const TableReader& t : top.tables("interactions")) {
    const auto pair = t.strings("materials");
    if (pair.size() != 2) t.fail("materials", "must name two materials");
    PairParams p;
    p.kn = t.positive("kn");
    p.kt = t.positive("kt");
    p.zeta_n = t.in_range("damping_n", 0.0, 0.99);
    p.zeta_t = t.in_range("damping_t", 0.0, 0.99, p.zeta_n);
    p.mu = t.in_range("friction", 0.0, 10.0);
    // Only the keys the selected rolling model reads; any other is refused by name.
    auto reads = [&](const char* key) {
      if (std::find(roll_keys.begin(), roll_keys.end(), key) != roll_keys.end()) return true;
      if (t.has(key)) t.fail(key, not_read_by(names.rolling, "rolling", key));
      return false;
    };
    if (reads("rolling_friction")) p.mu_r = t.in_range("rolling_friction", 0.0, 1.0, 0.0);
    if (reads("rolling_stiffness")) {
      p.k_r = t.number("rolling_stiffness", 0.0);
      if (p.k_r < 0) t.fail("rolling_stiffness", "must be >= 0 (0: 2.25 kn mu_r^2 R_eff^2)");
    }
    if (reads("rolling_damping")) p.zeta_r = t.in_range("rolling_damping", 0.0, 0.99, 0.3);
    int ia = -1, ib = -1;
    for (std::size_t k = 0; k < nm; ++k) {
      if (m.materials[k] == pair[0]) ia = static_cast<int>(k);
      if (m.materials[k] == pair[1]) ib = static_cast<int>(k);
    }
    if (ia < 0 || ib < 0) continue;  // a material this scene does not use
    m.pairs[ia * nm + ib] = m.pairs[ib * nm + ia] = p;
    given[ia * nm + ib] = given[ib * nm + ia] = true;
  }
  auto require = [&](int a, int b) {
    if (!given[a * nm + b])
      top.fail("interactions", "no entry for the pair " + m.materials[a] + "-" + m.materials[b]);
  };
  std::vector<int> per_material(nm, 0);
  for (const auto& b : m.bodies) ++per_material[b.material];
  for (std::size_t a = 0; a < nm; ++a) {
    if (per_material[a] == 0) continue;
    for (std::size_t b = a; b < nm; ++b)
      if (per_material[b] > 0 && (a != b || per_material[a] > 1)) require(static_cast<int>(a), static_cast<int>(b));
    for (const auto& part : m.parts) require(static_cast<int>(a), part.material);
  }

  m.backend = backend == "bullet" ? CollisionBackend::Bullet : CollisionBackend::Analytic;
  // Hulls have no closed-form contact: "auto" hands them to Bullet's narrowphase.
  for (const BodyModel& b : m.bodies)
    if (b.shape == Shape::Hull && backend == "auto") m.backend = CollisionBackend::Bullet;

  // Read here (with its defaults written back) so that the run file's resolved
  // scene says how the run is filmed; the renderer reads it from there.
  const TableReader cam = top.table("camera");
  FilmCameraSpec& fc = m.camera;
  fc.width = cam.int32("width", fc.width);
  fc.height = cam.int32("height", fc.height);
  if (fc.width < 16 || fc.height < 16 || fc.width > 8192 || fc.height > 8192 || fc.width % 2 || fc.height % 2)
    cam.fail(fc.width < 16 || fc.width > 8192 || fc.width % 2 ? "width" : "height",
             "must be an even number of px in 16..8192 (H.264 takes even sizes)");
  fc.fps = cam.in_range("fps", 0.1, 1e4, fc.fps);
  fc.distance = cam.in_range("distance", 0.01, 100.0, fc.distance);
  fc.hfov_deg = cam.in_range("hfov_deg", 0.0, 170.0, fc.hfov_deg);
  fc.supersample = cam.int32("supersample", fc.supersample);
  if (fc.supersample < 1 || fc.supersample > 8) cam.fail("supersample", "must be 1..8");
  fc.shadows = cam.int32("shadows", fc.shadows);
  if (fc.shadows != 0 && fc.shadows != 1) cam.fail("shadows", "must be 0 or 1");

  reject_unknown_keys(root, ctx);
  try {
    compile_model(m, step);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const auto colon = msg.find(':');
    ctx.fail(msg.substr(0, colon), msg.substr(colon + 2));
  }
  return m;
}

}  // namespace

MillModel load_scene_text(const std::string& text, const std::string& source_name, const std::string& base_dir,
                          const std::vector<std::string>& overrides) {
  SceneContext ctx;
  ctx.source = source_name;
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source_name << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(o.str());
  }
  for (const auto& o : overrides) apply_override(root, o, ctx);
  MillModel m = build(root, ctx, base_dir);
  std::ostringstream resolved;
  resolved << root;
  m.resolved_scene = resolved.str();
  m.scene_path = source_name;
  return m;
}

MillModel load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::stringstream buf;
  buf << in.rdbuf();
  const auto base = std::filesystem::path(path).parent_path();
  return load_scene_text(buf.str(), path, base.string(), overrides);
}

}  // namespace millsim
