#pragma once
// Contact parameters of one material pair (thesis Table 2-4, Table 4-5).
namespace millsim {

struct PairParams {
  double kn = 0;        // N/m, normal spring
  double kt = 0;        // N/m, tangential spring
  double zeta_n = 0;    // normal damping ratio, c_n = 2 zeta_n sqrt(m_eff kn)
  double zeta_t = 0;    // tangential damping ratio, c_t = 2 zeta_t sqrt(m_eff kt)
  double mu = 0;        // Coulomb friction
  double mu_r = 0;      // rolling-resistance coefficient (dimensionless, times R_eff)
  double k_r = 0;       // N m/rad, rolling spring (epsd); 0 = 2.25 kn mu_r^2 R_eff^2
  double zeta_r = 0;    // rolling damping ratio (epsd)
};

}  // namespace millsim
