#include "scene/load_scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "contact/contact_law.hpp"
#include "contact/registry.hpp"
#include "core/error.hpp"
#include "model/compile_model.hpp"
#include "scene/mill_parts.hpp"
#include "scene/read_bodies.hpp"
#include "scene/table_reader.hpp"

namespace millsim {
namespace {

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

// What [simulation] chooses that the model holds only once compiled: the step and
// the collision backend ("auto" is settled once the bodies are known).
struct SimulationChoice {
  StepChoice step;
  std::string backend;
};

SimulationChoice read_simulation(const TableReader& sim, MillModel& m) {
  m.duration = sim.number("duration", 10.0);
  if (m.duration < 0) sim.fail("duration", "must be >= 0");
  m.settle_time = sim.number("settle_time", 1.0);
  if (m.settle_time < 0) sim.fail("settle_time", "must be >= 0");
  SimulationChoice c;
  c.step.dt = sim.number("dt", 0.0);
  if (c.step.dt < 0) sim.fail("dt", "must be >= 0 (0 chooses dt_fraction * t_c)");
  c.step.dt_fraction = sim.in_range("dt_fraction", 1e-4, 0.1, 0.02);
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
  const std::string balls = sim.string("ball_update", "packed");
  if (balls != "packed" && balls != "bullet") sim.fail("ball_update", "must be \"packed\" or \"bullet\"");
  m.ball_update = balls == "bullet" ? BallUpdate::BulletCalls : BallUpdate::Packed;
  if (m.planar && m.gravity.z() != 0)
    sim.fail("planar", "needs gravity in the x-y plane (simulation.gravity[2] = 0): z is held fixed");
  c.backend = sim.string("collision", "auto");
  if (c.backend != "auto" && c.backend != "bullet" && c.backend != "analytic")
    sim.fail("collision", "must be \"auto\", \"analytic\" or \"bullet\"");
  return c;
}

void read_output(const TableReader& out, MillModel& m) {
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
}

void read_mill(const TableReader& mill, MillModel& m, Materials& mats, const std::filesystem::path& base) {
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
}

void read_drive(const TableReader& drive, MillModel& m) {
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
}

// The measurement window: what the run's summary and `measure` average over.
void read_measure_window(const TableReader& measure, MillModel& m) {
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
}

ContactLawNames read_contact(const TableReader& contact, SceneContext& ctx, MillModel& m) {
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
  return names;
}

// Pair parameters: every pair of materials that can touch must be given.
void read_pairs(const TableReader& top, MillModel& m, const ContactLawNames& names) {
  const std::vector<std::string> roll_keys = pair_keys<RollingModel>(names.rolling);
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
}

// Read here (with its defaults written back) so that the run file's resolved scene
// says how the run is filmed; the renderer reads it from there.
void read_camera(const TableReader& cam, FilmCameraSpec& fc) {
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
}

// "auto": the analytic contacts unless a body is a hull, which has no closed form and
// goes to Bullet's narrowphase.
CollisionBackend backend_for(const std::string& choice, const std::vector<BodyModel>& bodies) {
  if (choice == "bullet") return CollisionBackend::Bullet;
  if (choice == "auto")
    for (const BodyModel& b : bodies)
      if (b.shape == Shape::Hull) return CollisionBackend::Bullet;
  return CollisionBackend::Analytic;
}

// The scene's tables in the order their checks depend on: the mill before the drive
// (speed in % of critical needs its radius), the contact law before the pairs (the
// rolling model says which pair keys exist), the bodies before the pairs (only
// materials that can touch need one).
MillModel build(toml::table& root, SceneContext& ctx, const std::filesystem::path& base) {
  MillModel m;
  Materials mats;
  TableReader top(&root, "", &ctx);
  const SimulationChoice sim = read_simulation(top.table("simulation"), m);
  read_output(top.table("output"), m);
  read_mill(top.table("mill"), m, mats, base);
  read_drive(top.table("drive"), m);
  read_measure_window(top.table("measure"), m);
  const ContactLawNames names = read_contact(top.table("contact"), ctx, m);
  read_charge(top.table("charge"), m, mats, base, ctx.source);
  read_instrumented(top, m, mats, base, ctx.source);
  if (m.bodies.empty()) top.fail("charge", "the scene has no bodies (charge.count or [[instrumented]])");
  m.materials = mats.names;
  read_pairs(top, m, names);
  m.backend = backend_for(sim.backend, m.bodies);
  read_camera(top.table("camera"), m.camera);

  reject_unknown_keys(root, ctx);
  try {
    compile_model(m, sim.step);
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
