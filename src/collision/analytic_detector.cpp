// Analytic backend for spheres and cylinders. Body pairs come from a uniform
// cell list (the standard DEM neighbour search, O(N), where Bullet's dynamic tree
// grows faster than N at 20,000 balls: docs/notes/bullet-at-dem-scale.md), kept
// as a Verlet list: every pair and every mesh triangle within reach plus a skin,
// rebuilt only when some body has moved more than half the skin since (in the
// world frame for pairs, in the mill frame for triangles), so no contact can
// appear that the list does not hold. Mesh candidates come from Bullet's BVH of
// each part, queried in the mill frame; each step tests them in closed form
// (cylinder_contact.hpp for cylinders). Closed forms give a cylinder's line
// contact its two ends exactly, where GJK's manifolds rock it from end to end
// (tests/test_cylinder_contact.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "collision/bullet_convert.hpp"
#include "collision/closest_point.hpp"
#include "collision/cylinder_contact.hpp"
#include "collision/detector.hpp"
#include "collision/liner_part.hpp"
#include "core/parallel.hpp"

namespace millsim {
namespace {



// Mill-frame rotation by the mill angle (world = R(theta) mill).
struct Rot {
  double cs = 1, sn = 0;
  Vec3 to_world(const Vec3& u) const { return Vec3(cs * u.x() - sn * u.y(), sn * u.x() + cs * u.y(), u.z()); }
  Vec3 to_mill(const Vec3& u) const { return Vec3(cs * u.x() + sn * u.y(), -sn * u.x() + cs * u.y(), u.z()); }
};

// Collects the triangles of a part whose bounds overlap a query box.
struct TriangleList final : btTriangleCallback {
  std::vector<int> found;
  void processTriangle(btVector3*, int, int index) override { found.push_back(index); }
};

// One-sided: a triangle only pushes spheres whose centre is on its inner side.
void sphere_triangle(const Vec3& c, double r, int a, int b, const std::array<Vec3, 3>& t, const Vec3& normal,
                     const Rot& rot, std::vector<RawContact>& out) {
  const Vec3 p = closest_point_on_triangle(c, t[0], t[1], t[2]);
  const Vec3 d = c - p;
  const double d2 = d.squaredNorm();
  if (d2 >= r * r || d.dot(normal) <= 0) return;
  const double dist = std::sqrt(d2);
  const Vec3 n = dist > 0 ? Vec3(d / dist) : normal;
  out.push_back(RawContact{a, b, rot.to_world(p), rot.to_world(n), r - dist});
}

class AnalyticDetector final : public CollisionDetector {
  // One body's shape, and a cylinder's axis at this step (world frame).
  struct Primitive {
    Vec3 axis = Vec3::UnitZ();
    double r = 0, h = 0, bound = 0;
    bool cylinder = false;
  };
  struct Packed {
    Vec3 x;
    double r;
    int id;
  };
  struct Candidate {
    int part, tri;
  };

 public:
  explicit AnalyticDetector(const MillModel& m) : threads_(m.threads) {
    for (const auto& part : m.parts) parts_.push_back(make_liner_part(part.mesh));
    // Cell size: the largest bounding diameter among bodies no larger than 1.5x the
    // typical one, plus the skin; bigger bodies (an instrumented ball) are tested
    // against the charge through their own lists.
    std::vector<double> d;
    for (const auto& b : m.bodies) d.push_back(2 * b.bounding_radius());
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 1.0 : sorted[sorted.size() / 2];
    double dmax = 0;
    for (int i = 0; i < m.body_count(); ++i) {
      (d[i] <= 1.5 * median ? small_ : large_).push_back(i);
      if (d[i] <= 1.5 * median) dmax = std::max(dmax, d[i]);
      has_cylinders_ |= m.bodies[i].shape == Shape::Cylinder;
    }
    skin_ = m.neighbour_skin >= 0 ? m.neighbour_skin : kDefaultSkin * median;
    cell_ = dmax + skin_;
    if (cell_ <= 0) cell_ = median > 0 ? median : 1.0;
    prim_.resize(m.bodies.size());
    for (int i = 0; i < m.body_count(); ++i) {
      const BodyModel& b = m.bodies[i];
      Primitive& p = prim_[i];
      p.r = b.radius;
      p.bound = b.bounding_radius();
      p.cylinder = b.shape == Shape::Cylinder;
      p.h = 0.5 * b.length;
      axis_p_.push_back(b.R_bp.transpose() * Vec3::UnitY());  // the body-frame y axis, principal frame
    }
    x_built_.assign(m.bodies.size(), Vec3::Zero());
    xm_built_ = xm_ = x_built_;
  }

  // The skin as a fraction of the typical bounding diameter, when the scene gives none:
  // lab-3d's balls then rebuild every 50 to 100 steps (docs/performance.md, Neighbour list).
  static constexpr double kDefaultSkin = 0.1;

  // The blocks joined, sphere pairs' contacts back as the points they were made from.
  void detect(const MillModel& m, const MillState& s, std::vector<RawContact>& out) override {
    detect_blocks(m, s, blocks_);
    for (const DetectedBlock& b : blocks_) {
      out.insert(out.end(), b.points.begin(), b.points.end());
      for (const Contact& c : b.contacts) out.push_back(RawContact{c.a, c.b, c.point, c.normal, c.delta});
    }
  }

  void detect_blocks(const MillModel&, const MillState& s, std::vector<DetectedBlock>& blocks) override {
    prepare(s);
    // A charge of a few blocks is not worth a thread's start (lab-2d: 39 bodies): then
    // three blocks, the pairs, the large bodies' pairs and the mesh.
    if (threads_ <= 1 || prim_.size() < 4 * kBodiesPerBlock) {
      blocks.resize(3);
      for (auto& b : blocks) clear(b, false);
      if (has_cylinders_) {
        pairs(0, order_.size(), blocks[0].points);
      } else {
        blocks[0].merged = true;
        pairs(0, order_.size(), blocks[0].contacts);
      }
      large_pairs(blocks[1].points);
      mesh_pairs(0, prim_.size(), blocks[2].points);
      return;
    }
    // Threads: blocks of the charge's pairs, the large bodies' pairs, blocks of bodies
    // against the mesh; each block writes its own list, in an order fixed by the list alone.
    const std::size_t pair_blocks = block_count(order_.size(), kBodiesPerBlock);
    const std::size_t mesh_blocks = block_count(prim_.size(), kBodiesPerBlock);
    blocks.resize(pair_blocks + mesh_blocks + 1);
    for (std::size_t k = 0; k < blocks.size(); ++k) clear(blocks[k], k < pair_blocks && !has_cylinders_);
    for_blocks(order_.size(), kBodiesPerBlock, threads_, [&](std::size_t k, std::size_t p0, std::size_t p1) {
      if (blocks[k].merged)
        pairs(p0, p1, blocks[k].contacts);
      else
        pairs(p0, p1, blocks[k].points);
    });
    large_pairs(blocks[pair_blocks].points);
    for_blocks(prim_.size(), kBodiesPerBlock, threads_, [&](std::size_t k, std::size_t i0, std::size_t i1) {
      mesh_pairs(i0, i1, blocks[pair_blocks + 1 + k].points);
    });
  }

  std::uint64_t list_builds() const override { return builds_; }

 private:
  // This step's positions in the mill frame (and cylinders' axes), the list rebuilt if
  // it went stale, and the packed copy the pair loops read. World positions are read
  // from the state itself (x_): a copy of them was one more pass over every body.
  //
  // The list holds every contact of this step while no body has moved more than half
  // the skin since it was built: two bodies then closed in by less than the skin. A
  // position gone non-finite always rebuilds (and finds no pairs; the health watch reports it).
  void prepare(const MillState& s) {
    rot_ = Rot{std::cos(s.mill_angle), std::sin(s.mill_angle)};
    x_ = s.x.data();
    const Vec3* const x = x_;
    Vec3* const xm = xm_.data();
    const Rot rot = rot_;
    const double lim = 0.25 * skin_ * skin_;
    moved_.assign(block_count(prim_.size(), kBodiesPerBlock), 0);
    const bool built = built_;
    for_blocks(prim_.size(), kBodiesPerBlock, threads_, [&](std::size_t k, std::size_t i0, std::size_t i1) {
      for (std::size_t i = i0; i < i1; ++i) xm[i] = rot.to_mill(x[i]);
      if (has_cylinders_)
        for (std::size_t i = i0; i < i1; ++i)
          if (prim_[i].cylinder) prim_[i].axis = s.q[i] * axis_p_[i];
      // The block's staleness while its positions are in cache, in the same fork of the
      // threads; a loop of its own, as one loop with the one above does not vectorise.
      if (built)
        for (std::size_t i = i0; i < i1; ++i)
          if (!((x[i] - x_built_[i]).squaredNorm() <= lim) || !((xm[i] - xm_built_[i]).squaredNorm() <= lim)) {
            moved_[k] = 1;
            return;
          }
    });
    if (!built_ || std::find(moved_.begin(), moved_.end(), 1) != moved_.end()) rebuild();
    for_blocks(order_.size(), kBodiesPerBlock, threads_, [&](std::size_t, std::size_t k0, std::size_t k1) {
      for (std::size_t k = k0; k < k1; ++k) packed_[k].x = x[order_[k]];
    });
  }

  void rebuild() {
    ++builds_;
    for (std::size_t i = 0; i < prim_.size(); ++i) {
      x_built_[i] = x_[i];
      xm_built_[i] = xm_[i];
    }
    built_ = build_pair_list();
    build_large_list();
    build_mesh_list();
  }

  static void clear(DetectedBlock& b, bool merged) {
    b.points.clear();
    b.contacts.clear();
    b.merged = merged;
  }

  // Out is RawContact points, or (spheres only) Contacts: one point a pair, the same values.
  template <class Out>
  void touch(const Packed& p, const Packed& q, std::vector<Out>& out) const {
    const Vec3 d = p.x - q.x;
    const double d2 = d.squaredNorm(), rr = p.r + q.r;
    if (d2 >= rr * rr || d2 == 0) return;
    if constexpr (std::is_same_v<Out, RawContact>) {
      if (has_cylinders_) return touch_general(p.id, q.id, out);
    }
    const bool p_first = p.id < q.id;
    const Packed& a = p_first ? p : q;
    const Packed& b = p_first ? q : p;
    const double dist = std::sqrt(d2);
    const Vec3 n = (p_first ? d : Vec3(-d)) / dist;
    const double depth = rr - dist;
    // The midpoint of the overlap: each sphere deforms by half.
    out.push_back(Out{a.id, b.id, b.x + n * (b.r - 0.5 * depth), n, depth});
  }

  // Any pair of shapes, normal from the higher index to the lower.
  void touch_general(int i, int j, std::vector<RawContact>& out) const {
    const int a = std::min(i, j), b = std::max(i, j);
    const Primitive& A = prim_[a];
    const Primitive& B = prim_[b];
    const Vec3 &ac = x_[a], &bc = x_[b];
    if ((ac - bc).squaredNorm() >= (A.bound + B.bound) * (A.bound + B.bound)) return;
    Contact2 c;
    bool hit;
    if (A.cylinder && B.cylinder) {
      hit = cylinder_cylinder(ac, A.axis, A.h, A.r, bc, B.axis, B.h, B.r, c);
    } else if (A.cylinder) {
      hit = cylinder_sphere(ac, A.axis, A.h, A.r, bc, B.r, c, false);
    } else if (B.cylinder) {
      hit = cylinder_sphere(bc, B.axis, B.h, B.r, ac, A.r, c, true);
    } else {
      const Vec3 d = ac - bc;
      const double dist = d.norm();
      hit = dist < A.r + B.r && dist > 0;
      if (hit) {
        const Vec3 n = d / dist;
        const double depth = A.r + B.r - dist;
        c = Contact2{bc + n * (B.r - 0.5 * depth), n, depth};
      }
    }
    if (hit) out.push_back(RawContact{a, b, c.point, c.normal, c.depth});
  }

  // The cell list of the charge at this step's positions, walked once to list every
  // pair closer than their bounds plus the skin, each under its first body in cell order.
  bool build_pair_list() {
    order_.clear();
    packed_.clear();
    pair_start_.assign(1, 0);
    pair_q_.clear();
    if (small_.empty()) return true;
    Vec3 lo = x_[small_[0]], hi = lo;
    for (int i : small_) {
      lo = lo.cwiseMin(x_[i]);
      hi = hi.cwiseMax(x_[i]);
    }
    if (!(lo.allFinite() && hi.allFinite())) return false;
    double cell = cell_;
    int nx, ny, nz;
    // Bodies far outside the mill must not make the grid huge: coarsen instead, counting
    // cells in doubles (bodies 1e20 m apart, as a gravity of 1e30 makes them, overflow an int).
    for (;;) {
      const Vec3 n = (((hi - lo) / cell).array().floor() + 1.0).matrix();
      if (n.prod() <= 64.0 * small_.size() + 4096) {
        nx = static_cast<int>(n.x());
        ny = static_cast<int>(n.y());
        nz = static_cast<int>(n.z());
        break;
      }
      cell *= 2;
    }
    const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
    start_.assign(ncell + 1, 0);
    cell_of_.resize(small_.size());
    for (std::size_t k = 0; k < small_.size(); ++k) {
      const Vec3 u = (x_[small_[k]] - lo) / cell;
      const int ix = std::min(nx - 1, static_cast<int>(u.x()));
      const int iy = std::min(ny - 1, static_cast<int>(u.y()));
      const int iz = std::min(nz - 1, static_cast<int>(u.z()));
      cell_of_[k] = (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
      ++start_[cell_of_[k] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    // Positions and radii copied in cell order: the pair loops then read memory in sequence.
    order_.resize(small_.size());
    packed_.resize(small_.size());
    fill_ = start_;
    for (std::size_t k = 0; k < small_.size(); ++k) {
      const int i = small_[k];
      const std::size_t slot = fill_[cell_of_[k]]++;
      order_[slot] = i;
      packed_[slot] = Packed{x_[i], prim_[i].bound, i};
    }
    // Half-shell stencil: each neighbouring cell pair is visited once, and every
    // neighbour cell comes later in cell order, so each pair sits under its first body.
    // Listed block by block of bodies in cell order, joined in block order.
    static const int stencil[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
                                       {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
                                       {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
    const std::size_t ns = small_.size();
    slot_cell_.resize(ns);
    for (std::size_t c = 0; c < ncell; ++c)
      for (std::size_t p = start_[c]; p < start_[c + 1]; ++p) slot_cell_[p] = c;
    const std::size_t nb = block_count(ns, kBodiesPerBlock);
    pair_blocks_.resize(nb);
    pair_count_.assign(ns, 0);
    for_blocks(ns, kBodiesPerBlock, threads_, [&](std::size_t k, std::size_t p0, std::size_t p1) {
      std::vector<std::uint32_t>& list = pair_blocks_[k];
      list.clear();
      std::vector<std::uint32_t> near;  // a body's bodies within reach (written without a branch: see pairs)
      for (std::size_t p = p0; p < p1; ++p) {
        // The rest of p's cell, then the later neighbour cells.
        std::pair<std::size_t, std::size_t> ranges[14];
        int nr = 0;
        std::size_t total = 0;
        const std::size_t c = slot_cell_[p];
        const int ix = static_cast<int>(c % nx), iy = static_cast<int>((c / nx) % ny), iz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
        ranges[nr++] = {p + 1, start_[c + 1]};
        for (const auto& o : stencil) {
          const int jx = ix + o[0], jy = iy + o[1], jz = iz + o[2];
          if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= ny || jz >= nz) continue;
          const std::size_t cn = (static_cast<std::size_t>(jz) * ny + jy) * nx + jx;
          ranges[nr++] = {start_[cn], start_[cn + 1]};
        }
        for (int r = 0; r < nr; ++r) total += ranges[r].second - std::min(ranges[r].first, ranges[r].second);
        if (near.size() < total) near.resize(total);
        std::size_t nn = 0;
        const Packed& P = packed_[p];
        for (int r = 0; r < nr; ++r)
          for (std::size_t q = ranges[r].first; q < ranges[r].second; ++q) {
            const double reach = P.r + packed_[q].r + skin_;
            near[nn] = static_cast<std::uint32_t>(q);
            nn += (P.x - packed_[q].x).squaredNorm() < reach * reach;
          }
        list.insert(list.end(), near.begin(), near.begin() + static_cast<std::ptrdiff_t>(nn));
        pair_count_[p] = static_cast<std::uint32_t>(nn);
      }
    });
    pair_start_.resize(ns + 1);
    for (std::size_t p = 0; p < ns; ++p) pair_start_[p + 1] = pair_start_[p] + pair_count_[p];
    pair_q_.clear();
    pair_q_.reserve(pair_start_[ns]);
    for (const auto& list : pair_blocks_) pair_q_.insert(pair_q_.end(), list.begin(), list.end());
    return true;
  }

  void build_large_list() {
    large_start_.assign(1, 0);
    large_j_.clear();
    for (std::size_t k = 0; k < large_.size(); ++k) {
      const Primitive& L = prim_[large_[k]];
      const Vec3& lc = x_[large_[k]];
      for (int j : small_) {
        const double reach = L.bound + prim_[j].bound + skin_;
        if ((lc - x_[j]).squaredNorm() < reach * reach) large_j_.push_back(j);
      }
      for (std::size_t l = k + 1; l < large_.size(); ++l) large_j_.push_back(large_[l]);
      large_start_.push_back(static_cast<std::uint32_t>(large_j_.size()));
    }
  }

  void build_mesh_list() {
    const std::size_t n = prim_.size();
    cand_start_.assign(n + 1, 0);
    cand_.clear();
    if (parts_.empty()) return;
    // Found block by block (the BVH walks are most of a rebuild), joined in body order.
    const std::size_t nb = block_count(n, kBodiesPerBlock);
    std::vector<std::vector<Candidate>> found(nb);
    std::vector<std::uint32_t> count(n, 0);
    for_blocks(n, kBodiesPerBlock, threads_, [&](std::size_t k, std::size_t i0, std::size_t i1) {
      TriangleList list;
      for (std::size_t i = i0; i < i1; ++i) {
        const Vec3& c = xm_[i];
        const double reach = prim_[i].bound + skin_;
        const btVector3 lo(c.x() - reach, c.y() - reach, c.z() - reach);
        const btVector3 hi(c.x() + reach, c.y() + reach, c.z() + reach);
        for (std::size_t p = 0; p < parts_.size(); ++p) {
          if (!parts_[p].may_touch(c, reach)) continue;
          list.found.clear();
          parts_[p].bvh->shape()->processAllTriangles(&list, lo, hi);
          // Boxes overlap for far more triangles than come near (a CAD end wall's slivers
          // from the axis have boxes as large as the wall): keep those truly within reach.
          for (int t : list.found) {
            const auto& v = parts_[p].triangles[t];
            if ((closest_point_on_triangle(c, v[0], v[1], v[2]) - c).squaredNorm() >= reach * reach) continue;
            found[k].push_back(Candidate{static_cast<int>(p), t});
            ++count[i];
          }
        }
      }
    });
    for (std::size_t i = 0; i < n; ++i) cand_start_[i + 1] = cand_start_[i] + count[i];
    cand_.reserve(cand_start_[n]);
    for (const auto& f : found) cand_.insert(cand_.end(), f.begin(), f.end());
  }

  template <class Out>
  void pairs(std::size_t p0, std::size_t p1, std::vector<Out>& out) const {
    if (has_cylinders_) {
      for (std::size_t p = p0; p < p1; ++p)
        for (std::uint32_t k = pair_start_[p]; k < pair_start_[p + 1]; ++k) touch(packed_[p], packed_[pair_q_[k]], out);
      return;
    }
    // Spheres: which of a body's listed pairs touch is found first without a branch (about
    // half of them do, at random, and a mispredicted branch costs more than the test), then
    // touch makes the contacts of those, in list order.
    constexpr std::uint32_t kChunk = 32;
    std::uint32_t hit[kChunk];
    for (std::size_t p = p0; p < p1; ++p) {
      const Packed& P = packed_[p];
      for (std::uint32_t k0 = pair_start_[p], k1 = pair_start_[p + 1]; k0 < k1; k0 += kChunk) {
        const std::uint32_t ke = std::min(k1, k0 + kChunk);
        std::uint32_t nh = 0;
        for (std::uint32_t k = k0; k < ke; ++k) {
          const Packed& Q = packed_[pair_q_[k]];
          const double d2 = (P.x - Q.x).squaredNorm(), rr = P.r + Q.r;  // touch's own test, the same bits
          hit[nh] = k;
          nh += (d2 < rr * rr) & (d2 != 0);
        }
        for (std::uint32_t h = 0; h < nh; ++h) touch(P, packed_[pair_q_[hit[h]]], out);
      }
    }
  }

  void large_pairs(std::vector<RawContact>& out) const {
    for (std::size_t k = 0; k < large_.size(); ++k)
      for (std::uint32_t l = large_start_[k]; l < large_start_[k + 1]; ++l) touch_general(large_[k], large_j_[l], out);
  }

  // Each body against its candidate triangles, part by part (a pair's points stay together).
  void mesh_pairs(std::size_t i0, std::size_t i1, std::vector<RawContact>& out) const {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::uint32_t k0 = cand_start_[i], k1 = cand_start_[i + 1];
      if (k0 == k1) continue;
      const Primitive& pr = prim_[i];
      const Vec3& c = xm_[i];
      const Vec3 axis = pr.cylinder ? rot_.to_mill(pr.axis) : Vec3::UnitZ();
      for (std::uint32_t k = k0; k < k1; ++k) {
        const LinerPart& part = parts_[cand_[k].part];
        const int t = cand_[k].tri;
        const int a = static_cast<int>(i), b = -1 - cand_[k].part;
        const std::array<Vec3, 3>& tri = part.triangles[t];
        const Vec3& n = part.bvh->normals()[t];
        if (!pr.cylinder) {
          // Most candidates are within the skin, not touching, or face away: the plane's
          // distance rules them out before the closest point is sought. The margin, far
          // above the rounding of a normal (even a sliver's) and far below any overlap,
          // leaves every decision the closest point would make to it.
          const Vec3 u = c - tri[0];
          const double side = u.dot(n), margin = 1e-7 * (u.cwiseAbs().sum() + pr.r);
          if (side <= -margin || side >= pr.r + margin) continue;
          sphere_triangle(c, pr.r, a, b, tri, n, rot_, out);
          continue;
        }
        cylinder_triangle(c, axis, pr.h, pr.r, tri[0], tri[1], tri[2], n, [&](const Contact2& q) {
          out.push_back(RawContact{a, b, rot_.to_world(q.point), rot_.to_world(q.normal), q.depth});
        });
        for (const ConvexEdge& e : part.edges[t]) {
          Contact2 q;
          if (cylinder_edge(c, axis, pr.h, pr.r, e.e0, e.e1, e.na, e.nb, q))
            out.push_back(RawContact{a, b, rot_.to_world(q.point), rot_.to_world(q.normal), q.depth});
        }
      }
    }
  }

  int threads_ = 1;
  std::vector<LinerPart> parts_;
  double cell_ = 0, skin_ = 0;
  bool has_cylinders_ = false;
  std::vector<int> small_, large_;
  std::vector<Primitive> prim_;
  std::vector<Vec3> axis_p_;
  Rot rot_;
  const Vec3* x_ = nullptr;  // this step's world positions: the state's own
  // The list and where each body was when it was built (world and mill frame).
  bool built_ = false;
  std::uint64_t builds_ = 0;
  std::vector<Vec3> x_built_, xm_built_, xm_;
  std::vector<std::size_t> start_, fill_, cell_of_;
  std::vector<int> order_;                         // cell order at the build -> body
  std::vector<Packed> packed_;                     // this step's positions, in that order
  std::vector<std::uint32_t> pair_start_, pair_q_;  // per packed body, the later ones near it
  std::vector<std::uint32_t> large_start_;
  std::vector<int> large_j_;
  std::vector<std::uint32_t> cand_start_;          // per body, its candidate triangles
  std::vector<Candidate> cand_;
  std::vector<DetectedBlock> blocks_;           // detect()'s scratch
  std::vector<char> moved_;
  std::vector<std::size_t> slot_cell_;             // list build scratch: each packed body's cell,
  std::vector<std::uint32_t> pair_count_;          // its pair count, each block's pairs
  std::vector<std::vector<std::uint32_t>> pair_blocks_;
};

}  // namespace

std::unique_ptr<CollisionDetector> make_analytic_detector(const MillModel& m) {
  return std::make_unique<AnalyticDetector>(m);
}

std::unique_ptr<CollisionDetector> make_detector(const MillModel& m) {
  return m.backend == CollisionBackend::Analytic ? make_analytic_detector(m) : make_bullet_detector(m);
}

}  // namespace millsim
