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
  const Vec3 top1 = tops(a1, from, to), top2 = tops(a2, from, to);
  // The samples used: the pair's difference and the gyro at the same instant.
  std::vector<std::pair<Vec3, Vec3>> use;  // (f_2 - f_1, w_g)
  std::size_t j = 0;
  for (std::size_t k = 0; k < a1.t.size(); ++k) {
    const double t = a1.t[k];
    if (t < from || t > to || at_top(a1.v[k], top1) || at_top(a2.v[k], top2)) continue;
    while (j + 1 < g.t.size() && g.t[j + 1] < t) ++j;
    if (j + 1 >= g.t.size() || g.t[j] > t) continue;
    const Vec3 &w0 = g.v[j], &w1 = g.v[j + 1];
    if (w0.cwiseAbs().maxCoeff() >= gyro_top || w1.cwiseAbs().maxCoeff() >= gyro_top) continue;
    const double s = (t - g.t[j]) / (g.t[j + 1] - g.t[j]);
    use.emplace_back(a2.v[k] - a1.v[k], w0 + s * (w1 - w0));
  }
  out.samples = use.size();
  if (use.size() < kMinSamples) {
    out.error = "fewer than 100 samples with both sensors below their range";
    return out;
  }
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
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  for (const auto& [df, w] : use) {
    const double wd = w.dot(dh);
    const Eigen::Vector4d x(w.squaredNorm() - wd * wd, w.dot(e1), w.dot(e2), 1.0);
    A += x * x.transpose();
    r += x * df.dot(dh);
  }
  const Eigen::Vector4d beta = A.ldlt().solve(r);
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
