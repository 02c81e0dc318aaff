#pragma once
// The library of candidate effects a diagnosis tries (docs/diagnosis.md, The
// effects file): each a named change to the base scene with one strength, the
// strength at which the effect is absent (the base scene) and a prior range it is
// fitted over and drawn from in the blind check. A user extends the file; nothing
// here knows any effect by name.
#include <cstdint>
#include <string>
#include <vector>

namespace millsim::diagnose {

struct Effect {
  std::string name, doc, unit;
  // Effects whose signatures are alike by construction (three rolling-resistance
  // laws) share a family; the blind check scores the family as well as the effect.
  std::string family;             // "" = its own name
  std::vector<std::string> sets;  // overrides; "{s}" stands for the strength
  double null_value = 0;          // the strength at which the scene is the base scene
  double lo = 0, hi = 0;          // prior range
  bool log = false;               // strengths spaced (and fitted) on a log scale
  bool integer = false;           // strengths rounded to whole numbers
  int seeds = 0;                  // seeds per strength; 0 = the library's (a weak effect may want more)
  const std::string& family_name() const { return family.empty() ? name : family; }
};

struct EffectsFile {
  std::string source;
  std::vector<std::string> sets;  // every library run: run length, output kept
  std::string body;               // instrumented body measured ("" = the first)
  int levels = 3;                 // strengths per effect across the prior
  int seeds = 2;                  // seeds per strength
  int base_seeds = 8;             // seeds of the base scene (the noise model's backbone)
  // Base runs as long as the labs, measured in library-length pieces: how much of the
  // seed noise a longer record does not average away (docs/diagnosis.md, Slow noise).
  int long_seeds = 0;             // 0 = none: the lab's noise is the library's scaled by 1 / pieces
  double long_duration = 0;       // their simulation.duration (s)
  std::vector<Effect> effects;
};

// Reads and checks the file; every problem is an InputError "FILE: key: what".
EffectsFile load_effects(const std::string& path);

// A combination's name: its effects joined by '+' ("" for none), as the reports and
// the ranking spell it.
std::string joined_names(const std::vector<std::string>& names);
std::string joined_names(const std::vector<const Effect*>& effects);
// The effects' families joined by '+' ("none" for the base scene).
std::string joined_families(const std::vector<const Effect*>& effects);

// A float as TOML text that reads back as a float ("300.0", not "300").
std::string float_text(double v);

// The same file with every run `seconds` long (its simulation.duration override
// replaced): the blind check's labs and the long base runs.
EffectsFile with_run_length(EffectsFile fx, double seconds);

// The strength as the text that replaces {s}: integers without a decimal point.
std::string strength_text(const Effect& e, double s);
std::vector<std::string> effect_overrides(const Effect& e, double s);

// Where a strength lies on the effect's axis: 0 at the null, 1 at the prior's end
// farther from it (on a log scale for log effects); strength_at inverts it.
double axis(const Effect& e, double s);
double strength_at(const Effect& e, double x);

// The strengths the library runs: `levels` evenly spaced over the prior (on the axis).
std::vector<double> library_strengths(const Effect& e, int levels);

// The seeds the library runs a setting at (no effects: the base scene). The base gets
// 1 .. base_seeds; every other setting seeds of its own, from a hash of its effects and
// strengths (1000 .. 999999), never another setting's: with shared seeds the settings'
// seed-to-seed deviations would be one deviation repeated, and the pooled noise model
// would count one degree of freedom many times. Confirmations and blind labs use
// seeds from 1000000 up.
std::vector<std::int64_t> setting_seeds(const EffectsFile& fx, const std::vector<std::string>& effects,
                                        const std::vector<double>& strengths);

}  // namespace millsim::diagnose
