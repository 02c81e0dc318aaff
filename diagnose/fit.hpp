#pragma once
// The diagnosis's statistics (docs/diagnosis.md, The method): a noise model from
// the library's seed-to-seed scatter, a response model per effect and measurand,
// each effect's strength fitted to the lab's measurands by maximum likelihood, the
// effects ranked with a penalty per fitted parameter, and the verdict.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "diagnose/effects.hpp"
#include "diagnose/library.hpp"
#include "diagnose/robust.hpp"

namespace millsim::diagnose {

// Seed-to-seed covariance of the measurands, pooled over every library setting
// with two or more seeds, its correlations shrunk towards zero (Schaefer and
// Strimmer 2005) so that it stays invertible with fewer seeds than measurands.
struct NoiseModel {
  std::vector<std::string> names;
  Eigen::VectorXd sd;
  Eigen::MatrixXd cov;  // shrunk
  double shrinkage = 0;
  int dof = 0;
  // Held-out seeds' mean squared Mahalanobis length over the measurand count: how much
  // a quadratic form with this estimated covariance over-states a true one (with 44
  // measurands and 64 degrees of freedom, about 3). Every likelihood divides by it.
  double calibration = 1;
  int held_out = 0;
  std::vector<std::string> dropped;  // constant in every run, or moved by one run alone (half its scatter)
};

// An effect's measurands as a quadratic in its axis x (0 = the null, 1 = the
// prior's far end), least squares over the settings' seed means weighted by their
// seed counts; h(x) is the prediction's variance in units of the seed variance.
struct Response {
  const Effect* effect = nullptr;
  std::vector<double> x;      // the settings' axes (0 = the base)
  std::vector<int> n;         // seeds per setting
  Eigen::MatrixXd coef;       // P x F
  Eigen::MatrixXd a_inv;      // P x P
  double x_min = 0, x_max = 1;  // the prior on the axis: the strengths the fit may take
  // The quadratic's lack of fit beyond the seed noise, per measurand (a variance in
  // the measurand's units, at the prior's far end; 0 where the fit is as good as the
  // noise). A record far quieter than one run shows the response's own error.
  Eigen::VectorXd discrepancy;
  Eigen::VectorXd at(double x) const;
  double h(double x) const;
  Eigen::VectorXd d(double x) const;  // discrepancy * x^2: nothing at the null
};


// Base runs as long as the labs, each measured in pieces of the library's window:
// the spread of their piece means over seeds against the library's one-piece spread
// says how much of the noise a longer record does not average away (a slow mode,
// such as how the charge presses on the end walls for a whole record).
struct SlowNoise {
  int pieces = 0;                                   // pieces per long run
  std::vector<std::map<std::string, double>> runs;  // each run's piece means
  // Each run's pieces' own measurands, where the cache keeps them: diagnose takes the
  // means again from these under the piece rule (robust.hpp).
  std::vector<std::vector<std::map<std::string, double>>> per_piece;
  bool empty() const { return runs.size() < 3 || pieces < 2; }
};

// Per measurand of the noise model, the part of one piece's variance that is common
// to all pieces of a record: b = (var_long - S / n) / (1 - 1 / n), floored at 0,
// where var_long is the long runs' spread of their n-piece means. A record of m pieces
// then has variance (S - b) / m + b. NaN where fewer than 3 long runs have it.
Eigen::VectorXd slow_variance(const SlowNoise& slow, const NoiseModel& nm);

struct LabData {
  std::string source;
  std::vector<std::string> names;  // the measurands it has
  Eigen::VectorXd y;
  Eigen::MatrixXd cov;             // its own sampling noise
  std::string noise_from;          // "library, scaled by window length" | "its own intervals"
  Eigen::VectorXd slow;            // the slow part b added (zeros without long runs)
  // A record in pieces: the pieces its means leave out (robust.hpp, regime_pieces).
  std::vector<int> pieces_left_out;
};

struct ModelFit {
  std::vector<const Effect*> effects;  // empty: the base scene, no effect
  std::vector<double> strength, lo, hi;  // fitted strength and its 95 % profile interval
  std::vector<double> axis;
  double m2ll = 0;         // -2 log likelihood at the fit (constants dropped)
  double score = 0;        // m2ll + a penalty per fitted strength
  double chi2 = 0;         // the residual's squared Mahalanobis length
  double p_residual = 1;   // P(chi2 this large | the model), chi-square with F - k dof
  double weight = 0;       // exp(-score / 2), normalised over the ranking
  Eigen::VectorXd prediction;
  std::string label() const;
};

struct Gap {
  std::string name;
  double lab = 0, model = 0, gap = 0, sd = 0, z = 0, p = 1;
  bool significant = false;  // Holm-Bonferroni over the measurands, 5 % family-wise
};

struct Diagnosis {
  std::vector<std::string> names;
  std::vector<Gap> gaps;                 // the lab against the base scene
  std::vector<ModelFit> ranking;         // best first, the base ("none") among them
  std::string verdict;                   // "no gap" | "effect" | "none of these"
  std::string best;                      // the best model's label
  double penalty = 0;                    // per fitted strength
  bool pairs_tried = false;
  nlohmann::json signatures;             // effect -> measurand -> change over the prior, in seed sd
  nlohmann::json explained;              // effect -> measurand -> fraction of the gap
  // effect -> {"weakest_detectable", "shift_at_prior_end"}: the strength nearest the null
  // whose change alone, against this lab's and the library's noise, would beat the base
  // by the penalty (null: none in the prior), and the change at the prior's far end in
  // units of that noise (Mahalanobis). A property of the library and the lab's length only.
  nlohmann::json detectability;
  NoiseModel noise;
  // With long base runs: their count and pieces, and per measurand the slow part's
  // share of one piece's variance (b / S) and how far the long runs' mean lies from
  // the base's short runs (z), which a drift after the library's window would show.
  nlohmann::json slow;
  double window_ratio = 1;
  LibraryOutliers library_outliers;  // Groups::outliers
  LabData lab;  // the lab's features and noise as the fit used them
};

// Runs with origin "library" and seeds up to the library's counts, by setting.
struct Groups {
  std::vector<std::string> label;
  std::vector<std::vector<double>> strengths;
  std::vector<std::vector<std::map<std::string, double>>> runs;
  std::vector<double> windows;
  double window() const;  // the library runs' median window (s); NaN without one
  int base = -1;
  LibraryOutliers outliers;  // the regime outliers drop_library_outliers took out
};
Groups library_groups(const std::vector<LibraryRun>& runs, const EffectsFile& fx);

NoiseModel noise_model(const Groups& g, const std::vector<std::string>& names);
Response response(const Groups& g, const Effect& e, const NoiseModel& nm);

// The lab's measurands on the names both sides have; the noise from the library's
// covariance scaled by the window lengths when the lab is a record (a lab folder or
// a run), else from the lab's own intervals (a published table).
LabData lab_data(const nlohmann::json& lab_measure, const std::string& source, const NoiseModel& nm,
                 double library_window, const SlowNoise* slow = nullptr);

Eigen::VectorXd group_mean(const Groups& g, int k, const std::vector<std::string>& names);

struct DiagnoseOptions {
  double alpha = 0.05;          // family-wise: gaps (Holm) and the no-gap test (Bonferroni over effects)
  double p_unexplained = 1e-3;  // residual p below this: the model does not explain the gap
  int pair_candidates = 4;      // best single effects paired when none suffices
  bool allow_pairs = true;
  // A lab record in pieces is set against the long base runs' mean, not the library's
  // one-piece base runs' (docs/diagnosis.md, Slow noise): the responses keep their
  // changes from the library, the level comes from records as long as the lab's.
  bool long_reference = true;
};

Diagnosis diagnose(const Groups& g, const EffectsFile& fx, const nlohmann::json& lab_measure, const std::string& source,
                   const DiagnoseOptions& o = {}, const SlowNoise* slow = nullptr);

nlohmann::json to_json(const Diagnosis& d);

// Gaps of the lab against a set of runs (confirmation): the same noise model. With
// `expected` (the fitted model's prediction on the lab's measurands), a run in another
// regime is left out: one with any measurand beyond kPieceReject one-run sd of what the
// model expects, unless every run is (robust.hpp). `left_out`: the runs left out.
std::vector<Gap> gaps_against(const LabData& lab, const NoiseModel& nm, const std::vector<nlohmann::json>& runs,
                              double alpha, const Eigen::VectorXd* expected = nullptr, std::vector<int>* left_out = nullptr);
int failing(const std::vector<Gap>& g);

}  // namespace millsim::diagnose
