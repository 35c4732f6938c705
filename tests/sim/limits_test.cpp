// Which limit of the vehicle sets a miss (sim/limits.hpp): the lifted scenes are what they say
// and what their `--set` lines rebuild; the limit named is the first lift that takes every miss
// within; a lifted figure is the figure of the lifted scene run on its own; a noisy miss names
// the sensors, a drift across the approach the rotors.
#include "sim/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

const char* kSoftPads = "contact.stiffness_N_m=1e3";
const char* kDriftAcross = "target.velocity_m_s=[0, 0.02, 0]";

Json Fidelity(const std::vector<std::string>& sets) {
  return RunScene(LoadScene(test::ScenePath("capture_tumble.yaml"), sets), RunMode::kBoth)
      .summary["fidelity"];
}

std::string Reason(const Json& f, const std::string& what) {
  for (const Json& x : f["reasons"]) {
    if (x["what"] == what) return x["reason"].get<std::string>();
  }
  return std::string();
}

TEST(Limits, ALiftChangesWhatItSaysAndItsSetLinesRebuildIt) {
  const std::string path = test::ScenePath("capture_tumble.yaml");
  const SceneSpec scene = LoadScene(path, {});
  for (LimitLift lift : {LimitLift::kSensing, LimitLift::kRotors, LimitLift::kServos}) {
    std::vector<std::string> set;
    const SceneSpec s = Lifted(scene, lift, set);
    SCOPED_TRACE(LimitLiftName(lift));
    // Every lift has exact sensing; the dynamics only where lifted.
    EXPECT_FALSE(s.sensors.enabled);
    EXPECT_EQ(set.front(), "sensors.enabled=false");
    const bool rotors = lift == LimitLift::kRotors, servos = lift == LimitLift::kServos;
    EXPECT_EQ(s.drone.rotor.time_constant_s,
              rotors ? kLiftedMotorTimeConstant_s : scene.drone.rotor.time_constant_s);
    const ServoSpec& a = scene.drone.servo1;
    const ServoSpec& b = s.drone.servo1;
    EXPECT_DOUBLE_EQ(b.kp_Nm_rad, a.kp_Nm_rad * (servos ? 10.0 : 1.0));
    EXPECT_DOUBLE_EQ(b.stall_torque_Nm, a.stall_torque_Nm * (servos ? 10.0 : 1.0));
    EXPECT_DOUBLE_EQ(b.no_load_speed_rad_s, a.no_load_speed_rad_s * (servos ? 10.0 : 1.0));
    // The same damping ratio kd / sqrt(kp · J) about the same load.
    EXPECT_NEAR(b.kd_Nm_s_rad / std::sqrt(b.kp_Nm_rad), a.kd_Nm_s_rad / std::sqrt(a.kp_Nm_rad),
                test::kRoundOff);
    // The lines a reader would paste after --set give back the same scene, to the bit.
    const SceneSpec again = LoadScene(path, set);
    EXPECT_EQ(again.sensors.enabled, s.sensors.enabled);
    EXPECT_EQ(again.drone.rotor.time_constant_s, s.drone.rotor.time_constant_s);
    for (const auto& [x, y] : {std::pair(&again.drone.servo1, &s.drone.servo1),
                               std::pair(&again.drone.servo2, &s.drone.servo2)}) {
      EXPECT_EQ(x->kp_Nm_rad, y->kp_Nm_rad);
      EXPECT_EQ(x->kd_Nm_s_rad, y->kd_Nm_s_rad);
      EXPECT_EQ(x->stall_torque_Nm, y->stall_torque_Nm);
      EXPECT_EQ(x->no_load_speed_rad_s, y->no_load_speed_rad_s);
    }
  }
}

LiftedLimit Lift(const char* limit, std::vector<LiftedFigure> figures, bool ran = true) {
  LiftedLimit l;
  l.limit = limit;
  l.figures = std::move(figures);
  bool all = true;
  for (const LiftedFigure& f : l.figures) all = all && f.within;
  if (ran) l.faithful = all;
  return l;
}

TEST(Limits, TheLimitNamedIsTheFirstLiftThatTakesEveryMissWithin) {
  const LiftedFigure att_in{"post_contact_att_err_rms_deg", 0.24, 0.5, true};
  const LiftedFigure att_out{"post_contact_att_err_rms_deg", 1.34, 0.5, false};
  const LiftedFigure pos_in{"post_contact_pos_err_rms_m", 0.004, 0.005, true};
  const LiftedFigure pos_out{"post_contact_pos_err_rms_m", 0.0132, 0.005, false};
  EXPECT_EQ(NamedLimit({Lift("sensing", {att_in})}), "sensing");
  EXPECT_EQ(
      NamedLimit({Lift("sensing", {att_out}), Lift("rotors", {att_in}), Lift("servos", {att_in})}),
      "rotors");
  // One figure within is not the limit of the trial's misses.
  EXPECT_EQ(NamedLimit({Lift("sensing", {att_out, pos_out}), Lift("rotors", {att_in, pos_out}),
                        Lift("servos", {att_out, pos_out})}),
            std::nullopt);
  EXPECT_EQ(NamedLimit({Lift("sensing", {att_out, pos_out}), Lift("rotors", {att_out, pos_out}),
                        Lift("servos", {att_in, pos_in})}),
            "servos");
  EXPECT_EQ(NamedLimit({}), std::nullopt);
}

TEST(Limits, AReasonGivesEachLiftedValueAndTheLiftThatTakesItWithin) {
  const SceneSpec scene = LoadScene(test::ScenePath("capture_tumble.yaml"), {});
  const std::string att = "post_contact_att_err_rms_deg", pos = "post_contact_pos_err_rms_m";
  const std::string noisy =
      LiftedText({Lift("sensing", {{att, 0.238, 0.5, true}})}, att, "deg", scene);
  EXPECT_EQ(noisy,
            " — lifted: every sensor exact 0.238 deg: the sensors' noise, bias and "
            "delays set it");
  const std::vector<LiftedLimit> drift = {
      Lift("sensing", {{att, 1.34, 0.5, false}, {pos, 0.0132, 0.005, false}}),
      Lift("rotors", {{att, 0.428, 0.5, true}, {pos, 0.00693, 0.005, false}}),
      Lift("servos", {{att, 1.34, 0.5, false}, {pos, 0.0126, 0.005, false}})};
  EXPECT_EQ(LiftedText(drift, att, "deg", scene),
            " — lifted: every sensor exact 1.34 deg; with exact sensing, rotors of 10 ms motor "
            "lag 0.428 deg, servos 10 times stiffer 1.34 deg: the rotors' motor lag (0.127 s) "
            "sets it");
  // None takes the position within, but the rotors take most of its excess (8.2 mm over the
  // 5 mm, 6.3 of it): named as the largest share.
  const std::string p = LiftedText(drift, pos, "m", scene);
  EXPECT_NE(p.find("no limit lifted takes it within; the largest share goes with the rotors' "
                   "motor lag (0.0132 -> 0.00693 m)"),
            std::string::npos)
      << p;
  // A lift that takes less than half of the excess is not a share worth naming.
  const std::vector<LiftedLimit> little = {Lift("sensing", {{pos, 0.0132, 0.005, false}}),
                                           Lift("rotors", {{pos, 0.010, 0.005, false}}),
                                           Lift("servos", {{pos, 0.012, 0.005, false}})};
  const std::string q = LiftedText(little, pos, "m", scene);
  EXPECT_NE(q.find("no limit lifted takes it within"), std::string::npos) << q;
  EXPECT_EQ(q.find("largest share"), std::string::npos) << q;
  // A lifted run that diverged says so, and names nothing.
  const std::string d =
      LiftedText({Lift("sensing", {{att, std::nullopt, 0.5, false}}, false)}, att, "deg", scene);
  EXPECT_NE(d.find("every sensor exact diverged: no limit lifted takes it within"),
            std::string::npos)
      << d;
  // A figure no lift has is not mentioned.
  EXPECT_EQ(LiftedText(drift, "peak_force_err_rel", "", scene), "");
}

// capture_tumble on pads of 1e3 N/m, seed 2: 0.62° off its twin after contact. The same scene
// with every sensor exact is 0.24° off (every seed alike: nothing is drawn), so the sensors'
// noise, bias and delays set the miss; the figure given is that run's, to the bit. Switched
// off, the verdict is the same without it; a faithful run lifts nothing.
TEST(Limits, ANoisyMissOnSoftPadsIsTheSensors) {
  const Json f = Fidelity({kSoftPads, "seed=2"});
  ASSERT_FALSE(f["faithful"].get<bool>()) << f.dump();
  ASSERT_TRUE(f["limits"].is_array()) << f.dump();
  ASSERT_EQ(f["limits"].size(), 1u) << f["limits"].dump();
  const Json& l = f["limits"][0];
  EXPECT_EQ(l["limit"], "sensing");
  EXPECT_EQ(l["set"], Json::array({"sensors.enabled=false"}));
  EXPECT_TRUE(l["faithful"].get<bool>());
  EXPECT_EQ(f["limit"], "sensing");
  const Json exact = Fidelity({kSoftPads, "seed=2", "sensors.enabled=false"});
  ASSERT_EQ(l["figures"].size(), 1u);
  EXPECT_EQ(l["figures"][0]["what"], "post_contact_att_err_rms_deg");
  EXPECT_EQ(l["figures"][0]["value"].get<double>(),
            exact["post_contact_att_err_rms_deg"].get<double>());
  EXPECT_LT(exact["post_contact_att_err_rms_deg"].get<double>(), 0.5);
  EXPECT_NE(Reason(f, "post_contact_att_err_rms_deg")
                .find("— lifted: every sensor exact 0.238 deg: the sensors' noise, bias and "
                      "delays set it"),
            std::string::npos)
      << Reason(f, "post_contact_att_err_rms_deg");

  const Json off = Fidelity({kSoftPads, "seed=2", "fidelity.limit_lifts=false"});
  EXPECT_TRUE(off["limits"].is_null());
  EXPECT_TRUE(off["limit"].is_null());
  EXPECT_EQ(off["faithful"], f["faithful"]);
  EXPECT_EQ(off["post_contact_att_err_rms_deg"], f["post_contact_att_err_rms_deg"]);
  EXPECT_EQ(Reason(off, "post_contact_att_err_rms_deg").find("lifted"), std::string::npos);

  const Json shipped = Fidelity({});
  EXPECT_TRUE(shipped["faithful"].get<bool>()) << shipped.dump();
  EXPECT_TRUE(shipped["limits"].is_null());
}

// A drift across the approach (2 cm/s along y, seed 1): 13 mm and 1.3° off its twin after
// contact with every sensor exact too, the rotors' motor lag: with rotors of 10 ms (and exact
// sensing) the attitude is within and the position halves; stiffer servos change neither.
TEST(Limits, ADriftAcrossTheApproachIsTheRotors) {
  const Json f = Fidelity({kDriftAcross, "seed=1"});
  ASSERT_TRUE(f["limits"].is_array()) << f.dump();
  ASSERT_EQ(f["limits"].size(), 3u) << f["limits"].dump();
  EXPECT_EQ(f["limits"][0]["limit"], "sensing");
  EXPECT_EQ(f["limits"][1]["limit"], "rotors");
  EXPECT_EQ(f["limits"][2]["limit"], "servos");
  auto figure = [&](int k, const std::string& what) {
    for (const Json& x : f["limits"][k]["figures"]) {
      if (x["what"] == what) return x;
    }
    return Json();
  };
  const Json exact_rotors = Fidelity(
      {kDriftAcross, "seed=1", "sensors.enabled=false", "drone.rotor.time_constant_s=0.01"});
  const Json att = figure(1, "post_contact_att_err_rms_deg");
  ASSERT_TRUE(att.is_object()) << f["limits"].dump();
  EXPECT_EQ(att["value"].get<double>(), exact_rotors["post_contact_att_err_rms_deg"].get<double>());
  EXPECT_TRUE(att["within"].get<bool>());
  EXPECT_FALSE(figure(0, "post_contact_att_err_rms_deg")["within"].get<bool>());
  EXPECT_FALSE(figure(2, "post_contact_att_err_rms_deg")["within"].get<bool>());
  const double pos_exact = figure(0, "post_contact_pos_err_rms_m")["value"].get<double>();
  const double pos_rotors = figure(1, "post_contact_pos_err_rms_m")["value"].get<double>();
  EXPECT_LT(pos_rotors, 0.6 * pos_exact);
  EXPECT_NE(
      Reason(f, "post_contact_att_err_rms_deg").find("the rotors' motor lag (0.127 s) sets it"),
      std::string::npos)
      << Reason(f, "post_contact_att_err_rms_deg");
  EXPECT_NE(Reason(f, "post_contact_pos_err_rms_m").find("the largest share goes with the rotors'"),
            std::string::npos)
      << Reason(f, "post_contact_pos_err_rms_m");
  // Not every miss is taken within by one lift: no limit of the trial is named.
  EXPECT_TRUE(f["limit"].is_null()) << f["limit"].dump();
}

}  // namespace
}  // namespace zerog
