// The default composition (normal "linear", tangential "history", torque "standard",
// rolling "none") as one kernel over a batch of contacts; the equations are those of
// normal_linear.cpp, tangential_history.cpp and torque_standard.cpp (docs/equations.md).
// Each lane performs their operations in their order (Eigen's dot and squared norm
// add left to right), and each branch of theirs is a select between values computed
// on every lane, so the bits are theirs (tests/test_fused_law.cpp). The lanes are
// loops over plain arrays that the compiler turns into vector instructions: the roots
// and divisions of eight contacts proceed together, and no lane waits on a
// mispredicted stick/slip branch. This file is built with -fno-math-errno and
// -fno-trapping-math (CMakeLists.txt) so that the roots and the selects vectorise; the
// flags concern errno and the floating-point exception flags, not any value.
#include <cmath>

#include "contact/dashpot.hpp"
#include "contact/fused_law.hpp"
#include "contact/registry.hpp"
#include "core/lane_clones.hpp"

namespace millsim {
namespace {

constexpr int W = FusedLaw::kBatch;

// The batch's inputs and outputs, one array per quantity (lanes side by side).
struct In {
  alignas(64) double nx[W], ny[W], nz[W], de[W], vn[W], vx[W], vy[W], vz[W];
  alignas(64) double ax[W], ay[W], az[W], bx[W], by[W], bz[W];
  alignas(64) double kn[W], kt[W], mu[W], cn[W], ct[W], dt[W], xx[W], xy[W], xz[W];
};
struct Out {
  alignas(64) double fn[W], en[W], pn[W], dn[W];
  alignas(64) double fx[W], fy[W], fz[W], sx[W], sy[W], sz[W], et[W], pt[W], dtt[W], lt[W];
  alignas(64) double max[W], may[W], maz[W], mbx[W], mby[W], mbz[W];
  alignas(64) double sliding[W];
};

// The lanes, for the machine's widest vectors (core/lane_clones.hpp). Every select
// picks between values computed on every lane: the compiler may not move arithmetic
// into one arm (it could raise a floating-point flag).
MILLSIM_LANE_CLONES void lanes(const In& __restrict i, Out& __restrict o, bool no_tension) {
  for (int l = 0; l < W; ++l) {
    // normal_linear.cpp
    const double fn_raw = i.kn[l] * i.de[l] - i.cn[l] * i.vn[l];
    const double fnl = no_tension & (fn_raw < 0) ? 0.0 : fn_raw;
    o.fn[l] = fnl;
    o.en[l] = 0.5 * i.kn[l] * i.de[l] * i.de[l];
    o.pn[l] = -i.kn[l] * i.de[l] * i.vn[l];
    o.dn[l] = -(fnl - i.kn[l] * i.de[l]) * i.vn[l];

    // tangential_history.cpp: the spring turned into this step's plane, length kept
    const double len2 = i.xx[l] * i.xx[l] + i.xy[l] * i.xy[l] + i.xz[l] * i.xz[l];
    const double len = std::sqrt(len2);
    const double dot = i.xx[l] * i.nx[l] + i.xy[l] * i.ny[l] + i.xz[l] * i.nz[l];
    const double tx = i.xx[l] - dot * i.nx[l], ty = i.xy[l] - dot * i.ny[l], tz = i.xz[l] - dot * i.nz[l];
    const double l2 = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double s = len / l2;
    const double ux = tx * s, uy = ty * s, uz = tz * s;
    const bool keep = len == 0, turn = l2 > 0;
    const double rx = keep ? i.xx[l] : turn ? ux : 0.0;
    const double ry = keep ? i.xy[l] : turn ? uy : 0.0;
    const double rz = keep ? i.xz[l] : turn ? uz : 0.0;
    const double qx = rx + i.vx[l] * i.dt[l], qy = ry + i.vy[l] * i.dt[l], qz = rz + i.vz[l] * i.dt[l];
    const double gx = -i.kt[l] * qx - i.ct[l] * i.vx[l];
    const double gy = -i.kt[l] * qy - i.ct[l] * i.vy[l];
    const double gz = -i.kt[l] * qz - i.ct[l] * i.vz[l];
    const double cap = i.mu[l] * std::abs(fnl);
    const double mag2 = gx * gx + gy * gy + gz * gz;
    const double mag = std::sqrt(mag2);
    const bool slide = !(mag2 < cap * cap * (1 - 0x1p-50)) & (mag > cap);  // kinematics.hpp, surely_within
    const double c = cap / mag;
    const double cx = gx * c, cy = gy * c, cz = gz * c;
    const bool scaled = mag > 0, stiff = i.kt[l] > 0;
    const double hx = slide ? (scaled ? cx : 0.0) : gx;
    const double hy = slide ? (scaled ? cy : 0.0) : gy;
    const double hz = slide ? (scaled ? cz : 0.0) : gz;
    const double jx = -hx / i.kt[l], jy = -hy / i.kt[l], jz = -hz / i.kt[l];
    const double ex = slide ? (stiff ? jx : 0.0) : qx;
    const double ey = slide ? (stiff ? jy : 0.0) : qy;
    const double ez = slide ? (stiff ? jz : 0.0) : qz;
    const double d_slip = i.kt[l] * (ex * (qx - ex) + ey * (qy - ey) + ez * (qz - ez)) / i.dt[l];
    const double d_dash = i.ct[l] * (i.vx[l] * i.vx[l] + i.vy[l] * i.vy[l] + i.vz[l] * i.vz[l]);
    o.dtt[l] = slide ? d_slip : d_dash;
    o.pt[l] = i.kt[l] * (ex * (ex - rx) + ey * (ey - ry) + ez * (ez - rz)) / i.dt[l];
    o.lt[l] = 0.5 * i.kt[l] * (len2 - (rx * rx + ry * ry + rz * rz));
    o.et[l] = 0.5 * i.kt[l] * (ex * ex + ey * ey + ez * ez);
    o.sx[l] = ex, o.sy[l] = ey, o.sz[l] = ez;
    o.fx[l] = hx, o.fy[l] = hy, o.fz[l] = hz;
    o.sliding[l] = slide ? 1.0 : 0.0;

    // torque_standard.cpp: R x f_t on each body
    o.max[l] = i.ay[l] * hz - i.az[l] * hy;
    o.may[l] = i.az[l] * hx - i.ax[l] * hz;
    o.maz[l] = i.ax[l] * hy - i.ay[l] * hx;
    o.mbx[l] = -(i.by[l] * hz - i.bz[l] * hy);
    o.mby[l] = -(i.bz[l] * hx - i.bx[l] * hz);
    o.mbz[l] = -(i.bx[l] * hy - i.by[l] * hx);
  }
}

class LinearHistoryStandardNone final : public FusedLaw {
 public:
  LinearHistoryStandardNone(bool no_tension, bool exact) : no_tension_(no_tension), exact_(exact) {}

  void apply(int n, const PairParams* const* p, const ContactKinematics* k, ContactHistory* h,
             ContactForces* f) const override {
    In in;
    // Lanes past n repeat lane 0: every lane then computes ordinary numbers.
    for (int l = 0; l < W; ++l) {
      const int j = l < n ? l : 0;
      const ContactKinematics& q = k[j];
      const PairParams& pp = *p[j];
      in.nx[l] = q.n.x(), in.ny[l] = q.n.y(), in.nz[l] = q.n.z();
      in.de[l] = q.delta, in.vn[l] = q.vn, in.dt[l] = q.dt;
      in.vx[l] = q.vt.x(), in.vy[l] = q.vt.y(), in.vz[l] = q.vt.z();
      in.ax[l] = q.ra.x(), in.ay[l] = q.ra.y(), in.az[l] = q.ra.z();
      in.bx[l] = q.rb.x(), in.by[l] = q.rb.y(), in.bz[l] = q.rb.z();
      in.kn[l] = pp.kn, in.kt[l] = pp.kt, in.mu[l] = pp.mu;
      in.cn[l] = dashpot(pp.zeta_n, q.m_eff, pp.kn, q.dt, exact_);
      in.ct[l] = dashpot(pp.zeta_t, q.m_eff, pp.kt, q.dt, exact_);
      in.xx[l] = h[j].xi.x(), in.xy[l] = h[j].xi.y(), in.xz[l] = h[j].xi.z();
    }
    Out o;
    lanes(in, o, no_tension_);
    for (int l = 0; l < n; ++l) {
      ContactForces& r = f[l];
      r.fn = o.fn[l], r.e_n = o.en[l], r.p_n = o.pn[l], r.d_n = o.dn[l];
      r.ft = Vec3(o.fx[l], o.fy[l], o.fz[l]);
      r.sliding = o.sliding[l] != 0;
      r.d_t = o.dtt[l], r.p_t = o.pt[l], r.lost_t = o.lt[l], r.e_t = o.et[l];
      r.ma_t = Vec3(o.max[l], o.may[l], o.maz[l]);
      r.mb_t = Vec3(o.mbx[l], o.mby[l], o.mbz[l]);
      h[l].xi = Vec3(o.sx[l], o.sy[l], o.sz[l]);
      r.m_roll = Vec3::Zero();  // rolling "none"
      r.e_r = r.p_r = r.d_r = r.lost_r = 0;
    }
  }
  bool reads_rolling_terms() const override { return false; }

 private:
  bool no_tension_, exact_;
};

// The same keys, read with the same defaults, as the sub-models it fuses.
const bool registered = register_model<FusedLaw>(fused_key("linear", "history", "standard", "none"), [](const ParamFn& param) {
  return std::make_unique<LinearHistoryStandardNone>(param("no_tension", 0.0) != 0.0, param("exact_damping", 1.0) != 0.0);
});

}  // namespace
}  // namespace millsim
