// Eight balls' packed update side by side (ball_lanes.hpp). Each line is the Bullet 3.24
// operation it replaces, double precision without SIMD (as Debian's bullet-float64 is
// built): btRigidBody::integrateVelocities, btTransformUtil::integrateTransform,
// btQuaternion::operator*, safeNormalize, btMatrix3x3::setRotation and getRotation;
// sums in their order (a + b + c is (a + b) + c). Every select picks between values
// computed on every lane. Built with -fno-math-errno and -fno-trapping-math (CMakeLists.txt)
// so that the loops vectorise; neither flag changes a value.
// BulletWorld.ThePackedBallUpdateIsBulletsToTheBit holds it to Bullet's own calls.
#include "dynamics/ball_lanes.hpp"

#include <cmath>

#include "core/lane_clones.hpp"

namespace millsim {

MILLSIM_LANE_CLONES void ball_lanes_velocities(BallLanes& __restrict b) {
  constexpr int W = BallLanes::W;
  const double dt = b.dt, half_pi = b.half_pi, eps = b.epsilon, amt = b.angular_threshold;
  for (int l = 0; l < W; ++l) {
    // integrateVelocities: v += F (1/m dt); w += (I_w^-1 M) dt
    const double s = b.im[l] * dt;
    const double vx = b.vx[l] + b.fx[l] * s, vy = b.vy[l] + b.fy[l] * s, vz = b.vz[l] + b.fz[l] * s;
    const double mx = b.i00[l] * b.tx[l] + b.i01[l] * b.ty[l] + b.i02[l] * b.tz[l];
    const double my = b.i10[l] * b.tx[l] + b.i11[l] * b.ty[l] + b.i12[l] * b.tz[l];
    const double mz = b.i20[l] * b.tx[l] + b.i21[l] * b.ty[l] + b.i22[l] * b.tz[l];
    double wx = b.wx[l] + mx * dt, wy = b.wy[l] + my * dt, wz = b.wz[l] + mz * dt;
    // the clamp at pi/2 a tick
    const double speed = std::sqrt(wx * wx + wy * wy + wz * wz);
    const double c = (half_pi / dt) / speed;
    const double cx = wx * c, cy = wy * c, cz = wz * c;
    const bool clamp = speed * dt > half_pi;
    wx = clamp ? cx : wx, wy = clamp ? cy : wy, wz = clamp ? cz : wz;
    b.vx[l] = vx, b.vy[l] = vy, b.vz[l] = vz, b.wx[l] = wx, b.wy[l] = wy, b.wz[l] = wz;
    // integrateTransform: x += v dt; the angle, limited to a quarter turn a tick
    b.px[l] = b.px[l] + vx * dt, b.py[l] = b.py[l] + vy * dt, b.pz[l] = b.pz[l] + vz * dt;
    const double angle2 = wx * wx + wy * wy + wz * wz;
    const double root = std::sqrt(angle2);
    double angle = angle2 > eps ? root : 0.0;
    const double limit = amt / dt;
    angle = angle * dt > amt ? limit : angle;
    b.angle[l] = angle;
    b.arg_sin[l] = 0.5 * angle * dt;
    b.arg_cos[l] = angle * dt * 0.5;
  }
}

MILLSIM_LANE_CLONES void ball_lanes_attitude(BallLanes& __restrict b) {
  constexpr int W = BallLanes::W;
  const double dt = b.dt, eps = b.epsilon;
  for (int l = 0; l < W; ++l) {
    const double angle = b.angle[l];
    // the half-angle's sine over the angle, by Taylor's series below 1e-3 rad/s
    const double taylor = 0.5 * dt - (dt * dt * dt) * (0.020833333333) * angle * angle;
    const double ratio = b.sin_v[l] / angle;
    const double k = angle < 0.001 ? taylor : ratio;
    const double ax = b.wx[l] * k, ay = b.wy[l] * k, az = b.wz[l] * k, aw = b.cos_v[l];
    // btQuaternion(axis, cos) * orn0
    const double ox = b.ox[l], oy = b.oy[l], oz = b.oz[l], ow = b.ow[l];
    double qx = aw * ox + ax * ow + ay * oz - az * oy;
    double qy = aw * oy + ay * ow + az * ox - ax * oz;
    double qz = aw * oz + az * ow + ax * oy - ay * ox;
    double qw = aw * ow - ax * ox - ay * oy - az * oz;
    // safeNormalize: q *= 1 / |q| where |q|^2 > epsilon
    const double l2 = qx * qx + qy * qy + qz * qz + qw * qw;
    const double inv = 1.0 / std::sqrt(l2);
    const double sx = qx * inv, sy = qy * inv, sz = qz * inv, sw = qw * inv;
    const bool norm = l2 > eps;
    qx = norm ? sx : qx, qy = norm ? sy : qy, qz = norm ? sz : qz, qw = norm ? sw : qw;
    const double d = qx * qx + qy * qy + qz * qz + qw * qw;
    b.qx[l] = qx, b.qy[l] = qy, b.qz[l] = qz, b.qw[l] = qw;
    b.ok[l] = d > eps ? 1.0 : 0.0;
    // setRotation: the basis of the turn
    const double s = 2.0 / d;
    const double xs = qx * s, ys = qy * s, zs = qz * s;
    const double wxs = qw * xs, wys = qw * ys, wzs = qw * zs;
    const double xx = qx * xs, xy = qx * ys, xz = qx * zs;
    const double yy = qy * ys, yz = qy * zs, zz = qz * zs;
    const double m00 = 1.0 - (yy + zz), m01 = xy - wzs, m02 = xz + wys;
    const double m10 = xy + wzs, m11 = 1.0 - (xx + zz), m12 = yz - wxs;
    const double m20 = xz - wys, m21 = yz + wxs, m22 = 1.0 - (xx + yy);
    // getRotation: by the trace where it is positive, else from the largest diagonal i
    const double trace = m00 + m11 + m22;
    const bool by_trace = trace > 0.0;
    // i = m00 < m11 ? (m11 < m22 ? 2 : 1) : (m00 < m22 ? 2 : 0), as masks
    const bool lt01 = m00 < m11, lt12 = m11 < m22, lt02 = m00 < m22;
    const bool i0 = !lt01 & !lt02, i1 = lt01 & !lt12;
    const double r0 = m00 - m11 - m22 + 1.0, r1 = m11 - m22 - m00 + 1.0, r2 = m22 - m00 - m11 + 1.0;
    const double rad = by_trace ? trace + 1.0 : i0 ? r0 : i1 ? r1 : r2;
    const double root = std::sqrt(rad);
    const double half = root * 0.5;
    const double t = 0.5 / root;
    const double d21 = (m21 - m12) * t, d02 = (m02 - m20) * t, d10 = (m10 - m01) * t;
    const double s10 = (m10 + m01) * t, s20 = (m20 + m02) * t, s21 = (m21 + m12) * t;
    b.nx[l] = by_trace ? d21 : i0 ? half : i1 ? s10 : s20;
    b.ny[l] = by_trace ? d02 : i0 ? s10 : i1 ? half : s21;
    b.nz[l] = by_trace ? d10 : i0 ? s20 : i1 ? s21 : half;
    b.nw[l] = by_trace ? half : i0 ? d21 : i1 ? d02 : d10;
  }
}

}  // namespace millsim
