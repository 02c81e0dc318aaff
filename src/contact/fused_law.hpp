#pragma once
// A fused law: one composition of four named sub-models written out as a single kernel
// over a batch of contacts, registered under "normal/tangential/torque/rolling"
// (fused_key). Lane by lane it performs the sub-models' own floating-point operations
// in their order, so it gives their bits (tests/test_fused_law.cpp holds it to that);
// what it gains is that the batch's contacts go through the chain of roots and
// divisions side by side, with selects instead of the stick/slip branch, and the
// compiler sees the four models together. A law without one runs its sub-models
// contact by contact; a new sub-model needs no fused kernel.
#include <string>

#include "contact/submodels.hpp"

namespace millsim {

// A batch of contacts as a fused kernel reads it, one array per quantity (lanes side
// by side), and what it writes: the force stage fills these directly (no per-contact
// ContactKinematics or ContactForces between). The fields are ContactKinematics',
// ContactHistory's and ContactForces' of the same names; a kernel that needs more (a
// rolling law's w_rel, r_eff, mr) adds them here and where the force stage fills them.
struct FusedIn {
  static constexpr int W = 8;
  alignas(64) double nx[W], ny[W], nz[W], delta[W], vn[W], vtx[W], vty[W], vtz[W];
  alignas(64) double rax[W], ray[W], raz[W], rbx[W], rby[W], rbz[W];
  alignas(64) double m_eff[W], dt[W], xix[W], xiy[W], xiz[W];  // xi: the spring carried in
  alignas(64) double mrx[W], mry[W], mrz[W];                   // mr: the rolling spring carried in
  const PairParams* p[W];
};
struct FusedOut {
  static constexpr int W = FusedIn::W;
  alignas(64) double fn[W], e_n[W], p_n[W], d_n[W];
  alignas(64) double ftx[W], fty[W], ftz[W], e_t[W], p_t[W], d_t[W], lost_t[W];
  alignas(64) double xix[W], xiy[W], xiz[W];  // the spring carried out
  alignas(64) double matx[W], maty[W], matz[W], mbtx[W], mbty[W], mbtz[W];
  alignas(64) double mrollx[W], mrolly[W], mrollz[W], e_r[W], p_r[W], d_r[W], lost_r[W];
  alignas(64) double mrx[W], mry[W], mrz[W];  // the rolling spring carried out (in, if the law has none)
  alignas(64) double sliding[W];              // 1 or 0
};

// Lane l of a kernel's output as the per-contact records the sub-models fill.
inline void lane_record(const FusedOut& o, int l, ContactForces& r, ContactHistory& h) {
  r.fn = o.fn[l], r.e_n = o.e_n[l], r.p_n = o.p_n[l], r.d_n = o.d_n[l];
  r.ft = Vec3(o.ftx[l], o.fty[l], o.ftz[l]);
  r.e_t = o.e_t[l], r.p_t = o.p_t[l], r.d_t = o.d_t[l], r.lost_t = o.lost_t[l];
  r.ma_t = Vec3(o.matx[l], o.maty[l], o.matz[l]);
  r.mb_t = Vec3(o.mbtx[l], o.mbty[l], o.mbtz[l]);
  r.m_roll = Vec3(o.mrollx[l], o.mrolly[l], o.mrollz[l]);
  r.e_r = o.e_r[l], r.p_r = o.p_r[l], r.d_r = o.d_r[l], r.lost_r = o.lost_r[l];
  r.sliding = o.sliding[l] != 0;
  h.xi = Vec3(o.xix[l], o.xiy[l], o.xiz[l]);
  h.mr = Vec3(o.mrx[l], o.mry[l], o.mrz[l]);
}

struct FusedLaw {
  static constexpr int kBatch = FusedIn::W;  // contacts per call at most
  virtual ~FusedLaw() = default;
  // n <= kBatch contacts: lanes [0, n) of in hold them (the kernel fills the others);
  // every field of lanes [0, n) of out is set.
  virtual void apply_lanes(int n, FusedIn& in, FusedOut& out) const = 0;
  // The same on per-contact records (the law's tests; ContactLaw::evaluate_batch):
  // p[i], k[i] in; h[i] updated; every field of f[i] set.
  void apply(int n, const PairParams* const* p, const ContactKinematics* k, ContactHistory* h,
             ContactForces* f) const;
};

inline std::string fused_key(const std::string& normal, const std::string& tangential, const std::string& torque,
                             const std::string& rolling) {
  return normal + "/" + tangential + "/" + torque + "/" + rolling;
}

}  // namespace millsim
