// The capture planner on inputs made by hand: the stall abort, and exceeded limits that print
// the digits that show them; the bookkeeping every capture law shares; the law the scene names.
#include "arm/capture_planner.hpp"

#include <gtest/gtest.h>

#include "arm/straight_line_planner.hpp"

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

// A law that only reports phases (as a law outside C++ does): grasp to hold is the capture, rest
// its time, an abort keeps the note as its reason and ends the bookkeeping.
class PhasesOnly : public CaptureLaw {
 public:
  PlannerCommand Tick(const PlannerInputs&) override { return {}; }
};

TEST(CaptureLaw, PhaseChangesKeepTheSharedBookkeeping) {
  PhasesOnly law;
  law.ChangePhase(1.0, CapturePhase::kHold);  // not from grasp: no capture
  EXPECT_FALSE(law.captured_s().has_value());
  law.ChangePhase(2.0, CapturePhase::kGrasp);
  law.ChangePhase(2.5, CapturePhase::kHold, "caught");
  ASSERT_TRUE(law.captured_s().has_value());
  EXPECT_EQ(*law.captured_s(), 2.5);
  law.ChangePhase(3.0, CapturePhase::kRest);
  EXPECT_EQ(law.rest_s().value_or(-1.0), 3.0);
  law.ChangePhase(4.0, CapturePhase::kAborted, "gave up");
  EXPECT_EQ(law.abort_reason(), "gave up");
  law.ChangePhase(5.0, CapturePhase::kGrasp);  // nothing after an abort
  EXPECT_EQ(law.phase(), CapturePhase::kAborted);
  const auto tr = law.TakeTransitions();
  ASSERT_EQ(tr.size(), 5u);
  EXPECT_EQ(tr[2].note, "caught");
  EXPECT_TRUE(law.TakeTransitions().empty());
}

TEST(CaptureLaw, TheSceneKeyPicksTheLaw) {
  CaptureLawContext c;
  EXPECT_NE(dynamic_cast<CapturePlanner*>(MakeCaptureLaw(c).get()), nullptr);
  c.spec.planner = PlannerKind::kStraightLine;
  EXPECT_NE(dynamic_cast<StraightLinePlanner*>(MakeCaptureLaw(c).get()), nullptr);
  EXPECT_TRUE(PhaseNamed("close_in") == CapturePhase::kCloseIn);
  EXPECT_FALSE(PhaseNamed("nonesuch").has_value());
}

}  // namespace
}  // namespace zerog
