#include "sim/trial.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

Json RunScene(const std::string& name, const std::vector<std::string>& sets = {},
              const std::optional<std::filesystem::path>& out = std::nullopt) {
  Trial trial(LoadScene(test::ScenePath(name), sets), out);
  return trial.Run();
}

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Trial, ThrustStandReproducesFigureThreeA) {
  const Json s = RunScene("thrust_stand.yaml");
  ASSERT_EQ(s["status"], "ok");
  const Json& steady = s["thrust"]["steady_N"];
  ASSERT_EQ(steady.size(), 3u);
  // The paper's "≈9 N at half, ≈30 N at full throttle", within 5 % (the paper rounds both figures).
  EXPECT_NEAR(steady[1].get<double>(), 9.0, 0.05 * 9.0);
  EXPECT_NEAR(steady[2].get<double>(), 30.0, 0.05 * 30.0);
  // Motor lag: 63.2 % of the speed change at T_m = 0.127 s, ± one 1 ms step.
  EXPECT_NEAR(s["thrust"]["rise_63_s"][1].get<double>(), 0.127, 0.001);
  EXPECT_NEAR(s["thrust"]["rise_63_s"][2].get<double>(), 0.127, 0.001);
  EXPECT_TRUE(s["tracking"]["roll_err_mean_deg"].is_null());  // no closed loop: no figure
}

TEST(Trial, PositionStepsSettleWithoutSteadyErrorWhenSensorsAreOff) {
  // The last step (at 24 s) held for 26 s: the slowest closed-loop pole of the position PD
  // (≈ −1.1 /s) leaves e^(−1.1·24) of the transient, so any error left is a steady error.
  Trial trial(LoadScene(test::ScenePath("hover.yaml"), {"sensors.enabled=false", "duration_s=50"}));
  const Json s = trial.Run();
  ASSERT_EQ(s["status"], "ok");
  // PD on an exactly known mass with an exact mixer: no steady error, to 1e-6 m.
  EXPECT_LT((trial.state().p_W - Vec3(0, 0, 1)).norm(), 1e-6);
  for (const auto& t : s["tracking"]["pos_settle_each_s"]) EXPECT_FALSE(t.is_null());
  EXPECT_EQ(s["saturation"]["motor_airborne_s"].get<double>(), 0.0);
}

TEST(Trial, HoverSceneWithSensorsFliesWithoutSaturationOnceAirborne) {
  const Json s = RunScene("hover.yaml");
  ASSERT_EQ(s["status"], "ok");
  EXPECT_EQ(s["saturation"]["motor_airborne_s"].get<double>(), 0.0);
  for (const auto& t : s["tracking"]["pos_settle_each_s"]) EXPECT_FALSE(t.is_null());
  // Sensor noise leaves a small steady error (mocap noise through the D term, and the loss of
  // mean thrust from rotor-speed fluctuation, K_T ⟨Ω²⟩ vs K_T ⟨Ω⟩²): under 3 cm.
  EXPECT_LT(s["tracking"]["pos_steady_err_m"].get<double>(), 0.03);
}

TEST(Trial, CageRotationMeetsThePapersConclusion) {
  const Json s = RunScene("cage_rotation.yaml");
  ASSERT_EQ(s["status"], "ok");
  const Json& t = s["tracking"];
  // Paper §V: roll and pitch tracking errors within 0.5°, adjustment time about 0.3 s.
  EXPECT_LE(t["roll_err_mean_deg"].get<double>(), 0.5);
  EXPECT_LE(t["pitch_err_mean_deg"].get<double>(), 0.5);
  EXPECT_LE(t["roll_settle_s"].get<double>(), 0.3);
  EXPECT_LE(t["pitch_settle_s"].get<double>(), 0.3);
}

TEST(Trial, ServoFeedforwardReducesTheCageRotationDisturbance) {
  const std::vector<std::string> moves_only = {"duration_s=17"};
  std::vector<std::string> off = moves_only;
  off.push_back("control.servo_feedforward=false");
  const Json on_s = RunScene("cage_rotation.yaml", moves_only);
  const Json off_s = RunScene("cage_rotation.yaml", off);
  for (const char* k : {"cage_move_roll_err_mean_deg", "cage_move_pitch_err_mean_deg"}) {
    // Measured ratio ≈ 1.4–1.6 (docs/validation.md); 1.2 leaves room for retuning, not for no
    // effect.
    EXPECT_GT(off_s["tracking"][k].get<double>(), 1.2 * on_s["tracking"][k].get<double>()) << k;
  }
}

TEST(Trial, IdenticalSeedIdenticalOutputs) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_trial_test";
  std::filesystem::remove_all(dir);
  const std::vector<std::string> sets = {"duration_s=7"};
  RunScene("cage_rotation.yaml", sets, dir / "a");
  RunScene("cage_rotation.yaml", sets, dir / "b");
  std::vector<std::string> other = sets;
  other.push_back("seed=2");
  RunScene("cage_rotation.yaml", other, dir / "c");
  const std::string a = ReadFile(dir / "a" / "timeseries.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, ReadFile(dir / "b" / "timeseries.csv"));
  EXPECT_EQ(ReadFile(dir / "a" / "events.jsonl"), ReadFile(dir / "b" / "events.jsonl"));
  EXPECT_NE(a, ReadFile(dir / "c" / "timeseries.csv"));
  std::filesystem::remove_all(dir);
}

TEST(Trial, OutputsFollowTheContract) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_contract_test";
  std::filesystem::remove_all(dir);
  RunScene("thrust_stand.yaml", {"duration_s=1"}, dir);
  std::ifstream csv(dir / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  std::set<std::string> columns;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) columns.insert(c);
  for (const char* col : {"t_s",
                          "x_m",
                          "y_m",
                          "z_m",
                          "roll_deg",
                          "pitch_deg",
                          "yaw_deg",
                          "roll_ref_deg",
                          "pitch_ref_deg",
                          "yaw_ref_deg",
                          "servo1_deg",
                          "servo2_deg",
                          "servo1_ref_deg",
                          "servo2_ref_deg",
                          "thrust_N",
                          "omega1_rad_s",
                          "omega4_rad_s",
                          "throttle1",
                          "throttle4",
                          "cage_x_m",
                          "cage_qw",
                          "cage_qz",
                          "cage_vx_m_s",
                          "cage_wz_rad_s"}) {
    EXPECT_TRUE(columns.count(col)) << col;
  }
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 101);  // 1 s at 100 Hz, both ends
  const Json summary = Json::parse(ReadFile(dir / "summary.json"));
  for (const char* k : {"status", "mode", "scene", "seed", "sim_time_s", "wall_time_s", "steps"}) {
    EXPECT_TRUE(summary.contains(k)) << k;
  }
  EXPECT_TRUE(summary["capture"]["captured"].is_null());  // no arm: null, not a made-up value
  std::filesystem::remove_all(dir);
}

TEST(Trial, RunawayStopsWithAReason) {
  // Full throttle, floating, no gravity: the speed passes any lab flight and the guard stops it.
  Trial trial(LoadScene(test::ScenePath("thrust_stand.yaml"),
                        {"drone.fixed_base=false", "physics.gravity_m_s2=0", "duration_s=60",
                         "script.0.throttle=[1, 1, 1, 1]", "script.1.throttle=[1, 1, 1, 1]",
                         "script.2.throttle=[1, 1, 1, 1]"}));
  const Json s = trial.Run();
  EXPECT_TRUE(trial.diverged());
  EXPECT_EQ(s["status"].get<std::string>().rfind("diverged: step ", 0), 0u) << s["status"];
  EXPECT_NE(s["status"].get<std::string>().find("fuselage: |v_W| = "), std::string::npos)
      << s["status"];
  EXPECT_NE(s["status"].get<std::string>().find("m/s exceeds 100 m/s"), std::string::npos);
  EXPECT_LT(s["sim_time_s"].get<double>(), 60.0);
  // The rotors did all that work (4.5 kJ at 100 m/s): the energy bound is not what stopped it.
  EXPECT_LT(s["guard"]["energy_excess_max_J"].get<double>(), 1.0);
}

// The guard on purpose: a NaN written into the fuselage's velocity between two steps is caught
// on the very next step, which names step, body and quantity.
TEST(Trial, DivergenceGuardNamesTheStepBodyAndQuantityOfANaN) {
  Trial trial(LoadScene(test::ScenePath("hover.yaml"), {"duration_s=3", "sensors.enabled=false"}));
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(trial.Step());
  trial.drone().multibody()->setBaseVel(btVector3(std::nan(""), 0.0, 0.0));
  EXPECT_FALSE(trial.Step());
  EXPECT_TRUE(trial.diverged());
  const std::string& status = trial.status();
  EXPECT_EQ(status.rfind("diverged: step 1001 (t = 1.001 s), fuselage: p_W = (nan, ", 0), 0u)
      << status;
  EXPECT_NE(status.find("m is not finite"), std::string::npos) << status;
}

// Runaway energy: a 20 m/s kick that nothing applied (180 J in one step, where the rotors can
// give a hovering vehicle well under 1 J per step) trips the energy bound, though the speed
// stays far below the 100 m/s speed limit.
TEST(Trial, EnergyThatNothingPutInIsARunaway) {
  Trial trial(LoadScene(test::ScenePath("hover.yaml"), {"duration_s=3", "sensors.enabled=false"}));
  for (int i = 0; i < 1500; ++i) ASSERT_TRUE(trial.Step());
  trial.drone().multibody()->setBaseVel(btVector3(0.0, 0.0, 20.0));
  EXPECT_FALSE(trial.Step());
  const std::string& status = trial.status();
  EXPECT_EQ(status.rfind("diverged: step 1501 (t = 1.501 s), drone: mechanical energy = ", 0), 0u)
      << status;
  EXPECT_NE(status.find("exceeds what the rotors, servos and contact put in (bound "),
            std::string::npos)
      << status;
}

// The energy accounting behind the runaway check: through take-off, 1 m steps and the cage
// rotation the vehicle's energy never exceeds its initial value plus the work put in by more
// than 0.05 J (round-off and the trapezoid's error; losses make it negative), far inside the
// 1 J slack of the check.
TEST(Trial, NominalFlightsStayInsideTheEnergyBound) {
  for (const char* scene : {"hover.yaml", "cage_rotation.yaml"}) {
    const Json s = RunScene(scene);
    EXPECT_EQ(s["status"], "ok") << scene;
    EXPECT_LT(s["guard"]["energy_excess_max_J"].get<double>(), 0.05) << scene;
    EXPECT_GT(s["guard"]["energy_input_J"].get<double>(), 5.0) << scene;  // it did work
  }
}

}  // namespace
}  // namespace zerog

namespace zerog {
namespace {

// A target that starts tilted or yawed: before the release the script brings the cage to its
// attitude (servos and yaw along minimum-jerk moves over emulation.align_s), so the release
// asks for no step of the servos or the yaw, and the emulation is as good as from level.
TEST(Release, FromTheTargetsAttitudeWithoutAStep) {
  auto both = [](const std::string& attitude) {
    return RunScene(LoadScene(test::ScenePath("free_drift.yaml"),
                              {"duration_s=16", "target.attitude_deg=" + attitude}),
                    RunMode::kBoth)
        .summary;
  };
  const Json level = both("[0, 0, 0]");
  const double pos0 = level["fidelity"]["pre_contact_pos_err_rms_m"].get<double>();
  const double att0 = level["fidelity"]["pre_contact_att_err_rms_deg"].get<double>();
  for (const char* a : {"[10, 0, 0]", "[0, -15, 0]", "[0, 0, 90]", "[20, 10, 45]"}) {
    const Json s = both(a);
    EXPECT_TRUE(s["emulated"]["envelope"]["ok"].get<bool>())
        << a << ": " << s["emulated"]["envelope"].dump();
    // Measured against the level release's 0.57 mm and 0.043° (14 s): the same for roll and
    // pitch, 0.61 mm / 0.045° for [20, 10, 45] and 0.92 mm / 0.044° for the 90° yaw, whose turn
    // in the 2 s before the release costs the altitude loop a few tenths of a millimetre it is
    // still taking out after the release. 1 mm more than the level release's is one that has to
    // settle, not one that cannot follow; the verdict's own pre-contact tolerance (5 mm) holds
    // for all.
    EXPECT_LT(s["fidelity"]["pre_contact_pos_err_rms_m"].get<double>(), pos0 + 0.001) << a;
    EXPECT_LT(s["fidelity"]["pre_contact_pos_err_rms_m"].get<double>(), 0.005) << a;
    EXPECT_LT(s["fidelity"]["pre_contact_att_err_rms_deg"].get<double>(), 1.25 * att0) << a;
  }
}

}  // namespace
}  // namespace zerog
