#include "robot/ft_sensor.hpp"

#include <gtest/gtest.h>

namespace zerog {
namespace {

// An injected bias goes in before the filter and the deadband: one below the deadband reads
// as nothing, one above it reads as itself once the 200 Hz low-pass has settled.
TEST(ForceTorqueFaults, ABiasBelowTheDeadbandReadsNothingAboveItReadsItself) {
  ForceTorqueSpec spec;
  spec.noise_N = spec.noise_Nm = 0.0;
  spec.bias_N = spec.bias_Nm = 0.0;
  const double dt = 0.001;
  ForceTorqueSensor below(spec, true, 1, dt), above(spec, true, 1, dt);
  below.SetFaultBias(Vec3(0.1, 0.0, 0.0), Vec3::Zero());  // deadband 0.15 N
  above.SetFaultBias(Vec3(0.0, 0.0, -0.5), Vec3(0.0, 0.01, 0.0));
  for (int k = 0; k < 200; ++k) {
    below.Update(k, Vec3::Zero(), Vec3::Zero());
    above.Update(k, Vec3::Zero(), Vec3::Zero());
  }
  EXPECT_EQ(below.force_C(), Vec3::Zero());
  // e^(−2π·200·0.2 s) of the step is left: exact to round-off.
  EXPECT_NEAR((above.force_C() - Vec3(0.0, 0.0, -0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((above.torque_C() - Vec3(0.0, 0.01, 0.0)).norm(), 0.0, 1e-12);
}

TEST(ForceTorqueFaults, HeldKeepsTheLastReading) {
  ForceTorqueSpec spec;
  ForceTorqueSensor s(spec, false, 1, 0.001);  // exact, undelayed
  s.Update(0, Vec3(1.0, 2.0, 3.0), Vec3(0.1, 0.0, 0.0));
  s.SetHeld(true);
  s.Update(1, Vec3(5.0, 5.0, 5.0), Vec3::Zero());
  EXPECT_EQ(s.force_C(), Vec3(1.0, 2.0, 3.0));
  s.SetHeld(false);
  s.Update(2, Vec3(5.0, 5.0, 5.0), Vec3::Zero());
  EXPECT_EQ(s.force_C(), Vec3(5.0, 5.0, 5.0));
}

}  // namespace
}  // namespace zerog
