#pragma once
// The four kinds of contact sub-model. Each concrete model is one file that
// registers itself by name (see registry.hpp); the scene picks them by name.
#include <functional>
#include <string>

#include "contact/kinematics.hpp"
#include "model/interaction.hpp"

namespace millsim {

// Reads a model parameter "contact.<key>" from the scene (tracked, defaulted).
using ParamFn = std::function<double(const std::string& key, double fallback)>;

struct NormalModel {
  virtual ~NormalModel() = default;
  // Normal force along n; sets f.fn and f.e_n.
  virtual void apply(const PairParams&, const ContactKinematics&, ContactForces& f) const = 0;
};

struct TangentialModel {
  virtual ~TangentialModel() = default;
  // Tangential force from history; sets f.ft, f.e_t, f.sliding and updates h.xi.
  virtual void apply(const PairParams&, const ContactKinematics&, ContactHistory& h,
                     ContactForces& f) const = 0;
};

struct TorqueModel {
  virtual ~TorqueModel() = default;
  // Moments the tangential force puts on a and b; sets f.ma_t and f.mb_t.
  virtual void apply(const ContactKinematics&, ContactForces& f) const = 0;
};

struct RollingModel {
  virtual ~RollingModel() = default;
  // Rolling-resistance moment on a; sets f.m_roll, f.e_r and may update h.mr.
  virtual void apply(const PairParams&, const ContactKinematics&, ContactHistory& h,
                     ContactForces& f) const = 0;
};

}  // namespace millsim
