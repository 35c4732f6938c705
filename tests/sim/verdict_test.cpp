// The fidelity verdict (sim/verdict.hpp): tolerances exceeded become reasons, events, a status
// that is not plain "ok", a batch column and count; outcomes that cannot be misread.
#include "sim/verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sim/batch/batch.hpp"
#include "sim/feasibility.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

// The emulator without its servo torque feedforward: the servos' position loops alone.
constexpr const char* kNoServoFeedforward = "emulation.servo_torque_feedforward=false";

namespace fs = std::filesystem;

std::vector<Json> Events(const fs::path& p) {
  std::vector<Json> out;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) out.push_back(Json::parse(line));
  return out;
}

TEST(Verdict, ExceededLimitsPrintEnoughDigitsToShowIt) {
  // Never "4.00 N m (limit 4.00 N m)": as many digits as it takes for the two to differ.
  EXPECT_EQ(FormatExceeds(4.0012, 4.0, "N m"), "4.001 N m (limit 4 N m)");
  EXPECT_EQ(FormatExceeds(0.0191, 0.002, "J"), "0.0191 J (limit 0.002 J)");
  const std::string close = FormatExceeds(2.0000001, 2.0, "s");
  EXPECT_NE(close.substr(0, close.find(' ')), "2") << close;
}

TEST(Verdict, MonitorNamesTheFirstExceedanceAndDecidesOnTheWholeWindow) {
  FidelitySpec spec;
  FidelityMonitor m(spec);
  std::vector<Json> events;
  const EventSink sink = [&](Json e) { events.push_back(std::move(e)); };
  const double dt = 0.001;
  // 1 s before contact at 1 mm (inside 5 mm), then 1 s of contact at 8 mm (outside), and an
  // injection that crosses 2 mJ at t = 1.5 s.
  for (int i = 0; i < 2000; ++i) {
    const double t = 1.0 + i * dt;
    const bool contact = i >= 1000;
    const double energy = 0.004 * i * dt;  // 2 mJ at 0.5 s, i.e. t = 1.5 s
    m.Sample(t, dt, 1.0, contact ? 0.008 : 0.001, 0.0, contact, energy, false, sink);
  }
  const FidelityVerdict v = m.Verdict({});
  EXPECT_FALSE(v.faithful);
  ASSERT_EQ(v.reasons.size(), 2u);
  EXPECT_EQ(v.reasons[0].what, "energy_injected_J");
  EXPECT_NEAR(v.reasons[0].t_s, 1.5, 2 * dt);
  EXPECT_EQ(v.reasons[1].what, "contact_tracking_pos_err_rms_m");
  EXPECT_NEAR(v.reasons[1].value, 0.008, 1e-12);
  // One event per tolerance, when it was first exceeded (the contact window's after its first
  // quarter second, the shortest stretch the running RMS is judged on).
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["what"], "energy_injected_J");
  EXPECT_EQ(events[1]["what"], "contact_tracking_pos_err_rms_m");
  EXPECT_NEAR(events[1]["t_s"].get<double>(), 2.0 + 0.249, 2 * dt);
  EXPECT_EQ(v.Summary().rfind("the emulator injected 0.008 J (limit 0.002 J)", 0), 0u)
      << v.Summary();
}

// An emulation that departs from its free body once the target is held: the F/T deadband kept in
// contact hides the held target's small forces, and the virtual body drifts from the cage the arm
// holds (35 mm RMS on capture_tumble). The case that first showed the verdict was needed, a
// 1.5 kg elongated target spun at 8 deg/s about its long axis, read "ok" and "detumbled" with
// 8.5 N of peak force and 0.385 J injected; since the contact dampers are implicit, the bar is
// segmented and the deadband opens in contact, it is faithful by what the testbed knows alone
// (its attitude after contact stays 0.55 deg off the ideal body's in --mode both).
const std::vector<std::string> kDeadbandInContact = {"sensors.force_torque.open_in_contact=false"};

TEST(Verdict, AnUnfaithfulCaptureSaysSoInStatusSummaryEventsAndBatchRow) {
  const fs::path dir = fs::temp_directory_path() / "zerog_verdict_unfaithful";
  fs::remove_all(dir);
  const SceneSpec scene = LoadScene(test::ScenePath("capture_tumble.yaml"), kDeadbandInContact);
  const RunResult r = RunScene(scene, RunMode::kEmulated, dir);
  EXPECT_EQ(r.outcome.outcome, Outcome::kUnfaithful) << r.status;
  EXPECT_EQ(r.status.rfind("unfaithful: ", 0), 0u) << r.status;
  const Json& f = r.summary["fidelity"];
  EXPECT_FALSE(f["faithful"].get<bool>());
  ASSERT_FALSE(f["reasons"].empty());
  EXPECT_FALSE(r.summary["success"].get<bool>());
  int fidelity_events = 0;
  for (const Json& e : Events(dir / "events.jsonl")) fidelity_events += e["type"] == "fidelity";
  EXPECT_GE(fidelity_events, 1);
  // Detumbled only where the target really ends below both rest thresholds.
  const Json& c = r.summary["capture"];
  if (c["detumbled"] == true) {
    EXPECT_LT(c["final_speed_m_s"].get<double>(), scene.arm.rest_speed_m_s);
    EXPECT_LT(c["final_rate_deg_s"].get<double>(), scene.arm.rest_rate_deg_s);
  }

  // The same trial as a batch row: the status, the column and the count.
  std::string sweep_text = "base: capture_tumble.yaml\nmode: emulated\nseed: 1\nset: [";
  for (std::size_t i = 0; i < kDeadbandInContact.size(); ++i) {
    sweep_text += (i ? ", \"" : "\"") + kDeadbandInContact[i] + "\"";
  }
  sweep_text += "]\n";
  const Sweep sweep =
      LoadSweepFromString(sweep_text, std::string(ZEROG_SOURCE_DIR) + "/scenes/verdict.yaml");
  BatchOptions one;
  one.jobs = 1;
  one.progress = false;
  RunBatch(sweep, dir / "batch", one);
  const std::vector<Json> rows = Events(dir / "batch" / "results.jsonl");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["status"].get<std::string>().rfind("unfaithful: ", 0), 0u);
  EXPECT_EQ(rows[0]["figures"]["fidelity.faithful"], false);
  std::ifstream csv(dir / "batch" / "results.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("fidelity.faithful"), std::string::npos);
  std::ifstream sj(dir / "batch" / "summary.json");
  const Json summary = Json::parse(sj);
  EXPECT_EQ(summary["unfaithful"], 1);
  EXPECT_EQ(summary["by_status"]["unfaithful"], 1);
  fs::remove_all(dir);
}

TEST(Verdict, FreeDriftIsFaithfulAndANonEmulatingSceneHasNoVerdict) {
  const RunResult drift =
      RunScene(LoadScene(test::ScenePath("free_drift.yaml")), RunMode::kEmulated);
  EXPECT_EQ(drift.status, "ok");
  EXPECT_TRUE(drift.summary["fidelity"]["faithful"].get<bool>());
  EXPECT_TRUE(drift.summary["success"].get<bool>());
  const RunResult stand =
      RunScene(LoadScene(test::ScenePath("thrust_stand.yaml")), RunMode::kEmulated);
  EXPECT_TRUE(stand.summary["fidelity"].is_null());
}

TEST(Verdict, TheComparisonWithTheIdealRunAddsItsReasons) {
  // probe_offset at 1e4 N/m without the servo torque feedforward alone looks faithful (its own
  // figures are inside their tolerances); against the ideal body its spin-up is 32–43 % short,
  // outside the 30 % tolerance: a reason only the comparison can give.
  const SceneSpec scene = LoadScene(test::ScenePath("probe_offset.yaml"),
                                    {"contact.stiffness_N_m=1e4", kNoServoFeedforward});
  const RunResult alone = RunScene(scene, RunMode::kEmulated);
  EXPECT_TRUE(alone.summary["fidelity"]["faithful"].get<bool>()) << alone.status;
  const RunResult both = RunScene(scene, RunMode::kBoth);
  EXPECT_EQ(both.outcome.outcome, Outcome::kUnfaithful) << both.status;
  bool spin_up = false;
  for (const Json& x : both.summary["fidelity"]["reasons"]) {
    spin_up |= x["what"] == "delta_w_err_rel";
  }
  EXPECT_TRUE(spin_up) << both.summary["fidelity"]["reasons"].dump();
}

// The same strike at 1e4 N/m lasts 30 ms, shorter than the cage servos' response (about 40 ms):
// with the servos' position loops alone the spin-up falls 32–43 % short of the ideal body's, and
// the reason says which limit of the vehicle it was, from what the trial measured (the cage's
// rate against its virtual body's while in contact), not from a fixed sentence. At the scene's
// own 1e3 N/m the lag stays below the spin-up's tolerance and the spin-up passes.
TEST(Verdict, ASpinUpTheServosCannotFollowNamesTheServos) {
  const RunResult stiff = RunScene(LoadScene(test::ScenePath("probe_offset.yaml"),
                                             {"contact.stiffness_N_m=1e4", kNoServoFeedforward}),
                                   RunMode::kBoth);
  const Json& lag = stiff.summary["emulated"]["cage"]["contact_rate_lag_max_deg_s"];
  ASSERT_TRUE(lag.is_number()) << stiff.summary["emulated"]["cage"].dump();
  bool named = false;
  for (const Json& x : stiff.summary["fidelity"]["reasons"]) {
    if (x["what"] != "delta_w_err_rel") continue;
    EXPECT_NE(x["reason"].get<std::string>().find("servos' response"), std::string::npos)
        << x["reason"];
    named = true;
  }
  EXPECT_TRUE(named) << stiff.summary["fidelity"]["reasons"].dump();
  const RunResult soft = RunScene(
      LoadScene(test::ScenePath("probe_offset.yaml"), {kNoServoFeedforward}), RunMode::kBoth);
  for (const Json& x : soft.summary["fidelity"]["reasons"]) EXPECT_NE(x["what"], "delta_w_err_rel");
  EXPECT_LT(soft.summary["emulated"]["cage"]["contact_rate_lag_max_deg_s"].get<double>(),
            lag.get<double>());
}

// With the servo torque feedforward (the default) the servos add, from the sensed torque, what
// the lighter cage and ring lack against the target's inertia, and the same 30 ms strike spins
// the cage up within about 10 % of the ideal body (seeds 1–3), inside the 15 % asked at 1e3 N/m,
// where the servos' position loops alone leave it over 30 % short.
TEST(Verdict, TheServoTorqueFeedforwardMeetsTheStiffStrike) {
  const RunResult r =
      RunScene(LoadScene(test::ScenePath("probe_offset.yaml"), {"contact.stiffness_N_m=1e4"}),
               RunMode::kBoth);
  const Json& f = r.summary["fidelity"];
  ASSERT_TRUE(f["delta_w_err_rel"].is_number()) << f.dump();
  EXPECT_LT(f["delta_w_err_rel"].get<double>(), 0.15) << f.dump();
  EXPECT_TRUE(f["faithful"].get<bool>()) << f["reasons"].dump();
  const RunResult plain = RunScene(LoadScene(test::ScenePath("probe_offset.yaml"),
                                             {"contact.stiffness_N_m=1e4", kNoServoFeedforward}),
                                   RunMode::kBoth);
  EXPECT_GT(plain.summary["fidelity"]["delta_w_err_rel"].get<double>(), 0.3);
}

// A strike's miss says whether the virtual body missed too (fidelity.virtual_body: its own
// velocity change and restitution, as if it had come in as the cage did). probe_impact at
// 1e3 N/m without the wrench-lag compensation: an F/T filtered at 10 Hz gives the virtual body
// itself a restitution 0.036 off, and the cage's is 0.074 off; an F/T 20 ms late still gives it
// the strike's whole impulse (0.008 off), and what misses (0.071) is the cage following it late.
// With every sensor exact the virtual body's velocity change is the contact twin's within 0.2 %
// (it takes the measured wrench of the real contact; 1 % allows the contact's own difference
// between the cage and the free body).
TEST(Verdict, AStrikeMissSaysWhetherTheVirtualBodyMissedToo) {
  auto strike = [](const std::string& set, bool compensated = false) {
    std::vector<std::string> sets{"contact.stiffness_N_m=1e3"};
    if (!compensated) sets.emplace_back("emulation.wrench_lag_compensation=false");
    if (!set.empty()) sets.push_back(set);
    return RunScene(LoadScene(test::ScenePath("probe_impact.yaml"), sets), RunMode::kBoth).summary;
  };
  auto restitution_reason = [](const Json& f) {
    for (const Json& x : f["reasons"]) {
      if (x["what"] == "restitution_err") return x["reason"].get<std::string>();
    }
    return std::string();
  };
  const Json filtered = strike("sensors.force_torque.filter_hz=10")["fidelity"];
  EXPECT_GT(filtered["virtual_body"]["restitution_err"].get<double>(), 0.03) << filtered.dump();
  EXPECT_NE(restitution_reason(filtered).find("already gave the virtual body a miss"),
            std::string::npos)
      << filtered["reasons"].dump();
  const Json late = strike("sensors.force_torque.delay_s=0.02")["fidelity"];
  EXPECT_LT(late["virtual_body"]["restitution_err"].get<double>(), 0.03) << late.dump();
  EXPECT_NE(restitution_reason(late).find("the cage did not follow it"), std::string::npos)
      << late["reasons"].dump();
  const Json exact = strike("sensors.enabled=false")["fidelity"];
  EXPECT_LT(exact["virtual_body"]["delta_v_err_rel"].get<double>(), 0.01) << exact.dump();
}

// The wrench-lag compensation: the references are the virtual body carried ahead by how late it
// answers the contact (the F/T's delay and filter and the admittance's step), so the position
// loop does not take that lag in a strike for a tracking error. probe_impact at 1e3 N/m with an
// F/T 20 ms late: restitution 0.071 off without it, 0.012 with it (the tolerance 0.03); with
// the shipped sensor, 0.020 and 0.011 on seed 3 (docs/fidelity_levers.md).
TEST(Verdict, TheWrenchLagCompensationTakesALateSensorOutOfAStrike) {
  auto restitution_err = [](bool compensated) {
    const RunResult r = RunScene(
        LoadScene(
            test::ScenePath("probe_impact.yaml"),
            {"contact.stiffness_N_m=1e3", "sensors.force_torque.delay_s=0.02",
             std::string("emulation.wrench_lag_compensation=") + (compensated ? "true" : "false")}),
        RunMode::kBoth);
    return r.summary["fidelity"]["restitution_err"].get<double>();
  };
  EXPECT_GT(restitution_err(false), 0.05);
  EXPECT_LT(restitution_err(true), 0.02);
}

// A grasp's first touch, said in its reasons. capture_tumble with its drift turned across the
// arm's approach (3 cm/s along y) is met by one pad in a 30 ms strike that spins the ideal body up
// by 19 °/s; the cage, 3 °/s behind its virtual body in it, spins up 18 % less (inside the
// spin-up's 30 %, so no limit is named), and the held target ends 2.5° off the ideal body's
// attitude: the reason carries the touch's figures, and how much of the lag was about the axis
// neither servo turns (here nearly all of it: the vehicle's body, turned by its rotors, is what
// falls behind once the servos have their feedforward).
TEST(Verdict, AGraspMissSaysWhatItsFirstTouchWas) {
  const RunResult r = RunScene(
      LoadScene(test::ScenePath("capture_tumble.yaml"), {"target.velocity_m_s=[0, 0.03, 0]"}),
      RunMode::kBoth);
  const Json& f = r.summary["fidelity"];
  const Json& cage = r.summary["emulated"]["cage"];
  EXPECT_GT(f["touch_spin_up_ideal_deg_s"].get<double>(), 10.0) << f.dump();
  EXPECT_GT(cage["touch_rate_lag_max_deg_s"].get<double>(), 2.0) << cage.dump();
  EXPECT_GT(cage["touch_body_rate_lag_max_deg_s"].get<double>(),
            0.5 * cage["touch_rate_lag_max_deg_s"].get<double>())
      << cage.dump();
  bool said = false;
  for (const Json& x : f["reasons"]) {
    if (x["what"] != "post_contact_att_err_rms_deg") continue;
    const std::string text = x["reason"].get<std::string>();
    said = text.find("at the first touch the cage spun up by") != std::string::npos &&
           text.find("about the axis neither servo turns") != std::string::npos;
  }
  EXPECT_TRUE(said) << f["reasons"].dump();
}

// A grasp's trajectory miss says where it parted from the ideal body. capture_tumble on pads of
// 1e3 N/m (seed 2) ends 0.62° RMS off its twin after contact: 0.09° from the first touch to the
// capture, 0.64° held. The capture law holds the target at the motion it saw when it caught it,
// for the 1 s hold: the cage then turned 0.42 °/s off the ideal body, which is most of the
// held offset (the attitude 0.54° off at the end).
TEST(Verdict, AGraspMissSaysWhetherItPartedThroughTheTouchOrHeld) {
  const SceneSpec scene =
      LoadScene(test::ScenePath("capture_tumble.yaml"), {"contact.stiffness_N_m=1e3", "seed=2"});
  const RunResult r = RunScene(scene, RunMode::kBoth);
  const Json& f = r.summary["fidelity"];
  ASSERT_TRUE(f["held_att_err_rms_deg"].is_number()) << f.dump();
  const double g = f["grasp_att_err_rms_deg"].get<double>();
  const double h = f["held_att_err_rms_deg"].get<double>();
  const double post = f["post_contact_att_err_rms_deg"].get<double>();
  EXPECT_GT(post, 0.5) << f.dump();
  EXPECT_GT(h, 3.0 * g) << f.dump();
  // The two parts are the whole, by their durations: the logs' samples fall into one part or
  // the other, one sample at the seam at most (1 % of the 700 after the capture).
  const double touch_s = f["contact_twin_from_s"].get<double>();
  const double cap_s = r.summary["emulated"]["capture"]["captured_at_s"].get<double>();
  const double end_s = r.summary["sim_time_s"].get<double>();
  const double whole =
      std::sqrt(((cap_s - touch_s) * g * g + (end_s - cap_s) * h * h) / (end_s - touch_s));
  EXPECT_NEAR(whole, post, 0.01 * post) << f.dump();
  // The rate the arm held it at, against what the held offset became.
  const double dw = f["capture_rate_err_deg_s"].get<double>();
  EXPECT_GT(dw * scene.arm.hold_s, 0.5 * h) << f.dump();
  bool said = false;
  for (const Json& x : f["reasons"]) {
    if (x["what"] != "post_contact_att_err_rms_deg") continue;
    const std::string text = x["reason"].get<std::string>();
    said = text.find("RMS from the first touch to the capture") != std::string::npos &&
           text.find("RMS held") != std::string::npos &&
           text.find("at the capture the cage turned") != std::string::npos;
  }
  EXPECT_TRUE(said) << f["reasons"].dump();
}

// A second twin, turning 0.1 °/s faster after the touch, says how far the ideal capture itself
// moves for a difference no measurement could tell. On pads of 1e3 N/m it moves 0.40° on seed 4
// (the emulated run is 1.0° off) and 0.02° on seed 2 (0.62° off): the first miss says the grasp
// is sensitive, the second that it is not (the emulation's). On the shipped capture_static it
// moves 0.02°.
TEST(Verdict, AGraspMissSaysHowSensitiveTheIdealCaptureIs) {
  auto run = [](const char* scene, std::vector<std::string> sets) {
    return RunScene(LoadScene(test::ScenePath(scene), sets), RunMode::kBoth).summary["fidelity"];
  };
  auto reason = [](const Json& f) {
    for (const Json& x : f["reasons"]) {
      if (x["what"] == "post_contact_att_err_rms_deg") return x["reason"].get<std::string>();
    }
    return std::string();
  };
  const Json sensitive = run("capture_tumble.yaml", {"contact.stiffness_N_m=1e3", "seed=4"});
  const Json firm = run("capture_tumble.yaml", {"contact.stiffness_N_m=1e3", "seed=2"});
  const Json shipped = run("capture_static.yaml", {});
  for (const Json* f : {&sensitive, &firm, &shipped}) {
    ASSERT_TRUE((*f)["sensitivity"].is_object()) << f->dump();
    EXPECT_EQ((*f)["sensitivity"]["kick_deg_s"].get<double>(), 0.1);
  }
  EXPECT_GT(sensitive["sensitivity"]["post_contact_att_err_rms_deg"].get<double>(), 0.25);
  EXPECT_NE(reason(sensitive).find("the grasp itself is sensitive"), std::string::npos)
      << reason(sensitive);
  EXPECT_LT(firm["sensitivity"]["post_contact_att_err_rms_deg"].get<double>(), 0.1);
  EXPECT_NE(reason(firm).find("faster after the touch ends"), std::string::npos) << reason(firm);
  EXPECT_EQ(reason(firm).find("the grasp itself is sensitive"), std::string::npos) << reason(firm);
  EXPECT_LT(shipped["sensitivity"]["post_contact_att_err_rms_deg"].get<double>(), 0.1);
  // Switched off, there is none (and the verdict is the same: it is reported, not judged).
  const Json off = run("capture_static.yaml", {"fidelity.sensitivity_twin=false"});
  EXPECT_TRUE(off["sensitivity"].is_null()) << off.dump();
  EXPECT_EQ(off["faithful"], shipped["faithful"]);
}

// A campaign's summary counts the misses whose grasp is itself sensitive (fidelity.sensitivity),
// and the misses by the limit named (fidelity.limit):
// capture_tumble on pads of 1e3 N/m, sweep seed 1, three trials: one faithful, two not, one of
// those sensitive. The count is the rows' own, and the sensitive row's reason says so.
TEST(Verdict, ABatchCountsTheMissesOfASensitiveGrasp) {
  const fs::path dir = fs::temp_directory_path() / "zerog_verdict_sensitive";
  fs::remove_all(dir);
  const Sweep sweep = LoadSweepFromString(
      "base: capture_tumble.yaml\nmode: both\nseed: 1\nrepeats: 3\n"
      "set: [\"contact.stiffness_N_m=1e3\"]\n",
      std::string(ZEROG_SOURCE_DIR) + "/scenes/verdict.yaml");
  BatchOptions one;
  one.jobs = 1;
  one.progress = false;
  RunBatch(sweep, dir, one);
  int sensitive = 0;
  std::map<std::string, int> by_limit;
  for (const Json& row : Events(dir / "results.jsonl")) {
    const Json& f = row["figures"];
    if (f["fidelity.faithful"] == false) {
      ++by_limit[f["fidelity.limit"].is_string() ? f["fidelity.limit"].get<std::string>() : "none"];
    }
    if (f["fidelity.faithful"] != false || f["fidelity.sensitivity.sensitive"] != true) continue;
    ++sensitive;
    EXPECT_NE(row["status"].get<std::string>().find("the grasp itself is sensitive"),
              std::string::npos)
        << row["status"];
  }
  std::ifstream sj(dir / "summary.json");
  const Json summary = Json::parse(sj);
  EXPECT_EQ(summary["unfaithful"], 2) << summary.dump();
  EXPECT_EQ(sensitive, 1);
  EXPECT_EQ(summary["unfaithful_sensitive"], sensitive);
  // And by the limit their lifted runs name (fidelity.limit): the rows' own, each miss counted
  // once.
  EXPECT_EQ(summary["unfaithful_by_limit"], Json(by_limit)) << summary.dump();
  int named = 0;
  for (const auto& [limit, n] : by_limit) named += n;
  EXPECT_EQ(named, 2);
  fs::remove_all(dir);
}

// The contact's figures come from the contact twin: an ideal body that moved as the emulated
// cage did until its first touch and is free from that step on, so the arm meets both in the same
// state. capture_static seed 16 meets the gripper off the free reference by what the tracking
// before contact leaves (within the 2 mm it is allowed), and the free reference's peak force is
// 0.59 of the emulated one's (0.29 against 0.49 N). Against the twin the same touch is within
// 4 %. The twin is no free pass: an emulation that drops the held target's small forces (the F/T
// deadband left on in contact) is 2.7° off it after contact.
TEST(Verdict, TheContactTwinJudgesTheContactFromTheSameTouch) {
  const RunResult r =
      RunScene(LoadScene(test::ScenePath("capture_static.yaml"), {"seed=16"}), RunMode::kBoth);
  const Json& f = r.summary["fidelity"];
  const double touch_s = r.summary["emulated"]["contact"]["first_s"].get<double>();
  ASSERT_TRUE(f["contact_twin_from_s"].is_number()) << f.dump();
  EXPECT_DOUBLE_EQ(f["contact_twin_from_s"].get<double>(), touch_s);
  // Same state, same arm: the twin is touched in the same step as the emulated cage.
  EXPECT_DOUBLE_EQ(r.summary["contact_twin"]["contact"]["first_s"].get<double>(), touch_s);
  EXPECT_GT(f["free_reference"]["peak_force_err_rel"].get<double>(), 0.3) << f.dump();
  EXPECT_LT(f["peak_force_err_rel"].get<double>(), 0.3) << f.dump();
  EXPECT_TRUE(f["faithful"].get<bool>()) << r.status;

  const RunResult deaf = RunScene(LoadScene(test::ScenePath("capture_tumble.yaml"),
                                            {"sensors.force_torque.open_in_contact=false"}),
                                  RunMode::kBoth);
  bool after = false;
  for (const Json& x : deaf.summary["fidelity"]["reasons"]) {
    after |= x["what"] == "post_contact_att_err_rms_deg";
  }
  EXPECT_TRUE(after) << deaf.summary["fidelity"]["reasons"].dump();
}

TEST(Feasibility, TargetsOutsideTheValidatedMassRangeAreFlaggedWithNumbers) {
  auto mass_note = [](const std::string& mass) {
    const SceneSpec s =
        LoadScene(test::ScenePath("capture_static.yaml"), {"target.mass_kg=" + mass});
    for (const FeasibilityNote& n : CheckFeasibility(s)) {
      if (n.what == "target mass") return n;
    }
    return FeasibilityNote{};
  };
  for (const char* m : {"100", "0.2"}) {
    const FeasibilityNote n = mass_note(m);
    EXPECT_TRUE(n.warning) << m << ": " << n.text;
    EXPECT_NE(n.text.find(std::string("target ") + m + " kg"), std::string::npos) << n.text;
    EXPECT_NE(n.text.find("validated from 0.898 to 1.8 kg"), std::string::npos) << n.text;
  }
  EXPECT_FALSE(mass_note("0.9").warning);
  // A drift the arm cannot match, and a tumble near the servos' speed, are warned of too.
  const SceneSpec fast = LoadScene(
      test::ScenePath("capture_static.yaml"),
      {"target.velocity_m_s=[0.2, 0.0, 0.0]", "target.angular_velocity_deg_s=[300.0, 0.0, 0.0]"});
  int warnings = 0;
  for (const FeasibilityNote& n : CheckFeasibility(fast)) warnings += n.warning;
  EXPECT_EQ(warnings, 2);
  // And an emulated run records them in its summary.
  const RunResult r = RunScene(
      LoadScene(test::ScenePath("free_drift.yaml"), {"duration_s=5", "target.mass_kg=100"}),
      RunMode::kEmulated);
  bool recorded = false;
  for (const Json& n : r.summary["feasibility"]) recorded |= n["warning"] == true;
  EXPECT_TRUE(recorded) << r.summary["feasibility"].dump();
}

}  // namespace
}  // namespace zerog
