#include "ground_truth.hpp"

namespace millsim::render {

std::vector<MarkerTruth> ground_truth(const FrameScene& s) {
  std::vector<MarkerTruth> out;
  const PinholeCamera& cam = s.camera;
  for (const Marker& m : s.markers) {
    MarkerTruth g;
    g.name = m.name;
    const Vec3 c = marker_centre_world(s, m);
    const Vec3 n = marker_normal_world(s, m);
    const Projection p = project(cam, c);
    g.u = p.u;
    g.v = p.v;
    g.x = c.x();
    g.y = c.y();
    g.z = c.z();
    const bool facing = n.dot(cam.position - c) > 0;
    const bool inside = p.depth > 0 && g.u >= -0.5 && g.u <= cam.width - 0.5 && g.v >= -0.5 && g.v <= cam.height - 0.5;
    g.visible = facing && inside;
    out.push_back(g);
  }
  return out;
}

}  // namespace millsim::render
