#pragma once
// Regime outliers (docs/diagnosis.md, Regime outliers). A lab-2d disk can ride a layer
// in for a whole minute: 3 of 484 library runs did, and so do lab pieces. Its track's
// outer radius then lies 100 seed sd from the others, and a Gaussian noise model fed
// that tail grows an sd eleven times the rest's. Two rules keep such a run or piece
// from setting the noise or a lab's level, and leave Gaussian scatter alone.
#include <map>
#include <string>
#include <vector>

namespace millsim::diagnose {

struct Groups;
struct NoiseModel;
struct SlowNoise;

// A library run's measurand beyond kLibraryReject robust sd of its setting's median
// is in another regime: it takes the setting's median instead, so that it moves
// neither the setting's mean nor the pooled scatter. The robust sd is 1.4826 times
// the median absolute deviation of every run from its setting's median (settings of 3
// or more seeds); a run's own median pulls it in, and at 5 seeds a setting it reads
// 0.75 sd (simulated). So 10 of them are 7.5 sd: no Gaussian run reaches it, while the
// lab-2d disk a layer in lies 120 sd out. Measurands with merely heavy tails (E_r.sd,
// E_k.q10: 5 to 8 robust sd at most in 484 runs) are left as they are; a tighter rule
// (6 robust sd, values clipped there) cut their noise and cost the blind check two
// right diagnoses (docs/diagnosis.md, Regime outliers).
constexpr double kLibraryReject = 10;

// A lab's or a long run's piece beyond kPieceReject one-piece seed sd of the pieces'
// median is in another regime: it is left out of that measurand's mean. With 3 pieces
// or fewer no piece is judged.
constexpr double kPieceReject = 8;

// Replaces g's regime outliers in place; returns, per measurand, how many it replaced
// (none listed: none). A measurand whose MAD is 0 (most runs equal) is left alone.
std::map<std::string, int> reject_library_outliers(Groups& g);

struct PieceMean {
  double value = 0;
  std::vector<int> used;  // the pieces averaged, ascending
};
// The mean of the pieces within kPieceReject * sd of their median. sd <= 0 or not
// finite, or fewer than 4 pieces: the plain mean of all.
PieceMean piece_mean(const std::vector<double>& pieces, double sd);

// The long runs' piece means taken again under the piece rule, with the noise model's
// sd as the one-piece sd (their pieces are the library's window long). A measurand
// outside the noise model, or long runs without their pieces kept, stay as they are.
SlowNoise under_piece_rule(const SlowNoise& slow, const NoiseModel& nm);

}  // namespace millsim::diagnose
