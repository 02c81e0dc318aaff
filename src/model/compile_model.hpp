#pragma once
// Turns a filled-in MillModel into a runnable one: principal axes, derived
// constants, the contact time of the stiffest pair and the time step. Refuses
// what cannot work with an InputError naming the scene key.
#include "model/model.hpp"

namespace millsim {

constexpr double kMaxSteps = 1e10;  // settle + driven steps a scene may ask for

struct StepChoice {
  double dt = 0;            // s, 0: dt_fraction * t_c
  double dt_fraction = 0.02;
};

void compile_model(MillModel& m, const StepChoice& choice);

// Solid-body inertia in the body frame (cylinder axis along body y).
Mat3 solid_inertia(Shape shape, double mass, double radius, double length);

// Contact duration of a linear spring-dashpot: pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(kn/m_eff).
double contact_duration(double kn, double zeta_n, double m_eff);

}  // namespace millsim
