// zerog arm check (sim/arm_check.hpp): the report's figures against what a trial does with them.

#include "sim/arm_check.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "meshed_arm.hpp"
#include "sim/run.hpp"
#include "sim/scene/scene.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

std::string JointsSet(const std::vector<double>& q_deg) {
  std::string s = "arm.initial_joints_deg=[";
  for (std::size_t i = 0; i < q_deg.size(); ++i) s += (i ? ", " : "") + std::to_string(q_deg[i]);
  return s + "]";
}

// The shipped static capture with either shipped arm, and with a lab's own arm as a user brings
// it (meshed_arm7: collision meshes behind package:// and relative URIs, found through
// arm.package_path): the target's path is inside the reach and solvable at every sample, and
// the pose the check suggests is one the arm captures from, emulated and ideal alike: the
// suggestion is judged by a trial, not by the check's own arithmetic.
TEST(ArmCheck, TheSuggestedPoseFacesTheTargetAndCapturesIt) {
  test::ScratchDir dir("arm_check_meshed");
  const test::MeshedArmFiles meshed = test::WriteMeshedArm(dir.path());
  const std::vector<std::string> own = {"arm.urdf=" + meshed.urdf.string(),
                                        "arm.package_path=[" + meshed.package_root.string() + "]"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"capture_static.yaml", {}}, {"capture_panda.yaml", {}}, {"capture_static.yaml", own}};
  for (const auto& [file, sets] : cases) {
    SCOPED_TRACE(file + (sets.empty() ? "" : " with meshed_arm7"));
    const ArmCheck c = CheckArm(LoadScene(test::ScenePath(file), sets));
    EXPECT_TRUE(c.ok()) << c.text;
    ASSERT_FALSE(c.path.empty());
    for (const ArmPathSample& p : c.path) {
      EXPECT_TRUE(p.in_reach && p.ik_ok) << "t = " << p.t_s << "\n" << c.text;
      EXPECT_GT(p.manipulability, 0.0);
    }
    ASSERT_EQ(c.suggested_joints_deg.size(), 7u) << c.text;
    EXPECT_NE(c.text.find("arm.initial_joints_deg: ["), std::string::npos);
    std::vector<std::string> with_pose = sets;
    with_pose.push_back(JointsSet(c.suggested_joints_deg));
    const RunResult r = RunScene(LoadScene(test::ScenePath(file), with_pose), RunMode::kBoth);
    EXPECT_TRUE(r.summary["emulated"]["capture"]["captured"].get<bool>()) << r.status;
    EXPECT_TRUE(r.summary["ideal"]["capture"]["captured"].get<bool>()) << r.status;
  }
}

// An arm 5 m from a target it cannot reach (1.46 m from its shoulder): every sample out of
// reach, no joint solution, no suggestion, and the problems say so.
TEST(ArmCheck, ATargetOutOfReachIsAProblemWithItsCount) {
  const ArmCheck c = CheckArm(
      LoadScene(test::ScenePath("capture_static.yaml"), {"arm.base_position_m=[5.0, 0.0, 0.35]"}));
  EXPECT_FALSE(c.ok());
  ASSERT_FALSE(c.path.empty());
  for (const ArmPathSample& p : c.path) EXPECT_FALSE(p.in_reach || p.ik_ok);
  EXPECT_TRUE(c.suggested_joints_deg.empty());
  ASSERT_GE(c.problems.size(), 2u) << c.text;
  EXPECT_NE(c.problems[0].find("out of reach at " + std::to_string(c.path.size()) + " of"),
            std::string::npos)
      << c.problems[0];
}

// A start outside the limits is refused when the scene loads, naming every joint outside with
// its value and its limits (not only the first).
TEST(ArmCheck, AnInitialPoseOutsideTheLimitsNamesEveryJointWithValueAndLimits) {
  try {
    LoadScene(test::ScenePath("capture_static.yaml"),
              {"arm.initial_joints_deg=[-300, -45, -58, 300, -92.5, -43.5, -10.5]"});
    FAIL() << "accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("joint 'shoulder_roll' at -300 deg, limits [-269.978, 269.978] deg"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("joint 'elbow_pitch' at 300 deg"), std::string::npos) << m;
  }
}

TEST(ArmCheck, ASceneWithoutAnArmIsAnError) {
  EXPECT_THROW(CheckArm(LoadScene(test::ScenePath("free_drift.yaml"))), std::runtime_error);
}

}  // namespace
}  // namespace zerog
