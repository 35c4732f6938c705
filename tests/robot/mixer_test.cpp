#include "robot/mixer.hpp"

#include <gtest/gtest.h>

namespace zerog {
namespace {

class MixerTest : public ::testing::Test {
 protected:
  // Wrench produced at steady state by the throttles the mixer chose.
  Eigen::Vector4d Produced(const MixerOutput& out) const {
    Eigen::Vector4d w2;
    for (int i = 0; i < 4; ++i) {
      const double w = rotors.SteadyOmega(out.throttle[i]);
      w2[i] = w * w;
    }
    return rotors.allocation() * w2;
  }
  RotorSpec spec;
  RotorSet rotors{spec, 0.115};
  Mixer mixer{rotors};
};

TEST_F(MixerTest, UnsaturatedWrenchIsReproducedExactly) {
  const Vec3 tau(0.05, -0.03, 0.02);
  const MixerOutput out = mixer.Mix(9.0, tau);
  EXPECT_FALSE(out.saturated());
  const Eigen::Vector4d u = Produced(out);
  EXPECT_NEAR(u[0], 9.0, 1e-9);
  EXPECT_NEAR(u[1], tau.x(), 1e-9);
  EXPECT_NEAR(u[2], tau.y(), 1e-9);
  EXPECT_NEAR(u[3], tau.z(), 1e-9);
}

TEST_F(MixerTest, YawIsGivenUpBeforeRollPitch) {
  const Vec3 tau(0.2, 0.0, 5.0);  // yaw far beyond what the rotors can give
  const MixerOutput out = mixer.Mix(9.0, tau);
  EXPECT_TRUE(out.yaw_limited);
  EXPECT_FALSE(out.roll_pitch_limited);
  const Eigen::Vector4d u = Produced(out);
  EXPECT_NEAR(u[1], 0.2, 1e-9);  // roll kept
  EXPECT_NEAR(u[0], 9.0, 1e-9);  // thrust kept
  EXPECT_GT(u[3], 0.0);          // some yaw, same sign
  EXPECT_LT(u[3], 5.0);
}

TEST_F(MixerTest, ThrustIsShiftedToKeepRollPitch) {
  const MixerOutput out = mixer.Mix(29.5, Vec3(0.3, 0.0, 0.0));
  EXPECT_TRUE(out.thrust_limited);
  EXPECT_FALSE(out.roll_pitch_limited);
  EXPECT_NEAR(Produced(out)[1], 0.3, 1e-9);
  for (double d : out.throttle) {
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, 1.0);
  }
}

TEST_F(MixerTest, ImpossibleRollIsScaledAndFlagged) {
  const MixerOutput out = mixer.Mix(9.0, Vec3(50.0, 0.0, 0.0));
  EXPECT_TRUE(out.roll_pitch_limited);
  const Eigen::Vector4d u = Produced(out);
  EXPECT_GT(u[1], 0.0);
  EXPECT_LT(u[1], 50.0);
}

}  // namespace
}  // namespace zerog
