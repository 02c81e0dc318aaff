#pragma once
// Scratch that the step needs but that is not part of the state: the collision
// backend (it caches Bullet objects built from the model), per-body force
// accumulators split by sub-model (the energy books need each part's work),
// and stage timings for the benchmark.
#include <memory>
#include <vector>

#include "collision/detector.hpp"

namespace millsim {

struct StageTimes {
  double detect = 0, forces = 0, integrate = 0, account = 0;  // s of wall time, summed
};

struct Workspace {
  explicit Workspace(const MillModel& m);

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
  std::vector<double> power;  // W dissipated at each body's contacts (heats it: instruments)
  Vec3 mill_m_n = Vec3::Zero(), mill_m_t = Vec3::Zero(), mill_m_r = Vec3::Zero();  // on the mill, about the origin
  double e_n = 0, e_t = 0, e_r = 0;  // J, stored in the springs after this step's forces

  std::vector<Vec3> v_mid, w_mid;    // step-average velocities, the ones the kick's work uses
  double mill_omega_mid = 0;
  StageTimes times;
};

}  // namespace millsim
