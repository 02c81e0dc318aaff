#include "scene/mill_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/error.hpp"
#include "geometry/lifter_mill.hpp"
#include "geometry/mesh_loader.hpp"

namespace millsim {
namespace {

const char* const kProfileKeys[] = {"lifter_height", "lifter_base", "lifter_angle_deg", "segments",
                                    "first_lifter_deg"};

// Rotates a mesh given with its mill axis along x or y so that the axis is z.
void to_mill_frame(TriangleMesh& mesh, const std::string& axis, const Vec3& offset, double scale) {
  Mat3 R = Mat3::Identity();
  if (axis == "x") R << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // x -> z, y -> x, z -> y
  if (axis == "y") R << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // y -> z, z -> x, x -> y
  for (auto& v : mesh.vertices) v = R * (v - offset * scale);
}

struct FileFrame {
  std::string axis;
  double scale = 1;
  Vec3 offset = Vec3::Zero();
};

FileFrame read_file_frame(const TableReader& mill) {
  FileFrame f;
  f.axis = mill.string("axis", "z");
  if (f.axis != "x" && f.axis != "y" && f.axis != "z") mill.fail("axis", "must be \"x\", \"y\" or \"z\"");
  f.scale = mill.positive("scale", 1.0);
  f.offset = mill.vec3("offset", Vec3::Zero());
  return f;
}

// The generator names its parameter first ("lifter mill: lifter_height = ...");
// the user wrote a scene key, so the error must name that key instead.
[[noreturn]] void fail_as_scene_key(const TableReader& mill, const TableReader& profile, const InputError& e) {
  std::string msg = e.what();
  const std::string lead = "lifter mill: ";
  if (msg.rfind(lead, 0) == 0) msg.erase(0, lead.size());
  for (auto at = msg.find("inner_radius"); at != std::string::npos; at = msg.find("inner_radius", at))
    msg.replace(at, 12, "mill.radius");
  const std::string param = msg.substr(0, msg.find_first_of(" :="));
  for (const char* key : kProfileKeys)
    if (param == key) profile.fail(key, msg);
  if (param == "lifters") mill.fail("lifters", msg);
  mill.fail("profile", msg);
}

MillParts generate(const TableReader& mill, const MillSize& size, const std::string& part_key) {
  const std::string why = "must be > 0 for a generated part (" + part_key + ")";
  if (!(size.radius > 0)) mill.fail("radius", why);
  if (!(size.length > 0)) mill.fail("length", why);
  const TableReader profile = mill.table("profile");
  LifterMillParams p;
  p.inner_radius = size.radius;
  p.length = size.length;
  p.lifters = size.lifters;
  p.lifter_height = profile.number("lifter_height", p.lifter_height);
  p.lifter_base = profile.number("lifter_base", p.lifter_base);
  p.lifter_angle_deg = profile.number("lifter_angle_deg", p.lifter_angle_deg);
  const std::int64_t segments = profile.integer("segments", p.segments);
  // Checked before the int cast; past this, facets are finer than any body can feel.
  if (segments > 100000) profile.fail("segments", "must be at most 100000 (got " + std::to_string(segments) + ")");
  p.segments = static_cast<int>(segments);
  p.first_lifter_deg = profile.number("first_lifter_deg", p.first_lifter_deg);
  try {
    return make_lifter_mill(p);
  } catch (const InputError& e) {
    fail_as_scene_key(mill, profile, e);
  }
}

// The meshes must be the mill the scene describes: a shell drawn in mm with
// mill.scale 1, or a mill.radius meant for another mesh, would otherwise run with
// the charge placed by one size and contained by the other.
void check_extent(const TableReader& mill, const MillSize& size, const std::vector<MeshPart>& parts) {
  if (parts.empty()) return;
  // The shell is the part that reaches least far from the axis (end walls may overhang it).
  double r_max = INFINITY, z_min = INFINITY, z_max = -INFINITY;
  for (const auto& p : parts) {
    double reach = 0;
    for (const Vec3& v : p.mesh.vertices) {
      reach = std::max(reach, std::hypot(v.x(), v.y()));
      z_min = std::min(z_min, v.z());
      z_max = std::max(z_max, v.z());
    }
    if (!p.mesh.vertices.empty()) r_max = std::min(r_max, reach);
  }
  if (!std::isfinite(r_max)) return;
  auto text = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return std::string(b);
  };
  // A shell may have thickness or flanges outside its inner radius, never less than it.
  if (size.radius > 0 && (r_max < 0.98 * size.radius || r_max > 1.25 * size.radius))
    mill.fail("radius", text(size.radius) + " m, but the mill's shell (its part of least reach) reaches r = " +
                            text(r_max) + " m from the axis (check mill.scale, mill.axis and mill.offset)");
  if (size.length > 0 && (z_max - z_min < 0.98 * size.length || z_max - z_min > 1.5 * size.length))
    mill.fail("length", text(size.length) + " m, but the mill's meshes span z = " + text(z_min) + ".." + text(z_max) +
                            " m along the axis (check mill.scale, mill.axis and mill.offset)");
}

// Distance along the ray o + t d (t > 0) to the triangle, or infinity (Moller-Trumbore, both faces).
double ray_hit(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return INFINITY;
  const Vec3 s = o - a;
  const double u = s.dot(p) / det;
  if (u < -1e-9 || u > 1 + 1e-9) return INFINITY;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < -1e-9 || u + v > 1 + 1e-9) return INFINITY;
  const double t = e2.dot(q) / det;
  return t > 0 ? t : INFINITY;
}

// The shell must close around the axis: rays from the axis every half degree, at a
// quarter, half and three quarters of the length, must each meet a part within 1.25 R.
// A gap wider than half a degree (6.6 mm at the lab's R) is one a body can leave by;
// the run would otherwise lose bodies and be stopped by the health watch mid-run.
// End walls are not required (a planar run needs none).
void check_enclosure(const TableReader& mill, const MillSize& size, const std::vector<MeshPart>& parts) {
  if (parts.empty() || !(size.radius > 0) || !(size.length > 0)) return;
  constexpr int kRays = 720;
  for (double f : {0.25, 0.5, 0.75}) {
    const Vec3 o(0, 0, f * size.length);
    std::vector<bool> hit(kRays, false);
    // Each triangle is tested only against the rays whose angle it spans.
    for (const auto& p : parts)
      for (const auto& t : p.mesh.triangles) {
        const Vec3 &a = p.mesh.vertices[t[0]], &b = p.mesh.vertices[t[1]], &c = p.mesh.vertices[t[2]];
        const double zmin = std::min({a.z(), b.z(), c.z()}), zmax = std::max({a.z(), b.z(), c.z()});
        if (o.z() < zmin - 1e-9 || o.z() > zmax + 1e-9) continue;
        double lo = INFINITY, hi = -INFINITY;
        const double a0 = std::atan2(a.y(), a.x());
        for (const Vec3* v : {&a, &b, &c}) {
          const double ang = a0 + std::remainder(std::atan2(v->y(), v->x()) - a0, 2 * M_PI);
          lo = std::min(lo, ang);
          hi = std::max(hi, ang);
        }
        // A triangle spanning the axis itself (an end wall's fan) covers every angle.
        const bool around = hi - lo > M_PI;
        const int k0 = around ? 0 : static_cast<int>(std::floor(lo / (2 * M_PI) * kRays)) - 1;
        const int k1 = around ? kRays - 1 : static_cast<int>(std::ceil(hi / (2 * M_PI) * kRays)) + 1;
        for (int k = k0; k <= k1; ++k) {
          const int idx = ((k % kRays) + kRays) % kRays;
          if (hit[idx]) continue;
          const double th = 2 * M_PI * idx / kRays;
          if (ray_hit(o, Vec3(std::cos(th), std::sin(th), 0), a, b, c) <= 1.25 * size.radius) hit[idx] = true;
        }
      }
    for (int k = 0; k < kRays; ++k)
      if (!hit[k]) {
        char b[200];
        std::snprintf(b, sizeof b,
                      "the mill's meshes leave a gap: a ray from the axis at %.1f deg (from +x), z = %.4g m, meets no "
                      "part within 1.25 mill.radius (a hole in the shell, or a mesh not closed around the axis)",
                      360.0 * k / kRays, o.z());
        mill.fail("parts", b);
      }
  }
}

}  // namespace

std::vector<MeshPart> read_mill_parts(const TableReader& mill, const MillSize& size, const std::filesystem::path& base,
                                      const std::function<int(const std::string&)>& material) {
  const SceneContext& ctx = mill.context();
  const Vec3 interior(0, 0, 0.5 * size.length);
  std::optional<FileFrame> frame;    // read at the first mesh file
  std::optional<MillParts> made;     // generated once, at the first generated part
  std::vector<MeshPart> parts;
  for (const TableReader& p : mill.tables("parts")) {
    MeshPart part;
    part.name = p.string("name");
    const bool has_mesh = p.has("mesh"), has_generate = p.has("generate");
    if (has_mesh && has_generate) p.fail("generate", "give either mesh or generate, not both");
    if (!has_mesh && !has_generate)
      p.fail("mesh", "missing (give a mesh file, or generate = \"shell\", \"back\" or \"front\")");
    std::string what;
    if (has_mesh) {
      if (!frame) frame = read_file_frame(mill);
      const std::string file = p.string("mesh");
      const std::filesystem::path full =
          std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : base / file;
      what = ctx.source + ": " + p.path("mesh");
      part.mesh = load_mesh(full.string(), frame->scale, what);
      to_mill_frame(part.mesh, frame->axis, frame->offset, frame->scale);
    } else {
      const std::string kind = p.string("generate");
      if (kind != "shell" && kind != "back" && kind != "front")
        p.fail("generate", "must be \"shell\", \"back\" or \"front\" (got \"" + kind + "\")");
      if (!made) made = generate(mill, size, p.path("generate"));
      // Already in the mill frame: axis, scale and offset describe mesh files only.
      part.mesh = kind == "shell" ? made->shell : kind == "back" ? made->back : made->front;
      what = ctx.source + ": " + p.path("generate");
    }
    if (size.radius > 0) validate_inward(part.mesh, interior, what);
    part.material = material(p.string("material"));
    parts.push_back(std::move(part));
  }
  // Keys no part reads would otherwise pass as if they shaped the mill (any
  // other key in the table is left to the unknown-key check).
  if (!made && mill.has("profile")) {
    const TableReader profile = mill.table("profile");
    for (const char* key : kProfileKeys)
      if (profile.has(key)) profile.fail(key, "has no effect: no [[mill.parts]] part is generated");
  }
  check_extent(mill, size, parts);
  check_enclosure(mill, size, parts);
  if (!frame)
    for (const char* key : {"axis", "scale", "offset"})
      if (mill.has(key))
        mill.fail(key, "has no effect: no [[mill.parts]] part is a mesh file (generated parts are in the mill frame)");
  return parts;
}

}  // namespace millsim
