#include "robot/rotors.hpp"

#include <cmath>

namespace zerog {

RotorSet::RotorSet(const RotorSpec& spec, double arm_length_m) : spec_(spec) {
  // Per rotor, K_T Ω² = F/4 at δ = 1 and δ = 0.5; eq. (10) at steady state, Ω = C_m δ + Ω_m,
  // through those two points gives C_m = 2 (Ω_full − Ω_half) and Ω_m = 2 Ω_half − Ω_full.
  const double omega_full = std::sqrt(spec.full_throttle_thrust_N / 4.0 / spec.k_thrust_N_s2);
  const double omega_half = std::sqrt(spec.half_throttle_thrust_N / 4.0 / spec.k_thrust_N_s2);
  c_m_rad_s_ = 2.0 * (omega_full - omega_half);
  omega_idle_ = 2.0 * omega_half - omega_full;

  const double a = arm_length_m / std::sqrt(2.0);
  position_B_ = {Vec3(a, -a, 0), Vec3(a, a, 0), Vec3(-a, a, 0), Vec3(-a, -a, 0)};
  for (int i = 0; i < 4; ++i) {
    // Thrust k_T Ω² along +z_B at p: torque p × f = (p_y f, −p_x f, 0); drag torque −spin k_Q Ω².
    allocation_(0, i) = spec.k_thrust_N_s2;
    allocation_(1, i) = position_B_[i].y() * spec.k_thrust_N_s2;
    allocation_(2, i) = -position_B_[i].x() * spec.k_thrust_N_s2;
    allocation_(3, i) = -spin_[i] * spec.k_torque_Nm_s2;
  }
}

double RotorSet::StepOmega(double omega_rad_s, double throttle, double dt_s) const {
  return StepOmegaWithDecay(omega_rad_s, throttle, OmegaDecay(dt_s));
}

double RotorSet::OmegaDecay(double dt_s) const { return std::exp(-dt_s / spec_.time_constant_s); }

}  // namespace zerog
