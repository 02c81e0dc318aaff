#pragma once
// The library's long base runs (docs/diagnosis.md, Slow noise): the base scene at
// `[library] long_seeds` seeds, `long_duration` long, each measured in pieces of the
// library's window as a lab record is. They live in LIB/long, a sweep of their own
// (their run length differs from the library's); each run's piece means, and every
// piece's own measurands (for looking at a drift across them), are kept in
// LIB/long/pieces-SEED.json and its run file is then deleted.
#include <atomic>
#include <string>

#include "diagnose/effects.hpp"
#include "diagnose/fit.hpp"
#include "sweep/session.hpp"

namespace millsim::diagnose {

// The seeds the long runs use: from 4000001, apart from the library (below 1000000),
// blind labs (1000000 + case), confirmations (2000001, 3000000 + 100 case).
constexpr std::int64_t kLongSeed0 = 4000001;

// Where a long run's piece means are kept once it is measured (its run file is gone).
std::string pieces_path(const std::string& library_dir, std::int64_t seed);

// Runs what is missing and returns the piece means; empty when the effects file asks
// for no long runs. `piece` is the library's window (Groups::window()).
SlowNoise build_slow_noise(const sweep::World& w, const std::string& scene, const EffectsFile& fx,
                           const sweep::SessionOptions& library, const std::atomic<bool>* stop, double piece);

}  // namespace millsim::diagnose
