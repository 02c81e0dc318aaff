#include "dynamics/initial_state.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>

#include "collision/cylinder_contact.hpp"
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
  // Planar mode: one layer at mid-length, since bodies never leave their plane.
  const int nz = m.planar ? 1 : std::max(1, static_cast<int>((m.mill_length - 2 * e.z * spacing_factor) / sz) + 1);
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

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

// A body where a start file or the scene puts it, as the contact detection sees it.
struct Given {
  int body;
  Vec3 c, axis;  // centre; cylinder axis (body y) in the world
  double r, h;   // radius; half length (cylinders)
  bool cylinder;
};

// Depth of the deepest contact the force stage would see between two given bodies.
double overlap_depth(const Given& a, const Given& b) {
  if (!a.cylinder && !b.cylinder) return a.r + b.r - (a.c - b.c).norm();
  Contact2 k;
  if (a.cylinder && b.cylinder) {
    if (cylinder_cylinder(a.c, a.axis, a.h, a.r, b.c, b.axis, b.h, b.r, k)) return k.depth;
    // The closed form gives up on coaxial pairs, which overlap wholly once their lengths meet.
    const Vec3 d = b.c - a.c;
    const bool coaxial = std::abs(a.axis.dot(b.axis)) > 1 - 1e-12 && (d - d.dot(a.axis) * a.axis).norm() < 1e-12;
    return coaxial && std::abs(d.dot(a.axis)) < a.h + b.h ? a.r + b.r : 0.0;
  }
  const Given& cyl = a.cylinder ? a : b;
  const Given& sph = a.cylinder ? b : a;
  return cylinder_sphere(cyl.c, cyl.axis, cyl.h, cyl.r, sph.c, sph.r, k, true) ? k.depth : 0.0;
}

// A CSV start file's bodies must lie in the mill and clear of each other and of
// bodies the scene places. A settled bed presses into the shell and into its
// neighbours by the contact overlap, so both tests allow start.overlap_max of a
// radius; beyond that the first steps would fire the bodies apart.
void check_start(const MillModel& m, const std::vector<Given>& given) {
  const StartState& st = m.start;
  const std::string limit = " (charge.start_overlap_max = " + fmt(st.overlap_max) + ")";
  for (const Given& g : given) {
    if (!st.covers(g.body)) continue;
    const std::string where = st.where(g.body - st.first);
    const double tol = st.overlap_max * g.r;
    if (m.mill_radius > 0) {
      // A disc reaches its radius in some horizontal direction, so r bounds a cylinder's end too.
      double reach = std::hypot(g.c.x(), g.c.y()) + g.r;
      if (g.cylinder)
        for (double sgn : {-1.0, 1.0}) {
          const Vec3 e = g.c + sgn * g.h * g.axis;
          reach = std::max(reach, std::hypot(e.x(), e.y()) + g.r);
        }
      if (reach > m.mill_radius + tol)
        throw InputError(where + ": body outside the mill: distance from the axis + radius = " + fmt(reach) +
                         " m > mill.radius " + fmt(m.mill_radius) + " m" + limit);
    }
    if (m.mill_length > 0) {
      const double az = std::abs(g.axis.z());
      const double half = g.cylinder ? az * g.h + g.r * std::sqrt(std::max(0.0, 1 - az * az)) : g.r;
      if (g.c.z() - half < -tol || g.c.z() + half > m.mill_length + tol)
        throw InputError(where + ": body outside the mill: z from " + fmt(g.c.z() - half) + " to " +
                         fmt(g.c.z() + half) + " m, mill.length is " + fmt(m.mill_length) + " m" + limit);
    }
  }
  // Cell grid of twice the largest bounding radius: only the 27 cells around a
  // body can hold one that touches it, so 20,000 bodies cost a sort, not N^2.
  double reach = 0;
  for (const Given& g : given) reach = std::max(reach, std::sqrt(g.r * g.r + g.h * g.h));
  if (given.size() < 2 || !(reach > 0)) return;
  const double cell = 2 * reach;
  using Key = std::array<std::int64_t, 3>;
  auto key = [&](const Vec3& p) {
    return Key{static_cast<std::int64_t>(std::floor(p.x() / cell)), static_cast<std::int64_t>(std::floor(p.y() / cell)),
               static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  std::vector<std::pair<Key, std::size_t>> grid;
  for (std::size_t k = 0; k < given.size(); ++k) grid.emplace_back(key(given[k].c), k);
  std::sort(grid.begin(), grid.end());
  // given[] is in body order, so the first pair reported is the lowest (i, j).
  for (std::size_t i = 0; i < given.size(); ++i) {
    const Given& a = given[i];
    const Key ka = key(a.c);
    std::size_t worst = given.size();
    double depth = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const Key kb{ka[0] + dx, ka[1] + dy, ka[2] + dz};
          auto it = std::lower_bound(grid.begin(), grid.end(), std::make_pair(kb, std::size_t{0}));
          for (; it != grid.end() && it->first == kb; ++it) {
            const std::size_t j = it->second;
            const Given& b = given[j];
            if (j <= i || j >= worst || (!st.covers(a.body) && !st.covers(b.body))) continue;
            const double d = overlap_depth(a, b);
            if (d > st.overlap_max * std::min(a.r, b.r)) {
              worst = j;
              depth = d / std::min(a.r, b.r);
            }
          }
        }
    if (worst == given.size()) continue;
    const Given& b = given[worst];
    const std::string by = " by " + fmt(depth) + " of the smaller radius" + limit;
    auto number = [&](int body) { return std::to_string(st.csv ? body - st.first + 1 : body); };
    if (st.covers(a.body) && st.covers(b.body))
      throw InputError(st.source + (st.csv ? ": rows " : ": bodies ") + number(a.body) + " and " + number(b.body) +
                       ": bodies overlap" + by);
    const Given& f = st.covers(a.body) ? a : b;
    const Given& o = st.covers(a.body) ? b : a;
    throw InputError(st.where(f.body - st.first) + ": bodies overlap: this one and instrumented." +
                     m.bodies[o.body].name + " at its scene position" + by);
  }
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
  s.history.reset(n);
  s.time = -m.settle_time;
  return s;
}

MillState initial_state(const MillModel& m) {
  const std::size_t n = m.bodies.size();
  const StartState& st = m.start;
  if (!st.empty() && (st.first < 0 || static_cast<std::size_t>(st.first) + st.size() > n))
    throw InputError(st.source + ": " + std::to_string(st.size()) + " bodies from body " + std::to_string(st.first) +
                     ", the scene has " + std::to_string(n));
  std::vector<Vec3> pos(n, Vec3::Zero());
  std::vector<bool> placed(n, false);
  std::mt19937_64 rng(m.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double factor = m.placement.random ? 1.12 : 1.02;

  // The bodies placed so far, in the order placed (a walk over all n for each of n sites
  // took minutes at 100,000 balls; the test is the same, so is the result).
  std::vector<std::size_t> placed_ids;
  auto clear_of_placed = [&](const Vec3& p, double r) {
    for (const std::size_t j : placed_ids)
      if ((pos[j] - p).norm() < r + m.bodies[j].bounding_radius() + 1e-4) return false;
    return true;
  };
  // Bodies whose position is given: by the start file first, else by the scene.
  std::vector<Given> given;
  for (std::size_t i = 0; i < n; ++i) {
    const BodyModel& b = m.bodies[i];
    const bool from_file = st.covers(static_cast<int>(i));
    if (!from_file && !b.start) continue;
    pos[i] = from_file ? st.x[i - st.first] : *b.start;
    placed[i] = true;
    placed_ids.push_back(i);
    const Quat q_body = from_file && !st.q.empty() ? st.q[i - st.first] : placed_orientation(b);
    given.push_back(Given{static_cast<int>(i), pos[i], q_body * Vec3::UnitY(), b.radius,
                          b.shape == Shape::Cylinder ? 0.5 * b.length : 0.0, b.shape == Shape::Cylinder});
  }
  // A run file's state is its run's, in the same mill (checked when read): its contacts stay.
  if (!st.empty() && st.csv) check_start(m, given);
  const std::vector<bool> fixed = placed;  // not moved, renumbered or jittered below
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
    placed_ids.push_back(i);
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
      if (!fixed[i]) chosen.push_back(pos[i]);
    std::stable_sort(chosen.begin(), chosen.end(), [](const Vec3& a, const Vec3& b) {
      if (a.z() != b.z()) return a.z() < b.z();
      if (a.y() != b.y()) return a.y() < b.y();
      return a.x() < b.x();
    });
    std::size_t k = 0;
    for (int i = 0; i < m.charge_count; ++i) {
      if (fixed[i]) continue;
      pos[i] = chosen[k++];
      if (m.placement.random) pos[i] += jitter * Vec3(uni(rng), uni(rng), m.planar ? 0.0 : uni(rng));
    }
  }
  MillState s = state_at(m, pos);
  if (m.placement.random) {
    // Uniform random attitudes from the seeded stream (not Eigen's std::rand).
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i)
      if (m.bodies[i].shape != Shape::Cylinder && !st.covers(static_cast<int>(i)))
        s.q[i] = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized() * Quat(m.bodies[i].R_bp);
  }
  // The file's motion and attitudes as given; the integrator's frame is the principal one.
  for (std::size_t k = 0; k < st.size(); ++k) {
    const std::size_t i = st.first + k;
    if (!st.v.empty()) s.v[i] = st.v[k];
    if (!st.w.empty()) s.w[i] = st.w[k];
    if (!st.q.empty()) s.q[i] = (st.q[k] * Quat(m.bodies[i].R_bp)).normalized();
  }
  if (m.planar) {
    // Only the in-plane motion survives the constraint; a cylinder must lie along z to roll in it.
    for (std::size_t i = 0; i < n; ++i) {
      s.v[i].z() = 0;
      s.w[i] = Vec3(0, 0, s.w[i].z());
      const Vec3 axis = s.q[i] * (m.bodies[i].R_bp.transpose() * Vec3::UnitY());
      if (m.bodies[i].shape == Shape::Cylinder && std::abs(axis.z()) < 1 - 1e-9)
        throw InputError((st.covers(static_cast<int>(i)) ? st.where(static_cast<int>(i) - st.first) : "body " + std::to_string(i)) +
                         ": simulation.planar needs every cylinder's axis along z");
    }
  }
  return s;
}

}  // namespace millsim
