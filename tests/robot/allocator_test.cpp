#include "robot/allocator.hpp"

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace zerog {
namespace {

ServoSpec Continuous() {
  ServoSpec s;
  s.continuous = true;
  return s;
}

TEST(Allocator, ReproducesAnyCageOrientationUnderAnyModestTilt) {
  const AttitudeAllocator alloc(Continuous(), Continuous(), DegToRad(5.0));
  Rng rng(21);
  int solved = 0;
  for (int i = 0; i < 2000; ++i) {
    const Quat q = Quat(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double roll = DegToRad(40.0 * (rng.Uniform() - 0.5));
    const double pitch = DegToRad(40.0 * (rng.Uniform() - 0.5));
    const Allocation a = alloc.Solve(q.toRotationMatrix(), roll, pitch, Allocation{});
    if (a.near_lock || a.unreachable) {
      EXPECT_GT(a.residual_rad, 0.0);  // flagged cases leave an error, and say so
      continue;
    }
    ++solved;
    const Mat3 got = AttitudeAllocator::CageFrom(a.yaw_rad, roll, pitch, a.alpha_rad, a.beta_rad);
    // Closed form, a handful of trigonometric operations: round-off only.
    EXPECT_LT((got - q.toRotationMatrix()).norm(), 1e-9);
    EXPECT_LT(a.residual_rad, 1e-7);
    EXPECT_TRUE(a.within_limits);
  }
  // Unsolvable: the lock cap (cage x within 5° of the yaw axis) and, under tilt, the caps of cage
  // x axes steeper than the tilt allows; with tilts up to ±20° that is a few per cent.
  EXPECT_GT(solved, 1800);
}

TEST(Allocator, LevelVehicleGivesTheCagesZYXAngles) {
  const AttitudeAllocator alloc(ServoSpec{}, ServoSpec{}, DegToRad(5.0));
  const Euler e{DegToRad(30), DegToRad(-20), DegToRad(50)};
  const Allocation a = alloc.Solve(RotationFromEuler(e), 0.0, 0.0, Allocation{});
  EXPECT_NEAR(a.yaw_rad, e.yaw_rad, 1e-12);
  EXPECT_NEAR(a.alpha_rad, e.pitch_rad, 1e-12);
  EXPECT_NEAR(a.beta_rad, e.roll_rad, 1e-12);
}

TEST(Allocator, ServosCancelTheTilt) {
  // Cage level, vehicle pitched 10° to accelerate: servo 1 takes the pitch back.
  const AttitudeAllocator alloc(ServoSpec{}, ServoSpec{}, DegToRad(5.0));
  const Allocation a = alloc.Solve(Mat3::Identity(), 0.0, DegToRad(10), Allocation{});
  EXPECT_NEAR(a.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(a.alpha_rad, DegToRad(-10), 1e-12);
  EXPECT_NEAR(a.beta_rad, 0.0, 1e-12);
}

TEST(Allocator, StaysOnTheBranchItIsOnThroughASlowTumble) {
  const AttitudeAllocator alloc(Continuous(), Continuous(), DegToRad(5.0));
  Allocation prev;
  const Vec3 axis = Vec3(1.0, 0.4, 0.2).normalized();
  for (int k = 0; k < 3600; ++k) {  // one full turn in 0.1° steps
    const Mat3 M = Eigen::AngleAxisd(DegToRad(0.1 * k), axis).toRotationMatrix();
    const Allocation a = alloc.Solve(M, 0.0, 0.0, prev);
    ASSERT_FALSE(a.near_lock);
    if (k > 0) {
      // A 0.1° step of the cage never needs more than a few degrees of any command.
      EXPECT_LT(std::abs(a.yaw_rad - prev.yaw_rad), DegToRad(3));
      EXPECT_LT(std::abs(a.alpha_rad - prev.alpha_rad), DegToRad(3));
      EXPECT_LT(std::abs(a.beta_rad - prev.beta_rad), DegToRad(3));
    }
    EXPECT_LT(a.residual_rad, 1e-7);
    prev = a;
  }
}

TEST(Allocator, GimbalLockIsReportedNotHidden) {
  const AttitudeAllocator alloc(Continuous(), Continuous(), DegToRad(5.0));
  Allocation prev;
  prev.yaw_rad = 0.3;
  // Cage x axis straight up.
  const Mat3 M = RotY(DegToRad(-90)) * RotX(DegToRad(20));
  const Allocation a = alloc.Solve(M, DegToRad(3), DegToRad(-2), prev);
  EXPECT_TRUE(a.near_lock);
  EXPECT_DOUBLE_EQ(a.yaw_rad, 0.3);  // yaw held
  const Mat3 got =
      AttitudeAllocator::CageFrom(a.yaw_rad, DegToRad(3), DegToRad(-2), a.alpha_rad, a.beta_rad);
  EXPECT_NEAR(a.residual_rad, Eigen::AngleAxisd(got.transpose() * M).angle(), 1e-12);
}

TEST(Allocator, ServoRangeForcesTheOtherBranchOrIsFlagged) {
  ServoSpec narrow;
  narrow.angle_min_deg = -100;
  narrow.angle_max_deg = 100;
  const AttitudeAllocator alloc(narrow, narrow, DegToRad(5.0));
  // Cage rolled 150°: β = 150° is out of range, the other branch (ψ + π, π − α, β − π) has
  // β = −30°, α = 180° − 10°: also out of range for servo 1. Nothing fits: flagged.
  const Allocation a = alloc.Solve(RotationFromEuler({DegToRad(150), DegToRad(10), 0}), 0, 0, {});
  EXPECT_FALSE(a.within_limits);
  EXPECT_GT(a.residual_rad, DegToRad(10));
  EXPECT_LE(a.alpha_rad, DegToRad(100) + 1e-12);
  EXPECT_LE(a.beta_rad, DegToRad(100) + 1e-12);
  // With a wider servo 1 the second branch fits exactly.
  ServoSpec wide;
  wide.angle_min_deg = -180;
  wide.angle_max_deg = 180;
  const AttitudeAllocator alloc2(wide, narrow, DegToRad(5.0));
  const Allocation b = alloc2.Solve(RotationFromEuler({DegToRad(150), DegToRad(10), 0}), 0, 0, {});
  EXPECT_TRUE(b.within_limits);
  EXPECT_LT(b.residual_rad, 1e-7);
}

}  // namespace
}  // namespace zerog
