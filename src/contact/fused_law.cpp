// A fused kernel on per-contact records: the batch copied into its lanes and back,
// value for value, so a kernel's bits are the same by either door.
#include "contact/fused_law.hpp"

#include "contact/kinematics.hpp"

namespace millsim {

void FusedLaw::apply(int n, const PairParams* const* p, const ContactKinematics* k, ContactHistory* h,
                     ContactForces* f) const {
  FusedIn in;
  for (int l = 0; l < n; ++l) {
    const ContactKinematics& q = k[l];
    in.nx[l] = q.n.x(), in.ny[l] = q.n.y(), in.nz[l] = q.n.z();
    in.delta[l] = q.delta, in.vn[l] = q.vn, in.dt[l] = q.dt;
    in.vtx[l] = q.vt.x(), in.vty[l] = q.vt.y(), in.vtz[l] = q.vt.z();
    in.rax[l] = q.ra.x(), in.ray[l] = q.ra.y(), in.raz[l] = q.ra.z();
    in.rbx[l] = q.rb.x(), in.rby[l] = q.rb.y(), in.rbz[l] = q.rb.z();
    in.m_eff[l] = q.m_eff;
    in.xix[l] = h[l].xi.x(), in.xiy[l] = h[l].xi.y(), in.xiz[l] = h[l].xi.z();
    in.mrx[l] = h[l].mr.x(), in.mry[l] = h[l].mr.y(), in.mrz[l] = h[l].mr.z();
    in.p[l] = p[l];
  }
  FusedOut o;
  apply_lanes(n, in, o);
  for (int l = 0; l < n; ++l) {
    ContactForces& r = f[l];
    r.fn = o.fn[l], r.e_n = o.e_n[l], r.p_n = o.p_n[l], r.d_n = o.d_n[l];
    r.ft = Vec3(o.ftx[l], o.fty[l], o.ftz[l]);
    r.e_t = o.e_t[l], r.p_t = o.p_t[l], r.d_t = o.d_t[l], r.lost_t = o.lost_t[l];
    r.ma_t = Vec3(o.matx[l], o.maty[l], o.matz[l]);
    r.mb_t = Vec3(o.mbtx[l], o.mbty[l], o.mbtz[l]);
    r.m_roll = Vec3(o.mrollx[l], o.mrolly[l], o.mrollz[l]);
    r.e_r = o.e_r[l], r.p_r = o.p_r[l], r.d_r = o.d_r[l], r.lost_r = o.lost_r[l];
    r.sliding = o.sliding[l] != 0;
    h[l].xi = Vec3(o.xix[l], o.xiy[l], o.xiz[l]);
    h[l].mr = Vec3(o.mrx[l], o.mry[l], o.mrz[l]);
  }
}

}  // namespace millsim
