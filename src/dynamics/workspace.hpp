#pragma once
// Scratch that the step needs but that is not part of the state: the Bullet
// world that integrates the bodies, the collision backend (it caches Bullet
// objects built from the model), per-body force
// accumulators split by sub-model (the energy books need each part's work),
// and stage timings for the benchmark.
#include <memory>
#include <utility>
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
  // And this step's motion beside it: one record per body, so a contact reads each
  // of its bodies from one place (contact_forces.cpp).
  struct BodyKin {
    Vec3 x, v, w;
    BodyHot hot;
  };
  std::vector<BodyKin> kin;
  // Stage 1's scratch: the backend's points and their merged contacts, per block.
  std::vector<DetectedBlock> detected;
  std::vector<std::vector<Contact>> contact_blocks;
  std::vector<std::size_t> contact_offsets;
  HistoryTable next_history;

  // On each body, from this step's contacts (N, N m about its centre), and the W
  // dissipated at its contacts, every book (heats it: instruments).
  std::vector<Vec3> force, moment;
  std::vector<double> power;
  double e_n = 0, e_t = 0, e_r = 0;  // J, stored in the springs after this step's forces

  // History matching scratch (history_match.cpp): per contact, the slot of s.history
  // (one of a's) it continues (-1: new); candidate pairs of mesh contacts, per block of runs.
  std::vector<int> match;
  struct Candidate {
    double dot;
    int contact, entry;
  };
  std::vector<std::vector<Candidate>> candidate_blocks;
  std::vector<std::pair<std::size_t, std::size_t>> mesh_runs;  // one body's mesh contacts each
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> run_blocks;  // the runs by block of contacts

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

  // The force stage's scratch (contact_forces.cpp): per contact, what it puts on
  // a (force, moment about a's centre), on b (moment about b's centre, or about the
  // origin for a mill part; b takes -force) and the heat;
  // each body's contacts (index, or -1 - index where it is b); per block of
  // contacts, the partial sums; per block of bodies, the springs let go.
  struct ContactLoad {
    Vec3 force, moment_a, moment_b;
    double heat;
  };
  std::vector<ContactLoad> load;  // on one thread, filled only with keep_loads
  bool keep_loads = false;        // tests and tools that read each contact's loads
  std::vector<int> slot_fill;  // per body, its next free slot in next_history
  std::vector<int> by_body_start, by_body;
  std::vector<int> index_counts;  // threads' counts of contacts per body, then their offsets
  struct BlockSums {
    double e_n = 0, e_t = 0, e_r = 0;
    Vec3 mill_moment = Vec3::Zero();
    std::vector<PartLoad> parts;
    StepBooks books;
  };
  std::vector<BlockSums> block_sums;
  struct Released {
    double lost_t = 0, lost_r = 0;
    std::vector<std::pair<int, double>> partner;  // (body, W) of the other body of a pair
  };
  std::vector<Released> released;
  // Bodies with a gyroscopic term (unequal principal moments, not planar), and each
  // one's spin energy after this step's torque kick, by body (integrator.cpp), and the
  // kick's partial sums per block of bodies.
  std::vector<int> asymmetric;
  std::vector<char> isotropic;  // per body: equal principal moments (a sphere)
  std::vector<double> ball_inertia;  // per body: its first principal moment (a sphere's every one)
  std::vector<double> spin_after_kick, kick_sums;
  StageTimes times;
};

}  // namespace millsim
