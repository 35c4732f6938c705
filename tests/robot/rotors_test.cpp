#include "robot/rotors.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace zerog {
namespace {

class RotorsTest : public ::testing::Test {
 protected:
  RotorSpec spec;
  RotorSet rotors{spec, 0.115};
};

TEST_F(RotorsTest, ThrottleMapDerivedFromStatedThrusts) {
  // docs/design.md §3 quotes C_m ≈ 3281 rad/s and Ω_m ≈ 346 rad/s, rounded to the rad/s.
  EXPECT_NEAR(rotors.c_m_rad_s(), 3281.0, 1.0);
  EXPECT_NEAR(rotors.omega_idle_rad_s(), 346.0, 1.0);
  // And the stated figures come back exactly: 30 N at full, 9 N at half throttle.
  EXPECT_NEAR(4 * rotors.Thrust(rotors.SteadyOmega(1.0)), 30.0, 30.0 * test::kRoundOff);
  EXPECT_NEAR(4 * rotors.Thrust(rotors.SteadyOmega(0.5)), 9.0, 9.0 * test::kRoundOff);
}

TEST_F(RotorsTest, HoverEquilibrium) {
  const double weight = 0.898 * 9.81;
  const double omega = std::sqrt(weight / 4.0 / spec.k_thrust_N_s2);
  EXPECT_NEAR(omega, 1966.0, 1.0);                      // docs/design.md §3: Ω ≈ 1966 rad/s
  EXPECT_NEAR(rotors.ThrottleFor(omega), 0.49, 0.005);  // δ ≈ 0.49
}

TEST_F(RotorsTest, MotorStepReaches63PercentAtTimeConstant) {
  const double dt = 0.001;
  const double w0 = rotors.SteadyOmega(0.0), w1 = rotors.SteadyOmega(1.0);
  double w = w0;
  int k = 0;
  while ((w - w0) / (w1 - w0) < 0.632) {
    w = rotors.StepOmega(w, 1.0, dt);
    ++k;
  }
  EXPECT_NEAR(k * dt, spec.time_constant_s, dt);  // ± one step
  // Exact discretisation: the same at a 4x coarser step, to within that step.
  w = w0;
  k = 0;
  while ((w - w0) / (w1 - w0) < 0.632) {
    w = rotors.StepOmega(w, 1.0, 4 * dt);
    ++k;
  }
  EXPECT_NEAR(k * 4 * dt, spec.time_constant_s, 4 * dt);
}

TEST_F(RotorsTest, AllocationIsEquationEightInZUpFrame) {
  // Eq. (8) in the paper's z-down body frame (x forward, y right, z down).
  const double a = std::sqrt(2.0) / 2.0 * spec.k_thrust_N_s2 * 0.115;
  Eigen::Matrix4d paper;
  paper << spec.k_thrust_N_s2, spec.k_thrust_N_s2, spec.k_thrust_N_s2, spec.k_thrust_N_s2,  //
      -a, a, a, -a,                                                                         //
      a, a, -a, -a,                                                                         //
      spec.k_torque_Nm_s2, -spec.k_torque_Nm_s2, spec.k_torque_Nm_s2, -spec.k_torque_Nm_s2;
  // z-down → z-up: x kept, y and z flipped, so pitch and yaw moments change sign.
  const Eigen::Vector4d flip(1, 1, -1, -1);
  const Eigen::Matrix4d expected = flip.asDiagonal() * paper;
  EXPECT_LT((rotors.allocation() - expected).norm(), 1e-12 * expected.norm());
}

TEST_F(RotorsTest, ForcesAtRotorPositionsReproduceAllocation) {
  // Cross-check: summing p × f and drag torques of the rotors gives the allocation's rows.
  const Eigen::Vector4d omega_sq(1e6, 2e6, 3e6, 4e6);
  Vec3 torque = Vec3::Zero();
  double thrust = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 f(0, 0, spec.k_thrust_N_s2 * omega_sq[i]);
    torque += rotors.position_B(i).cross(f) +
              Vec3(0, 0, -rotors.spin(i) * spec.k_torque_Nm_s2 * omega_sq[i]);
    thrust += f.z();
  }
  const Eigen::Vector4d u = rotors.allocation() * omega_sq;
  EXPECT_NEAR(u[0], thrust, 1e-12);
  EXPECT_LT((u.tail<3>() - torque).norm(), 1e-12);
}

}  // namespace
}  // namespace zerog
