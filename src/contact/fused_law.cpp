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
  for (int l = 0; l < n; ++l) lane_record(o, l, f[l], h[l]);
}

}  // namespace millsim
