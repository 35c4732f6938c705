// Faults injected from the scene (sim/faults.hpp): strict validation, each shipped fault scene's
// outcome, faults the controller rides out against faults it cannot, and the nominal trial left
// bit-identical by a fault that never takes effect.
#include "sim/faults.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/run.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadSceneFromString(yaml, "s.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Json RunFaultScene(const std::string& name, const std::vector<std::string>& sets = {}) {
  Trial trial(LoadScene(test::ScenePath(name), sets));
  return trial.Run();
}

const Json& OnlyFault(const Json& summary) {
  EXPECT_EQ(summary["faults"].size(), 1u);
  return summary["faults"][0];
}

TEST(FaultScene, ErrorsNameFileLineKeyAndValue) {
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_loss, rotor: 5, t_s: 1, thrust_fraction: 0.5}\n"),
            "s.yaml:2: faults.0.rotor: '5' must be in [1, 4]");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_failure, rotor: 1, t_s: -1}\n"),
            "s.yaml:2: faults.0.t_s: '-1' must be >= 0");
  EXPECT_EQ(ErrorOf("faults:\n  - type: rotor_loss\n    rotor: 2\n    t_s: 3\n"
                    "    thrust_fraction: 1.5\n"),
            "s.yaml:5: faults.0.thrust_fraction: '1.5' must be in [0, 1]");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_failure, rotor: 1, t_s: 1, when: 2}\n"),
            "s.yaml:2: faults.0.when: unknown key");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_failure, rotor: 1, t_s: soon}\n"),
            "s.yaml:2: faults.0.t_s: 'soon' is not a number");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_melt, rotor: 1, t_s: 1}\n"),
            "s.yaml:2: faults.0.type: 'rotor_melt' is not one of: rotor_loss, rotor_failure, "
            "servo_stall, sensor_dropout, sensor_freeze, ft_bias");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: servo_stall, servo: 1, t_s: 1, rotor: 2}\n"),
            "s.yaml:2: faults.0.rotor: '2' applies only to rotor_loss and rotor_failure");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: rotor_loss, rotor: 2, t_s: 1}\n"),
            "s.yaml:2: faults.0.thrust_fraction: is required (the fraction of thrust kept, 0-1)");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: sensor_dropout, sensor: lidar, t_s: 1}\n"),
            "s.yaml:2: faults.0.sensor: 'lidar' is not one of: imu, attitude, mocap, encoder, "
            "force_torque");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: sensor_freeze, sensor: imu, t_s: 1, duration_s: 0}\n"),
            "s.yaml:2: faults.0.duration_s: '0' must be > 0");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: ft_bias, t_s: 1}\n"),
            "s.yaml:2: faults.0.type: 'ft_bias' ft_bias needs force_N or torque_Nm");
  EXPECT_EQ(ErrorOf("faults:\n  - {type: servo_stall, servo: 3, t_s: 1}\n"),
            "s.yaml:2: faults.0.servo: '3' must be in [1, 2]");
  EXPECT_EQ(ErrorOf("faults: {type: rotor_failure}\n"), "s.yaml:1: faults: expected a list");
}

TEST(FaultScene, EchoReadsBackToTheSameFaults) {
  const SceneSpec a = LoadScene(test::ScenePath("fault_servo_stall.yaml"));
  const SceneSpec b = LoadSceneFromString(SceneToYaml(a), "echo.yaml");
  ASSERT_EQ(b.faults.size(), 1u);
  EXPECT_EQ(b.faults[0].type, FaultType::kServoStall);
  EXPECT_EQ(b.faults[0].servo, 1);
  EXPECT_EQ(b.faults[0].t_s, a.faults[0].t_s);
  EXPECT_EQ(b.faults[0].duration_s, a.faults[0].duration_s);
  EXPECT_FALSE(b.faults[0].rotor.has_value());
  EXPECT_EQ(SceneToYaml(a), SceneToYaml(b));
}

// A fault that never takes effect leaves every logged byte of the trial as it was: the fault
// machinery is off the nominal path.
TEST(Faults, AFaultThatNeverStartsLeavesTheTrialBitIdentical) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_fault_identity";
  std::filesystem::remove_all(dir);
  const SceneSpec nominal = LoadScene(test::ScenePath("hover.yaml"), {"duration_s=3"});
  SceneSpec with_fault = nominal;
  FaultSpec late;
  late.type = FaultType::kRotorFailure;
  late.rotor = 3;
  late.t_s = 10.0;  // after the end
  with_fault.faults.push_back(late);
  RunScene(nominal, RunMode::kEmulated, dir / "a");
  const RunResult r = RunScene(with_fault, RunMode::kEmulated, dir / "b");
  EXPECT_EQ(Read(dir / "a" / "timeseries.csv"), Read(dir / "b" / "timeseries.csv"));
  EXPECT_EQ(Read(dir / "a" / "events.jsonl"), Read(dir / "b" / "events.jsonl"));
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.summary["faults"][0]["outcome"], "not reached");
  EXPECT_EQ(r.summary["faults"][0]["took_effect"], false);
  std::filesystem::remove_all(dir);
}

// Rides out: 30 % thrust lost on one rotor leaves 4 × 7.5 N × (3.7/4) ≈ 28 N of authority
// against 8.8 N of weight, and the rate integrators absorb the torque imbalance; the position
// error must come back within the recovery band (10 cm, held 1 s).
TEST(Faults, APartialRotorLossIsRiddenOut) {
  const Json s = RunFaultScene("fault_rotor_loss.yaml");
  EXPECT_EQ(s["status"], "ok");
  const Json& f = OnlyFault(s);
  EXPECT_EQ(f["type"], "rotor_loss");
  EXPECT_EQ(f["target"], "rotor 2");
  EXPECT_EQ(f["outcome"], "recovered");
  EXPECT_TRUE(f["recovered"].get<bool>());
  EXPECT_GT(f["recovered_s"].get<double>(), 3.0);
  EXPECT_LE(f["final_pos_err_m"].get<double>(), 0.1);
  // The lift lost (0.3 × 2.2 N) sags the vehicle before the altitude integral takes it up.
  EXPECT_GT(f["peak_pos_err_m"].get<double>(), 0.1);
}

// The paper's position PD alone has no integral: the lost lift leaves a steady sag of
// ΔF / (m k_p,z), about 0.18 m with the default K_P, never back in the 0.1 m band: the trial
// says so.
TEST(Faults, WithoutAnAltitudeIntegralTheSameLossIsNotRecovered) {
  const Json s = RunFaultScene("fault_rotor_loss.yaml", {"control.position.ki_z_1_s3=0"});
  const std::string status = s["status"];
  EXPECT_EQ(
      status.rfind("faulted: rotor_loss rotor 2 at t = 3 s not recovered (position error ", 0), 0u)
      << status;
  EXPECT_EQ(OnlyFault(s)["outcome"], "not recovered");
  EXPECT_GT(OnlyFault(s)["final_pos_err_m"].get<double>(), 0.1);
}

// Cannot ride out: with one rotor gone the remaining three cannot balance roll, pitch and yaw
// torque together (the mixer has no yaw-sacrificing mode), so the vehicle tumbles and falls
// 1 m: it meets the floor at several m/s (free fall from 1 m alone gives 4.4 m/s).
TEST(Faults, ARotorFailureCrashes) {
  const Json s = RunFaultScene("fault_rotor_failure.yaml");
  const std::string status = s["status"];
  EXPECT_EQ(status.rfind("crashed: the cage hit the floor at t = ", 0), 0u) << status;
  EXPECT_NE(status.find("after rotor_failure rotor 1 at t = 4 s"), std::string::npos) << status;
  EXPECT_EQ(OnlyFault(s)["outcome"], "crashed");
  EXPECT_LT(s["sim_time_s"].get<double>(), 6.0);  // ended at the crash, not at duration_s
  EXPECT_GT(s["sim_time_s"].get<double>(), 4.0);
}

TEST(Faults, AStalledServoHoldsItsAngleThenCatchesUp) {
  const Json s = RunFaultScene("fault_servo_stall.yaml");
  EXPECT_EQ(s["status"], "ok");
  const Json& f = OnlyFault(s);
  EXPECT_EQ(f["outcome"], "recovered");
  // During the stall the reference runs on to 90° while the joint holds where it was at 3.3 s
  // (16 % of the min-jerk move, ~14°): over 70° of error.
  EXPECT_GT(f["peak_servo_err_deg"].get<double>(), 70.0);
  EXPECT_GE(f["recovered_s"].get<double>(), 4.3);  // only once the stall is over
}

// Stalled for good (no duration_s): the joint stays ~76° short of the 90° it was sent to, and
// the trial says so, with the joint error. The position does not come back either: eq. (20)'s
// feedforward estimates the servo torque from the servo's own PID on the encoder error, so it
// keeps cancelling a stall torque (0.25 N·m) the held servo does not exert, a constant pitch
// disturbance the rate loop's clamped integrator only partly takes out: the cage ends 0.06 m
// off (the position loop's K_P = 10 /s² holds it there; a recovered position is within 0.01 m).
TEST(Faults, APermanentStallIsNotRecoveredAndTheStatusSaysWhy) {
  const Json s = RunFaultScene("fault_servo_stall.yaml", {"faults.0.duration_s=null"});
  const std::string status = s["status"];
  EXPECT_EQ(status.rfind("faulted: servo_stall servo 1 at t = 3.3 s not recovered (", 0), 0u)
      << status;
  EXPECT_NE(status.find("; joint error 7"), std::string::npos) << status;
  EXPECT_NE(status.find("recovered means within 0.1 m and 2 deg for 1 s)"), std::string::npos)
      << status;
  EXPECT_TRUE(OnlyFault(s)["duration_s"].is_null());
  EXPECT_GT(OnlyFault(s)["final_pos_err_m"].get<double>(), 0.03);
}

TEST(Faults, ALimpServoLetsTheCageSwing) {
  // Limp from the start of the move: the servo gives no torque, so the joint does not follow
  // the 90° command at all and the fault is not recovered until it ends.
  // (The cage is balanced about the joint: nothing but the fuselage's motion moves it.)
  const Json s =
      RunFaultScene("fault_servo_stall.yaml", {"faults.0.mode=limp", "faults.0.t_s=3.0"});
  const Json& f = OnlyFault(s);
  EXPECT_EQ(f["mode"], "limp");
  EXPECT_GT(f["peak_servo_err_deg"].get<double>(), 80.0);
  EXPECT_GE(f["recovered_s"].get<double>(), 4.0);
}

TEST(Faults, AShortMocapDropoutIsRiddenOut) {
  const Json s = RunFaultScene("fault_sensor_dropout.yaml");
  EXPECT_EQ(s["status"], "ok");
  const Json& f = OnlyFault(s);
  EXPECT_EQ(f["outcome"], "recovered");
  // 0.3 s on held measurements in hover: the vehicle hardly moves (a few cm at most).
  EXPECT_LT(f["peak_pos_err_m"].get<double>(), 0.1);
}

// A stuck gyro leaves the rate loop blind while the attitude loop still sees the tilt: the
// rate integrator winds up an oscillation that grows over the freeze. 0.5 s is caught in time
// (a few cm); after 1 s it has reached tens of degrees and dropped the vehicle by more than
// half a metre, and 2 s are not enough to come back within 10 cm.
TEST(Faults, AShortImuFreezeIsRiddenOutALongOneIsNot) {
  const Json s = RunFaultScene("fault_sensor_freeze.yaml");
  const Json& f = OnlyFault(s);
  EXPECT_EQ(f["type"], "sensor_freeze");
  EXPECT_EQ(f["target"], "imu");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(f["outcome"], "recovered");
  EXPECT_LT(f["peak_pos_err_m"].get<double>(), 0.1);
  const Json long_freeze = RunFaultScene("fault_sensor_freeze.yaml", {"faults.0.duration_s=1"});
  const std::string status = long_freeze["status"];
  EXPECT_EQ(status.rfind("faulted: sensor_freeze imu at t = 4 s not recovered", 0), 0u) << status;
  EXPECT_GT(OnlyFault(long_freeze)["peak_pos_err_m"].get<double>(), 0.5);
}

// Below the F/T deadband (0.15 N) a 0.1 N bias hardly reaches the virtual body (only where
// noise lifts the reading past the deadband: well under the 5 mm/s tolerance). 1 N, above it,
// pushes the weightless target like a phantom contact at 1.1 m/s² (0.9 kg): within a second
// the pre-grasp pose moves faster than the arm can follow and the capture planner aborts.
TEST(Faults, AnFtBiasBelowTheDeadbandIsRiddenOutOneAboveIsNot) {
  const Json small = RunFaultScene("fault_ft_bias.yaml");
  EXPECT_TRUE(test::RanToEnd(small["status"])) << small["status"];
  EXPECT_EQ(OnlyFault(small)["outcome"], "recovered");
  EXPECT_LT(OnlyFault(small)["phantom_dv_m_s"].get<double>(), 1e-3);
  const Json big = RunFaultScene("fault_ft_bias.yaml", {"faults.0.force_N=[1.0, 0.0, 0.0]"});
  const std::string status = big["status"];
  EXPECT_EQ(status.rfind("aborted: target too fast for the arm", 0), 0u) << status;
  EXPECT_EQ(OnlyFault(big)["outcome"], "aborted");
  EXPECT_GT(OnlyFault(big)["phantom_dv_m_s"].get<double>(), 0.5);
}

// The divergence guard on the virtual body: a 10 N·m torque bias (the sensor's full range)
// spins the emulated target up at τ/J ≈ 1e3 rad/s² with nothing to stop it; past 500 rad/s,
// which no lab target reaches, the trial stops and names the virtual body.
TEST(Faults, AWildTorqueBiasSpinsTheVirtualBodyIntoTheGuard) {
  Trial trial(
      LoadScene(test::ScenePath("free_drift.yaml"),
                {"duration_s=10", "faults=[{type: ft_bias, t_s: 7.0, torque_Nm: [0, 0, 10]}]"}));
  const Json s = trial.Run();
  EXPECT_TRUE(trial.diverged());
  const std::string status = s["status"];
  EXPECT_EQ(status.rfind("diverged: step ", 0), 0u) << status;
  EXPECT_NE(status.find("virtual body: |w_C| = "), std::string::npos) << status;
  EXPECT_NE(status.find("rad/s exceeds 500 rad/s"), std::string::npos) << status;
  EXPECT_EQ(OnlyFault(s)["outcome"], "diverged");
  EXPECT_LT(s["sim_time_s"].get<double>(), 8.0);  // within a second of the bias
}

// Several faults: each acts at its own time whatever the list order, and the summary keeps
// the scene's order so that faults[i] is the scene's faults[i].
TEST(Faults, SeveralFaultsKeepTheScenesOrderAndActAtTheirTimes) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_fault_several";
  std::filesystem::remove_all(dir);
  const SceneSpec scene =
      LoadScene(test::ScenePath("fault_sensor_dropout.yaml"),
                {"faults=[{type: rotor_loss, rotor: 3, t_s: 5.0, thrust_fraction: 0.9}, "
                 "{type: sensor_dropout, sensor: encoder, t_s: 4.0, duration_s: 0.2}]"});
  const RunResult r = RunScene(scene, RunMode::kEmulated, dir);
  ASSERT_EQ(r.summary["faults"].size(), 2u);
  EXPECT_EQ(r.summary["faults"][0]["type"], "rotor_loss");
  EXPECT_EQ(r.summary["faults"][1]["type"], "sensor_dropout");
  std::ifstream in(dir / "events.jsonl");
  std::vector<double> starts;
  for (std::string line; std::getline(in, line);) {
    const Json e = Json::parse(line);
    if (e["type"] == "fault") starts.push_back(e["t_s"].get<double>());
  }
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_NEAR(starts[0], 4.0, 1e-9);
  EXPECT_NEAR(starts[1], 5.0, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(Faults, EventsMarkWhenEachFaultTakesEffect) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_fault_events";
  std::filesystem::remove_all(dir);
  RunScene(LoadScene(test::ScenePath("fault_sensor_dropout.yaml")), RunMode::kEmulated, dir);
  std::ifstream in(dir / "events.jsonl");
  std::string line;
  std::vector<Json> faults;
  for (; std::getline(in, line);) {
    const Json e = Json::parse(line);
    if (e["type"] == "fault" || e["type"] == "fault_end" || e["type"] == "fault_recovered")
      faults.push_back(e);
  }
  ASSERT_EQ(faults.size(), 3u);
  EXPECT_EQ(faults[0]["type"], "fault");
  EXPECT_EQ(faults[0]["fault"], "sensor_dropout");
  EXPECT_EQ(faults[0]["target"], "mocap");
  EXPECT_NEAR(faults[0]["t_s"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(faults[1]["type"], "fault_end");
  EXPECT_NEAR(faults[1]["t_s"].get<double>(), 4.3, 1e-9);
  EXPECT_EQ(faults[2]["type"], "fault_recovered");
  const Json summary = Json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary["faults"][0]["outcome"], "recovered");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace zerog
