#pragma once
// Regime outliers (docs/diagnosis.md, Regime outliers). A lab-2d disk can ride a layer
// in for a whole minute: 3 of 484 library runs did, and so do lab pieces and
// confirmation runs. Its track's outer radius then lies about 120 seed sd from the
// other runs', its shoulder angle and power skewness move too, and a Gaussian noise
// model fed that run grows an sd eleven times the rest's. Such a run or piece is in
// another regime as a whole: these rules leave it out whole, and leave Gaussian
// scatter, and merely heavy tails, as they are.
#include <map>
#include <string>
#include <vector>

namespace millsim::diagnose {

struct Groups;
struct NoiseModel;
struct SlowNoise;

// A library run with any measurand beyond kLibraryReject robust sd of its setting's
// median leaves its setting. The robust sd is 1.4826 times the median absolute
// deviation of every run from its setting's median (settings of 3 or more seeds); a
// run's own median pulls it in, and at 5 seeds a setting it reads 0.75 sd (simulated).
// So 10 of them are 7.5 sd: no Gaussian run reaches it, while the lab-2d disk a layer
// in lies 120 sd out. The heaviest ordinary tails in lab-2d's library (E_r.sd, E_k.q10,
// the torque shares) reach 5 to 8 robust sd in 484 runs.
// A tighter rule (values clipped at 6 robust sd, pieces left out beyond 4 sd) cut those
// measurands' noise and cost the blind check two right diagnoses.
constexpr double kLibraryReject = 10;

// A piece (of a lab or a long run) with any measurand beyond kPieceReject one-piece
// seed sd of the pieces' median is left out. With 3 pieces or fewer none is judged.
// Confirmation runs, two by default, are judged against the fitted model's prediction
// instead (gaps_against).
constexpr double kPieceReject = 8;

struct LibraryOutliers {
  int runs = 0;                             // runs left out
  std::map<std::string, int> by_measurand;  // runs beyond the line on each measurand
};
// Takes the regime outliers out of g. Settings of fewer than 3 seeds are not judged, so
// none is emptied; a measurand whose MAD is 0 (most runs equal) judges nothing.
LibraryOutliers drop_library_outliers(Groups& g);

// The pieces to keep, ascending: those with none of nm's measurands (where the pieces
// have them) beyond kPieceReject * nm.sd * sd_scale of the pieces' median. sd_scale is
// sqrt(library window / piece length), 1 when the pieces are the library's window.
std::vector<int> regime_pieces(const std::vector<std::map<std::string, double>>& pieces, const NoiseModel& nm,
                               double sd_scale = 1);

// The long runs' piece means taken again over their regime_pieces (their pieces are the
// library's window long). Long runs without their pieces kept stay as they are.
SlowNoise under_piece_rule(const SlowNoise& slow, const NoiseModel& nm);

}  // namespace millsim::diagnose
