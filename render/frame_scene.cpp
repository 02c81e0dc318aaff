#include "frame_scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "geometry/mesh_loader.hpp"
#include "io/h5file.hpp"

namespace millsim::render {

PinholeCamera camera_from_hfov(int width, int height, double hfov_rad, double distance, double mill_length) {
  if (width < 1 || height < 1) throw InputError("camera: image size must be positive");
  if (!(hfov_rad > 0 && hfov_rad < M_PI)) throw InputError("camera: horizontal field of view must be in (0, 180) deg");
  if (!(distance > 0)) throw InputError("camera: distance must be positive");
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  c.position = Vec3(0, 0, mill_length + distance);
  c.znear = std::max(0.01, 0.5 * distance);
  c.zfar = distance + mill_length + 1.0;
  return c;
}

double framing_hfov(int width, int height, double frame_radius, double distance) {
  // The circle must span 90 % of the shorter side: f = 0.45 * min(w, h) * distance / radius.
  const double f = 0.45 * std::min(width, height) * distance / frame_radius;
  return 2 * std::atan(0.5 * width / f);
}

Vec3 world_to_camera(const PinholeCamera& cam, const Vec3& p) {
  return Vec3(p.x() - cam.position.x(), -(p.y() - cam.position.y()), cam.position.z() - p.z());
}

Projection project(const PinholeCamera& cam, const Vec3& p) {
  const Vec3 c = world_to_camera(cam, p);
  Projection r;
  r.depth = c.z();
  r.u = cam.fx * c.x() / c.z() + cam.cx;
  r.v = cam.fy * c.y() / c.z() + cam.cy;
  return r;
}

std::array<double, 2> marker_hue_window(MarkerColour c) {
  return c == MarkerColour::blue ? std::array<double, 2>{190, 260} : std::array<double, 2>{45, 75};
}

Marker make_marker(const SceneBody& b, int index, int nth) {
  Marker m;
  m.colour = nth % 2 == 0 ? MarkerColour::blue : MarkerColour::yellow;
  m.body = index;
  m.name = b.name;
  m.radius = 0.6 * b.radius;
  if (b.shape == BodyShape::sphere) {
    m.normal_body = Vec3(0, 0, 1);
    m.centre_body = Vec3(0, 0, b.radius);
  } else {
    m.normal_body = Vec3(0, 1, 0);
    m.centre_body = Vec3(0, 0.5 * b.length, 0);
  }
  return m;
}

Vec3 marker_centre_world(const FrameScene& s, const Marker& m) {
  const SceneBody& b = s.bodies.at(m.body);
  return b.position + b.orientation * m.centre_body;
}

Vec3 marker_normal_world(const FrameScene& s, const Marker& m) {
  return s.bodies.at(m.body).orientation * m.normal_body;
}

PartKind part_kind(const std::string& name, const std::string& material) {
  if (name == "shell") return PartKind::shell;
  if (name == "back") return PartKind::back;
  if (name == "front" || material == "plexiglas") return PartKind::front;
  return PartKind::other;
}

std::vector<PartSpec> parse_mill_parts(const std::string& toml_text, const std::string& base_dir,
                                       const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name + ": resolved scene: " + std::string(e.description()));
  }
  const double scale = root["mill"]["scale"].value_or(1.0);
  const toml::array* parts = root["mill"]["parts"].as_array();
  if (!parts || parts->empty()) throw InputError(source_name + ": resolved scene has no mill.parts");
  std::vector<PartSpec> out;
  for (std::size_t i = 0; i < parts->size(); ++i) {
    const toml::table* t = (*parts)[i].as_table();
    const std::string what = source_name + ": mill.parts[" + std::to_string(i) + "]";
    if (!t) throw InputError(what + ": not a table");
    PartSpec p;
    p.name = (*t)["name"].value_or(std::string("part") + std::to_string(i));
    p.material = (*t)["material"].value_or(std::string());
    const std::optional<std::string> mesh = (*t)["mesh"].value<std::string>();
    if (!mesh) throw InputError(what + ": no mesh");
    std::filesystem::path mp(*mesh);
    if (mp.is_relative()) mp = std::filesystem::path(base_dir) / mp;
    p.mesh = mp.lexically_normal().string();
    p.scale = scale;
    out.push_back(p);
  }
  return out;
}

FilmCameraSpec parse_film_camera(const std::string& toml_text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name + ": resolved scene: " + std::string(e.description()));
  }
  FilmCameraSpec c;
  const auto t = root["camera"];
  c.width = static_cast<int>(t["width"].value_or<int64_t>(c.width));
  c.height = static_cast<int>(t["height"].value_or<int64_t>(c.height));
  c.fps = t["fps"].value_or(c.fps);
  c.distance = t["distance"].value_or(c.distance);
  c.hfov_deg = t["hfov_deg"].value_or(c.hfov_deg);
  c.supersample = static_cast<int>(t["supersample"].value_or<int64_t>(c.supersample));
  c.shadows = static_cast<int>(t["shadows"].value_or<int64_t>(c.shadows));
  return c;
}

RunData read_run(const std::string& file) {
  if (!std::filesystem::exists(file)) throw InputError(file + ": no such run file");
  io::H5Reader h(file);
  RunData r;
  r.file = file;
  for (const char* p : {"/time", "/mill/angle", "/bodies/radius", "/bodies/length", "/bodies/shape", "/bodies/name"})
    if (!h.has(p)) throw InputError(file + ": not a millsim run file (no " + std::string(p) + ")");
  if (!h.has("/bodies/position") || !h.has("/bodies/orientation"))
    throw InputError(file + ": the run has no per-body series (written with output.charge = \"none\"); rendering needs them");
  io::require_complete_run(h, file);
  r.time = h.read("/time");
  r.mill_angle = h.read("/mill/angle");
  // output.charge_rate below output.rate: body samples fall on every charge_stride-th output sample.
  if (h.has("/bodies/time")) {
    const std::int64_t stride = h.attr_int("/", "charge_stride");
    std::vector<double> angle;
    for (std::size_t k = 0; k * stride < r.mill_angle.size(); ++k) angle.push_back(r.mill_angle[k * stride]);
    r.time = h.read("/bodies/time");
    r.mill_angle = std::move(angle);
    r.mill_angle.resize(std::min(r.mill_angle.size(), r.time.size()));
  }
  r.mill_radius = h.read("/mill/radius").at(0);
  r.mill_length = h.read("/mill/length").at(0);
  r.names = h.read_strings("/bodies/name");
  r.shapes = h.read_strings("/bodies/shape");
  r.radius = h.read("/bodies/radius");
  r.length = h.read("/bodies/length");
  r.instrumented = h.has("/bodies/instrumented") ? h.read("/bodies/instrumented")
                                                 : std::vector<double>(r.names.size(), 0.0);
  r.position = h.read("/bodies/position");
  r.orientation = h.read("/bodies/orientation");
  const std::size_t T = r.time.size(), N = r.names.size();
  if (r.mill_angle.size() != T || r.position.size() != T * N * 3 || r.orientation.size() != T * N * 4 ||
      r.radius.size() != N || r.length.size() != N || r.shapes.size() != N)
    throw InputError(file + ": inconsistent dataset sizes");

  // End walls are drawn as discs of the shell's radius: the collision plates are
  // square grids a little wider than the shell (docs/assumptions.md), and their
  // corners, which no body can reach, would show behind the mill as a square.
  auto as_disc = [&](const TriangleMesh& plate) {
    if (plate.triangles.empty() || !(r.mill_radius > 0)) return plate;
    double z = 0;
    for (const auto& v : plate.vertices) z += v.z() / plate.vertices.size();
    const bool plus_z = plate.normal(0).z() > 0;
    TriangleMesh d;
    const int n = 180;
    d.vertices.push_back(Vec3(0, 0, z));
    for (int k = 0; k < n; ++k)
      d.vertices.push_back(Vec3(r.mill_radius * std::cos(2 * M_PI * k / n), r.mill_radius * std::sin(2 * M_PI * k / n), z));
    for (int k = 0; k < n; ++k) {
      const int a = 1 + k, b = 1 + (k + 1) % n;
      d.triangles.push_back(plus_z ? std::array<int, 3>{0, a, b} : std::array<int, 3>{0, b, a});
    }
    return d;
  };
  const std::string scene = h.attr_string("/", "scene");
  const std::string scene_path = h.attr_string("/", "scene_path");
  const std::string base = std::filesystem::path(scene_path).parent_path().string();
  r.camera = parse_film_camera(scene, file + " (scene " + scene_path + ")");
  for (const PartSpec& p : parse_mill_parts(scene, base.empty() ? "." : base, file + " (scene " + scene_path + ")")) {
    MillPart part;
    part.name = p.name;
    part.kind = part_kind(p.name, p.material);
    TriangleMesh mesh = load_mesh(p.mesh, p.scale, file + ": mill part " + p.name);
    if (part.kind == PartKind::back || part.kind == PartKind::front) mesh = as_disc(mesh);
    part.mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
    r.parts.push_back(std::move(part));
  }
  return r;
}

namespace {

// Fills everything but the body poses and mill angle.
FrameScene scene_frame(const RunData& run, const PinholeCamera& cam) {
  FrameScene s;
  s.mill_radius = run.mill_radius;
  s.mill_length = run.mill_length;
  s.parts = run.parts;
  s.camera = cam;
  return s;
}

SceneBody body_at(const RunData& run, std::size_t i, const Vec3& position, const Quat& orientation) {
  SceneBody b;
  b.name = run.names[i];
  b.shape = run.shapes[i] == "cylinder" ? BodyShape::cylinder : BodyShape::sphere;
  b.position = position;
  b.orientation = orientation;
  b.radius = run.radius[i];
  b.length = run.length[i];
  b.instrumented = run.instrumented[i] != 0;
  return b;
}

}  // namespace

namespace {

// The scene a share w of the way from output sample a to sample b.
FrameScene scene_between(const RunData& run, std::size_t a, std::size_t b, double w, const PinholeCamera& cam) {
  const std::size_t N = run.bodies();
  FrameScene s = scene_frame(run, cam);
  s.t = (1 - w) * run.time[a] + w * run.time[b];
  s.sample = static_cast<int>(a);
  s.mill_angle = (1 - w) * run.mill_angle[a] + w * run.mill_angle[b];
  s.bodies.reserve(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double* pa = &run.position[(a * N + i) * 3];
    const double* pb = &run.position[(b * N + i) * 3];
    const double* qa = &run.orientation[(a * N + i) * 4];
    const double* qb = &run.orientation[(b * N + i) * 4];
    const Quat q0 = Quat(qa[0], qa[1], qa[2], qa[3]).normalized();
    const Vec3 p = (1 - w) * Vec3(pa[0], pa[1], pa[2]) + w * Vec3(pb[0], pb[1], pb[2]);
    const Quat q = w == 0 ? q0 : q0.slerp(w, Quat(qb[0], qb[1], qb[2], qb[3]).normalized());
    s.bodies.push_back(body_at(run, i, p, q));
    if (s.bodies.back().instrumented)
      s.markers.push_back(make_marker(s.bodies.back(), static_cast<int>(i), static_cast<int>(s.markers.size())));
  }
  return s;
}

}  // namespace

FrameScene build_frame_scene_at(const RunData& run, double t, const PinholeCamera& cam) {
  if (run.samples() == 0) throw InputError(run.file + ": no output samples");
  const std::size_t T = run.samples();
  t = std::clamp(t, run.time.front(), run.time.back());
  const std::size_t hi = static_cast<std::size_t>(std::upper_bound(run.time.begin(), run.time.end(), t) - run.time.begin());
  const std::size_t a = hi == 0 ? 0 : std::min(hi - 1, T - 1), b = std::min(a + 1, T - 1);
  const double span = run.time[b] - run.time[a];
  FrameScene s = scene_between(run, a, b, span > 0 ? (t - run.time[a]) / span : 0.0, cam);
  s.t = t;
  return s;
}

FrameScene build_frame_scene(const RunData& run, std::size_t sample, const PinholeCamera& cam) {
  if (sample >= run.samples())
    throw InputError(run.file + ": sample " + std::to_string(sample) + " beyond the last (" +
                     std::to_string(run.samples() - 1) + ")");
  return scene_between(run, sample, sample, 0.0, cam);
}

}  // namespace millsim::render
