#pragma once
// The effects' response library of one base scene (docs/diagnosis.md, The
// library): the base scene at many seeds and every effect at a few strengths and
// seeds, run through the sweep engine into one catalogue. It depends on the base
// scene and the effects file only, never on lab data, so it is built once and
// reused: a new lab folder costs only its confirmation runs.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnose/effects.hpp"
#include "sweep/session.hpp"

namespace millsim::diagnose {

// One finished run: which effects at which strengths ("base": none), its seed, what
// the run was for ("library", "confirm", "lab") and its measure JSON.
struct LibraryRun {
  std::vector<std::string> effects;
  std::vector<double> strengths;
  std::int64_t seed = 0;
  std::string origin;
  nlohmann::json measure;
};

// A combination of effects at strengths; empty = the base scene.
struct Setting {
  std::vector<const Effect*> effects;
  std::vector<double> strengths;
  std::string label() const;  // "base", "reduced_torque", "a+b"
};

class Library {
 public:
  // Rank 0 only. Checks every effect's overrides against the scene (at both prior
  // ends) before anything runs; InputError names the effects file and the effect.
  // `keep` = Run for the blind check's labs, whose run files are exported as lab folders.
  Library(const sweep::World& w, const std::string& scene, EffectsFile effects, const sweep::SessionOptions& o,
          const std::atomic<bool>* stop, sweep::Keep keep = sweep::Keep::None);

  // Runs what the library lacks; returns the counts.
  sweep::Counts build();
  int size() const;  // runs the library holds when complete

  // Runs `setting` at `seeds` (adds them to the catalogue under `origin`) and returns
  // the finished runs in seed order (a failed run is missing).
  struct Finished {
    std::int64_t run, seed;
    nlohmann::json measure;
    std::string file;  // DIR/runs/rNNNNNN.h5 when the library keeps run files
  };
  std::vector<Finished> run(const Setting& setting, const std::vector<std::int64_t>& seeds, const std::string& origin,
                            sweep::Counts* counts = nullptr);
  // Many settings at once, so their runs share the workers; seeds[k] belongs to settings[k].
  std::vector<std::vector<Finished>> run_batch(const std::vector<Setting>& settings,
                                               const std::vector<std::vector<std::int64_t>>& seeds,
                                               const std::string& origin, sweep::Counts* counts = nullptr);

  // Every finished run (library, confirmations and labs alike).
  std::vector<LibraryRun> runs() const;
  const EffectsFile& effects() const { return fx_; }
  const std::string& scene() const { return scene_; }
  sweep::Session& session() { return *s_; }
  std::vector<std::string> overrides(const Setting& s) const;

 private:
  sweep::Point point_of(const Setting& s) const;
  EffectsFile fx_;
  std::string scene_, dir_;
  std::unique_ptr<sweep::Session> s_;
};

}  // namespace millsim::diagnose
