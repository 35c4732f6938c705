#include "sim/ideal.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "robot/free_body.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

TEST(Ideal, BulletFreeBodyConservesMomentumInTheLoggedState) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_ideal_test";
  std::filesystem::remove_all(dir);
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"));
  IdealTrial ideal(scene, dir);
  ideal.Run();
  // World-frame angular momentum from what was logged: H = R J Rᵀ ω_W.
  std::ifstream csv(dir / "timeseries.csv");
  std::string line;
  std::getline(csv, line);
  const Vec3 J(scene.target.inertia_kg_m2[0], scene.target.inertia_kg_m2[1],
               scene.target.inertia_kg_m2[2]);
  Vec3 H0 = Vec3::Zero();
  double worst = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    double v[14];
    for (double& x : v) {
      std::string f;
      std::getline(ss, f, ',');
      x = std::stod(f);
    }
    if (v[0] < 4.0 + 1e-9) continue;  // before the release the body rests
    const Mat3 R = Quat(v[4], v[5], v[6], v[7]).normalized().toRotationMatrix();
    const Vec3 H = R * J.asDiagonal() * R.transpose() * Vec3(v[11], v[12], v[13]);
    if (rows++ == 0) H0 = H;
    worst = std::max(worst, (H - H0).norm() / H0.norm());
  }
  EXPECT_GT(rows, 2900);
  // Bullet's implicit gyroscopic step is first order; measured drift 2e-5 over 30 s at 5°/s.
  // The CSV keeps 10 significant digits, so 1e-4 bounds integration and print round-off.
  EXPECT_LT(worst, 1e-4);
  std::filesystem::remove_all(dir);
}

TEST(Ideal, BulletBodyAgreesWithTheEmulatorsVirtualBody) {
  // Two integrators of the same torque-free motion: Bullet's implicit gyroscopic step and the
  // emulator's RK4 (fourth order, effectively exact here). Their difference is Bullet's error.
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"));
  IdealTrial ideal(scene);
  FreeBody rk4 = FreeBody::FromSpec(scene.target);
  for (bool more = true; more;) {
    more = ideal.Step();
    if (ideal.time_s() > ideal.release_s() + 1e-9) rk4.Step(scene.physics.dt_s);
  }
  const FreeBodyState b = ideal.state(), r = rk4.state();
  EXPECT_LT((b.p_W - r.p_W).norm(), 1e-9);  // straight-line drift: both exact
  // First-order error ~ ω² dt t ≈ 0.087² · 1e-3 · 30 ≈ 2e-4 rad; 1e-3 rad (0.06°) bounds it.
  EXPECT_LT(b.q_WC.angularDistance(r.q_WC), 1e-3);
  EXPECT_LT((b.w_C - r.w_C).norm(), 1e-3 * r.w_C.norm());
}

TEST(Ideal, FreeDriftEmulationIsFaithful) {
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"));
  const RunResult r = RunScene(scene, RunMode::kBoth);
  ASSERT_EQ(r.status, "ok");
  const Json& f = r.summary["fidelity"];
  // docs/design.md §4 figures: emulated cage within 5 mm and 0.5° RMS of the ideal free body.
  EXPECT_LT(f["pre_contact_pos_err_rms_m"].get<double>(), 5e-3);
  EXPECT_LT(f["pre_contact_att_err_rms_deg"].get<double>(), 0.5);
  EXPECT_TRUE(r.summary["emulated"]["envelope"]["ok"].get<bool>());
}

TEST(Ideal, TumbleBeyondTheServosIsAnEnvelopeViolationNotADivergence) {
  // 600°/s about the cage x axis: servo 2 would have to turn at 10.5 rad/s, its no-load speed
  // is 7 rad/s.
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"),
                                    {"target.angular_velocity_deg_s=[600, 0, 0]", "duration_s=8"});
  const RunResult r = RunScene(scene, RunMode::kEmulated);
  EXPECT_FALSE(r.diverged);
  EXPECT_FALSE(r.summary["envelope"]["ok"].get<bool>());
  EXPECT_EQ(r.status.rfind("envelope: servo2 rate", 0), 0u) << r.status;
}

TEST(Ideal, YawFasterThanTheVehicleIsAnEnvelopeViolation) {
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"),
                                    {"target.angular_velocity_deg_s=[0, 0, 500]", "duration_s=8"});
  const RunResult r = RunScene(scene, RunMode::kEmulated);
  EXPECT_FALSE(r.diverged);
  bool yaw = false;
  for (const auto& v : r.summary["envelope"]["violations"]) yaw |= v["what"] == "yaw rate";
  EXPECT_TRUE(yaw) << r.summary["envelope"].dump();
}

// The ideal reference's guard: a contact law 1e6 times too stiff for the 1 ms step, struck at
// 1 m/s, pushes the free body with a force no lab contact reaches; the run stops and says where.
TEST(Ideal, DivergenceNamesStepBodyAndQuantity) {
  const RunResult r = RunScene(LoadScene(test::ScenePath("probe_impact.yaml"),
                                         {"contact.stiffness_N_m=1e9", "probe.start_s=4.2",
                                          "probe.speed_m_s=1", "duration_s=5"}),
                               RunMode::kIdeal);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.status.rfind("diverged: step ", 0), 0u) << r.status;
  EXPECT_NE(r.status.find("s), contact: |force_W| = "), std::string::npos) << r.status;
  EXPECT_NE(r.status.find(" N exceeds 100000 N"), std::string::npos) << r.status;
}

}  // namespace
}  // namespace zerog
