#include "sim/ideal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "robot/free_body.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

TEST(Ideal, FreeBodyConservesMomentumInTheLoggedState) {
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
    if (v[0] < ideal.release_s() + 1e-9) continue;  // before the release the body rests
    const Mat3 R = Quat(v[4], v[5], v[6], v[7]).normalized().toRotationMatrix();
    const Vec3 H = R * J.asDiagonal() * R.transpose() * Vec3(v[11], v[12], v[13]);
    if (rows++ == 0) H0 = H;
    worst = std::max(worst, (H - H0).norm() / H0.norm());
  }
  EXPECT_GT(rows, 2900);
  // The RK4 body keeps H to round-off (ideal.angular_momentum_drift_rel); what is left is the
  // CSV's 10 significant digits on q and ω, a few 1e-10 relative: 1e-8 bounds the print.
  EXPECT_LT(worst, 1e-8);
  std::filesystem::remove_all(dir);
}

TEST(Ideal, BodyAgreesWithTheEmulatorsVirtualBody) {
  // The same RK4 integrator as the emulator's virtual body, sub-stepped: the two differ by the
  // virtual body's own (fourth-order) error, ~(ω dt)⁴ per step at 5°/s, far below 1e-9.
  const SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"));
  IdealTrial ideal(scene);
  FreeBody rk4 = FreeBody::FromSpec(scene.target);
  for (bool more = true; more;) {
    more = ideal.Step();
    if (ideal.time_s() > ideal.release_s() + 1e-9) rk4.Step(scene.physics.dt_s);
  }
  const FreeBodyState b = ideal.state(), r = rk4.state();
  EXPECT_LT((b.p_W - r.p_W).norm(), 1e-9);  // straight-line drift: both exact
  EXPECT_LT(b.q_WC.angularDistance(r.q_WC), 1e-9);
  EXPECT_LT((b.w_C - r.w_C).norm(), 1e-9 * r.w_C.norm());
}

// The intermediate-axis tumble (J = [0.01, 0.02, 0.03] kg m², spin 30°/s about the middle axis,
// perturbed by 1°/s about the others, dt = 1 ms): the spin turns over within the 36 s after the
// release, the hardest case of torque-free motion for an integrator. Bullet's rigid body, the
// reference before, drifted |H - H0| / |H0| by 3.3e-4 and T by 4.3e-4 here; the sub-stepped RK4
// body keeps H's magnitude and direction to round-off (measured 2.0e-14 and 8.5e-14 rad). The
// bound, 1e-6, is three decades below the smallest error the reference judges (the emulated
// cage's 0.27° RMS attitude error in free drift, 5e-3 rad) and seven above round-off, so
// neither a loose reference nor a change of compiler or flags slips through.
TEST(Ideal, IntermediateAxisTumbleKeepsAngularMomentumMagnitudeAndDirection) {
  SceneSpec scene = LoadScene(test::ScenePath("free_drift.yaml"),
                              {"target.inertia_kg_m2=[0.01, 0.02, 0.03]",
                               "target.angular_velocity_deg_s=[1, 30, 1]", "physics.dt_s=0.001"});
  // 36 s after the release, wherever the scene puts it.
  scene.duration_s = IdealTrial(scene).release_s() + 36.0;
  IdealTrial ideal(scene);
  Vec3 H0 = Vec3::Zero();
  double min_wy = 1.0, magnitude = 0.0, direction_rad = 0.0, energy = 0.0, T0 = 0.0;
  for (bool more = true; more;) {
    more = ideal.Step();
    if (ideal.time_s() < ideal.release_s() + 0.5e-3) continue;  // at rest before the release
    const Vec3 H = ideal.AngularMomentum_W();
    if (H0.isZero()) {
      H0 = H;
      T0 = ideal.KineticEnergy_J();
    }
    magnitude = std::max(magnitude, std::abs(H.norm() / H0.norm() - 1.0));
    direction_rad = std::max(direction_rad, std::atan2(H.cross(H0).norm(), H.dot(H0)));
    energy = std::max(energy, std::abs(ideal.KineticEnergy_J() / T0 - 1.0));
    min_wy = std::min(min_wy, ideal.state().w_C.y());
  }
  EXPECT_EQ(ideal.status(), "ok");
  EXPECT_NEAR(ideal.time_s() - ideal.release_s(), 36.0, 1e-9);
  EXPECT_LT(min_wy, -0.4);  // it did turn over (30°/s = 0.52 rad/s about +y at the release)
  EXPECT_LE(magnitude, 1e-6);
  EXPECT_LE(direction_rad, 1e-6);
  EXPECT_LE(energy, 1e-6);
  // The figures the summary reports agree (|H - H0| / |H0| bounds both of the above).
  const Json j = ideal.Run();
  EXPECT_LE(j["ideal"]["angular_momentum_drift_rel"].get<double>(), 1e-6);
  EXPECT_LE(j["ideal"]["kinetic_energy_drift_rel"].get<double>(), 1e-6);
}

// probe_impact's strike through the cage's centre, with the law's and the bodies' figures set
// here (0.9 kg cage at rest, the probe at 0.1 m/s, c = 2 N s/m, δ_ramp = 1 mm): the contact
// law's own restitution, with nothing of the step in it.
constexpr double kProbeSpeed_m_s = 0.1, kCageMass_kg = 0.9, kDamping_Ns_m = 2.0, kRamp_m = 1e-3;

// Below δ_ramp the law is Hunt–Crossley's F = δ (k + λ δ̇), λ = c / δ_ramp, whose motion keeps
// (m/λ) (δ̇ − (k/λ) ln(k + λ δ̇)) + δ²/2: at δ = 0 on the way in and out, with u = λ δ̇ / k,
// u_in − ln(1 + u_in) = u_out − ln(1 + u_out), independent of the mass. Valid while the
// strike stays below δ_ramp (0.94 mm at 1e4 N/m).
double HuntCrossleyRestitution(double k_N_m) {
  const double u_in = kDamping_Ns_m / kRamp_m * kProbeSpeed_m_s / k_N_m;
  const double g = u_in - std::log1p(u_in);
  double lo = -u_in, hi = 0.0;  // u_out in (−u_in, 0): u − ln(1 + u) falls on it toward 0
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid - std::log1p(mid) > g ? lo : hi) = mid;
  }
  return -lo / u_in;
}

// Any stiffness (the strike deeper than δ_ramp at 1e3 N/m): the law's one-dimensional motion
// integrated by RK4 at 1 µs, five decades finer than the trial's step (converged to 1e-9).
double ContactLawRestitution(double k_N_m) {
  auto acc = [&](double d, double dd) {
    return -std::max(0.0, k_N_m * d + kDamping_Ns_m * std::min(1.0, d / kRamp_m) * dd) /
           kCageMass_kg;
  };
  const double h = 1e-6;
  double d = 0.0, dd = kProbeSpeed_m_s;
  while (true) {
    const double v1 = dd, a1 = acc(d, v1);
    const double v2 = dd + 0.5 * h * a1, a2 = acc(d + 0.5 * h * v1, v2);
    const double v3 = dd + 0.5 * h * a2, a3 = acc(d + 0.5 * h * v2, v3);
    const double v4 = dd + h * a3, a4 = acc(d + h * v3, v4);
    d += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    dd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (d < 0.0) return -dd / kProbeSpeed_m_s;  // free again: the speed stays
  }
}

// The ideal run's restitution along the probe's line, as `zerog run --mode both` reports it
// (fidelity.restitution_ideal): mean velocities 0.3–0.05 s before the contact and 0.2–0.5 s
// after, relative to the probe, whose speed is constant through the strike.
double IdealRestitution(double k_N_m, double dt_s) {
  SceneSpec scene =
      LoadScene(test::ScenePath("probe_impact.yaml"), {"physics.dt_s=" + std::to_string(dt_s)});
  scene.target.mass_kg = kCageMass_kg;
  scene.target.velocity_m_s = {0.0, 0.0, 0.0};
  scene.target.angular_velocity_deg_s = {0.0, 0.0, 0.0};
  scene.contact.stiffness_N_m = k_N_m;
  scene.contact.damping_Ns_m = kDamping_Ns_m;
  scene.contact.damping_ramp_m = kRamp_m;
  scene.probe.speed_m_s = kProbeSpeed_m_s;
  IdealTrial ideal(scene);
  ideal.Run();
  EXPECT_EQ(ideal.status(), "ok");
  const auto& episodes = ideal.contacts().episodes();
  EXPECT_EQ(episodes.size(), 1u);
  if (episodes.size() != 1u || episodes[0].end_s < 0) return 0.0;
  const double t0 = episodes[0].start_s, t1 = episodes[0].end_s;
  const Vec3 d = Vec3(scene.probe.direction[0], scene.probe.direction[1], scene.probe.direction[2])
                     .normalized();
  auto mean_speed = [&](double a, double b) {
    double sum = 0.0;
    int n = 0;
    for (const CageSample& s : ideal.cage_log()) {
      if (s.t_s >= a && s.t_s <= b) {
        sum += s.v_W.dot(d);
        ++n;
      }
    }
    EXPECT_GT(n, 10);
    return n ? sum / n : 0.0;
  };
  const double before = mean_speed(t0 - 0.3, t0 - 0.05) - kProbeSpeed_m_s;
  const double after = mean_speed(t1 + 0.2, t1 + 0.5) - kProbeSpeed_m_s;
  return -after / before;
}

// The contact kicks the body once a step and the body then moves (symplectic Euler, the step
// of the emulated cage): at 1 ms the restitution is within 0.002 of the law's (measured: 1e4
// N/m 0.98780 against 0.98684, 1e3 N/m 0.92151 against 0.92142), and it converges with the
// step (0.1 ms: both within 3e-6). A wrench held over the step instead, x += v dt + a dt²/2,
// gave 1.0722 and 0.9950 at 1e4 N/m: the 1e-4 bound at 0.1 ms, ten times below the 1 ms one,
// tells the two apart.
TEST(Ideal, ProbeRestitutionIsTheContactLawsAtStiffContact) {
  const double exact = HuntCrossleyRestitution(1e4);
  EXPECT_NEAR(exact, ContactLawRestitution(1e4), 1e-7);  // the two references agree
  EXPECT_NEAR(IdealRestitution(1e4, 1e-3), exact, 2e-3);
  EXPECT_NEAR(IdealRestitution(1e4, 1e-4), exact, 1e-4);
}

TEST(Ideal, ProbeRestitutionIsTheContactLawsAtTheScenesStiffness) {
  const double exact = ContactLawRestitution(1e3);
  EXPECT_NEAR(IdealRestitution(1e3, 1e-3), exact, 2e-3);
  EXPECT_NEAR(IdealRestitution(1e3, 1e-4), exact, 1e-4);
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
