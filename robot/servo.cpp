#include "robot/servo.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace zerog {

Servo::Servo(const ServoSpec& spec, double initial_angle_rad)
    : spec_(spec), setpoint_rad_(initial_angle_rad) {}

double Servo::Update(double command_rad, double angle_rad, double rate_rad_s, double dt_s) {
  flags_ = {};
  double target = command_rad;
  if (!spec_.continuous) {
    const double lo = DegToRad(spec_.angle_min_deg), hi = DegToRad(spec_.angle_max_deg);
    if (target < lo || target > hi) flags_.angle_limited = true;
    target = std::clamp(target, lo, hi);
  }

  // Setpoint slews toward the target at no more than the no-load speed.
  const double max_step = spec_.no_load_speed_rad_s * dt_s;
  double step = target - setpoint_rad_;
  if (std::abs(step) > max_step) {
    step = std::copysign(max_step, step);
    flags_.speed_limited = true;
  }
  setpoint_rad_ += step;
  setpoint_rate_ = step / dt_s;

  const double error = setpoint_rad_ - angle_rad;
  const double error_rate = setpoint_rate_ - rate_rad_s;
  integral_Nm_ = std::clamp(integral_Nm_ + spec_.ki_Nm_rad_s * error * dt_s,
                            -spec_.integral_limit_Nm, spec_.integral_limit_Nm);
  const double demand = spec_.kp_Nm_rad * error + integral_Nm_ + spec_.kd_Nm_s_rad * error_rate;

  // Torque-speed line: driving along the motion, the available torque falls to zero at the
  // no-load speed; braking against the motion gets the full stall torque.
  const double along = (demand * rate_rad_s > 0.0) ? std::abs(rate_rad_s) : 0.0;
  const double available =
      spec_.stall_torque_Nm * std::max(0.0, 1.0 - along / spec_.no_load_speed_rad_s);
  const double torque = std::clamp(demand, -available, available);
  if (torque != demand) flags_.torque_limited = true;
  return torque;
}

}  // namespace zerog
