#include "sim/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "robot/rotors.hpp"

namespace zerog {

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

bool Emulates(const SceneSpec& scene) {
  for (const ScriptEntry& e : scene.script) {
    if (e.mode == FlightMode::kEmulate) return true;
  }
  return false;
}

}  // namespace

std::vector<FeasibilityNote> CheckFeasibility(const SceneSpec& scene) {
  std::vector<FeasibilityNote> out;
  const double m_v = scene.drone.airframe.mass_kg;
  const double g = scene.physics.gravity_m_s2;
  // Thrust margin: the most the four rotors give against the vehicle's weight.
  const RotorSet rotors(scene.drone.rotor, scene.drone.airframe.arm_length_m);
  const double t_max = 4.0 * rotors.Thrust(rotors.omega_max_rad_s());
  const double weight = m_v * g;
  if (weight > 0.0) {
    const double ratio = t_max / weight;
    out.push_back({ratio < 1.5, "thrust margin",
                   "full thrust " + Num(t_max) + " N against the vehicle's weight " + Num(weight) +
                       " N: thrust to weight " + Num(ratio) +
                       (ratio < 1.5 ? " (below 1.5: little left to follow the body)" : "")});
  }
  if (!Emulates(scene)) return out;

  const TargetSpec& t = scene.target;
  const double ratio = t.mass_kg / m_v;
  const bool outside = ratio < kValidatedMassRatioLow || ratio > kValidatedMassRatioHigh;
  out.push_back({outside, "target mass",
                 "target " + Num(t.mass_kg) + " kg, " + Num(ratio) + " times the vehicle's " +
                     Num(m_v) + " kg; the emulation is validated from " +
                     Num(kValidatedMassRatioLow * m_v) + " to " +
                     Num(kValidatedMassRatioHigh * m_v) + " kg" +
                     (outside ? ": outside it a contact saturates the rotors (measured at 0.45 "
                                "and 3.6 kg on a 0.1 m/s probe strike), expect an unfaithful "
                                "or envelope verdict"
                              : "")});
  // Tumble: the allocator turns the body's rate into servo and yaw rates of the same order
  // (more near gimbal lock); at or above a servo's no-load speed or the yaw loop's rate limit
  // the references cannot be followed.
  const Vec3 w(t.angular_velocity_deg_s[0], t.angular_velocity_deg_s[1],
               t.angular_velocity_deg_s[2]);
  const double w_deg_s = w.norm();
  const double servo_deg_s = RadToDeg(
      std::min(scene.drone.servo1.no_load_speed_rad_s, scene.drone.servo2.no_load_speed_rad_s));
  const double yaw_deg_s = scene.control.attitude.max_rate_deg_s;
  const double limit = std::min(servo_deg_s, yaw_deg_s);
  const bool fast = w_deg_s >= 0.5 * limit;
  out.push_back({fast, "tumble rate",
                 "tumble " + Num(w_deg_s) + " deg/s against the slower servo's " +
                     Num(servo_deg_s) + " deg/s and the yaw rate limit " + Num(yaw_deg_s) +
                     " deg/s" +
                     (fast ? ": within a factor 2 of the limit, expect servo or yaw rate "
                             "envelope violations (more near gimbal lock)"
                           : "")});
  if (scene.arm.enabled) {
    const Vec3 v(t.velocity_m_s[0], t.velocity_m_s[1], t.velocity_m_s[2]);
    const double tool = scene.arm.max_tool_speed_m_s;
    const bool too_fast = v.norm() >= 0.5 * tool;
    out.push_back({too_fast, "drift",
                   "target drift " + Num(v.norm()) + " m/s against the arm's tool speed " +
                       Num(tool) + " m/s" +
                       (too_fast ? ": the arm cannot match it and still close in (the "
                                   "planner will abort as too fast)"
                                 : "")});
  }
  return out;
}

}  // namespace zerog
