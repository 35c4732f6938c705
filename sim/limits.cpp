#include "sim/limits.hpp"

#include <cmath>

#include "core/number_text.hpp"
#include "sim/summary_archive.hpp"

namespace zerog {

const char* LimitLiftName(LimitLift lift) {
  switch (lift) {
    case LimitLift::kSensing:
      return "sensing";
    case LimitLift::kRotors:
      return "rotors";
    case LimitLift::kServos:
      return "servos";
  }
  return "?";
}

SceneSpec Lifted(const SceneSpec& scene, LimitLift lift, std::vector<std::string>& set) {
  SceneSpec s = scene;
  auto put = [&](const std::string& key, double v) { set.push_back(key + "=" + NumberText(v)); };
  if (s.sensors.enabled) {
    s.sensors.enabled = false;
    set.push_back("sensors.enabled=false");
  }
  if (lift == LimitLift::kRotors && s.drone.rotor.time_constant_s > kLiftedMotorTimeConstant_s) {
    s.drone.rotor.time_constant_s = kLiftedMotorTimeConstant_s;
    put("drone.rotor.time_constant_s", kLiftedMotorTimeConstant_s);
  }
  if (lift == LimitLift::kServos) {
    // Stiffness and torque by the factor, the damping by its root: the same damping ratio of
    // the loop about the same load, at √factor times its natural frequency; the speed by the
    // factor, so that the motor's own limit does not hold the faster loop back.
    const double k = kLiftedServoFactor;
    ServoSpec* servos[2] = {&s.drone.servo1, &s.drone.servo2};
    const char* names[2] = {"drone.servo1.", "drone.servo2."};
    for (int i = 0; i < 2; ++i) {
      ServoSpec& v = *servos[i];
      v.kp_Nm_rad *= k;
      v.kd_Nm_s_rad *= std::sqrt(k);
      v.stall_torque_Nm *= k;
      v.no_load_speed_rad_s *= k;
      const std::string n = names[i];
      put(n + "kp_Nm_rad", v.kp_Nm_rad);
      put(n + "kd_Nm_s_rad", v.kd_Nm_s_rad);
      put(n + "stall_torque_Nm", v.stall_torque_Nm);
      put(n + "no_load_speed_rad_s", v.no_load_speed_rad_s);
    }
  }
  return s;
}

std::vector<LiftedFigure> LiftedFigures(const std::vector<FidelityReason>& missed,
                                        const ComparisonFidelity* lifted,
                                        const std::vector<FidelityReason>& lifted_reasons,
                                        const TrialSummary* emulated) {
  std::vector<LiftedFigure> out;
  Json flat = Json::object();
  if (lifted) FlatWriter::Write(*lifted, "", flat);
  for (const FidelityReason& x : missed) {
    LiftedFigure& fig = out.emplace_back(LiftedFigure{x.what, std::nullopt, x.limit, false});
    if (!lifted) continue;
    if (x.what == "final_speed_m_s") {
      fig.value = emulated->capture.final_speed_m_s;
    } else if (x.what == "final_rate_deg_s") {
      fig.value = emulated->capture.final_rate_deg_s;
    } else if (x.what == "outcomes_agree") {
      if (lifted->outcomes_agree) fig.value = *lifted->outcomes_agree ? 1.0 : 0.0;
    } else if (const auto it = flat.find(x.what); it != flat.end() && it->is_number()) {
      fig.value = it->get<double>();
    }
    fig.within = true;
    for (const FidelityReason& y : lifted_reasons) fig.within = fig.within && y.what != x.what;
  }
  return out;
}

std::optional<std::string> NamedLimit(const std::vector<LiftedLimit>& lifted) {
  for (const LiftedLimit& l : lifted) {
    bool all = !l.figures.empty();
    for (const LiftedFigure& x : l.figures) all = all && x.within;
    if (all) return l.limit;
  }
  return std::nullopt;
}

std::string LiftedText(const std::vector<LiftedLimit>& lifted, const std::string& what,
                       const std::string& unit, const SceneSpec& scene) {
  std::string sensing, dynamics, named;
  // The base the dynamics lifts are measured from: the run with every sensor exact.
  std::optional<double> base;
  double tolerance = 0.0;
  const LiftedLimit* best = nullptr;
  double best_value = 0.0;
  for (const LiftedLimit& l : lifted) {
    const LiftedFigure* fig = nullptr;
    for (const LiftedFigure& x : l.figures) {
      if (x.what == what) fig = &x;
    }
    if (fig == nullptr) continue;
    tolerance = fig->limit;
    const std::string value = !l.faithful.has_value() ? std::string("diverged")
                              : fig->value
                                  ? FormatNumber(*fig->value, 3) + (unit.empty() ? "" : " ") + unit
                                  : std::string("none");
    if (l.limit == "sensing") {
      sensing = "every sensor exact " + value;
      if (l.faithful.has_value()) base = fig->value;
    } else {
      if (l.faithful.has_value() && fig->value && (!best || *fig->value < best_value)) {
        best = &l;
        best_value = *fig->value;
      }
      const std::string phrase =
          l.limit == "rotors"
              ? "rotors of " + FormatNumber(kLiftedMotorTimeConstant_s * 1e3, 3) + " ms motor lag"
              : "servos " + FormatNumber(kLiftedServoFactor, 3) + " times stiffer";
      dynamics += (dynamics.empty() ? "" : ", ") + phrase + " " + value;
    }
    if (!named.empty() || !fig->within) continue;
    named = l.limit == "sensing" ? "the sensors' noise, bias and delays set it"
            : l.limit == "rotors"
                ? "the rotors' motor lag (" + FormatNumber(scene.drone.rotor.time_constant_s, 3) +
                      " s) sets it"
                : "the cage servos' bandwidth sets it";
  }
  if (sensing.empty() && dynamics.empty()) return "";
  std::string text = " — lifted: " + sensing;
  if (!dynamics.empty()) {
    text += (sensing.empty() ? "" : "; ") + std::string("with exact sensing, ") + dynamics;
  }
  if (!named.empty()) return text + ": " + named;
  text += ": no limit lifted takes it within";
  // Where one dynamics lift takes at least half of what exact sensing left over the tolerance,
  // it is named as the largest share (a drift across the approach: the rotors, 13 -> 6.9 mm
  // against 5 mm).
  if (best && base && *base > tolerance && *base - best_value >= 0.5 * (*base - tolerance)) {
    text += "; the largest share goes with the " +
            std::string(best->limit == "rotors" ? "rotors' motor lag" : "cage servos' bandwidth") +
            " (" + FormatNumber(*base, 3) + " -> " + FormatNumber(best_value, 3) +
            (unit.empty() ? "" : " ") + unit + ")";
  }
  return text;
}

}  // namespace zerog
