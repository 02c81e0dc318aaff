#pragma once
// MillModel: everything about a run that does not change while it runs
// (geometry, bodies, materials, contact law, drive, time step, outputs).
// Built once by compile_model(); every engine function takes it as const.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "model/body.hpp"
#include "model/drive.hpp"
#include "model/film_camera.hpp"
#include "model/instrument_spec.hpp"
#include "model/interaction.hpp"
#include "model/mesh_part.hpp"
#include "model/start_state.hpp"

namespace millsim {

enum class CollisionBackend { Analytic, Bullet };
// How an asymmetric body turns: the symmetric splitting of the free rigid body
// (energy and |L| kept), or Bullet's implicit gyroscopic step (first-order loss).
enum class GyroscopicStep { Splitting, BulletImplicit };
// How a ball's tick runs: Bullet's per-body routines on its btRigidBody, or the same
// operations on a packed copy of what they read (docs/bullet.md; the same bytes).
enum class BallUpdate { Packed, BulletCalls };

enum class ChargeOutput { Full, None };
enum class OutputPrecision { Float64, Float32 };

struct OutputModel {
  double rate = 100;               // Hz, whole charge, mill and energy
  double instrumented_rate = 1000; // Hz, instrumented bodies only
  // The per-body series (/bodies/position ...) are what make run files large.
  ChargeOutput charge = ChargeOutput::Full;
  double charge_rate = 100;        // Hz, per-body series; rate divided by a whole number
  OutputPrecision precision = OutputPrecision::Float64;  // body poses and velocities
};

struct PlacementModel {
  bool random = false;       // lattice sites jittered and bodies randomly turned
  double clearance = 0.05;   // m, kept free inside the shell radius (lifters)
};

struct MillModel {
  std::vector<BodyModel> bodies;   // charge first, then instrumented bodies
  int charge_count = 0;            // bodies [0, charge_count) are the charge
  std::vector<MeshPart> parts;
  std::vector<std::string> materials;
  std::vector<PairParams> pairs;   // materials.size()^2, symmetric
  std::shared_ptr<const ContactLaw> law;
  std::vector<InstrumentSpec> instruments;  // one per instrumented body that carries any
  FilmCameraSpec camera;                    // how the run is filmed (render only)
  int lifters = 0;                 // informational (spectra, lab metadata): lifter count of the mesh
  double merge_cos = 0.9962;       // cos(5 deg): contacts with one mesh part closer than this merge

  Vec3 gravity{0, -9.81, 0};       // m/s^2
  Vec3 pe_origin{0, 0, 0};         // m, E_p = -m g.(x - pe_origin); the lowest shell point in a mill
  double mill_radius = 0;          // m, nominal inner radius (0 when there is no mill)
  double mill_length = 0;          // m, along z from 0
  DriveModel drive;
  PlacementModel placement;
  StartState start;                // bodies started from a file; empty: all placed

  double dt = 0;                   // s
  double contact_time = 0;         // s, t_c of the stiffest pair
  double duration = 0;             // s, simulated after settling
  double settle_time = 0;          // s, mill at rest before the drive starts
  double measure_from = 0;         // s, start of the measurement window (spin-up left out)
  OutputModel output;
  std::uint64_t seed = 1;
  int threads = 1;                 // OpenMP threads of the step; results do not depend on it
  double neighbour_skin = -1;      // m, the Verlet list's skin; < 0: a tenth of the typical body diameter
  // Planar (2D) mode: bodies stay in their x-y plane (z fixed) and turn about z only,
  // the constraint a 2D DEM such as CORSim imposes (docs/equations.md, Planar mode).
  bool planar = false;
  CollisionBackend backend = CollisionBackend::Analytic;
  GyroscopicStep gyroscopic = GyroscopicStep::Splitting;
  BallUpdate ball_update = BallUpdate::Packed;

  std::string scene_path;          // where the scene came from ("" if built in code)
  std::string resolved_scene;      // TOML text with every default and override filled in

  const PairParams& pair(int ma, int mb) const {
    return pairs[static_cast<std::size_t>(ma) * materials.size() + mb];
  }
  int body_count() const { return static_cast<int>(bodies.size()); }
};

}  // namespace millsim
