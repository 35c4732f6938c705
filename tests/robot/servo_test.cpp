#include "robot/servo.hpp"

#include <gtest/gtest.h>

#include "core/rotation.hpp"

namespace zerog {
namespace {

TEST(Servo, SetpointSlewsAtTheSpeedLimit) {
  ServoSpec spec;
  Servo s(spec, 0.0);
  const double dt = 0.001;
  for (int k = 0; k < 100; ++k) s.Update(DegToRad(90), 0.0, 0.0, dt);
  EXPECT_NEAR(s.setpoint_rad(), spec.no_load_speed_rad_s * 0.1, 1e-12);
  EXPECT_TRUE(s.flags().speed_limited);
}

TEST(Servo, CommandClampedToRangeUnlessContinuous) {
  ServoSpec spec;
  spec.no_load_speed_rad_s = 1e6;  // no slewing, to see the clamp alone
  Servo s(spec, 0.0);
  s.Update(DegToRad(200), 0.0, 0.0, 0.001);
  EXPECT_NEAR(s.setpoint_rad(), DegToRad(spec.angle_max_deg), 1e-12);
  EXPECT_TRUE(s.flags().angle_limited);
  spec.continuous = true;
  Servo c(spec, 0.0);
  c.Update(DegToRad(200), 0.0, 0.0, 0.001);
  EXPECT_NEAR(c.setpoint_rad(), DegToRad(200), 1e-12);
  EXPECT_FALSE(c.flags().angle_limited);
}

TEST(Servo, TorqueSpeedCurve) {
  ServoSpec spec;
  spec.no_load_speed_rad_s = 1e6;
  Servo s(spec, 0.0);
  // Large error at rest: stall torque.
  EXPECT_NEAR(s.Update(1.0, 0.0, 0.0, 0.001), spec.stall_torque_Nm, 1e-12);
  EXPECT_TRUE(s.flags().torque_limited);
  // Driving along the motion at half the no-load speed: half the stall torque.
  ServoSpec slow = spec;
  slow.no_load_speed_rad_s = 7.0;
  Servo t(slow, 1.0);
  EXPECT_NEAR(t.Update(1.0, 0.0, 3.5, 0.001), 0.5 * slow.stall_torque_Nm, 1e-12);
  // Braking against the motion: full stall torque available.
  Servo b(slow, 0.0);
  EXPECT_NEAR(b.Update(0.0, 0.0, 3.5, 0.001), -slow.stall_torque_Nm, 1e-12);
}

}  // namespace
}  // namespace zerog
