#pragma once
// The virtual instruments of a run: gyro, two accelerometers, a lumped thermal
// model and the camera's track, sampled at their own rates from the state and
// this step's contact forces. Holds the instruments' mutable state (noise
// streams, temperature); writes through a sink, so it knows nothing of HDF5.
#include <random>
#include <vector>

#include "dynamics/workspace.hpp"

namespace millsim {

class InstrumentSink {
 public:
  virtual ~InstrumentSink() = default;
  virtual void gyro(int k, double t, const Vec3& clean, const Vec3& measured) = 0;
  virtual void accel(int k, double t, const Vec3 clean[2], const Vec3 measured[2]) = 0;
  virtual void temperature(int k, double t, double kelvin, double heat_in) = 0;
  virtual void camera(int k, double t, double x, double y) = 0;
};

class InstrumentBank {
 public:
  explicit InstrumentBank(const MillModel& m);
  // Call once per step from the drive start (step_index 0) on.
  void step(const MillModel& m, const MillState& s, const Workspace& ws, std::int64_t step_index, InstrumentSink& out);

 private:
  struct Live {
    std::mt19937_64 rng;
    double temperature = 0, heat_in = 0;  // K, J since the drive start
    std::int64_t gyro_stride = 1, accel_stride = 1, thermal_stride = 1, camera_stride = 1;
  };
  std::vector<Live> live_;
};

}  // namespace millsim
