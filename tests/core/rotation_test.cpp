#include "core/rotation.hpp"

#include <gtest/gtest.h>

#include "core/number_text.hpp"
#include "core/random.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

TEST(Rotation, EquationOneIsOrthonormalWithDeterminantOne) {
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Euler e{(rng.Uniform() * 2 - 1) * kPi, (rng.Uniform() - 0.5) * kPi,
                  (rng.Uniform() * 2 - 1) * kPi};
    const Mat3 R = RotationFromEuler(e);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), test::kRoundOff);
    EXPECT_NEAR(R.determinant(), 1.0, test::kRoundOff);
  }
}

TEST(Rotation, MatchesIntrinsicZYX) {
  const Euler e{0.3, -0.7, 2.1};
  const Mat3 expected = RotZ(e.yaw_rad) * RotY(e.pitch_rad) * RotX(e.roll_rad);
  EXPECT_LT((RotationFromEuler(e) - expected).norm(), test::kRoundOff);
}

TEST(Rotation, ErratumEntryTwoTwo) {
  // The paper prints sψ sθ sφ − cψ cφ; the correct entry is sψ sθ sφ + cψ cφ.
  const Euler e{0.4, 0.2, -0.9};
  const double sf = std::sin(e.roll_rad), cf = std::cos(e.roll_rad);
  const double st = std::sin(e.pitch_rad);
  const double sp = std::sin(e.yaw_rad), cp = std::cos(e.yaw_rad);
  EXPECT_NEAR(RotationFromEuler(e)(1, 1), sp * st * sf + cp * cf, test::kRoundOff);
}

TEST(Rotation, EulerRoundTrip) {
  Rng rng(11);
  for (int i = 0; i < 1000; ++i) {
    const Euler e{(rng.Uniform() * 2 - 1) * 3.1, (rng.Uniform() - 0.5) * 3.1,
                  (rng.Uniform() * 2 - 1) * 3.1};
    const Euler back = EulerFromRotation(RotationFromEuler(e));
    // Away from gimbal lock (|pitch| < 89°) the inverse is well conditioned.
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-9);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-9);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-9);
  }
}

TEST(Rotation, SignsInTheZUpFrame) {
  // Positive pitch tilts the thrust axis (body z) toward +x, positive roll toward −y.
  const Vec3 z_pitch = RotationFromEuler({0.0, 0.1, 0.0}) * Vec3::UnitZ();
  const Vec3 z_roll = RotationFromEuler({0.1, 0.0, 0.0}) * Vec3::UnitZ();
  EXPECT_GT(z_pitch.x(), 0.0);
  EXPECT_LT(z_roll.y(), 0.0);
}

TEST(Rotation, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
}

// The rotation vector of a quaternion and back, against Eigen's angle-axis form, from 1e-9 rad
// to near π, either sign of w, unit or scaled by 1.001: the series branch (below 0.02 rad) and
// the atan2 branch agree with AngleAxisd to a few ulps of the angle (6e-16 relative: each form
// rounds two or three times), and with QuatFromRotationVector they round-trip.
TEST(Rotation, RotationVectorFromQuatMatchesAngleAxis) {
  Rng rng(7);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    Vec3 axis(rng.Normal(), rng.Normal(), rng.Normal());
    axis.normalize();
    const double angle = std::pow(10.0, -9.0 + 9.5 * rng.Uniform()) * (k % 7 == 0 ? 0.1 : 1.0);
    if (angle >= kPi) continue;
    const Vec3 phi = std::min(angle, 3.1) * axis;
    Quat q = QuatFromRotationVector(phi);
    if (k % 2) q.coeffs() *= -1.0;        // the same rotation
    if (k % 3 == 0) q.coeffs() *= 1.001;  // not unit
    const Eigen::AngleAxisd aa(q);
    const Vec3 want = aa.angle() * aa.axis();
    const Vec3 got = RotationVectorFromQuat(q);
    const double err = (got - want).norm() / want.norm();
    worst = std::max(worst, err);
    EXPECT_LT(err, 6e-16) << "angle " << want.norm();
    EXPECT_LT((got - phi).norm(), 1e-15 * std::max(1.0, phi.norm()) + 2e-16 * phi.norm());
  }
  RecordProperty("worst_relative_error", NumberText(worst));
}

}  // namespace
}  // namespace zerog
