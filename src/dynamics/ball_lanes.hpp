#pragma once
// The balls' packed update (bullet_world.cpp, update_ball) for up to eight balls side by
// side: Bullet's operations on each lane, in Bullet's order, each branch of Bullet's a
// select, so every lane gives the bytes Bullet's own calls give (ball_lanes.cpp). The sine
// and cosine of the exponential map stay scalar libm calls between the two halves: a
// vector sine would not give libm's bits.
namespace millsim {

struct BallLanes {
  static constexpr int W = 8;
  double dt = 0, half_pi = 0, epsilon = 0, angular_threshold = 0;  // Bullet's constants
  // In: the applied force and torque as Bullet sums them, the state, 1/m, I_w^-1 (row by
  // row), the basis' quaternion (orn0). Out, in place: v, w, x.
  alignas(64) double fx[W], fy[W], fz[W], tx[W], ty[W], tz[W];
  alignas(64) double vx[W], vy[W], vz[W], wx[W], wy[W], wz[W], px[W], py[W], pz[W];
  alignas(64) double im[W], i00[W], i01[W], i02[W], i10[W], i11[W], i12[W], i20[W], i21[W], i22[W];
  alignas(64) double ox[W], oy[W], oz[W], ow[W];
  // Between the halves: the angle, the sine's and cosine's arguments, their values.
  alignas(64) double angle[W], arg_sin[W], arg_cos[W], sin_v[W], cos_v[W];
  // Out: the turned attitude (normalised) and its basis' quaternion, kept where ok != 0.
  alignas(64) double qx[W], qy[W], qz[W], qw[W], nx[W], ny[W], nz[W], nw[W], ok[W];
};

// integrateVelocities, the clamp, x += v dt and the exponential map's angle and arguments.
void ball_lanes_velocities(BallLanes& b);
// From the sine and cosine: the turn, safeNormalize, its basis and getRotation of it.
void ball_lanes_attitude(BallLanes& b);

}  // namespace millsim
