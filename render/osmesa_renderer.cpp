#include "osmesa_renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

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
constexpr float kBackground[3] = {0.06f, 0.06f, 0.07f};

void set_material(const Rgb& c, float specular, float shininess) {
  const float amb[4] = {c.r, c.g, c.b, 1}, dif[4] = {c.r, c.g, c.b, 1};
  const float spe[4] = {specular, specular, specular, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, amb);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, dif);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spe);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, shininess);
}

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
  I.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!I.ctx) throw std::runtime_error("renderer: OSMesaCreateContextExt failed");
  I.buf.assign(static_cast<std::size_t>(4) * width * I.k * height * I.k, 0);
  if (!OSMesaMakeCurrent(I.ctx, I.buf.data(), GL_UNSIGNED_BYTE, width * I.k, height * I.k)) {
    OSMesaDestroyContext(I.ctx);
    throw std::runtime_error("renderer: OSMesaMakeCurrent failed (" + std::to_string(width * I.k) + "x" +
                             std::to_string(height * I.k) + ")");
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
    glTexParameteri(GL_TEXTURE_2D, GL_DEPTH_TEXTURE_MODE, GL_INTENSITY);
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
  const Vec3 light_dir = Vec3(-0.35, 0.55, 0.76).normalized();  // towards the light, world frame

  // Everything but the front wall; materials only when lit, markers optional.
  auto draw = [&](bool materials, bool markers) {
    glPushMatrix();
    glRotated(s.mill_angle * 180 / M_PI, 0, 0, 1);
    for (const MillPart& p : s.parts) {
      if (p.kind == PartKind::front || !p.mesh) continue;
      if (materials) {
        if (p.kind == PartKind::shell) set_material(kShell, 0.35f, 24);
        else if (p.kind == PartKind::back) set_material(kBack, 0.1f, 8);
        else set_material(kOther, 0.2f, 16);
      }
      glCallList(I.mesh_list(p.mesh));
    }
    glPopMatrix();
    // Bodies, level of detail from the projected radius.
    for (const SceneBody& b : s.bodies) {
      const double depth = cam.position.z() - b.position.z();
      const double r_px = depth > 0 ? fx * b.radius / depth : 1e9;
      const int lod = r_px < 8 ? 0 : r_px < 30 ? 1 : 2;
      if (materials) set_material(b.instrumented ? kInstr : kWood, 0.15f, 12);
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
    if (!markers) return;
    // Markers: flat discs on the surface, pulled slightly towards the viewer.
    if (materials) set_material(kMarker, 0.0f, 1);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-2, -2);
    for (const Marker& m : s.markers) {
      const SceneBody& b = s.bodies.at(m.body);
      // Disc frame: z along the marker normal.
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

  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);

  // Shadow map: depth from the light (orthographic, covering the mill), copied
  // from the depth buffer into a depth texture.
  Eigen::Matrix4d light_tex = Eigen::Matrix4d::Identity();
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
    Eigen::Matrix4d bias = Eigen::Matrix4d::Identity() * 0.5;
    bias(3, 3) = 1;
    bias.block<3, 1>(0, 3) = Eigen::Vector3d(0.5, 0.5, 0.5 - 2e-4);
    light_tex = bias * P * V;

    glViewport(0, 0, S, S);
    glClear(GL_DEPTH_BUFFER_BIT);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(V.data());
    glDisable(GL_LIGHTING);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2, 4);
    draw(false, false);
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
  glEnable(GL_LIGHTING);
  // One-sided: every surface the camera sees faces it with the normal given
  // (mill normals point into the mill, body normals out of the body).
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  const float ambient[4] = {0.35f, 0.35f, 0.35f, 1}, none[4] = {0, 0, 0, 1};
  const float dir[4] = {float(light_dir.x()), float(light_dir.y()), float(light_dir.z()), 0};
  const float white[4] = {0.72f, 0.72f, 0.72f, 1}, spec[4] = {0.5f, 0.5f, 0.5f, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, white);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  if (!shadows) {
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glEnable(GL_LIGHT0);
    draw(true, true);
  } else {
    // Pass 1: ambient only, everywhere.
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glDisable(GL_LIGHT0);
    draw(true, true);
    // Pass 2: the directional light, added where the shadow test passes.
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, none);
    glEnable(GL_LIGHT0);
    // Eye-linear texgen with identity planes given under the camera view = world coordinates.
    const double rows[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    const GLenum coord[4] = {GL_S, GL_T, GL_R, GL_Q};
    const GLenum gen[4] = {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R, GL_TEXTURE_GEN_Q};
    for (int c = 0; c < 4; ++c) {
      glTexGeni(coord[c], GL_TEXTURE_GEN_MODE, GL_EYE_LINEAR);
      glTexGendv(coord[c], GL_EYE_PLANE, rows[c]);
      glEnable(gen[c]);
    }
    glMatrixMode(GL_TEXTURE);
    glLoadMatrixd(light_tex.data());
    glMatrixMode(GL_MODELVIEW);
    glBindTexture(GL_TEXTURE_2D, I.shadow_tex);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GREATER, 0.5f);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glDepthFunc(GL_EQUAL);
    glDepthMask(GL_FALSE);
    draw(true, true);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glDisable(GL_ALPHA_TEST);
    glDisable(GL_TEXTURE_2D);
    for (int c = 0; c < 4; ++c) glDisable(gen[c]);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
  }
  glFinish();

  // Box filter k x k; OSMesa's buffer has row 0 at the bottom.
  tracker::Image img(I.width, I.height);
  const double inv = 1.0 / (k * k);
  for (int j = 0; j < I.height; ++j)
    for (int i = 0; i < I.width; ++i) {
      int acc[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy) {
        const std::uint8_t* row = I.buf.data() + 4 * (static_cast<std::size_t>(H - 1 - (j * k + dy)) * W + i * k);
        for (int dx = 0; dx < k; ++dx)
          for (int c = 0; c < 3; ++c) acc[c] += row[4 * dx + c];
      }
      std::uint8_t* px = img.at(i, j);
      for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>(std::lround(acc[c] * inv));
    }
  return img;
}

}  // namespace millsim::render
