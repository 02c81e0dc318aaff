#include "dynamics/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.hpp"

namespace millsim {
namespace {

// Body-frame orientation as placed: cylinders lie with their axis (body y) along the mill axis.
Quat placed_orientation(const BodyModel& b) {
  return b.shape == Shape::Cylinder ? Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX())) : Quat::Identity();
}

struct Extent {
  double xy, z;  // half extents across and along the mill axis, as placed
};
Extent extent(const BodyModel& b) {
  return b.shape == Shape::Cylinder ? Extent{b.radius, 0.5 * b.length} : Extent{b.radius, b.radius};
}

// Lattice sites for a body of this extent, lowest first.
std::vector<Vec3> sites(const MillModel& m, Extent e, double spacing_factor) {
  std::vector<Vec3> out;
  const double sxy = 2 * e.xy * spacing_factor, sz = 2 * e.z * spacing_factor;
  const double rmax = m.mill_radius - m.placement.clearance - e.xy * spacing_factor;
  const int nz = std::max(1, static_cast<int>((m.mill_length - 2 * e.z * spacing_factor) / sz) + 1);
  const double z0 = 0.5 * (m.mill_length - (nz - 1) * sz);
  const int nxy = static_cast<int>(rmax / sxy) + 1;
  for (int iy = -nxy; iy <= nxy; ++iy)
    for (int ix = -nxy; ix <= nxy; ++ix)
      for (int iz = 0; iz < nz; ++iz) {
        const Vec3 p(ix * sxy, iy * sxy, z0 + iz * sz);
        if (std::hypot(p.x(), p.y()) <= rmax && z0 - e.z > 0) out.push_back(p);
      }
  std::stable_sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
    if (a.y() != b.y()) return a.y() < b.y();
    if (std::abs(a.x()) != std::abs(b.x())) return std::abs(a.x()) < std::abs(b.x());
    if (a.x() != b.x()) return a.x() < b.x();
    return a.z() < b.z();
  });
  return out;
}

}  // namespace

MillState state_at(const MillModel& m, const std::vector<Vec3>& positions) {
  MillState s;
  const std::size_t n = m.bodies.size();
  s.x = positions;
  s.v.assign(n, Vec3::Zero());
  s.w.assign(n, Vec3::Zero());
  s.q.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    s.q[i] = (placed_orientation(m.bodies[i]) * Quat(m.bodies[i].R_bp)).normalized();
  s.history.resize(n);
  s.time = -m.settle_time;
  return s;
}

MillState initial_state(const MillModel& m) {
  const std::size_t n = m.bodies.size();
  std::vector<Vec3> pos(n, Vec3::Zero());
  std::vector<bool> placed(n, false);
  std::mt19937_64 rng(m.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double factor = m.placement.random ? 1.12 : 1.02;

  auto clear_of_placed = [&](const Vec3& p, double r) {
    for (std::size_t j = 0; j < n; ++j)
      if (placed[j] && (pos[j] - p).norm() < r + m.bodies[j].bounding_radius() + 1e-4) return false;
    return true;
  };
  for (std::size_t i = 0; i < n; ++i)
    if (m.bodies[i].start) {
      pos[i] = *m.bodies[i].start;
      placed[i] = true;
    }
  // Instrumented bodies first, each at one of the low sites of its own lattice.
  for (std::size_t i = m.charge_count; i < n; ++i) {
    if (placed[i]) continue;
    const auto cand = sites(m, extent(m.bodies[i]), factor);
    std::vector<Vec3> free;
    for (const auto& p : cand)
      if (clear_of_placed(p, m.bodies[i].bounding_radius())) free.push_back(p);
    if (free.empty()) throw InputError("instrumented." + m.bodies[i].name + ": does not fit in the mill");
    const std::size_t pick = std::min<std::size_t>(free.size(), 12);
    pos[i] = free[std::uniform_int_distribution<std::size_t>(0, pick - 1)(rng)];
    placed[i] = true;
  }
  if (m.charge_count > 0) {
    const BodyModel& b = m.bodies[0];
    const Extent e = extent(b);
    const auto cand = sites(m, e, factor);
    std::size_t next = 0;
    const double jitter = 0.45 * (factor - 1.0) * 2 * std::min(e.xy, e.z);
    for (int i = 0; i < m.charge_count; ++i) {
      if (placed[i]) continue;
      while (next < cand.size() && !clear_of_placed(cand[next], b.bounding_radius())) ++next;
      if (next >= cand.size())
        throw InputError("charge.count: " + std::to_string(m.charge_count) +
                         " bodies do not fit in the mill (room for " + std::to_string(i) + " at this placement)");
      pos[i] = cand[next++];
    }
    // Number the charge along the mill axis: the cell list walks z-major and axial
    // mixing is slow, so neighbours in space stay neighbours in memory (at 20,000
    // balls the bodies no longer fit in cache and random numbering doubles the cost).
    std::vector<Vec3> chosen;
    for (int i = 0; i < m.charge_count; ++i)
      if (!m.bodies[i].start) chosen.push_back(pos[i]);
    std::stable_sort(chosen.begin(), chosen.end(), [](const Vec3& a, const Vec3& b) {
      if (a.z() != b.z()) return a.z() < b.z();
      if (a.y() != b.y()) return a.y() < b.y();
      return a.x() < b.x();
    });
    std::size_t k = 0;
    for (int i = 0; i < m.charge_count; ++i) {
      if (m.bodies[i].start) continue;
      pos[i] = chosen[k++];
      if (m.placement.random) pos[i] += jitter * Vec3(uni(rng), uni(rng), uni(rng));
    }
  }
  MillState s = state_at(m, pos);
  if (m.placement.random) {
    // Uniform random attitudes from the seeded stream (not Eigen's std::rand).
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i)
      if (m.bodies[i].shape == Shape::Sphere)
        s.q[i] = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized() * Quat(m.bodies[i].R_bp);
  }
  return s;
}

}  // namespace millsim
