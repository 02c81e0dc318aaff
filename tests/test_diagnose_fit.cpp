// The diagnosis's statistics on a synthetic library whose truth is known: six
// measurands with correlated seed noise, three effects with different signatures.
// An effect added to a lab record is found with its strength inside the interval;
// a record of the base scene says "no gap"; a gap no effect can make says "none of
// these"; the noise model recovers the seed covariance (docs/diagnosis.md).
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "diagnose/blind.hpp"
#include "diagnose/effects.hpp"
#include "diagnose/features.hpp"
#include "diagnose/fit.hpp"
#include "diagnose/report.hpp"

namespace millsim::test {
namespace {

using diagnose::Effect;
using diagnose::EffectsFile;
using diagnose::LibraryRun;

constexpr int F = 6;
const double kBase[F] = {3.0, 0.4, 0.2, 0.1, 0.08, 1.5};
const double kSd[F] = {0.05, 0.02, 0.1, 0.004, 0.004, 0.15};

// Each effect moves the measurands by its signature (in seed sd) times its axis x;
// "curved" bends (x^2). Measurand 5 (E_k.skewness) is moved by none of them.
const double kSig[3][F] = {{4, -3, 0, 1, 0, 0}, {0, 0, 3, 3, 2, 0}, {-2, 0, 0, 0, 4, 0}};

nlohmann::json as_measure(const std::vector<double>& v, double window = 50) {
  return {{"E_p", {{"mean", v[0]}, {"sd", v[1]}, {"skewness", v[2]}}},
          {"E_k", {{"mean", v[3]}, {"sd", v[4]}, {"skewness", v[5]}}},
          {"window_s", {0.0, window}}};
}

struct Synthetic {
  EffectsFile fx;
  std::mt19937_64 rng{7};
  std::normal_distribution<double> n01{0, 1};

  Synthetic() {
    fx.seeds = 2;
    fx.base_seeds = 8;
    fx.levels = 3;
    for (const char* name : {"linear_a", "linear_b", "curved"}) {
      Effect e;
      e.name = name;
      e.null_value = 0;
      e.lo = 0.2;
      e.hi = 1.0;
      e.sets = {"x={s}"};
      fx.effects.push_back(e);
    }
  }
  // One record: the base, the effects at their axes, correlated noise (measurands
  // 0 and 1 share half their noise) scaled by 1/sqrt(window ratio).
  std::vector<double> record(const std::vector<double>& x, double noise_scale = 1) {
    std::vector<double> v(F);
    const double shared = n01(rng);
    for (int j = 0; j < F; ++j) {
      double m = kBase[j];
      for (int e = 0; e < 3; ++e) m += kSig[e][j] * kSd[j] * (e == 2 ? x[e] * x[e] : x[e]);
      const double z = j < 2 ? std::sqrt(0.5) * shared + std::sqrt(0.5) * n01(rng) : n01(rng);
      v[j] = m + noise_scale * kSd[j] * z;
    }
    return v;
  }
  std::vector<LibraryRun> library() {
    std::vector<LibraryRun> runs;
    for (int s = 1; s <= fx.base_seeds; ++s) runs.push_back({{}, {}, s, "library", as_measure(record({0, 0, 0}))});
    for (int e = 0; e < 3; ++e)
      for (double st : diagnose::library_strengths(fx.effects[e], fx.levels))
        for (std::int64_t s : diagnose::setting_seeds(fx, {fx.effects[e].name}, {st})) {
          std::vector<double> x(3, 0.0);
          x[e] = st;
          runs.push_back({{fx.effects[e].name}, {st}, s, "library", as_measure(record(x))});
        }
    // A library run at a seed not its setting's (a stray, or another library's) is left out.
    runs.push_back({{"linear_a"}, {1.0}, 1, "library", as_measure(record({50, 0, 0}))});
    // A confirmation run and a lab at a library strength must not enter the model.
    runs.push_back({{"linear_a"}, {1.0}, 100001, "confirm", as_measure(record({50, 0, 0}))});
    runs.push_back({{}, {}, 1000000, "lab", as_measure(record({50, 0, 0}))});
    return runs;
  }
};

TEST(DiagnoseFit, NoiseModelRecoversTheSeedSpreadAndIgnoresForeignRuns) {
  Synthetic s;
  std::vector<LibraryRun> lib;
  // A bigger library than usual: the estimate's own scatter is then small.
  s.fx.base_seeds = 200;
  lib = s.library();
  const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
  EXPECT_EQ(g.runs.size(), 10u);  // base + 3 effects x 3 strengths; the confirmation and the lab left out
  EXPECT_EQ(g.runs[g.base].size(), 200u);
  const auto nm = diagnose::noise_model(g, {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"});
  EXPECT_EQ(nm.dof, 199 + 9);
  for (int j = 0; j < F; ++j) EXPECT_NEAR(nm.sd[j] / kSd[j], 1.0, 0.12) << j;
  // The shared half of measurands 0 and 1: correlation 0.5, shrunk towards 0 by
  // lambda; with 14 of 15 pairs truly uncorrelated, lambda = sum (1-r^2)^2/dof / sum r^2
  // is about 2 x 15 / 208 / (2 x (0.25 + 14 / 208)) = 0.23.
  const double r01 = nm.cov(0, 1) / (nm.sd[0] * nm.sd[1]);
  EXPECT_NEAR(r01 / (1 - nm.shrinkage), 0.5, 0.12);
  EXPECT_GT(nm.shrinkage, 0.1);
  EXPECT_LT(nm.shrinkage, 0.4);
  // 208 degrees of freedom for 6 measurands: held-out seeds' lengths barely inflated
  // (Wishart: dof / (dof - F - 1) = 1.035).
  EXPECT_EQ(nm.held_out, 200 + 18);
  EXPECT_GE(nm.calibration, 1.0);
  EXPECT_LT(nm.calibration, 1.15);
}

// A response the quadratic cannot follow (a step of 20 seed sd in E_k.sd between the
// first and second strengths) shows as lack of fit in that measurand only, of the
// step's order; a linear response shows none beyond its seed noise.
TEST(DiagnoseFit, AResponseTheQuadraticCannotFollowCarriesItsLackOfFit) {
  Synthetic s;
  s.fx.seeds = 4;
  auto lib = s.library();
  const double step = 20 * kSd[4];
  for (auto& r : lib)
    if (r.origin == "library" && !r.effects.empty() && r.effects[0] == "curved" && r.strengths[0] > 0.5)
      r.measure["E_k"]["sd"] = r.measure["E_k"]["sd"].get<double>() + step;
  const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
  const auto nm = diagnose::noise_model(g, {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"});
  const auto curved = diagnose::response(g, s.fx.effects[2], nm), linear = diagnose::response(g, s.fx.effects[0], nm);
  // Four settings (0, 0.2, 0.6, 1) and a quadratic: one degree of freedom. The step's
  // residuals are a few tenths of it.
  EXPECT_GT(std::sqrt(curved.discrepancy[4]), 0.1 * step);
  EXPECT_LT(std::sqrt(curved.discrepancy[4]), step);
  for (int j = 0; j < F; ++j) {
    if (j != 4) {
      EXPECT_LT(std::sqrt(curved.discrepancy[j]), 3 * kSd[j]) << j;
    }
    EXPECT_LT(std::sqrt(linear.discrepancy[j]), 3 * kSd[j]) << j;
  }
  EXPECT_DOUBLE_EQ(curved.d(0.0)[4], 0.0);
  EXPECT_DOUBLE_EQ(curved.d(1.0)[4], curved.discrepancy[4]);
}

TEST(DiagnoseFit, ASmallLibraryIsCalibratedByItsHeldOutSeeds) {
  // 16 degrees of freedom for 6 measurands: an estimated covariance over-states
  // Mahalanobis lengths by about 15 / 8 = 1.9 unshrunk; the shrinkage (about 0.4 here)
  // takes most of that away, and what is left is measured.
  double mean = 0;
  for (int t = 0; t < 20; ++t) {
    Synthetic s;
    s.rng.seed(900 + t);
    const auto lib = s.library();
    const auto nm = diagnose::noise_model(diagnose::library_groups(lib, s.fx),
                                          {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"});
    EXPECT_EQ(nm.dof, 16);
    mean += nm.calibration / 20;
  }
  EXPECT_GT(mean, 1.05);
  EXPECT_LT(mean, 2.2);
}

TEST(DiagnoseFit, AnAddedEffectIsFoundWithItsStrength) {
  int right = 0, held = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    Synthetic s;
    s.rng.seed(100 + t);
    const auto lib = s.library();
    const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
    const int e = t % 3;
    const double x = 0.7 + 0.3 * (t % 4) / 3.0;  // 0.7 .. 1.0 of the prior's span
    std::vector<double> xs(3, 0.0);
    xs[e] = x;
    const auto d = diagnose::diagnose(g, s.fx, as_measure(s.record(xs)), "synthetic");
    if (d.verdict == "effect" && d.best == s.fx.effects[e].name) {
      ++right;
      const auto& f = d.ranking.front();
      held += f.lo[0] <= x && x <= f.hi[0];
    }
  }
  // Shifts of 3.5 to 5 seed sd (Mahalanobis) at full strength, 1.5 (curved) to 3.5 at
  // the weakest, against a no-gap threshold of chi2_1 at 5 % / 3 = 5.7: most are found.
  EXPECT_GE(right, 32) << right << " of " << trials;
  EXPECT_GE(held, right * 85 / 100) << held << " of " << right;
}

TEST(DiagnoseFit, TheBaseSceneSaysNoGap) {
  int none = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    Synthetic s;
    s.rng.seed(500 + t);
    const auto lib = s.library();
    const auto d = diagnose::diagnose(diagnose::library_groups(lib, s.fx), s.fx, as_measure(s.record({0, 0, 0})), "synthetic");
    none += d.verdict == "no gap";
    EXPECT_EQ(d.ranking.size(), 4u);  // none and the three effects; no pairs without a need
  }
  EXPECT_GE(none, 36) << none << " of " << trials;
}

// An effect's quadratic pools the base runs with its own, so near its null its
// prediction is surer than the base's seed mean. That must not let it beat the base
// on a record of the base: a fit may not be credited with less noise than the base
// model's (h(x) is floored at 1 / base_seeds). A long record (window 10 x the
// library's) makes the library's noise the larger part, where this showed.
TEST(DiagnoseFit, AnEffectNearItsNullIsNoSurerThanTheBase) {
  Synthetic s;
  const auto lib = s.library();
  std::vector<double> mean(F, 0.0);
  int n = 0;
  for (const auto& r : lib)
    if (r.effects.empty() && r.origin == "library") {
      const auto f = diagnose::feature_map(r.measure);
      int j = 0;
      for (const char* k : {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"}) mean[j++] += f.at(k);
      ++n;
    }
  for (double& v : mean) v /= n;
  const auto d = diagnose::diagnose(diagnose::library_groups(lib, s.fx), s.fx, as_measure(mean, 500), "synthetic");
  ASSERT_EQ(d.ranking.front().label(), "none");
  double none_m2ll = NAN;
  for (const auto& f : d.ranking)
    if (f.effects.empty()) none_m2ll = f.m2ll;
  for (const auto& f : d.ranking) EXPECT_GE(f.m2ll, none_m2ll - 1e-9) << f.label();
  EXPECT_EQ(d.verdict, "no gap");
}

TEST(DiagnoseFit, AGapNoEffectCanMakeIsNoneOfThese) {
  Synthetic s;
  const auto lib = s.library();
  std::vector<double> v = s.record({0, 0, 0});
  v[5] += 8 * kSd[5];  // E_k.skewness: no effect moves it
  const auto d = diagnose::diagnose(diagnose::library_groups(lib, s.fx), s.fx, as_measure(v), "synthetic");
  EXPECT_EQ(d.verdict, "none of these");
  EXPECT_TRUE(d.pairs_tried);
  EXPECT_GT(d.ranking.size(), 4u);
  ASSERT_EQ(d.gaps.size(), 6u);
  EXPECT_TRUE(d.gaps[5].significant);
  // 8 sd over sqrt(1 + 1/8) for the base's own mean, give or take the draw and the
  // noise model's estimate (17 degrees of freedom).
  EXPECT_GT(d.gaps[5].z, 5);
  EXPECT_LT(d.gaps[5].z, 15);
}

// An effect is the file's: a strength inside its prior. A record whose shift lies
// between the null and the prior's near end (linear_a at a tenth of its axis, the
// prior starting at 0.2) gets no strength there: every fit and interval stays inside
// its prior, and the one at its end says so (fitted from the null, linear_a took
// strengths and intervals below 0.2 in most of these records).
TEST(DiagnoseFit, AStrengthIsFittedInsideItsPriorOnly) {
  for (int t = 0; t < 40; ++t) {
    Synthetic s;
    s.rng.seed(900 + t);
    const auto lib = s.library();
    const auto d = diagnose::diagnose(diagnose::library_groups(lib, s.fx), s.fx, as_measure(s.record({0.1, 0, 0}, 0.3), 500),
                                      "synthetic");
    for (const auto& f : d.ranking)
      for (std::size_t k = 0; k < f.effects.size(); ++k) {
        EXPECT_GE(f.strength[k], f.effects[k]->lo - 1e-12) << f.label();
        EXPECT_LE(f.strength[k], f.effects[k]->hi + 1e-12) << f.label();
        EXPECT_GE(f.lo[k], f.effects[k]->lo - 1e-12) << f.label();
      }
    if (t == 0) {
      const nlohmann::json j = diagnose::to_json(d);
      bool seen = false;
      for (const auto& r : j["ranking"])
        if (r["model"] == "linear_a") {
          seen = true;
          EXPECT_DOUBLE_EQ(r["strengths"][0]["value"].get<double>(), 0.2);
          EXPECT_TRUE(r["strengths"][0]["at_prior_edge"].get<bool>());
        }
      EXPECT_TRUE(seen);
    }
  }
}

TEST(DiagnoseFit, DetectabilityFollowsTheSignatures) {
  Synthetic s;
  const auto lib = s.library();
  const auto d = diagnose::diagnose(diagnose::library_groups(lib, s.fx), s.fx, as_measure(s.record({0, 0, 0})), "synthetic");
  // linear_a moves (4, -3, 0, 1, 0, 0) seed sd at full strength, measurands 0 and 1
  // correlated 0.5: Mahalanobis length about sqrt(50 / (1 + h(1))) ~ 6; it beats the
  // penalty chi2_1(1 - 0.05/3) = 5.7 from x ~ sqrt(5.7 (1 + h) / 50) ~ 0.4.
  const auto& a = d.detectability["linear_a"];
  EXPECT_GT(a["shift_at_prior_end"].get<double>(), 4);
  EXPECT_LT(a["shift_at_prior_end"].get<double>(), 8);
  EXPECT_GT(a["weakest_detectable"].get<double>(), 0.25);
  EXPECT_LT(a["weakest_detectable"].get<double>(), 0.6);
  // curved moves as x^2: detectable only further out than linear_a.
  EXPECT_GT(d.detectability["curved"]["weakest_detectable"].get<double>(), a["weakest_detectable"].get<double>());
}

TEST(DiagnoseFit, ALongerLabRecordIsLessNoisy) {
  Synthetic s;
  const auto lib = s.library();
  const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
  const auto nm = diagnose::noise_model(g, {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"});
  const auto lab = diagnose::lab_data(as_measure(s.record({0, 0, 0}), 200), "lab", nm, 50);
  for (int j = 0; j < F; ++j) EXPECT_NEAR(lab.cov(j, j), nm.cov(j, j) / 4, 1e-15);
  // A published table has no window: its own intervals stand.
  nlohmann::json table = {{"E_p", {{"mean", 3.0}, {"mean_ci95", {2.9, 3.1}}}}};
  const auto t = diagnose::lab_data(table, "table", nm, 50);
  ASSERT_EQ(t.names.size(), 1u);
  EXPECT_NEAR(std::sqrt(t.cov(0, 0)), 0.1 / 1.959964, 1e-9);
}

TEST(DiagnoseFit, TheSlowPartOfTheNoiseIsMeasuredOnLongRunsAndKeptInALongRecord) {
  Synthetic s;
  const auto lib = s.library();
  const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
  const std::vector<std::string> names = {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"};
  const auto nm = diagnose::noise_model(g, names);
  // Long runs of 4 pieces each: in E_p.mean 60 % of one piece's variance is common to
  // the whole run (a slow mode), in E_k.sd 30 %; the rest averages away piece by piece.
  const double share[F] = {0.6, 0, 0, 0, 0.3, 0};
  const int pieces = 4, runs = 4000;
  diagnose::SlowNoise slow;
  slow.pieces = pieces;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0, 1);
  for (int r = 0; r < runs; ++r) {
    std::map<std::string, double> m;
    for (int j = 0; j < F; ++j) {
      const double s1 = nm.cov(j, j), common = std::sqrt(share[j] * s1) * n01(rng);
      double sum = 0;
      for (int k = 0; k < pieces; ++k) sum += kBase[j] + common + std::sqrt((1 - share[j]) * s1) * n01(rng);
      m[names[j]] = sum / pieces;
    }
    slow.runs.push_back(m);
  }
  const Eigen::VectorXd b = diagnose::slow_variance(slow, nm);
  // var_long is known to about sqrt(2 / 4000) = 2 %; b = (var_long - S / 4) * 4 / 3.
  for (int j = 0; j < F; ++j) EXPECT_NEAR(b[j] / nm.cov(j, j), share[j], 0.05) << names[j];
  // A record of 4 library windows: S / 4 + (3 / 4) b on the diagonal, S / 4 off it.
  const auto lab = diagnose::lab_data(as_measure(s.record({0, 0, 0}), 200), "lab", nm, 50, &slow);
  for (int j = 0; j < F; ++j) {
    EXPECT_NEAR(lab.cov(j, j), nm.cov(j, j) / 4 + 0.75 * b[j], 1e-12 * nm.cov(j, j));
    EXPECT_EQ(lab.slow[j], b[j]);
  }
  EXPECT_EQ(lab.cov(0, 1), nm.cov(0, 1) / 4);
  // Fewer than three long runs say nothing: the window scaling alone.
  slow.runs.resize(2);
  EXPECT_TRUE(slow.empty());
  const auto plain = diagnose::lab_data(as_measure(s.record({0, 0, 0}), 200), "lab", nm, 50, &slow);
  for (int j = 0; j < F; ++j) EXPECT_EQ(plain.cov(j, j), nm.cov(j, j) / 4);
}

// Records as long as the lab's sit at a level of their own (here E_p.mean 4 seed sd
// above the library's base runs, as seeds far from the library's may): a lab record in
// pieces is set against the long runs' mean, so such a record of the base says "no gap",
// which against the short runs it would not.
TEST(DiagnoseFit, ALabInPiecesIsSetAgainstTheLongRunsLevel) {
  Synthetic s;
  const auto lib = s.library();
  const diagnose::Groups g = diagnose::library_groups(lib, s.fx);
  const std::vector<std::string> names = {"E_p.mean", "E_p.sd", "E_p.skewness", "E_k.mean", "E_k.sd", "E_k.skewness"};
  auto in_pieces = [&](std::vector<double> v) {
    v[0] += 4 * kSd[0];
    nlohmann::json m = as_measure(v, 200);
    nlohmann::json f = nlohmann::json::object();
    for (int j = 0; j < F; ++j) f[names[j]] = v[j];
    m["pieces"] = {{"count", 4}, {"length_s", 50.0}, {"from_s", 0.0}, {"features", f}};
    return m;
  };
  diagnose::SlowNoise slow;
  slow.pieces = 4;
  for (int r = 0; r < 16; ++r) {
    const nlohmann::json m = in_pieces(s.record({0, 0, 0}, 0.5));
    slow.runs.push_back(m["pieces"]["features"].get<std::map<std::string, double>>());
  }
  const nlohmann::json lab = in_pieces(s.record({0, 0, 0}, 0.5));
  const auto d = diagnose::diagnose(g, s.fx, lab, "lab", {}, &slow);
  EXPECT_EQ(d.verdict, "no gap");
  EXPECT_LT(std::abs(d.gaps[0].z), 3);
  EXPECT_NEAR(d.slow["measurands"]["E_p.mean"]["shift_to_long_reference"].get<double>(), 4 * kSd[0], 1.5 * kSd[0]);
  diagnose::DiagnoseOptions short_ref;
  short_ref.long_reference = false;
  const auto ds = diagnose::diagnose(g, s.fx, lab, "lab", short_ref, &slow);
  EXPECT_TRUE(ds.gaps[0].significant) << ds.gaps[0].z;
  EXPECT_GT(ds.gaps[0].z, 4);
}

TEST(DiagnoseEffects, AnEffectMayAskForMoreSeedsThanTheLibrary) {
  Synthetic s;
  s.fx.effects[1].seeds = 5;
  EXPECT_EQ(diagnose::setting_seeds(s.fx, {"linear_a"}, {0.6}).size(), 2u);
  const auto more = diagnose::setting_seeds(s.fx, {"linear_b"}, {0.6});
  ASSERT_EQ(more.size(), 5u);
  for (int k = 1; k < 5; ++k) EXPECT_EQ(more[k], more[0] + k);
  // Its first seeds are the ones it had with the library's two: a raised count adds runs.
  s.fx.effects[1].seeds = 0;
  const auto two = diagnose::setting_seeds(s.fx, {"linear_b"}, {0.6});
  EXPECT_EQ(two[0], more[0]);
  EXPECT_EQ(two[1], more[1]);
}

TEST(DiagnoseEffects, EverySettingHasSeedsOfItsOwn) {
  Synthetic s;
  std::set<std::int64_t> seen;
  for (std::int64_t k = 1; k <= s.fx.base_seeds; ++k) seen.insert(k);
  EXPECT_EQ(diagnose::setting_seeds(s.fx, {}, {}), (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 7, 8}));
  for (const auto& e : s.fx.effects)
    for (double st : diagnose::library_strengths(e, 3))
      for (std::int64_t k : diagnose::setting_seeds(s.fx, {e.name}, {st})) {
        EXPECT_GE(k, 1000);
        EXPECT_LT(k, 1000000);
        EXPECT_TRUE(seen.insert(k).second) << e.name << " " << st << " seed " << k;
      }
  // The same setting always gets the same seeds (a resumed or shared library finds its runs).
  EXPECT_EQ(diagnose::setting_seeds(s.fx, {"linear_a"}, {0.6}), diagnose::setting_seeds(s.fx, {"linear_a"}, {0.6}));
}

TEST(DiagnoseEffects, AxisAndStrengthsFollowTheScale) {
  Effect e;
  e.null_value = 1e4;
  e.lo = 2e4;
  e.hi = 5e4;
  e.log = true;
  EXPECT_NEAR(diagnose::axis(e, 1e4), 0, 1e-12);
  EXPECT_NEAR(diagnose::axis(e, 5e4), 1, 1e-12);
  EXPECT_NEAR(diagnose::axis(e, std::sqrt(5e8)), 0.5, 1e-12);
  EXPECT_NEAR(diagnose::strength_at(e, diagnose::axis(e, 3.3e4)), 3.3e4, 1e-6);
  const auto s = diagnose::library_strengths(e, 3);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[1], std::sqrt(1e9), 1e-6);
  Effect i;
  i.null_value = 37;
  i.lo = 40;
  i.hi = 45;
  i.integer = true;
  i.sets = {"charge.count={s}", "a.b=[0.0, {s}]"};
  EXPECT_EQ(diagnose::effect_overrides(i, 41.6), (std::vector<std::string>{"charge.count=42", "a.b=[0.0, 42]"}));
  Effect f;
  f.sets = {"contact.alpha={s}"};
  EXPECT_EQ(diagnose::effect_overrides(f, 1.0).front(), "contact.alpha=1.0");
}

TEST(DiagnoseEffects, BlindDrawsAreFixedBySeedAndInsideThePriors) {
  Synthetic s;
  diagnose::BlindOptions o;
  o.cases = 200;
  o.seed = 3;
  const auto a = diagnose::draw_cases(s.fx, o), b = diagnose::draw_cases(s.fx, o);
  int none = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].truth, b[i].truth);
    if (a[i].truth == "none") {
      ++none;
      continue;
    }
    EXPECT_EQ(a[i].strength, b[i].strength);
    EXPECT_GE(a[i].strength, 0.2);
    EXPECT_LE(a[i].strength, 1.0);
  }
  // One in four (three effects and none): 50 expected, sd 6.
  EXPECT_GT(none, 30);
  EXPECT_LT(none, 70);
}

TEST(DiagnoseEffects, BlindDrawsFollowTheChanceOfNone) {
  Synthetic s;
  diagnose::BlindOptions o;
  o.cases = 400;
  o.seed = 11;
  o.p_none = 0.5;
  int none = 0;
  for (const auto& c : diagnose::draw_cases(s.fx, o)) none += c.truth == "none";
  // Binomial(400, 0.5): 200 expected, sd 10.
  EXPECT_GT(none, 160);
  EXPECT_LT(none, 240);
  o.p_none = 0;
  for (const auto& c : diagnose::draw_cases(s.fx, o)) EXPECT_NE(c.truth, "none");
}

// A case is "detectable" when its drawn strength lies at least as far from the null,
// on the effect's axis, as the report's weakest detectable strength.
TEST(DiagnoseBlind, ACaseIsDetectableBeyondTheWeakestDetectableStrength) {
  Synthetic s;
  const Effect& e = s.fx.effects[0];  // null 0, prior 0.2 to 1
  nlohmann::json rep = {{"verdict", "no gap"},
                        {"best", "none"},
                        {"ranking", nlohmann::json::array({{{"model", "none"}}})},
                        {"detectability", {{"linear_a", {{"weakest_detectable", 0.5}}}}},
                        {"failing_base", 0},
                        {"confirmation", nlohmann::json::object()}};
  diagnose::BlindCase c;
  c.truth = "linear_a";
  c.strength = 0.4;
  nlohmann::json r = diagnose::score_case(c, rep, &e);
  EXPECT_FALSE(r["detectable"].get<bool>());
  EXPECT_EQ(r["weakest_detectable"].get<double>(), 0.5);
  EXPECT_FALSE(r["top1"].get<bool>());
  c.strength = 0.6;
  EXPECT_TRUE(diagnose::score_case(c, rep, &e)["detectable"].get<bool>());
  // An effect no strength in its prior makes visible is never detectable.
  rep["detectability"]["linear_a"]["weakest_detectable"] = nullptr;
  EXPECT_FALSE(diagnose::score_case(c, rep, &e)["detectable"].get<bool>());
  // Without the effect (a "none" case) there is nothing to place.
  c.truth = "none";
  EXPECT_FALSE(diagnose::score_case(c, rep)["none_right"].is_null());
  EXPECT_FALSE(diagnose::score_case(c, rep).contains("detectable"));
}

// Look-alike effects share a family: saying the truth's look-alike is a family hit,
// not a top-1 hit; saying "no gap" for an effect is neither.
TEST(DiagnoseBlind, ALookAlikeIsAFamilyHit) {
  Synthetic s;
  s.fx.effects[0].family = "linear";
  s.fx.effects[1].family = "linear";
  const auto fam = [&](int k) { return diagnose::joined_families({&s.fx.effects[k]}); };
  EXPECT_EQ(fam(0), "linear");
  EXPECT_EQ(fam(2), "curved");  // no family: its own name
  EXPECT_EQ(diagnose::joined_families({}), "none");
  const nlohmann::json rep = {{"verdict", "effect"},
                              {"best", "linear_b"},
                              {"ranking", nlohmann::json::array({{{"model", "linear_b"}, {"family", fam(1)}},
                                                                 {{"model", "curved"}, {"family", fam(2)}, {"strengths", {{{"value", 0.5}, {"ci95", {0.3, 0.7}}}}}},
                                                                 {{"model", "none"}, {"family", "none"}},
                                                                 {{"model", "linear_a"}, {"family", fam(0)}, {"strengths", {{{"value", 0.45}, {"ci95", {0.3, 0.6}}}}}}})},
                              {"failing_base", 2},
                              {"confirmation", nlohmann::json::object()}};
  diagnose::BlindCase c;
  c.truth = "linear_a";
  c.strength = 0.5;
  nlohmann::json r = diagnose::score_case(c, rep, &s.fx.effects[0]);
  EXPECT_FALSE(r["top1"].get<bool>());
  EXPECT_FALSE(r["top3"].get<bool>());
  EXPECT_EQ(r["truth_rank"].get<int>(), 4);
  EXPECT_TRUE(r["top1_family"].get<bool>());
  EXPECT_TRUE(r["top3_family"].get<bool>());
  c.truth = "curved";
  r = diagnose::score_case(c, rep, &s.fx.effects[2]);
  EXPECT_FALSE(r["top1_family"].get<bool>());
  EXPECT_TRUE(r["top3_family"].get<bool>());
  nlohmann::json nogap = rep;
  nogap["verdict"] = "no gap";
  c.truth = "linear_a";
  EXPECT_FALSE(diagnose::score_case(c, nogap, &s.fx.effects[0])["top1_family"].get<bool>());
  c.truth = "none";
  EXPECT_TRUE(diagnose::score_case(c, nogap)["top1_family"].get<bool>());
}

// A record measured in pieces: each measurand is the pieces' mean, one a piece lacks
// is dropped, and the window is the pieces' total length (not the record's).
TEST(DiagnoseFeatures, ARecordInPiecesIsThePiecesMean) {
  nlohmann::json whole = as_measure({3.0, 0.4, 0.2, 0.1, 0.08, 1.5}, 130);
  std::vector<nlohmann::json> parts = {as_measure({2.0, 0.3, 0.1, 0.1, 0.07, 1.0}, 60),
                                       as_measure({4.0, 0.5, 0.3, 0.3, 0.09, 2.0}, 60)};
  parts[1]["E_k"].erase("skewness");
  diagnose::add_pieces(whole, parts, 5.0, 60.0);
  const auto f = diagnose::feature_map(whole);
  EXPECT_DOUBLE_EQ(f.at("E_p.mean"), 3.0);
  EXPECT_DOUBLE_EQ(f.at("E_p.sd"), 0.4);
  EXPECT_DOUBLE_EQ(f.at("E_k.mean"), 0.2);
  EXPECT_EQ(f.count("E_k.skewness"), 0u);
  EXPECT_EQ(f.size(), 5u);
  EXPECT_DOUBLE_EQ(diagnose::window_length(whole), 120.0);
  EXPECT_DOUBLE_EQ(diagnose::window_length(parts[0]), 60.0);
  // The order is the features' own, as for a whole record.
  const auto v = diagnose::features(whole);
  EXPECT_EQ(v.front().name, "E_p.mean");
  EXPECT_EQ(v.back().name, "E_k.sd");
}

TEST(DiagnoseReport, Base64) {
  EXPECT_EQ(diagnose::base64(""), "");
  EXPECT_EQ(diagnose::base64("M"), "TQ==");
  EXPECT_EQ(diagnose::base64("Ma"), "TWE=");
  EXPECT_EQ(diagnose::base64("Man"), "TWFu");
  EXPECT_EQ(diagnose::base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

}  // namespace
}  // namespace millsim::test
