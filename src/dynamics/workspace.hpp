#pragma once
// Scratch that the step needs but that is not part of the state: the Bullet
// world that integrates the bodies, the collision backend (it caches Bullet
// objects built from the model), per-body force
// accumulators split by sub-model (the energy books need each part's work),
// and stage timings for the benchmark.
#include <memory>
#include <vector>

#include "collision/detector.hpp"
#include "dynamics/bullet_world.hpp"

namespace millsim {

struct StageTimes {
  double detect = 0, forces = 0, integrate = 0, account = 0;  // s of wall time, summed
};

struct Workspace {
  explicit Workspace(const MillModel& m);

  std::unique_ptr<BulletWorld> world;
  std::unique_ptr<CollisionDetector> detector;

  // What the force stage reads of each body, packed (the full BodyModel is cold).
  struct BodyHot {
    double mass, radius, rolling_inertia;
    int material;
  };
  std::vector<BodyHot> hot;
  std::vector<RawContact> raw;
  std::vector<std::vector<HistoryEntry>> next_history;

  // On each body, from this step's contacts (N, N m): normal, tangential, rolling parts.
  std::vector<Vec3> f_n, f_t, m_n, m_t, m_r;
  std::vector<double> power;  // W dissipated at each body's contacts, every book (heats it: instruments)
  Vec3 mill_m_n = Vec3::Zero(), mill_m_t = Vec3::Zero(), mill_m_r = Vec3::Zero();  // on the mill, about the origin
  double e_n = 0, e_t = 0, e_r = 0;  // J, stored in the springs after this step's forces

  // History matching scratch (history_match.cpp): per contact, the entry of
  // s.history[a] it continues (-1: new); candidate pairs of mesh contacts.
  std::vector<int> match;
  struct Candidate {
    double dot;
    int contact, entry;
  };
  std::vector<Candidate> candidates;

  // What the charge puts on each mill part this step: force, and moment about the origin.
  struct PartLoad {
    Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  };
  std::vector<PartLoad> parts;

  // This step's contributions to the energy books (docs/equations.md, Energy books).
  struct StepBooks {
    double spring_power = 0;            // W, into every spring at the laws' own rates
    double d_n = 0, d_t = 0, d_r = 0;   // W, the mechanisms' dissipation
    double d_torque = 0;                // W, withheld by the torque model
    double lost_t = 0, lost_r = 0;      // J, spring energy released without work
    double kick = 0;                    // J, the integrator's own second-order kinetic term
  };
  StepBooks books;
  // Bodies with a gyroscopic term (unequal principal moments, not planar), and each
  // one's spin energy after this step's torque kick (integrator.cpp).
  std::vector<int> asymmetric;
  std::vector<char> isotropic;  // per body: equal principal moments (a sphere)
  std::vector<double> spin_after_kick;
  StageTimes times;
};

}  // namespace millsim
