// Position servo (micro-servo class) driving one cage joint.
//
// The commanded angle is clamped to the declared range (unless the joint is declared
// continuous); the servo's internal setpoint slews toward it no faster than the speed limit; a
// PID on the joint angle gives the torque, which is limited by a linear torque-speed curve
// (stall torque at rest, zero at the no-load speed), the usual DC-motor characteristic.
// The torque acts between the two bodies of the joint in the multibody, so its reaction on the
// fuselage comes out of the dynamics.
#pragma once

#include "core/settings.hpp"

namespace zerog {

struct ServoSpec {
  double stall_torque_Nm{0.25};     // micro-servo class, 0.1–0.3 N·m (docs/design.md §3)
  double no_load_speed_rad_s{7.0};  // 5–10 rad/s (docs/design.md §3)
  double angle_min_deg{-120.0};     // range of the commanded angle
  double angle_max_deg{120.0};
  bool continuous{false};  // continuous rotation: no range; must be declared
  double kp_Nm_rad{1.2};   // position loop of the servo itself
  double ki_Nm_rad_s{0.0};
  double kd_Nm_s_rad{0.08};
  double integral_limit_Nm{0.05};  // anti-windup clamp on the integral term
};

template <class A>
void Visit(A& a, ServoSpec& s) {
  a.Field("stall_torque_Nm", s.stall_torque_Nm, Check::Positive());
  a.Field("no_load_speed_rad_s", s.no_load_speed_rad_s, Check::Positive());
  a.Field("angle_min_deg", s.angle_min_deg, Check::Range(-360, 360));
  a.Field("angle_max_deg", s.angle_max_deg, Check::Range(-360, 360));
  a.Field("continuous", s.continuous);
  a.Field("kp_Nm_rad", s.kp_Nm_rad, Check::Positive());
  a.Field("ki_Nm_rad_s", s.ki_Nm_rad_s, Check::NonNegative());
  a.Field("kd_Nm_s_rad", s.kd_Nm_s_rad, Check::NonNegative());
  a.Field("integral_limit_Nm", s.integral_limit_Nm, Check::NonNegative());
  a.Require(s.angle_min_deg < s.angle_max_deg, "angle_max_deg", "must exceed angle_min_deg");
}

struct ServoFlags {
  bool angle_limited{false};   // command outside the range, clamped
  bool speed_limited{false};   // setpoint slewing at the speed limit
  bool torque_limited{false};  // PID torque cut by the torque-speed curve
  bool any() const { return angle_limited || speed_limited || torque_limited; }
};

class Servo {
 public:
  Servo(const ServoSpec& spec, double initial_angle_rad);

  // One control tick: command in, joint torque out (N·m, positive about the joint axis).
  // angle_rad / rate_rad_s are what the servo senses of its joint.
  double Update(double command_rad, double angle_rad, double rate_rad_s, double dt_s);

  double setpoint_rad() const { return setpoint_rad_; }
  double setpoint_rate_rad_s() const { return setpoint_rate_; }
  const ServoFlags& flags() const { return flags_; }
  const ServoSpec& spec() const { return spec_; }

 private:
  ServoSpec spec_;
  double setpoint_rad_;
  double setpoint_rate_{0.0};
  double integral_Nm_{0.0};
  ServoFlags flags_;
};

}  // namespace zerog
