// The arm against itself and the floor (arm.self_collision, sim/arm_rig.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "arm/capture_law.hpp"
#include "core/random.hpp"
#include "sim/arm_rig.hpp"
#include "sim/contact.hpp"
#include "sim/scene/scene.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

bool Has(const std::vector<std::pair<std::string, std::string>>& pairs, const std::string& a,
         const std::string& b) {
  return std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) {
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
  });
}

// Adjacent bodies (one joint apart, or joined by a fixed joint) are never checked, as URDF
// users expect; bodies two joints apart are; an excluded pair is not.
TEST(SelfCollision, AdjacentBodiesAreNeverCheckedAndOthersAre) {
  ContactWorld world;
  const ArmRig rig(LoadScene(test::ScenePath("capture_static.yaml")), world);
  const auto pairs = rig.CheckedPairs();
  EXPECT_FALSE(Has(pairs, "upper_boom_link", "lower_boom_link"));  // the elbow joint
  EXPECT_FALSE(Has(pairs, "wrist_roll_link", "tool0"));            // a fixed joint
  EXPECT_FALSE(Has(pairs, "wrist_yaw_link", "tool0"));             // one movable joint, through it
  EXPECT_FALSE(Has(pairs, "finger0", "finger1"));
  EXPECT_FALSE(Has(pairs, "finger0", "tool0"));
  EXPECT_TRUE(Has(pairs, "upper_boom_link", "wrist_pitch_link"));
  EXPECT_TRUE(Has(pairs, "shoulder_roll_link", "finger0"));
  EXPECT_TRUE(Has(pairs, "lower_boom_link", "floor"));
  ContactWorld world2;
  const ArmRig excluded(
      LoadScene(test::ScenePath("capture_static.yaml"),
                {"arm.self_collision.exclude=[\"wrist_pitch_link:upper_boom_link\"]"}),
      world2);
  EXPECT_FALSE(Has(excluded.CheckedPairs(), "upper_boom_link", "wrist_pitch_link"));
  EXPECT_EQ(excluded.CheckedPairs().size() + 1, pairs.size());
}

// The shipped ready pose is clear of itself and of the floor, by what the geometry says: its
// lowest links hang 0.35–0.5 m above the floor (the base stands at 0.35 m), so the closest
// checked pair is well beyond the margin. (A floor slab left at the world origin instead of
// below z = 0 put its top at 0.5 m and stopped this pose at once.)
TEST(SelfCollision, TheReadyPoseIsClearOfItselfAndTheFloor) {
  ContactWorld world;
  const ArmRig rig(LoadScene(test::ScenePath("capture_static.yaml")), world);
  const ArmRig::Clearance c = rig.ClosestCheckedPair();
  EXPECT_GT(c.distance_m, 0.05) << c.a << " / " << c.b;
}

// The same for the shipped panda (capture_panda): its initial pose is clear by more than the
// margin, and the pairs it checks include the wrist's two-apart links (panda_link5 and
// panda_link7 sit 0.088 m apart, axis to axis, around joint 6) but not the adjacent ones.
TEST(SelfCollision, ThePandaStartsClearAndChecksItsWrist) {
  ContactWorld world;
  const ArmRig rig(LoadScene(test::ScenePath("capture_panda.yaml")), world);
  const ArmRig::Clearance c = rig.ClosestCheckedPair();
  EXPECT_GT(c.distance_m, 0.005) << c.a << " / " << c.b;
  const auto pairs = rig.CheckedPairs();
  EXPECT_TRUE(Has(pairs, "panda_link5", "panda_link7"));
  EXPECT_FALSE(Has(pairs, "panda_link6", "panda_link7"));
  EXPECT_FALSE(Has(pairs, "panda_link0", "panda_link1"));
}

// At random joint vectors within the limits the closest checked pair is never an adjacent one
// (the check cannot name what it does not check), and its distance agrees with FCL's for that
// pair in the contact world's own terms: ≤ 0 means overlap.
TEST(SelfCollision, RandomPosesNameOnlyCheckedPairs) {
  ContactWorld world;
  ArmRig rig(LoadScene(test::ScenePath("capture_static.yaml")), world);
  const auto pairs = rig.CheckedPairs();
  const ArmModel& m = rig.kinematics().model();
  Rng rng(3);
  int overlapping = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      q[i] = m.q_min_rad[i] + (m.q_max_rad[i] - m.q_min_rad[i]) * rng.Uniform();
    }
    rig.SetConfiguration(q, 0.08);
    const ArmRig::Clearance c = rig.ClosestCheckedPair();
    ASSERT_FALSE(c.a.empty());
    EXPECT_TRUE(Has(pairs, c.a, c.b)) << c.a << " / " << c.b;
    overlapping += c.distance_m <= 0.0;
  }
  // Over the ±270° joint ranges the arm folds onto itself or the floor in many poses: the check
  // sees it (a check that never fires would pass the line above too).
  EXPECT_GT(overlapping, 30);
}

// A law that pulls the tool straight back toward the arm's shoulder and down: the resolved-rate
// step folds the elbow until the arm meets itself or the floor. The rig stops it there with the
// pair named, the capture aborts with that reason, and the joints stay where they stopped.
class FoldLaw : public CaptureLaw {
 public:
  explicit FoldLaw(Vec3 toward_W) : toward_W_(toward_W) {}
  PlannerCommand Tick(const PlannerInputs& in) override {
    if (phase() == CapturePhase::kIdle) ChangePhase(in.t_s, CapturePhase::kApproach, "fold");
    PlannerCommand c;
    if (phase() != CapturePhase::kAborted) {
      c.V_WT.head<3>() = 0.2 * (toward_W_ - in.X_WT.translation()).normalized();
    }
    return c;
  }

 private:
  Vec3 toward_W_;
};

TEST(SelfCollision, FoldingTheArmOntoItselfStopsItWithTheNamedReason) {
  const SceneSpec scene = LoadScene(test::ScenePath("capture_static.yaml"));
  ContactWorld world;
  ArmRig rig(scene, world);
  const Vec3 base(scene.arm.base_position_m[0], scene.arm.base_position_m[1], 0.0);
  rig.SetPlanner(std::make_unique<FoldLaw>(base));
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.translation() = Vec3(-5.0, 0.0, 1.0);  // the target far away: nothing else to touch
  const double dt = 1e-3;
  double t = 0.0;
  for (; t < 20.0 && rig.safety_stop().empty(); t += dt) rig.Step(t, dt, X_WF, PlannerInputs{});
  ASSERT_FALSE(rig.safety_stop().empty()) << "the arm never stopped";
  EXPECT_NE(rig.safety_stop().find("imminent"), std::string::npos) << rig.safety_stop();
  EXPECT_EQ(rig.planner().phase(), CapturePhase::kAborted);
  EXPECT_EQ(rig.planner().abort_reason(), rig.safety_stop());
  const Eigen::VectorXd stopped = rig.q();
  for (int k = 0; k < 500; ++k, t += dt) rig.Step(t, dt, X_WF, PlannerInputs{});
  EXPECT_LT((rig.q() - stopped).norm(), 1e-12);
  EXPECT_LT(rig.ClosestCheckedPair().distance_m, scene.arm.self_collision.margin_m);
}

}  // namespace
}  // namespace zerog
