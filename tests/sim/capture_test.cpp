// The capture pipeline: geometric enclosure on constructed cases, the static capture in both
// modes, clear aborts when a capture cannot succeed, and identical output for the same seed.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "meshed_arm.hpp"
#include "sim/arm_rig.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/ideal.hpp"
#include "sim/run.hpp"
#include "sim/trial.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

// A bar of radius 1 cm along world z at the origin, and a gripper whose tool frame puts the bar
// at grasp depth between the fingers: tool z = −x_W (approach), tool y = y_W (closing),
// tool x = z_W (bar axis).
struct GraspFixture {
  GripperSpec spec;
  Gripper gripper{spec};
  ContactWorld world;
  int fingers[2]{10, 11};
  static constexpr int kBar = 2;
  static constexpr double kRadius = 0.01;

  GraspFixture() {
    world.AddCylinder(kBar, kRadius, 0.1);
    for (int k = 0; k < 2; ++k) world.AddBox(fingers[k], gripper.FingerHalfExtents());
  }
  Eigen::Isometry3d Tool(const Vec3& offset_W) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    X.translation() = Vec3(gripper.grasp_depth_m(), 0, 0) + offset_W;
    return X;
  }
  bool Enclosed(double opening_m, const Vec3& offset_W) {
    gripper.set_opening_m(opening_m);
    const Eigen::Isometry3d X_WT = Tool(offset_W);
    for (int k = 0; k < 2; ++k) {
      const Eigen::Isometry3d X = X_WT * Eigen::Translation3d(gripper.FingerCentre_T(k));
      world.SetBodyPose(fingers[k], X.translation(), Quat(X.linear()));
    }
    world.SetBodyPose(kBar, Vec3::Zero(), Quat::Identity());
    double d[2];
    for (int k = 0; k < 2; ++k) d[k] = world.Distance(fingers[k], kBar);
    EnclosureCheck check(gripper, 0.1);
    // The bar frame: x outward (toward the gripper), z along the bar.
    return check.Enclosed(X_WT, Eigen::Isometry3d::Identity(), d, spec.touch_tolerance_m);
  }
};

TEST(Enclosure, ClosedOnTheBarIsEnclosed) {
  GraspFixture g;
  EXPECT_TRUE(g.Enclosed(2 * GraspFixture::kRadius - 0.002, Vec3::Zero()));  // pads pressed in
  EXPECT_TRUE(g.Enclosed(2 * GraspFixture::kRadius, Vec3::Zero()));          // just touching
}

TEST(Enclosure, TouchingOneFingerIsNot) {
  GraspFixture g;
  // Open wide, the bar against finger 0's pad only.
  const double w = 0.06;
  EXPECT_FALSE(g.Enclosed(w, Vec3(0, 0.5 * w - GraspFixture::kRadius, 0)));
}

TEST(Enclosure, ClosedBesideTheBarIsNot) {
  GraspFixture g;
  // Fingers shut 5 cm to the side: missed.
  EXPECT_FALSE(g.Enclosed(0.0, Vec3(0, 0.05, 0)));
  // Fingers shut short of the bar (the tool stopped 10 cm early).
  EXPECT_FALSE(g.Enclosed(0.0, Vec3(0.10, 0, 0)));
}

TEST(Enclosure, TouchingWithTheTipsOnlyIsNot) {
  GraspFixture g;
  // Tool pulled back so only the finger tips reach the bar's sides: the bar's axis lies beyond
  // the tips, outside the region between the fingers, though both pads touch it.
  const double back = 0.5 * g.spec.finger_length_m + 0.006;
  EXPECT_FALSE(g.Enclosed(2 * GraspFixture::kRadius - 0.004, Vec3(back, 0, 0)));
}

SceneSpec Static() { return LoadScene(test::ScenePath("capture_static.yaml")); }

TEST(Capture, StaticTargetIsCapturedInBothModes) {
  const RunResult r = RunScene(Static(), RunMode::kBoth, std::nullopt);
  for (const char* mode : {"emulated", "ideal"}) {
    const Json& c = r.summary[mode]["capture"];
    EXPECT_TRUE(c["captured"].get<bool>()) << mode << ": " << c.dump();
    EXPECT_TRUE(test::RanToEnd(r.summary[mode]["status"])) << mode << r.summary[mode]["status"];
    // A target at rest is caught gently: contact force within the grip's order of magnitude,
    // no rebound, and it is still at rest afterwards (below 1 cm/s).
    EXPECT_LT(r.summary[mode]["contact"]["peak_force_N"].get<double>(), 10.0) << mode;
    EXPECT_EQ(r.summary[mode]["contact"]["rebounds"], 0) << mode;
    EXPECT_LT(c["final_speed_m_s"].get<double>(), 0.01) << mode;
  }
  EXPECT_TRUE(r.summary["fidelity"]["outcomes_agree"].get<bool>());
  // Both captures close within a few planner ticks of each other.
  EXPECT_LT(std::abs(r.summary["fidelity"]["capture_time_diff_s"].get<double>()), 0.5);
}

// The same capture with the arm's cylinders as mesh files (package:// and relative paths): the
// links stand in by their hulls and the capture goes as with the primitives, in both modes.
TEST(Capture, AMeshedArmCapturesTheStaticTargetInBothModes) {
  test::ScratchDir dir("capture_meshed");
  const test::MeshedArmFiles arm = test::WriteMeshedArm(dir.path());
  const SceneSpec scene = LoadScene(
      test::ScenePath("capture_static.yaml"),
      {"arm.urdf=" + arm.urdf.string(), "arm.package_path=[" + arm.package_root.string() + "]"});
  const RunResult r = RunScene(scene, RunMode::kBoth, std::nullopt);
  for (const char* mode : {"emulated", "ideal"}) {
    const Json& c = r.summary[mode]["capture"];
    EXPECT_TRUE(c["captured"].get<bool>()) << mode << ": " << c.dump();
    EXPECT_TRUE(test::RanToEnd(r.summary[mode]["status"])) << mode << r.summary[mode]["status"];
  }
  EXPECT_TRUE(r.summary["fidelity"]["outcomes_agree"].get<bool>());
}

// The second shipped arm (capture_panda: the Panda's kinematics, meshed links standing in by
// their hulls, on a pedestal) captures the static target from the pose `zerog arm check`
// suggested, in both modes, as space_arm7 does in capture_static.
TEST(Capture, ThePandaCapturesTheStaticTargetInBothModes) {
  const RunResult r =
      RunScene(LoadScene(test::ScenePath("capture_panda.yaml")), RunMode::kBoth, std::nullopt);
  for (const char* mode : {"emulated", "ideal"}) {
    const Json& c = r.summary[mode]["capture"];
    EXPECT_TRUE(c["captured"].get<bool>()) << mode << ": " << c.dump();
    EXPECT_TRUE(test::RanToEnd(r.summary[mode]["status"])) << mode << r.summary[mode]["status"];
    EXPECT_EQ(r.summary[mode]["contact"]["rebounds"], 0) << mode;
    EXPECT_LT(c["final_speed_m_s"].get<double>(), 0.01) << mode;
  }
  EXPECT_TRUE(r.summary["fidelity"]["outcomes_agree"].get<bool>());
  // Its first touch is both pads closing on the bar at once: a strike, which the cage answers
  // with the servo torque feedforward before the grasp is left to the arm. Peak force 0.28 short
  // of the contact twin's (0.138 against 0.191 N; the tolerance 0.3); 0.34 when the feedforward
  // stopped at the pads' first contact, and the scene read `unfaithful`.
  EXPECT_LT(r.summary["fidelity"]["peak_force_err_rel"].get<double>(), 0.3);
  EXPECT_TRUE(r.summary["fidelity"]["faithful"].get<bool>()) << r.summary["status"];
}

// The straight-line baseline (arm.planner: straight_line), chosen from the scene, captures the
// static target too, in both modes, and reports its phases through the same bookkeeping: the
// capture event comes from grasp to hold. Cut at 15.5 s: it holds from 14.54 s in either mode.
TEST(Capture, TheStraightLineBaselineCapturesTheStaticTargetInBothModes) {
  const SceneSpec scene = LoadScene(test::ScenePath("capture_static.yaml"),
                                    {"arm.planner=straight_line", "duration_s=15.5"});
  const RunResult r = RunScene(scene, RunMode::kBoth, std::nullopt);
  for (const char* mode : {"emulated", "ideal"}) {
    const Json& c = r.summary[mode]["capture"];
    EXPECT_TRUE(c["captured"].get<bool>()) << mode << ": " << c.dump();
    EXPECT_EQ(c["phase"], "hold") << mode;
    EXPECT_TRUE(test::RanToEnd(r.summary[mode]["status"])) << mode << r.summary[mode]["status"];
    EXPECT_LT(r.summary[mode]["contact"]["peak_force_N"].get<double>(), 20.0) << mode;
  }
  // It is a different law: it never matches, so it captures at another time than the shipped.
  const RunResult shipped =
      RunScene(LoadScene(test::ScenePath("capture_static.yaml"), {"duration_s=15.5"}),
               RunMode::kEmulated, std::nullopt);
  EXPECT_NE(shipped.summary["capture"]["time_s"], r.summary["emulated"]["capture"]["time_s"]);
}

// The emulated held target comes to rest as the ideal one does: below 5 mm/s and 2 °/s at the
// end of each capture scene (the fidelity target for a held target). Measured at the scenes'
// seed: 1.9 / 3.0 / 2.6 mm/s and 0.48 / 0.77 / 0.63 °/s (static, drift, tumble; the ideal
// 0.3 / 0.8 / 1.5 mm/s). Over seeds 1–20 of the four capture scenes 3 of 80 still end above
// 5 mm/s, the last sample of the grasp's rocking (docs/fidelity_levers.md), so this pins the
// scenes as shipped, not the emulation at every seed. Before the state estimator and the
// gyro-fused attitude, capture_tumble ended at 29.5 mm/s and 5 °/s.
TEST(Capture, AHeldEmulatedTargetComesToRest) {
  for (const char* scene : {"capture_static.yaml", "capture_drift.yaml", "capture_tumble.yaml"}) {
    const RunResult r = RunScene(LoadScene(test::ScenePath(scene)), RunMode::kEmulated);
    const Json& c = r.summary["capture"];
    ASSERT_TRUE(c["captured"].get<bool>()) << scene << ": " << r.status;
    EXPECT_TRUE(c["detumbled"].get<bool>()) << scene;
    EXPECT_LT(c["final_speed_m_s"].get<double>(), 5e-3) << scene;
    EXPECT_LT(c["final_rate_deg_s"].get<double>(), 2.0) << scene;
  }
}

TEST(Capture, ConfirmedByEnclosureAndGripNotByTime) {
  Trial trial(Static());
  bool enclosed_before_capture = false;
  while (trial.Step()) {
    const ArmRig* arm = trial.contacts().arm();
    if (arm->planner().phase() == CapturePhase::kHold) break;
    enclosed_before_capture =
        enclosed_before_capture || arm->planner().phase() == CapturePhase::kGrasp;
  }
  const ArmRig* arm = trial.contacts().arm();
  ASSERT_EQ(arm->planner().phase(), CapturePhase::kHold);
  EXPECT_TRUE(enclosed_before_capture);
  // At the moment of capture the fingers have closed to about the bar's diameter (the pads
  // compress by grip / stiffness, a few millimetres).
  EXPECT_LT(arm->gripper().opening_m(), 0.021);
  EXPECT_GT(arm->gripper().opening_m(), 0.010);
}

TEST(Capture, OutOfReachAbortsWithAReason) {
  const SceneSpec s =
      LoadScene(test::ScenePath("capture_static.yaml"), {"target.position_m=[-1.5,0,1]"});
  IdealTrial ideal(s);
  const Json j = ideal.Run();
  EXPECT_EQ(j["capture"]["captured"], false);
  EXPECT_NE(j["status"].get<std::string>().find("aborted: fixture out of reach"), std::string::npos)
      << j["status"];
  EXPECT_LT(j["sim_time_s"].get<double>(), s.duration_s);  // it stops there, it does not hang
}

TEST(Capture, TumbleTooFastForTheArmAbortsWithAReason) {
  const SceneSpec s =
      LoadScene(test::ScenePath("capture_static.yaml"), {"target.angular_velocity_deg_s=[0,0,60]"});
  for (RunMode mode : {RunMode::kEmulated, RunMode::kIdeal}) {
    const RunResult r = RunScene(s, mode, std::nullopt);
    EXPECT_NE(r.status.find("aborted: target too fast for the arm"), std::string::npos) << r.status;
    EXPECT_FALSE(r.diverged);
  }
}

TEST(Capture, TimeoutAbortsWithAReason) {
  // A target that drifts away slowly stays reachable for a while but is never matched in time.
  const SceneSpec s = LoadScene(test::ScenePath("capture_static.yaml"), {"arm.timeout_s=2.0"});
  IdealTrial ideal(s);
  const Json j = ideal.Run();
  EXPECT_NE(j["status"].get<std::string>().find("aborted: timeout in"), std::string::npos)
      << j["status"];
}

TEST(Capture, SameSeedSameOutput) {
  const SceneSpec s = LoadScene(test::ScenePath("capture_tumble.yaml"));
  const auto a = std::filesystem::temp_directory_path() / "zerog_capture_a";
  const auto b = std::filesystem::temp_directory_path() / "zerog_capture_b";
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
  RunScene(s, RunMode::kEmulated, a);
  RunScene(s, RunMode::kEmulated, b);
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(read(a / "timeseries.csv"), read(b / "timeseries.csv"));
  EXPECT_EQ(read(a / "events.jsonl"), read(b / "events.jsonl"));
}

TEST(CaptureScene, ArmNeedsAFixture) {
  EXPECT_THROW(LoadSceneFromString("arm: {enabled: true}\n", "nofixture.yaml"), SceneError);
  try {
    LoadSceneFromString(
        "drone: {fixture: {enabled: true}}\narm:\n  enabled: true\n  urdf: nope.urdf\n",
        "badarm.yaml");
    FAIL();
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("badarm.yaml:4: arm.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("nope.urdf"), std::string::npos) << m;
  }
  try {
    LoadSceneFromString(
        "drone: {fixture: {enabled: true}}\narm:\n  enabled: true\n  initial_joints_deg: [0, 0]\n",
        "short.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("initial_joints_deg has 2 values"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace zerog
