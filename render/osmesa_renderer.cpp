#include "osmesa_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl_shaders.hpp"

namespace millsim::render {
namespace {

struct Rgb {
  float r, g, b;
};
// Colours (linear 0..1, lit by one white directional light plus ambient).
constexpr Rgb kShell{0.62f, 0.63f, 0.66f};   // grey metal: shell and lifters
constexpr Rgb kBack{0.30f, 0.31f, 0.33f};    // back wall, darker
constexpr Rgb kOther{0.50f, 0.50f, 0.52f};   // any other mill part
constexpr Rgb kWood{0.76f, 0.55f, 0.33f};    // charge bodies (birch, PVC alike)
constexpr Rgb kInstr{0.80f, 0.80f, 0.78f};   // instrumented bodies (aluminium / white PVC)
constexpr Rgb kMarker{0.12f, 0.31f, 0.86f};  // the blue patch, about (30, 80, 220)
constexpr Rgb kYellow{0.90f, 0.88f, 0.12f};  // the fluorescent yellow patch
constexpr float kBackground[3] = {0.06f, 0.06f, 0.07f};

// Unit sphere, smooth normals.
void emit_sphere(int slices, int stacks) {
  for (int i = 0; i < stacks; ++i) {
    const double t0 = M_PI * i / stacks - M_PI / 2, t1 = M_PI * (i + 1) / stacks - M_PI / 2;
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= slices; ++j) {
      const double p = 2 * M_PI * j / slices;
      for (double t : {t1, t0}) {
        const double x = std::cos(t) * std::cos(p), y = std::cos(t) * std::sin(p), z = std::sin(t);
        glNormal3d(x, y, z);
        glVertex3d(x, y, z);
      }
    }
    glEnd();
  }
}

// Unit-radius cylinder along y, y in [-0.5, 0.5], with both end caps.
void emit_cylinder(int slices) {
  glBegin(GL_QUAD_STRIP);
  for (int j = 0; j <= slices; ++j) {
    const double p = 2 * M_PI * j / slices, x = std::cos(p), z = std::sin(p);
    glNormal3d(x, 0, z);
    glVertex3d(x, 0.5, z);
    glVertex3d(x, -0.5, z);
  }
  glEnd();
  for (double s : {1.0, -1.0}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, s, 0);
    glVertex3d(0, 0.5 * s, 0);
    for (int j = 0; j <= slices; ++j) {
      const double p = 2 * M_PI * j / slices * s;
      glVertex3d(std::cos(p), 0.5 * s, std::sin(p));
    }
    glEnd();
  }
}

// Unit disc in the plane z = 0, normal +z.
void emit_disc(int slices) {
  glBegin(GL_TRIANGLE_FAN);
  glNormal3d(0, 0, 1);
  glVertex3d(0, 0, 0);
  for (int j = 0; j <= slices; ++j) {
    const double p = 2 * M_PI * j / slices;
    glVertex3d(std::cos(p), std::sin(p), 0);
  }
  glEnd();
}

// Rotation matrix (column-major 4x4) of a quaternion with a translation.
void mult_pose(const Vec3& p, const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  double m[16] = {R(0, 0), R(1, 0), R(2, 0), 0, R(0, 1), R(1, 1), R(2, 1), 0,
                  R(0, 2), R(1, 2), R(2, 2), 0, p.x(), p.y(), p.z(), 1};
  glMultMatrixd(m);
}

struct Material {
  Rgb c;
  float specular, shininess;
};
constexpr Material kShellMat{kShell, 0.35f, 24}, kBackMat{kBack, 0.1f, 8}, kOtherMat{kOther, 0.2f, 16},
    kWoodMat{kWood, 0.15f, 12}, kInstrMat{kInstr, 0.15f, 12}, kMarkerMat{kMarker, 0.0f, 1},
    kYellowMat{kYellow, 0.0f, 1};

void set_material(const GlProgram& p, const Material& m) {
  glUniform3f(p.color, m.c.r, m.c.g, m.c.b);
  glUniform1f(p.spec, m.specular);
  glUniform1f(p.shin, m.shininess);
}

}  // namespace

struct OsMesaRenderer::Impl {
  int width = 0, height = 0, k = 1;
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buf;
  static constexpr int kLods = 3;
  GLuint sphere[kLods] = {}, cylinder[kLods] = {}, disc = 0;
  bool shadows = false;
  int shadow_size = 0;
  GLuint shadow_tex = 0;
  GlProgram mesh_prog, sphere_prog;
  std::vector<float> sphere_attr, corner_attr;  // impostor quads, 4 vertices a sphere
  std::vector<std::pair<double, int>> order;    // impostors front to back
  // The last camera pass, for the occlusion probe.
  double fx = 0, fy = 0, cx = 0, cy = 0, znear = 0, zfar = 0;
  Vec3 cam_pos = Vec3::Zero();
  // Mesh display lists, keyed by the mesh; the shared_ptr keeps the key alive.
  std::map<const TriangleMesh*, std::pair<std::shared_ptr<const TriangleMesh>, GLuint>> meshes;

  GLuint mesh_list(const std::shared_ptr<const TriangleMesh>& m) {
    auto it = meshes.find(m.get());
    if (it != meshes.end()) return it->second.second;
    const GLuint id = glGenLists(1);
    glNewList(id, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (std::size_t t = 0; t < m->triangles.size(); ++t) {
      const Vec3 n = m->normal(t);
      glNormal3d(n.x(), n.y(), n.z());
      for (int c = 0; c < 3; ++c) {
        const Vec3& v = m->vertices[m->triangles[t][c]];
        glVertex3d(v.x(), v.y(), v.z());
      }
    }
    glEnd();
    glEndList();
    meshes[m.get()] = {m, id};
    return id;
  }
};

OsMesaRenderer::OsMesaRenderer(int width, int height, RenderOptions opt) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  if (width < 1 || height < 1) throw std::runtime_error("renderer: image size must be positive");
  I.width = width;
  I.height = height;
  I.k = std::clamp(opt.supersample, 1, 8);
  // GLSL 1.30 needs a 3.0 context; the compatibility profile keeps display lists
  // and the matrix stack.
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 0, 0};
  I.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!I.ctx) throw std::runtime_error("renderer: OSMesa gave no OpenGL 3.0 compatibility context");
  I.buf.assign(static_cast<std::size_t>(4) * width * I.k * height * I.k, 0);
  if (!OSMesaMakeCurrent(I.ctx, I.buf.data(), GL_UNSIGNED_BYTE, width * I.k, height * I.k)) {
    OSMesaDestroyContext(I.ctx);
    throw std::runtime_error("renderer: OSMesaMakeCurrent failed (" + std::to_string(width * I.k) + "x" +
                             std::to_string(height * I.k) + ")");
  }
  try {
    I.mesh_prog = make_mesh_program();
    I.sphere_prog = make_sphere_program();
  } catch (...) {
    OSMesaDestroyContext(I.ctx);
    throw;
  }
  const int slices[Impl::kLods] = {12, 24, 48};
  for (int l = 0; l < Impl::kLods; ++l) {
    I.sphere[l] = glGenLists(1);
    glNewList(I.sphere[l], GL_COMPILE);
    emit_sphere(slices[l], slices[l] / 2);
    glEndList();
    I.cylinder[l] = glGenLists(1);
    glNewList(I.cylinder[l], GL_COMPILE);
    emit_cylinder(slices[l]);
    glEndList();
  }
  I.disc = glGenLists(1);
  glNewList(I.disc, GL_COMPILE);
  emit_disc(64);
  glEndList();
  I.shadows = opt.shadows;
  if (I.shadows) {
    // The light's depth is drawn into OSMesa's own buffer and copied into the
    // texture: on llvmpipe that is several times faster than a depth-texture
    // framebuffer, and caps the map at the frame's shorter side.
    I.shadow_size = std::min({opt.shadow_map, width * I.k, height * I.k});
    glGenTextures(1, &I.shadow_tex);
    glBindTexture(GL_TEXTURE_2D, I.shadow_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, I.shadow_size, I.shadow_size, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_R_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  }
}

OsMesaRenderer::~OsMesaRenderer() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

tracker::Image OsMesaRenderer::render(const FrameScene& s) {
  Impl& I = *impl_;
  const PinholeCamera& cam = s.camera;
  if (cam.width != I.width || cam.height != I.height)
    throw std::invalid_argument("renderer: camera is " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                ", renderer " + std::to_string(I.width) + "x" + std::to_string(I.height));
  const int k = I.k, W = I.width * k, H = I.height * k;
  OSMesaMakeCurrent(I.ctx, I.buf.data(), GL_UNSIGNED_BYTE, W, H);
  // Supersampled pinhole: low-res u <-> high-res k u + (k - 1) / 2.
  const double fx = cam.fx * k, fy = cam.fy * k, cx = cam.cx * k + 0.5 * (k - 1), cy = cam.cy * k + 0.5 * (k - 1);
  const double n = cam.znear, f = cam.zfar;
  I.fx = fx, I.fy = fy, I.cx = cx, I.cy = cy, I.znear = n, I.zfar = f, I.cam_pos = cam.position;
  const Vec3 light_dir = Vec3(-0.35, 0.55, 0.76).normalized();  // towards the light, world frame

  // Plain charge spheres are impostors; cylinders and instrumented bodies (which
  // carry markers and must show their orientation) are meshes.
  auto impostor = [](const SceneBody& b) { return b.shape == BodyShape::sphere && !b.instrumented; };
  I.order.clear();
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    if (impostor(s.bodies[i])) I.order.emplace_back(cam.position.z() - s.bodies[i].position.z(), static_cast<int>(i));
  // Front to back, so the early depth test (valid under conservative depth) skips hidden balls.
  std::sort(I.order.begin(), I.order.end());
  I.sphere_attr.resize(16 * I.order.size());
  I.corner_attr.resize(8 * I.order.size());
  static constexpr float kCorners[8] = {-1, -1, 1, -1, 1, 1, -1, 1};
  for (std::size_t q = 0; q < I.order.size(); ++q) {
    const SceneBody& b = s.bodies[I.order[q].second];
    for (int v = 0; v < 4; ++v) {
      float* a = &I.sphere_attr[16 * q + 4 * v];
      a[0] = float(b.position.x()), a[1] = float(b.position.y()), a[2] = float(b.position.z()), a[3] = float(b.radius);
      I.corner_attr[8 * q + 2 * v] = kCorners[2 * v];
      I.corner_attr[8 * q + 2 * v + 1] = kCorners[2 * v + 1];
    }
  }

  auto common = [&](const GlProgram& p, bool depth_only, bool ortho, bool shadowed, const Eigen::Matrix4f& light_tex) {
    glUseProgram(p.id);
    glUniform3f(p.light, float(light_dir.x()), float(light_dir.y()), float(light_dir.z()));
    glUniform1i(p.depth_only, depth_only);
    glUniform1i(p.shadows, shadowed);
    glUniform1i(p.shadow_map, 0);
    glUniformMatrix4fv(p.light_tex, 1, GL_FALSE, light_tex.data());
    glUniform3f(p.cam, float(cam.position.x()), float(cam.position.y()), float(cam.position.z()));
    if (p.ortho >= 0) glUniform1i(p.ortho, ortho);
  };
  // Bodies before the mill, so the early depth test rejects the walls behind them.
  auto draw_meshes = [&](bool materials, bool markers, double pixel_scale) {
    const GlProgram& p = I.mesh_prog;
    for (const SceneBody& b : s.bodies) {
      if (impostor(b)) continue;
      const double depth = cam.position.z() - b.position.z();
      const double r_px = depth > 0 ? pixel_scale * b.radius / depth : 1e9;
      const int lod = r_px < 8 ? 0 : r_px < 30 ? 1 : 2;
      if (materials) set_material(p, b.instrumented ? kInstrMat : kWoodMat);
      glPushMatrix();
      mult_pose(b.position, b.orientation);
      if (b.shape == BodyShape::sphere) {
        glScaled(b.radius, b.radius, b.radius);
        glCallList(I.sphere[lod]);
      } else {
        glScaled(b.radius, b.length, b.radius);
        glCallList(I.cylinder[lod]);
      }
      glPopMatrix();
    }
    glPushMatrix();
    glRotated(s.mill_angle * 180 / M_PI, 0, 0, 1);
    for (const MillPart& part : s.parts) {
      if (part.kind == PartKind::front || !part.mesh) continue;
      // The back wall lies behind everything the light reaches first: it takes shadows, casts none.
      if (!materials && part.kind == PartKind::back) continue;
      if (materials)
        set_material(p, part.kind == PartKind::shell ? kShellMat : part.kind == PartKind::back ? kBackMat : kOtherMat);
      glCallList(I.mesh_list(part.mesh));
    }
    glPopMatrix();
    if (!markers) return;
    // Markers: flat discs on the surface, pulled slightly towards the viewer.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-2, -2);
    for (const Marker& m : s.markers) {
      if (materials) set_material(p, m.colour == MarkerColour::blue ? kMarkerMat : kYellowMat);
      const SceneBody& b = s.bodies.at(m.body);
      const Quat to_n = Quat::FromTwoVectors(Vec3(0, 0, 1), m.normal_body);
      glPushMatrix();
      mult_pose(b.position, b.orientation);
      mult_pose(m.centre_body + m.normal_body * (1e-3 * b.radius), to_n);
      glScaled(m.radius, m.radius, m.radius);
      glCallList(I.disc);
      glPopMatrix();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
  };
  auto draw_impostors = [&](bool materials) {
    if (I.order.empty()) return;
    const GlProgram& p = I.sphere_prog;
    if (materials) set_material(p, kWoodMat);
    glEnableVertexAttribArray(p.a_sphere);
    glEnableVertexAttribArray(p.a_corner);
    glVertexAttribPointer(p.a_sphere, 4, GL_FLOAT, GL_FALSE, 0, I.sphere_attr.data());
    glVertexAttribPointer(p.a_corner, 2, GL_FLOAT, GL_FALSE, 0, I.corner_attr.data());
    glDrawArrays(GL_QUADS, 0, static_cast<GLsizei>(4 * I.order.size()));
    glDisableVertexAttribArray(p.a_sphere);
    glDisableVertexAttribArray(p.a_corner);
  };

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LIGHTING);

  // Shadow map: depth from the light (orthographic, covering the mill), copied
  // from the depth buffer into a depth texture.
  Eigen::Matrix4f light_tex = Eigen::Matrix4f::Identity();
  const bool shadows = I.shadows;
  if (shadows) {
    const int S = I.shadow_size;
    const Vec3 centre(0, 0, 0.5 * s.mill_length);
    const double B = 1.15 * s.mill_radius + 0.05, reach = 3.0;
    // Light view: eye at centre + reach * light_dir looking at the centre.
    const Vec3 zl = light_dir, xl = Vec3::UnitY().cross(zl).normalized(), yl = zl.cross(xl);
    Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
    V.block<1, 3>(0, 0) = xl.transpose();
    V.block<1, 3>(1, 0) = yl.transpose();
    V.block<1, 3>(2, 0) = zl.transpose();
    const Vec3 eye = centre + reach * light_dir;
    V(0, 3) = -xl.dot(eye);
    V(1, 3) = -yl.dot(eye);
    V(2, 3) = -zl.dot(eye);
    const double ln = 0.1, lf = 2 * reach;
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    P(0, 0) = 1 / B;
    P(1, 1) = 1 / B;
    P(2, 2) = -2 / (lf - ln);
    P(2, 3) = -(lf + ln) / (lf - ln);
    P(3, 3) = 1;
    // The lookup is biased towards the light by 3e-4 of the depth range (1.8 mm):
    // impostor depths are written by the shader, which polygon offset cannot shift.
    Eigen::Matrix4d bias = Eigen::Matrix4d::Identity() * 0.5;
    bias(3, 3) = 1;
    bias.block<3, 1>(0, 3) = Eigen::Vector3d(0.5, 0.5, 0.5 - 3e-4);
    light_tex = (bias * P * V).cast<float>();

    glViewport(0, 0, S, S);
    glClear(GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(V.data());
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    common(I.sphere_prog, true, true, false, light_tex);
    draw_impostors(false);
    common(I.mesh_prog, true, false, false, light_tex);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2, 4);
    // The light's pixel scale picks coarse body meshes: a shadow edge need not be exact.
    draw_meshes(false, false, 0.0);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glBindTexture(GL_TEXTURE_2D, I.shadow_tex);
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, S, S);
  }

  glViewport(0, 0, W, H);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // Window x of pixel column i's centre is i + 0.5; rows are flipped on readback,
  // so image row j is GL row H - 1 - j (see docs/rendering.md for the algebra).
  glFrustum(-n * (cx + 0.5) / fx, n * (W - cx - 0.5) / fx, -n * (H - cy - 0.5) / fy, n * (cy + 0.5) / fy, n, f);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  // Eye frame = world translated: the camera looks along -z with y up.
  glTranslated(-cam.position.x(), -cam.position.y(), -cam.position.z());
  glClearColor(kBackground[0], kBackground[1], kBackground[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (shadows) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, I.shadow_tex);
  }
  common(I.sphere_prog, false, false, shadows, light_tex);
  draw_impostors(true);
  common(I.mesh_prog, false, false, shadows, light_tex);
  draw_meshes(true, true, fx);
  glUseProgram(0);
  glFinish();

  // Box filter k x k; OSMesa's buffer has row 0 at the bottom.
  tracker::Image img(I.width, I.height);
  const int kk = k * k;
  for (int j = 0; j < I.height; ++j)
    for (int i = 0; i < I.width; ++i) {
      int acc[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy) {
        const std::uint8_t* row = I.buf.data() + 4 * (static_cast<std::size_t>(H - 1 - (j * k + dy)) * W + i * k);
        for (int dx = 0; dx < k; ++dx)
          for (int c = 0; c < 3; ++c) acc[c] += row[4 * dx + c];
      }
      std::uint8_t* px = img.at(i, j);
      for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>((2 * acc[c] + kk) / (2 * kk));  // rounded
    }
  return img;
}

double OsMesaRenderer::visible_fraction(const FrameScene& s, const Marker& m) const {
  const Impl& I = *impl_;
  const int W = I.width * I.k, H = I.height * I.k;
  const SceneBody& b = s.bodies.at(m.body);
  const Vec3 c = marker_centre_world(s, m), nrm = marker_normal_world(s, m);
  const Vec3 e1 = nrm.unitOrthogonal(), e2 = nrm.cross(e1);
  // Depth slack: the disc sits 1e-3 r proud of its body and polygon offset pulls
  // it further forward; anything nearer than this is another body.
  const double slack = std::max(1e-3, 0.05 * b.radius);
  int seen = 0, total = 0;
  for (int ring = 0; ring < 3; ++ring) {
    const int count = ring == 0 ? 1 : 8;
    const double rr = ring == 0 ? 0 : (ring == 1 ? 0.45 : 0.85) * m.radius;
    for (int q = 0; q < count; ++q) {
      const double a = 2 * M_PI * q / count;
      const Vec3 p = c + nrm * (1e-3 * b.radius) + rr * (std::cos(a) * e1 + std::sin(a) * e2);
      ++total;
      const double depth = I.cam_pos.z() - p.z();
      if (depth <= I.znear) continue;
      const double U = I.fx * (p.x() - I.cam_pos.x()) / depth + I.cx, V = I.fy * -(p.y() - I.cam_pos.y()) / depth + I.cy;
      const int iu = static_cast<int>(std::lround(U)), iv = static_cast<int>(std::lround(V));
      if (iu < 0 || iv < 0 || iu >= W || iv >= H) continue;
      float d = 1;
      glReadPixels(iu, H - 1 - iv, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &d);
      const double n = I.znear, f = I.zfar;
      const double z_buf = 2 * f * n / (f + n - (2.0 * d - 1) * (f - n));
      if (z_buf >= depth - slack) ++seen;
    }
  }
  return static_cast<double>(seen) / total;
}

}  // namespace millsim::render
