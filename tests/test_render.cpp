// Off-screen renderer (render/, docs/rendering.md): the pinhole, and a rendered
// frame of a small scene built in code, whose marker must land where the ground
// truth projects it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/error.hpp"
#include "media/png_io.hpp"
#include "render/frame_scene.hpp"
#include "render/ground_truth.hpp"
#include "render/osmesa_renderer.hpp"
#include "tracker/colour_tracker.hpp"
#include "tracker/rim_calibration.hpp"

using namespace millsim;
using namespace millsim::render;

namespace {

// A closed ring of quads: the shell (radius R, z in [0, L]) and a back disc at z = 0.
std::shared_ptr<TriangleMesh> ring(double R, double L, bool back) {
  auto m = std::make_shared<TriangleMesh>();
  const int n = 96;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    if (back) {
      m->vertices.push_back(Vec3(R * std::cos(a), R * std::sin(a), 0));
    } else {
      m->vertices.push_back(Vec3(R * std::cos(a), R * std::sin(a), 0));
      m->vertices.push_back(Vec3(R * std::cos(a), R * std::sin(a), L));
    }
  }
  if (back) {
    m->vertices.push_back(Vec3(0, 0, 0));
    for (int i = 0; i < n; ++i) m->triangles.push_back({n, i, (i + 1) % n});  // normal +z, into the mill
  } else {
    for (int i = 0; i < n; ++i) {
      const int a = 2 * i, b = 2 * ((i + 1) % n);
      m->triangles.push_back({a, a + 1, b});
      m->triangles.push_back({b, a + 1, b + 1});
    }
  }
  return m;
}

FrameScene small_scene(int w, int h, const Vec3& ball) {
  FrameScene s;
  s.mill_radius = 0.762;
  s.mill_length = 0.3;
  s.parts.push_back({"shell", PartKind::shell, ring(0.762, 0.3, false)});
  s.parts.push_back({"back", PartKind::back, ring(0.762, 0.3, true)});
  s.camera = camera_from_hfov(w, h, framing_hfov(w, h, 0.8, 1.5), 1.5, 0.3);
  SceneBody b;
  b.shape = BodyShape::sphere;
  b.position = ball;
  b.radius = 0.05;
  b.instrumented = true;
  b.name = "ball";
  s.bodies.push_back(b);
  s.markers.push_back(make_marker(b, 0));
  return s;
}

// Chroma-weighted centroid of the blue pixels (hue 190..260), as the tracker measures it.
bool blue_centroid(const tracker::Image& img, double& u, double& v) {
  const std::vector<tracker::Blob> blobs = tracker::detect_blobs(img, tracker::TrackerConfig{});
  if (blobs.size() != 1) return false;
  u = blobs[0].u;
  v = blobs[0].v;
  return true;
}

}  // namespace

TEST(RenderPinhole, ProjectionIsTheFormula) {
  const PinholeCamera c = camera_from_hfov(640, 480, 60 * M_PI / 180, 1.5, 0.3);
  EXPECT_NEAR(c.fx, 320 / std::tan(30 * M_PI / 180), 1e-9);
  EXPECT_DOUBLE_EQ(c.fx, c.fy);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
  EXPECT_DOUBLE_EQ(c.position.z(), 1.8);
  const Vec3 p(0.2, -0.1, 0.05);
  const Projection q = project(c, p);
  const double Z = 1.8 - 0.05;
  EXPECT_NEAR(q.depth, Z, 1e-12);
  EXPECT_NEAR(q.u, c.fx * 0.2 / Z + 319.5, 1e-9);
  EXPECT_NEAR(q.v, c.fy * 0.1 / Z + 239.5, 1e-9);  // y up in the world, v down in the image
  // The axis projects onto the principal point.
  const Projection o = project(c, Vec3(0, 0, 0.1));
  EXPECT_NEAR(o.u, 319.5, 1e-12);
  EXPECT_NEAR(o.v, 239.5, 1e-12);
}

TEST(RenderPinhole, FramingFitsTheMill) {
  const double hfov = framing_hfov(640, 480, 0.762, 1.5);
  const PinholeCamera c = camera_from_hfov(640, 480, hfov, 1.5, 0.1016);
  // The front rim at depth 1.5 m spans 90 % of the 480 px height.
  const Projection top = project(c, Vec3(0, 0.762, 0.1016));
  EXPECT_NEAR(c.cy - top.v, 0.45 * 480, 1e-6);
}

TEST(RenderGroundTruth, VisibleOnlyWhenFacingAndInside) {
  FrameScene s = small_scene(320, 240, Vec3(0.1, -0.3, 0.15));
  std::vector<MarkerTruth> g = ground_truth(s);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_TRUE(g[0].visible);
  EXPECT_NEAR(g[0].z, 0.2, 1e-12);
  const Projection p = project(s.camera, Vec3(0.1, -0.3, 0.2));
  EXPECT_DOUBLE_EQ(g[0].u, p.u);
  EXPECT_DOUBLE_EQ(g[0].v, p.v);
  s.bodies[0].orientation = Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));  // marker to the back
  EXPECT_FALSE(ground_truth(s)[0].visible);
  s.bodies[0].orientation = Quat::Identity();
  s.bodies[0].position = Vec3(5, 0, 0.15);  // outside the image
  EXPECT_FALSE(ground_truth(s)[0].visible);
}

TEST(RenderFrame, MarkerCentroidOnGroundTruth) {
  OsMesaRenderer r(320, 240);
  double worst = 0;
  for (const Vec3& ball : {Vec3(0.0, -0.45, 0.15), Vec3(0.337, -0.281, 0.1), Vec3(-0.413, 0.127, 0.2)}) {
    const FrameScene s = small_scene(320, 240, ball);
    const tracker::Image img = r.render(s);
    const MarkerTruth g = ground_truth(s).at(0);
    ASSERT_TRUE(g.visible);
    double u = 0, v = 0;
    ASSERT_TRUE(blue_centroid(img, u, v)) << "ball at " << ball.transpose();
    const double e = std::hypot(u - g.u, v - g.v);
    worst = std::max(worst, e);
    EXPECT_LT(e, 0.5) << "ball at " << ball.transpose() << ": measured (" << u << ", " << v << "), truth (" << g.u
                      << ", " << g.v << ")";
  }
  RecordProperty("worst_error_px", std::to_string(worst));
  std::printf("RenderFrame: worst marker centroid error %.4f px\n", worst);
}

TEST(RenderFrame, NotBlankMillIsGrey) {
  OsMesaRenderer r(320, 240);
  const FrameScene s = small_scene(320, 240, Vec3(0.0, -0.45, 0.15));
  const tracker::Image img = r.render(s);
  // A point on the shell's lower inside, near the front (z = 0.28), and the back wall near the axis.
  for (const Vec3& p : {Vec3(0.0, -0.75, 0.28), Vec3(0.3, 0.3, 0.0)}) {
    const Projection q = project(s.camera, p);
    const std::uint8_t* px = img.at(static_cast<int>(std::lround(q.u)), static_cast<int>(std::lround(q.v)));
    const int mx = std::max({px[0], px[1], px[2]}), mn = std::min({px[0], px[1], px[2]});
    EXPECT_GT(mx, 30) << "dark at " << p.transpose();
    EXPECT_LT(mx - mn, 20) << "not grey at " << p.transpose() << ": " << int(px[0]) << "," << int(px[1]) << ","
                           << int(px[2]);
  }
  // The shell (near rim) is lighter than the back wall.
  const Projection sh = project(s.camera, Vec3(0.0, -0.75, 0.28)), bk = project(s.camera, Vec3(0.3, 0.3, 0.0));
  EXPECT_GT(img.at(int(std::lround(sh.u)), int(std::lround(sh.v)))[1],
            img.at(int(std::lround(bk.u)), int(std::lround(bk.v)))[1]);
  // A charge body is wood-coloured (reddish brown: r well above b).
  FrameScene s2 = s;
  SceneBody wood = s.bodies[0];
  wood.instrumented = false;
  wood.name = "charge";
  wood.position = Vec3(0.2, -0.45, 0.15);
  s2.bodies.push_back(wood);
  const tracker::Image img2 = r.render(s2);
  const Projection c = project(s2.camera, Vec3(0.2, -0.45, 0.2));
  const std::uint8_t* w = img2.at(int(std::lround(c.u)), int(std::lround(c.v)));
  EXPECT_GT(w[0], w[2] + 40) << int(w[0]) << "," << int(w[1]) << "," << int(w[2]);
  if (const char* dump = std::getenv("MILLSIM_RENDER_DUMP")) tracker::write_png(img2, dump);
}

TEST(RenderFrame, ShadowDarkensTheBackWall) {
  // The ball's shadow falls on the back wall (z = 0) along the light direction.
  const Vec3 ball(0.0, 0.0, 0.15), to_light = Vec3(-0.35, 0.55, 0.76).normalized();
  const Vec3 spot = ball - to_light * (ball.z() / to_light.z());
  RenderOptions with, without;
  without.shadows = false;
  OsMesaRenderer a(320, 240, with), b(320, 240, without);
  const FrameScene s = small_scene(320, 240, ball);
  const tracker::Image ia = a.render(s), ib = b.render(s);
  const Projection q = project(s.camera, spot);
  const int i = int(std::lround(q.u)), j = int(std::lround(q.v));
  EXPECT_LT(ia.at(i, j)[1] + 15, ib.at(i, j)[1]) << "shadowed " << int(ia.at(i, j)[1]) << ", unshadowed " << int(ib.at(i, j)[1]);
  // Away from the shadow the two agree.
  const Projection far = project(s.camera, Vec3(0.4, -0.3, 0.0));
  EXPECT_NEAR(ia.at(int(std::lround(far.u)), int(std::lround(far.v)))[1],
              ib.at(int(std::lround(far.u)), int(std::lround(far.v)))[1], 2);
}

namespace {
bool is_wood(const std::uint8_t* px) { return px[0] > px[2] + 20; }  // shadowed wood too
}  // namespace

TEST(RenderFrame, ImpostorSphereHasTheProjectedSilhouette) {
  // A plain charge sphere (drawn as a ray-traced impostor) off the axis: every
  // pixel whose ray passes inside the sphere by more than a pixel is wood, every
  // pixel whose ray misses it by more than a pixel is not.
  OsMesaRenderer r(320, 240);
  FrameScene s = small_scene(320, 240, Vec3(-0.5, 0.5, 0.1));  // instrumented ball out of the way
  SceneBody wood;
  wood.shape = BodyShape::sphere;
  wood.position = Vec3(0.31, -0.22, 0.18);
  wood.radius = 0.1;
  wood.name = "charge";
  s.bodies.push_back(wood);
  const tracker::Image img = r.render(s);
  const PinholeCamera& c = s.camera;
  int inside = 0, wrong = 0;
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i) {
      const Vec3 d = Vec3((i - c.cx) / c.fx, -(j - c.cy) / c.fy, -1).normalized();
      const Vec3 oc = wood.position - c.position;
      const double miss = (oc - oc.dot(d) * d).norm() - wood.radius;  // m, closest approach less r
      const double px = std::abs(miss) * c.fx / oc.norm();
      if (px < 1.0) continue;
      const bool hit = miss < 0;
      inside += hit;
      if (hit != is_wood(img.at(i, j))) ++wrong;
    }
  EXPECT_GT(inside, 300);
  EXPECT_EQ(wrong, 0);
}

TEST(RenderFrame, OcclusionHidesTheMarker) {
  OsMesaRenderer r(320, 240);
  FrameScene s = small_scene(320, 240, Vec3(0.1, -0.3, 0.15));
  ASSERT_TRUE(ground_truth(s).at(0).visible);
  r.render(s);
  EXPECT_DOUBLE_EQ(r.visible_fraction(s, s.markers[0]), 1.0);
  // A charge ball between the marker and the camera hides it; one behind does not.
  SceneBody wood = s.bodies[0];
  wood.instrumented = false;
  wood.name = "charge";
  wood.position = Vec3(0.1, -0.3, 0.27);
  s.bodies.push_back(wood);
  const tracker::Image hidden = r.render(s);
  EXPECT_DOUBLE_EQ(r.visible_fraction(s, s.markers[0]), 0.0);
  double u, v;
  EXPECT_FALSE(blue_centroid(hidden, u, v));
  // Half covered: a ball beside the line of sight, overlapping the marker's left half.
  s.bodies[1].position = Vec3(0.1 - 0.05, -0.3, 0.27);
  r.render(s);
  const double f = r.visible_fraction(s, s.markers[0]);
  EXPECT_GT(f, 0.2);
  EXPECT_LT(f, 0.8);
  s.bodies[1].position = Vec3(0.1, -0.3, 0.03);  // behind
  r.render(s);
  EXPECT_DOUBLE_EQ(r.visible_fraction(s, s.markers[0]), 1.0);
}

TEST(RenderFrame, RimCalibrationFindsTheProjectedFrontRim) {
  // The shell's front edge (radius 0.762 m at z = 0.3) projects to a circle of
  // fx R / D px around the principal point; the fit recovers it from the frame.
  OsMesaRenderer r(640, 480);
  const FrameScene s = small_scene(640, 480, Vec3(0.2, -0.55, 0.15));
  const tracker::Image img = r.render(s);
  const tracker::RimFit fit = tracker::fit_rim(img);
  const double D = s.camera.position.z() - 0.3, want = s.camera.fx * 0.762 / D;
  EXPECT_NEAR(fit.u0, s.camera.cx, 0.1);
  EXPECT_NEAR(fit.v0, s.camera.cy, 0.1);
  EXPECT_NEAR(fit.radius_px, want, 0.1);
  EXPECT_GT(fit.points, 600);
  // The calibration maps a point of the rim plane to its mill coordinates.
  const auto c = tracker::rim_calibration(fit, 0.762);
  const Projection q = project(s.camera, Vec3(0.5, -0.4, 0.3));
  EXPECT_NEAR(c[0][0] * q.u + c[0][1] * q.v + c[0][2], 0.5, 0.5e-3);
  EXPECT_NEAR(c[1][0] * q.u + c[1][1] * q.v + c[1][2], -0.4, 0.5e-3);
  // A frame without a dark surround has no rim.
  tracker::Image grey(320, 240);
  std::fill(grey.rgb.begin(), grey.rgb.end(), 128);
  EXPECT_THROW(tracker::fit_rim(grey), InputError);
}
