#include "robot/controller.hpp"

#include <gtest/gtest.h>

namespace zerog {
namespace {

class ControllerTest : public ::testing::Test {
 protected:
  FlightController Make() { return FlightController(control, drone, rotors, 0.001, 9.81); }
  ControlSpec control;
  DroneSpec drone;
  RotorSet rotors{drone.rotor, drone.airframe.arm_length_m};
  Measurements m;
  References ref;
};

TEST_F(ControllerTest, PositionLoopSignsZUp) {
  // Below the setpoint: more than the weight.
  ref.p_W = Vec3(0, 0, 1);
  auto c = Make();
  EXPECT_GT(c.Tick(0, ref, m).thrust_N, 0.898 * 9.81);
  // Setpoint ahead in +x at zero yaw: pitch positive (nose down, thrust toward +x), no roll.
  ref.p_W = Vec3(0.1, 0, 0);
  auto c2 = Make();
  const ControlOutput& u = c2.Tick(0, ref, m);
  EXPECT_GT(u.tilt_demand_rad[1], 0.0);
  EXPECT_GT(u.attitude_ref.pitch_rad, 0.0);  // through the tilt filter, same sign
  EXPECT_NEAR(u.tilt_demand_rad[0], 0.0, 1e-15);
  EXPECT_NEAR(u.thrust_N, 0.898 * 9.81, 1e-12);  // eq. (15): hover thrust at zero z error
  // Setpoint in +y: roll negative (thrust toward +y).
  ref.p_W = Vec3(0, 0.1, 0);
  auto c3 = Make();
  EXPECT_LT(c3.Tick(0, ref, m).tilt_demand_rad[0], 0.0);
  // Yawed 90°: world +x is the body's right (−y_B), reached by rolling positive.
  ref.p_W = Vec3(0.1, 0, 0);
  m.attitude.yaw_rad = kPi / 2;
  auto c4 = Make();
  const ControlOutput& u4 = c4.Tick(0, ref, m);
  EXPECT_GT(u4.tilt_demand_rad[0], 0.0);
  EXPECT_NEAR(u4.tilt_demand_rad[1], 0.0, 1e-12);
}

TEST_F(ControllerTest, EquationFourteenInvertsTheLinearisedDynamics) {
  // Feeding the demanded angles back through eq. (13) (z up, p̈_h = g A_ψ θ_h) gives the
  // demanded acceleration K_P e.
  control.position.max_tilt_deg = 80;
  ref.p_W = Vec3(0.05, -0.03, 0);
  m.attitude.yaw_rad = 0.7;
  auto c = Make();
  const ControlOutput& u = c.Tick(0, ref, m);
  const double s = std::sin(0.7), co = std::cos(0.7);
  Eigen::Matrix2d A;
  A << s, co, -co, s;
  const Eigen::Vector2d acc =
      9.81 * A * Eigen::Vector2d(u.tilt_demand_rad[0], u.tilt_demand_rad[1]);
  EXPECT_NEAR(acc.x(), control.position.kp_xy_1_s2 * 0.05, 1e-12);
  EXPECT_NEAR(acc.y(), control.position.kp_xy_1_s2 * -0.03, 1e-12);
}

TEST_F(ControllerTest, FeedforwardIsTheServoTorqueAboutTheJointAxes) {
  ref.p_W.setZero();
  ref.servo_rad = {0.2, 0.0};
  auto on = Make();
  const ControlOutput& u = on.Tick(0, ref, m);
  // The servo model's first torque: K_P (setpoint − angle) with the setpoint slewed one step.
  const double sp = drone.servo1.no_load_speed_rad_s * 0.001;
  const double expected = drone.servo1.kp_Nm_rad * sp + drone.servo1.kd_Nm_s_rad * sp / 0.001;
  EXPECT_NEAR(u.feedforward_B.y(), std::min(expected, drone.servo1.stall_torque_Nm), 1e-12);
  EXPECT_NEAR(u.feedforward_B.x(), 0.0, 1e-15);
  control.servo_feedforward = false;
  auto off = Make();
  EXPECT_EQ(off.Tick(0, ref, m).feedforward_B, Vec3::Zero());
}

TEST_F(ControllerTest, IntegratorFrozenWhileSaturated) {
  // A rate error that saturates the mixer every tick must not wind the integral up: once the
  // error is removed the torque returns to zero within one tick.
  control.rate.kp_Nm_s_rad = {10.0, 10.0, 10.0};
  control.rate.kd_Nm_s2_rad = {0.0, 0.0, 0.0};  // isolate the integral term
  control.servo_feedforward = false;
  ref.mode = FlightMode::kAttitude;
  ref.roll_rad = 1.0;
  auto c = Make();
  for (int k = 0; k < 500; ++k) c.Tick(k, ref, m);
  EXPECT_TRUE(c.output().mix.saturated());
  ref.roll_rad = 0.0;
  for (int k = 500; k < 504; ++k) c.Tick(k, ref, m);
  EXPECT_LT(std::abs(c.output().torque_B.x()), 0.05);
}

}  // namespace
}  // namespace zerog
