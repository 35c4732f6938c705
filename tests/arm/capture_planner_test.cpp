// The capture planner on inputs made by hand: the stall abort, and exceeded limits that print
// the digits that show them.
#include "arm/capture_planner.hpp"

#include <gtest/gtest.h>

namespace zerog {
namespace {

// A fixture at rest 0.6 m in front of the shoulder; the tool is held where it is (it never
// moves, whatever the planner asks), so the approach makes no progress.
PlannerInputs Still(double t_s) {
  PlannerInputs in;
  in.t_s = t_s;
  in.fixture.valid = true;
  in.fixture.p_W = Vec3(0.6, 0.0, 1.0);
  in.X_WT.translation() = Vec3(0.2, 0.0, 1.0);
  return in;
}

TEST(CapturePlanner, AnApproachThatMakesNoProgressAbortsAsStalledWithTheRemainingError) {
  ArmSpec spec;
  spec.start_s = 0.0;
  CapturePlanner planner(spec, CaptureTarget{}, Vec3::Zero(), 2.0);
  const double dt = 1.0 / spec.control_rate_hz;
  double t = 0.0;
  while (planner.phase() != CapturePhase::kAborted && t < spec.timeout_s - 1.0) {
    planner.Tick(Still(t));
    t += dt;
  }
  ASSERT_EQ(planner.phase(), CapturePhase::kAborted) << planner.abort_reason();
  const std::string& why = planner.abort_reason();
  EXPECT_EQ(why.rfind("stalled in approach: no progress toward the pre-grasp pose", 0), 0u) << why;
  EXPECT_NE(why.find(" m / "), std::string::npos) << why;
  // The stall is declared stall_s after the approach's last progress (its first tick here), not
  // at the timeout.
  EXPECT_LT(t, spec.start_s + spec.observe_s + spec.stall_s + 0.1);
}

TEST(CapturePlanner, AnExceededTorqueLimitPrintsTheDigitsThatShowIt) {
  ArmSpec spec;
  spec.start_s = 0.0;
  CapturePlanner planner(spec, CaptureTarget{}, Vec3::Zero(), 2.0);
  PlannerInputs in = Still(0.0);
  in.cage_torque_Nm = spec.max_contact_torque_Nm * (1.0 + 1e-4);
  planner.Tick(in);
  ASSERT_EQ(planner.phase(), CapturePhase::kAborted);
  EXPECT_EQ(planner.abort_reason(), "excessive contact torque: 4.0004 N m (limit 4 N m)");
}

}  // namespace
}  // namespace zerog
