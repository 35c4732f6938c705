// The paper's flight controller (§IV), each loop at its own rate, on sensed state:
//   position PD, eq. (14)–(15)  → desired roll, pitch and collective thrust   (position_hz)
//   attitude P,  eq. (18)       → desired body rates                          (attitude_hz)
//   rate PID,    eq. (19)       → body torque, plus the servo feedforward     (rate_hz)
//   servo feedforward, eq. (20) → the torque the servos put on the cage, from a model of the
//                                 servo's own PID fed with the encoder readings (the paper's
//                                 ∫e_ω in eq. 20 is read as ∫e_i, docs/design.md §2)
//   mixer (mixer.hpp)           → throttles                                   (rate_hz)
// The paper's equations are z-down; in zerog's z-up frames eq. (13) reads p̈_h = +g A_ψ θ_h and
// eq. (15) reads f_d = m (g + p̈_zd + K_D ė_z + K_P e_z).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "core/settings.hpp"
#include "robot/drone.hpp"
#include "robot/mixer.hpp"
#include "robot/rotors.hpp"
#include "robot/sensors.hpp"
#include "robot/servo.hpp"

namespace zerog {

// kEmulate: the position loop tracks the virtual free body (position, velocity, acceleration)
// and the yaw and servo commands come from the attitude allocator (robot/allocator.hpp).
enum class FlightMode { kOpenLoop, kPosition, kAttitude, kEmulate };
inline const EnumNames<FlightMode> kFlightModeNames = {{"open_loop", FlightMode::kOpenLoop},
                                                       {"position", FlightMode::kPosition},
                                                       {"attitude", FlightMode::kAttitude},
                                                       {"emulate", FlightMode::kEmulate}};

// How the servo reaction is estimated for the feedforward.
enum class FeedforwardModel {
  kPaper,           // eq. (20): the servo PID evaluated on encoder readings
  kLagCompensated,  // eq. (20) plus a lead of T_m d/dt, so the torque arrives through the motor lag
};
inline const EnumNames<FeedforwardModel> kFeedforwardModelNames = {
    {"paper", FeedforwardModel::kPaper}, {"lag_compensated", FeedforwardModel::kLagCompensated}};

struct LoopRatesSpec {
  double position_hz{100.0};
  double attitude_hz{250.0};
  double rate_hz{1000.0};
};
struct PositionGainsSpec {
  // The paper gives eq. (14) and (15) but not their gains. The horizontal pair puts the loop at
  // ω = √3 = 1.7 rad/s, ζ = 0.89: what drives the cage off the free body before any contact is
  // the attitude estimate's error below the gyro fusion's crossover (a tilt error δθ is a push
  // of g·δθ), and the loop's stiffness is what answers it. K_P = 1.5, K_D = 2.2 left 1.4–1.9 mm
  // RMS per axis there; these leave 0.7–1.3 (docs/fidelity_levers.md, "Position gains").
  double kp_xy_1_s2{10.0};  // K_P of eq. (14)
  double kd_xy_1_s{5.7};    // K_D of eq. (14)
  double kp_z_1_s2{5.88};   // K_P of eq. (15)
  double kd_z_1_s{4.2};     // K_D of eq. (15)
  // Not in the paper (0 = its PD): integral on the altitude error. Rotor-speed noise costs
  // mean thrust (K_T⟨Ω²⟩ > K_T⟨Ω⟩² only helps the sensed side), which a PD leaves as a few
  // millimetres of steady sag; the integral removes it. With K_P and K_D above, K_I = 2.744 /s³
  // puts the altitude loop's three poles together at −1.4 rad/s ((s + 1.4)³: no overshoot of
  // its own). The earlier (s + 1)³ (K_P = K_D = 3, K_I = 1) still carried the take-off's
  // transient 1–1.5 mm into the first seconds after a release at 6 s. Clamped at
  // ±max_integral_m_s2.
  double ki_z_1_s3{2.744};
  double max_integral_m_s2{2.0};
  // Conditional integration: the integral holds while the reference accelerates vertically by
  // more than this (a scripted climb). Integrated through a climb, it stores the tracking lag
  // of the move and gives it back as an overshoot the altitude loop takes seconds to bleed off
  // (2 cm, 2 s after a 0.82 m take-off in 2 s); a thrust deficit, which the integral is for,
  // persists when the reference is still.
  double integral_hold_accel_m_s2{0.1};
  double max_tilt_deg{20.0};
  // Low-pass, run at the attitude rate, on the roll/pitch demand the position loop holds for
  // a whole position period: without it each 100 Hz update is a small attitude step that the
  // rate loop's derivative turns into a torque spike. Attitude-mode setpoints are not filtered.
  double tilt_filter_hz{10.0};
};
// Default gains: tuned on scenes/cage_rotation.yaml (grid over rate-loop bandwidth, D/P ratio
// and attitude gain; docs/controller.md, "Tuning"). The rate gains are J·ω_c with ω_c = 40 rad/s,
// K_D/K_P = 0.10 s (close to T_m, so the D term cancels most of the motor lag) and K_I = 2 K_P.
struct AttitudeGainsSpec {
  std::array<double, 3> kp_1_s{12.0, 12.0, 12.0};  // K_P of eq. (18), roll, pitch, yaw
  double max_rate_deg_s{360.0};
};
struct RateGainsSpec {
  std::array<double, 3> kp_Nm_s_rad{0.146, 0.2032, 0.2644};      // K_P of eq. (19)
  std::array<double, 3> ki_Nm_rad{0.292, 0.4064, 0.5288};        // K_I
  std::array<double, 3> kd_Nm_s2_rad{0.0146, 0.02032, 0.02644};  // K_D
  double integral_limit_Nm{0.1};                                 // anti-windup clamp
  double derivative_cutoff_hz{15.0};                             // low-pass on the derivative term
  // Derivative of the error, ė_ω as eq. (19) writes it, or of the measured rate only (−ω̇),
  // which gives the same disturbance rejection without a kick on each reference step.
  bool derivative_on_measurement{false};
};
struct ControlSpec {
  bool servo_feedforward{true};
  // Not in the paper (an added option, off by default): rotor-speed lead (1 + T_m s)/(1 + τ s)
  // on each rotor's command, so that the rotors answer with time constant τ instead of T_m.
  // 0 switches it off.
  double motor_lag_compensation_s{0.0};
  FeedforwardModel feedforward_model{FeedforwardModel::kPaper};
  LoopRatesSpec rates;
  PositionGainsSpec position;
  AttitudeGainsSpec attitude;
  RateGainsSpec rate;
};

template <class A>
void Visit(A& a, LoopRatesSpec& s) {
  a.Field("position_hz", s.position_hz, Check::Positive());
  a.Field("attitude_hz", s.attitude_hz, Check::Positive());
  a.Field("rate_hz", s.rate_hz, Check::Positive());
}
template <class A>
void Visit(A& a, PositionGainsSpec& s) {
  a.Field("kp_xy_1_s2", s.kp_xy_1_s2, Check::NonNegative());
  a.Field("kd_xy_1_s", s.kd_xy_1_s, Check::NonNegative());
  a.Field("kp_z_1_s2", s.kp_z_1_s2, Check::NonNegative());
  a.Field("kd_z_1_s", s.kd_z_1_s, Check::NonNegative());
  a.Field("ki_z_1_s3", s.ki_z_1_s3, Check::NonNegative());
  a.Field("max_integral_m_s2", s.max_integral_m_s2, Check::NonNegative());
  a.Field("integral_hold_accel_m_s2", s.integral_hold_accel_m_s2, Check::NonNegative());
  a.Field("max_tilt_deg", s.max_tilt_deg, Check{0.0, 80.0, true, false});
  a.Field("tilt_filter_hz", s.tilt_filter_hz, Check::Positive());
}
template <class A>
void Visit(A& a, AttitudeGainsSpec& s) {
  a.Field("kp_1_s", s.kp_1_s, Check::NonNegative());
  a.Field("max_rate_deg_s", s.max_rate_deg_s, Check::Positive());
}
template <class A>
void Visit(A& a, RateGainsSpec& s) {
  a.Field("kp_Nm_s_rad", s.kp_Nm_s_rad, Check::NonNegative());
  a.Field("ki_Nm_rad", s.ki_Nm_rad, Check::NonNegative());
  a.Field("kd_Nm_s2_rad", s.kd_Nm_s2_rad, Check::NonNegative());
  a.Field("integral_limit_Nm", s.integral_limit_Nm, Check::NonNegative());
  a.Field("derivative_cutoff_hz", s.derivative_cutoff_hz, Check::Positive());
  a.Field("derivative_on_measurement", s.derivative_on_measurement);
}
template <class A>
void Visit(A& a, ControlSpec& s) {
  a.Field("servo_feedforward", s.servo_feedforward);
  a.Field("motor_lag_compensation_s", s.motor_lag_compensation_s, Check::NonNegative());
  a.Enum("feedforward_model", s.feedforward_model, kFeedforwardModelNames);
  a.Section("rates", s.rates);
  a.Section("position", s.position);
  a.Section("attitude", s.attitude);
  a.Section("rate", s.rate);
}

// What the experiment script asks of the vehicle at this instant.
struct References {
  FlightMode mode{FlightMode::kPosition};
  Vec3 p_W{Vec3::Zero()};  // position mode
  Vec3 v_W{Vec3::Zero()};
  Vec3 a_W{Vec3::Zero()};
  double yaw_rad{0.0};
  // Feedforward of the yaw reference's rate (world z): the attitude loop's P on the angle alone
  // lags a turning reference by ψ̇/K_P (0.22° at the 2.6°/s of free_drift's tumble).
  double yaw_rate_rad_s{0.0};
  double roll_rad{0.0};  // attitude mode
  double pitch_rad{0.0};
  std::optional<double> thrust_N;     // attitude mode; unset: altitude held by eq. (15)
  std::array<double, 4> throttle{};   // open-loop mode
  std::array<double, 2> servo_rad{};  // servo commands (all modes)
};

struct ControlOutput {
  std::array<double, 4> throttle{};
  Euler attitude_ref;                   // the attitude the inner loops track
  double tilt_demand_rad[2]{0.0, 0.0};  // roll, pitch of eq. (14), before the tilt filter
  double thrust_N{0.0};                 // collective thrust demand
  Vec3 rate_ref_B{Vec3::Zero()};
  Vec3 torque_B{Vec3::Zero()};  // total torque demand, feedforward included
  Vec3 feedforward_B{Vec3::Zero()};
  MixerOutput mix;
};

class FlightController {
 public:
  FlightController(const ControlSpec& spec, const DroneSpec& drone, const RotorSet& rotors,
                   double dt_s, double gravity_m_s2);

  // Called every physics step; each loop runs on the steps of its own rate.
  const ControlOutput& Tick(std::int64_t step, const References& ref, const Measurements& m);
  const ControlOutput& output() const { return out_; }

 private:
  void PositionLoop(const References& ref, const Measurements& m);
  void AttitudeLoop(const References& ref, const Measurements& m);
  void RateLoop(const References& ref, const Measurements& m);

  ControlSpec spec_;
  double mass_kg_, gravity_, rotor_time_constant_s_;
  Mixer mixer_;
  int position_every_, attitude_every_, rate_every_;
  double dt_rate_s_;
  double dt_attitude_s_;
  double dt_s_;
  // Gains of the attitude loop's tilt filter, the rate loop's derivative filter and the motor
  // lead's low-pass (LowPassGain at the loops' periods).
  double tilt_gain_{0.0}, derivative_gain_{0.0}, lead_gain_{0.0};
  std::array<Servo, 2> servo_model_;  // the servos' own PID, as the feedforward estimate
  Vec3 integral_Nm_{Vec3::Zero()};
  double z_integral_m_s2_{0.0};
  Vec3 prev_error_{Vec3::Zero()};
  Vec3 derivative_{Vec3::Zero()};
  Vec3 prev_feedforward_B_{Vec3::Zero()};
  Vec3 ff_rate_{Vec3::Zero()};
  bool first_rate_tick_{true};
  const RotorSet& rotors_;
  std::array<double, 4> lead_state_rad_s_{};  // low-passed rotor speed demand of the lead
  ControlOutput out_;
};

}  // namespace zerog
