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

// The pair's parameters and dashpots of each lane.
struct Params {
  alignas(64) double kn[W], kt[W], mu[W], cn[W], ct[W];
};

// The lanes, for the machine's widest vectors (core/lane_clones.hpp). Every select
// picks between values computed on every lane: the compiler may not move arithmetic
// into one arm (it could raise a floating-point flag).
MILLSIM_LANE_CLONES void lanes(const FusedIn& __restrict i, const Params& __restrict q, FusedOut& __restrict o,
                               bool no_tension) {
  for (int l = 0; l < W; ++l) {
    // normal_linear.cpp
    const double fn_raw = q.kn[l] * i.delta[l] - q.cn[l] * i.vn[l];
    const double fnl = no_tension & (fn_raw < 0) ? 0.0 : fn_raw;
    o.fn[l] = fnl;
    o.e_n[l] = 0.5 * q.kn[l] * i.delta[l] * i.delta[l];
    o.p_n[l] = -q.kn[l] * i.delta[l] * i.vn[l];
    o.d_n[l] = -(fnl - q.kn[l] * i.delta[l]) * i.vn[l];

    // tangential_history.cpp: the spring turned into this step's plane, length kept
    const double len2 = i.xix[l] * i.xix[l] + i.xiy[l] * i.xiy[l] + i.xiz[l] * i.xiz[l];
    const double len = std::sqrt(len2);
    const double dot = i.xix[l] * i.nx[l] + i.xiy[l] * i.ny[l] + i.xiz[l] * i.nz[l];
    const double tx = i.xix[l] - dot * i.nx[l], ty = i.xiy[l] - dot * i.ny[l], tz = i.xiz[l] - dot * i.nz[l];
    const double l2 = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double s = len / l2;
    const double ux = tx * s, uy = ty * s, uz = tz * s;
    const bool keep = len == 0, turn = l2 > 0;
    const double rx = keep ? i.xix[l] : turn ? ux : 0.0;
    const double ry = keep ? i.xiy[l] : turn ? uy : 0.0;
    const double rz = keep ? i.xiz[l] : turn ? uz : 0.0;
    const double vx = i.vtx[l], vy = i.vty[l], vz = i.vtz[l];
    const double qx = rx + vx * i.dt[l], qy = ry + vy * i.dt[l], qz = rz + vz * i.dt[l];
    const double gx = -q.kt[l] * qx - q.ct[l] * vx;
    const double gy = -q.kt[l] * qy - q.ct[l] * vy;
    const double gz = -q.kt[l] * qz - q.ct[l] * vz;
    const double cap = q.mu[l] * std::abs(fnl);
    const double mag2 = gx * gx + gy * gy + gz * gz;
    const double mag = std::sqrt(mag2);
    const bool slide = !(mag2 < cap * cap * (1 - 0x1p-50)) & (mag > cap);  // kinematics.hpp, surely_within
    const double c = cap / mag;
    const double cx = gx * c, cy = gy * c, cz = gz * c;
    const bool scaled = mag > 0, stiff = q.kt[l] > 0;
    const double hx = slide ? (scaled ? cx : 0.0) : gx;
    const double hy = slide ? (scaled ? cy : 0.0) : gy;
    const double hz = slide ? (scaled ? cz : 0.0) : gz;
    const double jx = -hx / q.kt[l], jy = -hy / q.kt[l], jz = -hz / q.kt[l];
    const double ex = slide ? (stiff ? jx : 0.0) : qx;
    const double ey = slide ? (stiff ? jy : 0.0) : qy;
    const double ez = slide ? (stiff ? jz : 0.0) : qz;
    const double d_slip = q.kt[l] * (ex * (qx - ex) + ey * (qy - ey) + ez * (qz - ez)) / i.dt[l];
    const double d_dash = q.ct[l] * (vx * vx + vy * vy + vz * vz);
    o.d_t[l] = slide ? d_slip : d_dash;
    o.p_t[l] = q.kt[l] * (ex * (ex - rx) + ey * (ey - ry) + ez * (ez - rz)) / i.dt[l];
    o.lost_t[l] = 0.5 * q.kt[l] * (len2 - (rx * rx + ry * ry + rz * rz));
    o.e_t[l] = 0.5 * q.kt[l] * (ex * ex + ey * ey + ez * ez);
    o.xix[l] = ex, o.xiy[l] = ey, o.xiz[l] = ez;
    o.ftx[l] = hx, o.fty[l] = hy, o.ftz[l] = hz;
    o.sliding[l] = slide ? 1.0 : 0.0;

    // torque_standard.cpp: R x f_t on each body
    o.matx[l] = i.ray[l] * hz - i.raz[l] * hy;
    o.maty[l] = i.raz[l] * hx - i.rax[l] * hz;
    o.matz[l] = i.rax[l] * hy - i.ray[l] * hx;
    o.mbtx[l] = -(i.rby[l] * hz - i.rbz[l] * hy);
    o.mbty[l] = -(i.rbz[l] * hx - i.rbx[l] * hz);
    o.mbtz[l] = -(i.rbx[l] * hy - i.rby[l] * hx);

    // rolling "none": no moment, no books, its spring left as it came
    o.mrollx[l] = o.mrolly[l] = o.mrollz[l] = 0.0;
    o.e_r[l] = o.p_r[l] = o.d_r[l] = o.lost_r[l] = 0.0;
    o.mrx[l] = i.mrx[l], o.mry[l] = i.mry[l], o.mrz[l] = i.mrz[l];
  }
}

// Lanes [n, W) take lane 0's values: every lane then computes ordinary numbers.
void fill_idle_lanes(int n, FusedIn& in) {
  for (double* a : {in.nx, in.ny, in.nz, in.delta, in.vn, in.vtx, in.vty, in.vtz, in.rax, in.ray, in.raz, in.rbx,
                    in.rby, in.rbz, in.m_eff, in.dt, in.xix, in.xiy, in.xiz, in.mrx, in.mry, in.mrz})
    for (int l = n; l < W; ++l) a[l] = a[0];
  for (int l = n; l < W; ++l) in.p[l] = in.p[0];
}

class LinearHistoryStandardNone final : public FusedLaw {
 public:
  LinearHistoryStandardNone(bool no_tension, bool exact) : no_tension_(no_tension), exact_(exact) {}

  void apply_lanes(int n, FusedIn& in, FusedOut& out) const override {
    if (n < W) fill_idle_lanes(n, in);
    Params q;
    for (int l = 0; l < W; ++l) {
      const PairParams& pp = *in.p[l];
      q.kn[l] = pp.kn, q.kt[l] = pp.kt, q.mu[l] = pp.mu;
      // A charge of alike balls gives most lanes the last one's pair and mass: its
      // dashpots then, the same function of the same inputs.
      if (l > 0 && in.p[l] == in.p[l - 1] && in.m_eff[l] == in.m_eff[l - 1] && in.dt[l] == in.dt[l - 1]) {
        q.cn[l] = q.cn[l - 1];
        q.ct[l] = q.ct[l - 1];
        continue;
      }
      q.cn[l] = dashpot(pp.zeta_n, in.m_eff[l], pp.kn, in.dt[l], exact_);
      q.ct[l] = dashpot(pp.zeta_t, in.m_eff[l], pp.kt, in.dt[l], exact_);
    }
    lanes(in, q, out, no_tension_);
  }

 private:
  bool no_tension_, exact_;
};

// The same keys, read with the same defaults, as the sub-models it fuses.
const bool registered = register_model<FusedLaw>(fused_key("linear", "history", "standard", "none"), [](const ParamFn& param) {
  return std::make_unique<LinearHistoryStandardNone>(param("no_tension", 0.0) != 0.0, param("exact_damping", 1.0) != 0.0);
});

}  // namespace
}  // namespace millsim
