// Ducted-fan rotors: throttle map and motor lag (eq. 10), thrust and drag torque (eq. 8),
// X-configuration geometry and the allocation matrix the mixer inverts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/rotation.hpp"
#include "core/settings.hpp"

namespace zerog {

struct RotorSpec {
  double k_thrust_N_s2{5.7e-7};         // K_T: thrust per rotor = K_T Ω², N/(rad/s)²  (Table II)
  double k_torque_Nm_s2{6e-8};          // K_Q: drag torque per rotor = K_Q Ω², N·m/(rad/s)²
  double time_constant_s{0.127};        // T_m of eq. (10)
  double full_throttle_thrust_N{30.0};  // total thrust of four rotors at δ = 1 (paper §III-C)
  double half_throttle_thrust_N{9.0};   // total thrust of four rotors at δ = 0.5
};

template <class A>
void Visit(A& a, RotorSpec& s) {
  a.Field("k_thrust_N_s2", s.k_thrust_N_s2, Check::Positive());
  a.Field("k_torque_Nm_s2", s.k_torque_Nm_s2, Check::Positive());
  a.Field("time_constant_s", s.time_constant_s, Check::Positive());
  a.Field("full_throttle_thrust_N", s.full_throttle_thrust_N, Check::Positive());
  a.Field("half_throttle_thrust_N", s.half_throttle_thrust_N, Check::Positive());
  // Eq. (10) is affine in δ; the zero-throttle intercept Ω_m must not be negative.
  a.Require(s.half_throttle_thrust_N < s.full_throttle_thrust_N &&
                2.0 * std::sqrt(s.half_throttle_thrust_N) >= std::sqrt(s.full_throttle_thrust_N),
            "half_throttle_thrust_N",
            "must lie in [full/4, full) so that the throttle map has a non-negative intercept");
}

// The four rotors of the X configuration and their shared throttle map. Rotor numbering and
// spin follow eq. (8) of the paper, written there in a z-down body frame; in zerog's z-up body
// frame (x forward, y left) the same rotors are
//   1 front-right (+a, -a)   spins counter-clockwise seen from above
//   2 front-left  (+a, +a)   clockwise
//   3 rear-left   (-a, +a)   counter-clockwise
//   4 rear-right  (-a, -a)   clockwise
// with a = l / √2. Roll torque keeps the paper's sign (x is shared), pitch and yaw torques change
// sign with the flipped y and z axes; tests/robot/rotors_test.cpp checks this against eq. (8).
class RotorSet {
 public:
  RotorSet(const RotorSpec& spec, double arm_length_m);

  // Eq. (10) constants derived from the stated full- and half-throttle thrusts.
  double c_m_rad_s() const { return c_m_rad_s_; }          // C_m
  double omega_idle_rad_s() const { return omega_idle_; }  // Ω_m, speed at δ = 0
  double omega_max_rad_s() const { return c_m_rad_s_ + omega_idle_; }
  double time_constant_s() const { return spec_.time_constant_s; }

  double SteadyOmega(double throttle) const { return c_m_rad_s_ * throttle + omega_idle_; }
  double ThrottleFor(double omega_rad_s) const { return (omega_rad_s - omega_idle_) / c_m_rad_s_; }
  double Thrust(double omega_rad_s) const {
    return spec_.k_thrust_N_s2 * omega_rad_s * omega_rad_s;
  }
  double DragTorque(double omega_rad_s) const {
    return spec_.k_torque_Nm_s2 * omega_rad_s * omega_rad_s;
  }

  const Vec3& position_B(int i) const { return position_B_[i]; }
  // +1: spins counter-clockwise seen from above, so its drag torque on the body is along -z_B.
  int spin(int i) const { return spin_[i]; }

  // [f, Mx, My, Mz] (N, N·m, body frame, z up) = allocation · [Ω1², Ω2², Ω3², Ω4²].
  const Eigen::Matrix4d& allocation() const { return allocation_; }

  // Advances one rotor speed over dt_s with the throttle held (exact solution of eq. 10).
  double StepOmega(double omega_rad_s, double throttle, double dt_s) const;
  // The same with the step's decay exp(−dt_s / T_m) in hand (OmegaDecay): a caller with a fixed
  // step need not take the exponential four times a step.
  double OmegaDecay(double dt_s) const;
  double StepOmegaWithDecay(double omega_rad_s, double throttle, double decay) const {
    const double target = SteadyOmega(throttle);
    return target + (omega_rad_s - target) * decay;
  }

 private:
  RotorSpec spec_;
  double c_m_rad_s_;
  double omega_idle_;
  std::array<Vec3, 4> position_B_;
  std::array<int, 4> spin_{{+1, -1, +1, -1}};
  Eigen::Matrix4d allocation_;
};

}  // namespace zerog
