// The figures of merit of a trial's flight (summary.json: tracking.*, thrust.*, saturation.*):
// attitude and position tracking errors, the settling of every setpoint step, the open-loop
// thrust segments of a thrust-stand scene, and time spent saturated. The script tells it of
// each new setpoint; every step it samples the vehicle.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "sim/events.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

// tracking.* of summary.json: attitude errors (mean, over the trial and during cage moves),
// the settling time of every setpoint step (null: never settled; the mean null if one did
// not), the RMS and steady-state position errors. Null where the trial had no such samples.
struct TrackingSummary {
  std::optional<double> roll_err_mean_deg, pitch_err_mean_deg, yaw_err_mean_deg;
  std::optional<double> cage_move_roll_err_mean_deg, cage_move_pitch_err_mean_deg,
      cage_move_yaw_err_mean_deg;
  std::optional<double> roll_settle_s, pitch_settle_s;
  std::vector<std::optional<double>> roll_settle_each_s, pitch_settle_each_s;
  std::optional<double> pos_err_rms_m, pos_settle_s;
  std::vector<std::optional<double>> pos_settle_each_s;
  std::optional<double> pos_steady_err_m;
};

template <class A>
void Visit(A& a, TrackingSummary& s) {
  a.Field("roll_err_mean_deg", s.roll_err_mean_deg);
  a.Field("pitch_err_mean_deg", s.pitch_err_mean_deg);
  a.Field("yaw_err_mean_deg", s.yaw_err_mean_deg);
  a.Field("cage_move_roll_err_mean_deg", s.cage_move_roll_err_mean_deg);
  a.Field("cage_move_pitch_err_mean_deg", s.cage_move_pitch_err_mean_deg);
  a.Field("cage_move_yaw_err_mean_deg", s.cage_move_yaw_err_mean_deg);
  a.Field("roll_settle_s", s.roll_settle_s);
  a.Field("pitch_settle_s", s.pitch_settle_s);
  a.Field("roll_settle_each_s", s.roll_settle_each_s);
  a.Field("pitch_settle_each_s", s.pitch_settle_each_s);
  a.Field("pos_err_rms_m", s.pos_err_rms_m);
  a.Field("pos_settle_s", s.pos_settle_s);
  a.Field("pos_settle_each_s", s.pos_settle_each_s);
  a.Field("pos_steady_err_m", s.pos_steady_err_m);
}

// thrust.* of summary.json: each open-loop segment's throttle, steady thrust and 63 % rise time
// (null for a segment too short to rise); null lists without segments.
struct ThrustSummary {
  std::optional<std::vector<double>> throttle, steady_N;
  std::optional<std::vector<std::optional<double>>> rise_63_s;
};

template <class A>
void Visit(A& a, ThrustSummary& s) {
  a.Field("throttle", s.throttle);
  a.Field("steady_N", s.steady_N);
  a.Field("rise_63_s", s.rise_63_s);
}

// saturation.* of summary.json: time with the motors saturated (in all, and airborne) and with
// a servo saturated.
struct SaturationSummary {
  double motor_s{0.0}, motor_airborne_s{0.0}, servo_s{0.0};
};

template <class A>
void Visit(A& a, SaturationSummary& s) {
  a.Field("motor_s", s.motor_s);
  a.Field("motor_airborne_s", s.motor_airborne_s);
  a.Field("servo_s", s.servo_s);
}

// saturation_start and saturation_end events: the motors or a servo saturate, or no longer do.
struct SaturationEvent {
  double t_s{0.0};
  bool start{false};
  std::string what;  // "motor", "servo1" or "servo2"
};

template <class A>
void Visit(A& a, SaturationEvent& e) {
  std::string type = e.start ? "saturation_start" : "saturation_end";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("what", e.what);
}

class TrialMetrics {
 public:
  TrialMetrics(const MetricsSpec& spec, double cage_radius_m, double dt_s)
      : spec_(spec), cage_radius_m_(cage_radius_m), dt_s_(dt_s) {}

  // The script changes the flight mode at t (trackers of the old mode close).
  void OnModeChange(double t_s, FlightMode from, const DroneState& s);
  // A new position setpoint p_W in position mode, the previous one `previous_W`.
  void OnPositionStep(double t_s, const Vec3& p_W, const Vec3& previous_W, const DroneState& s);
  // A new roll (axis 0) or pitch (axis 1) setpoint in attitude mode, from `previous_rad`.
  void OnAttitudeStep(int axis, double t_s, double ref_rad, double previous_rad);
  // New open-loop throttles (a thrust-stand segment starts; omega1: rotor 1's speed now).
  void OnThrottle(double t_s, const std::array<double, 4>& throttle, double omega1_rad_s);

  // One step's sample at t (attitude: s's fuselage attitude, EulerFromRotation(s.R_WB)).
  // cage_moving: a scripted cage move is in progress (or just ended).
  void Update(double t_s, const DroneState& s, const Euler& attitude, const ControlOutput& u,
              const References& refs, const std::array<bool, 2>& servo_saturated, bool cage_moving,
              double omega1_rad_s, double thrust_N, const EventSink& event);
  // An open-loop segment is sampling rotor 1's speed and the total thrust (Update's last two).
  bool sampling_thrust() const { return segment_.has_value(); }
  // Closes what is still open at the end (refs: the references in force).
  void Close(double t_s, const DroneState& s, const References& refs);

  TrackingSummary Tracking() const;
  ThrustSummary Thrust() const;
  SaturationSummary Saturation() const;

 private:
  struct StepTracker {  // settling of one setpoint step
    double t0_s, size, last_outside_s;
    bool open;
    Vec3 target{Vec3::Zero()};  // position steps: the final setpoint
  };
  struct OpenLoopSegment {
    double t0_s, throttle;
    double omega1_start_rad_s;  // rotor 1 speed at the throttle step
    std::vector<double> omega1, thrust;
  };
  void CloseTrackers(double t_s, std::vector<StepTracker>& trackers,
                     std::vector<std::optional<double>>& out);
  void ClosePositionSteps(double t_s, const DroneState& s);
  void CloseOpenLoopSegment();
  void Flag(double t_s, bool now, bool& was, const char* what, const EventSink& event);

  MetricsSpec spec_;
  double cage_radius_m_, dt_s_;
  double att_err_sum_rad_[3]{0, 0, 0};
  std::int64_t att_samples_{0};
  double move_err_sum_rad_[3]{0, 0, 0};  // while a cage move is in progress (and 0.5 s after)
  std::int64_t move_samples_{0};
  double pos_err_sq_sum_{0.0};
  std::int64_t pos_samples_{0};
  std::vector<StepTracker> roll_steps_, pitch_steps_, pos_steps_;
  std::vector<std::optional<double>> roll_settle_, pitch_settle_, pos_settle_;
  std::vector<double> pos_steady_err_;
  std::int64_t motor_sat_steps_{0}, motor_sat_airborne_steps_{0}, servo_sat_steps_{0};
  bool motor_sat_{false};
  std::array<bool, 2> servo_sat_{};
  std::optional<OpenLoopSegment> segment_;
  std::vector<double> steady_thrust_, steady_throttle_, rise_63_;
};

}  // namespace zerog
