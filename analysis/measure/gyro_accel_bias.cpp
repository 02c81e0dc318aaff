#include "measure/gyro_accel_bias.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "measure/gyro_clip.hpp"

namespace millsim::measure {

namespace {

// Enough samples that the four-term fit is over-determined many times; a lab record
// has hundreds of thousands.
constexpr std::size_t kMinSamples = 100;
// An axis within 10 degrees of perpendicular to d carries its own bias component.
const double kAcrossCos = std::sin(10 * M_PI / 180);

// Per axis, the largest |reading| of a sensor over the window: a clipped sensor sits there.
Vec3 tops(const TimeSeries3& s, double from, double to) {
  Vec3 top = Vec3::Zero();
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= from && s.t[k] <= to) top = top.cwiseMax(s.v[k].cwiseAbs());
  return top;
}

bool at_top(const Vec3& v, const Vec3& top) {
  for (int a = 0; a < 3; ++a)
    if (top[a] > 0 && std::abs(v[a]) >= top[a] * (1 - clip_rule::kAtRangeRel)) return true;
  return false;
}

// The gyro's white noise sd (the largest over its axes), from the second difference
// n_k = w_k - (w_{k-1} + w_{k+1}) / 2, whose sd is sqrt(3/2) sigma for a white noise on a
// motion smooth over 2 ms; a median absolute deviation, so impacts do not count.
double white_noise_sd(const TimeSeries3& g, double from, double to) {
  double worst = 0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> d;
    for (std::size_t k = 1; k + 1 < g.t.size(); ++k)
      if (g.t[k - 1] >= from && g.t[k + 1] <= to) d.push_back(std::abs(g.v[k][a] - 0.5 * (g.v[k - 1][a] + g.v[k + 1][a])));
    if (d.empty()) continue;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    worst = std::max(worst, 1.4826 * d[d.size() / 2] / std::sqrt(1.5));
  }
  return worst;
}

}  // namespace

GyroAccelBias gyro_accel_bias(const BodySeries& b, double from, double to) {
  GyroAccelBias out;
  if (!b.accel_1 || !b.accel_2) {
    out.error = "no accelerometers";
    return out;
  }
  if (!b.accel_offsets) {
    out.error = "the accelerometers' offsets are not known (a lab's meta.toml accel_offsets)";
    return out;
  }
  const TimeSeries3 &a1 = *b.accel_1, &a2 = *b.accel_2, &g = b.gyro;
  if (a1.t.size() != a2.t.size() || g.t.size() < 2) {
    out.error = "the accelerometers' series differ in length, or no gyro";
    return out;
  }
  const GyroClip clip = gyro_clip(b, from, to);
  const double gyro_top = clip.range ? *clip.range * (1 - clip_rule::kAtRangeRel) : INFINITY;
  // Near the range a sample survives only if its noise pulls it back below, so the
  // noise of the samples kept there is not zero-mean and reads as a bias. The samples
  // are therefore chosen by their neighbours (the instrument), 4 noise sd inside the
  // range: their noise is independent of the sample's, and the sample itself then
  // clips only beyond 4 sd.
  const double keep_below = gyro_top - 4 * white_noise_sd(g, from, to);
  const Vec3 top1 = tops(a1, from, to), top2 = tops(a2, from, to);
  const Vec3 dh = ((*b.accel_offsets)[1] - (*b.accel_offsets)[0]).normalized();
  out.d_hat = dh;
  out.offsets_baseline = ((*b.accel_offsets)[1] - (*b.accel_offsets)[0]).norm();
  // Across d: the body axes where d lies along one (the bias then has body-axis
  // components), else any orthonormal pair.
  int along = -1;
  for (int a = 0; a < 3; ++a)
    if (std::abs(dh[a]) >= std::cos(10 * M_PI / 180)) along = a;
  Vec3 e1, e2;
  if (along >= 0) {
    e1 = Vec3::Unit((along + 1) % 3);
    e2 = Vec3::Unit((along + 2) % 3);
  } else {
    e1 = (std::abs(dh.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(dh).normalized();
    e2 = dh.cross(e1);
  }
  // Instrumental variables: the gyro's noise is in u and in w_g alike, and correlated
  // between them (u holds 2 w . n), so plain least squares reads noise as a bias (-0.02
  // rad/s at 0.5 rad/s of noise on lab-2d). The regressors rebuilt from the gyro's two
  // neighbouring samples carry the same motion (it changes little in 2 ms) and noise
  // independent of the sample's own, which makes the estimate consistent for a white noise.
  auto regressors = [&](const Vec3& w) {
    const double wd = w.dot(dh);
    return Eigen::Vector4d(w.squaredNorm() - wd * wd, w.dot(e1), w.dot(e2), 1.0);
  };
  // Every sample used adds its pair's difference, the gyro at the same instant and the
  // gyro's neighbours on both sides (the instrument) to the normal equations.
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  std::size_t j = 0;
  for (std::size_t k = 0; k < a1.t.size(); ++k) {
    const double t = a1.t[k];
    if (t < from || t > to || at_top(a1.v[k], top1) || at_top(a2.v[k], top2)) continue;
    while (j + 1 < g.t.size() && g.t[j + 1] < t) ++j;
    if (j < 1 || j + 2 >= g.t.size() || g.t[j] > t) continue;
    const Vec3 &w0 = g.v[j], &w1 = g.v[j + 1], &wl = g.v[j - 1], &wr = g.v[j + 2];
    if (std::max(wl.cwiseAbs().maxCoeff(), wr.cwiseAbs().maxCoeff()) >= keep_below) continue;
    if (std::max(w0.cwiseAbs().maxCoeff(), w1.cwiseAbs().maxCoeff()) >= gyro_top) continue;
    const double s = (t - g.t[j]) / (g.t[j + 1] - g.t[j]);
    const Eigen::Vector4d z = regressors(0.5 * (wl + wr));
    A += z * regressors(w0 + s * (w1 - w0)).transpose();
    r += z * (a2.v[k] - a1.v[k]).dot(dh);
    ++out.samples;
  }
  if (out.samples < kMinSamples) {
    out.error = "fewer than 100 samples with both sensors below their range";
    return out;
  }
  const Eigen::Vector4d beta = A.partialPivLu().solve(r);
  if (!(beta[0] < 0)) {
    out.error = "the pair's reading does not fall with the spin's square: not two sensors on one rigid body";
    return out;
  }
  out.baseline = -beta[0];
  const Vec3 bias = -(beta[1] * e1 + beta[2] * e2) / (2 * beta[0]);
  for (int a = 0; a < 3; ++a)
    if (std::abs(dh[a]) <= kAcrossCos) out.bias[a] = bias[a];
  return out;
}

nlohmann::json to_json(const GyroAccelBias& g) {
  nlohmann::json j = {{"samples", g.samples}};
  if (!g.error.empty()) {
    j["error"] = g.error;
    return j;
  }
  j["baseline_direction"] = {g.d_hat.x(), g.d_hat.y(), g.d_hat.z()};
  j["baseline_m"] = g.baseline;
  j["offsets_baseline_m"] = g.offsets_baseline;
  nlohmann::json bias = nlohmann::json::array();
  for (const auto& v : g.bias) bias.push_back(v ? nlohmann::json(*v) : nlohmann::json(nullptr));
  j["bias_rad_s"] = bias;
  j["rule"] =
      "y = (f_2 - f_1) . d_hat fitted on |w_g|^2 - (w_g . d_hat)^2, w_g across d and 1, over samples below both "
      "sensors' ranges; bias per body axis across d (docs/measurands.md, The gyro's bias from the accelerometers)";
  return j;
}

}  // namespace millsim::measure
