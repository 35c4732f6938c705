#include "robot/controller.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

FlightController::FlightController(const ControlSpec& spec, const DroneSpec& drone,
                                   const RotorSet& rotors, double dt_s, double gravity_m_s2)
    : spec_(spec),
      mass_kg_(drone.airframe.mass_kg),
      gravity_(gravity_m_s2),
      rotor_time_constant_s_(rotors.time_constant_s()),
      mixer_(rotors),
      position_every_(StepsPerSample(spec.rates.position_hz, dt_s, "control.rates.position_hz")),
      attitude_every_(StepsPerSample(spec.rates.attitude_hz, dt_s, "control.rates.attitude_hz")),
      rate_every_(StepsPerSample(spec.rates.rate_hz, dt_s, "control.rates.rate_hz")),
      dt_rate_s_(rate_every_ * dt_s),
      dt_attitude_s_(attitude_every_ * dt_s),
      dt_s_(dt_s),
      servo_model_{Servo(drone.servo1, 0.0), Servo(drone.servo2, 0.0)},
      rotors_(rotors) {
  lead_state_rad_s_.fill(rotors.omega_idle_rad_s());
  // The filters' gains at the loops' fixed rates, once rather than an exp every tick.
  tilt_gain_ = LowPassGain(spec_.position.tilt_filter_hz, dt_attitude_s_);
  derivative_gain_ = LowPassGain(spec_.rate.derivative_cutoff_hz, dt_rate_s_);
  if (spec_.motor_lag_compensation_s > 0.0) {
    lead_gain_ = 1.0 - std::exp(-dt_rate_s_ / spec_.motor_lag_compensation_s);
  }
}

const ControlOutput& FlightController::Tick(std::int64_t step, const References& ref,
                                            const Measurements& m) {
  if (ref.mode == FlightMode::kOpenLoop) {
    if (step % rate_every_ == 0) {
      out_.throttle = ref.throttle;
      out_.mix = {};
      out_.mix.throttle = ref.throttle;
    }
    return out_;
  }
  if (step % position_every_ == 0) PositionLoop(ref, m);
  if (step % attitude_every_ == 0) AttitudeLoop(ref, m);
  if (step % rate_every_ == 0) RateLoop(ref, m);
  return out_;
}

void FlightController::PositionLoop(const References& ref, const Measurements& m) {
  const PositionGainsSpec& g = spec_.position;
  const Vec3 e_p = ref.p_W - m.p_W;
  const Vec3 e_v = ref.v_W - m.v_W;
  out_.attitude_ref.yaw_rad = ref.yaw_rad;

  // Eq. (15), z up.
  if (ref.mode == FlightMode::kAttitude && ref.thrust_N) {
    out_.thrust_N = *ref.thrust_N;
  } else {
    if (std::abs(ref.a_W.z()) <= g.integral_hold_accel_m_s2) {
      z_integral_m_s2_ =
          std::clamp(z_integral_m_s2_ + g.ki_z_1_s3 * e_p.z() * position_every_ * dt_s_,
                     -g.max_integral_m_s2, g.max_integral_m_s2);
    }
    const double a_z =
        ref.a_W.z() + g.kd_z_1_s * e_v.z() + g.kp_z_1_s2 * e_p.z() + z_integral_m_s2_;
    out_.thrust_N = std::max(0.0, mass_kg_ * (gravity_ + a_z));
  }

  if (ref.mode == FlightMode::kAttitude) {
    out_.attitude_ref.roll_rad = ref.roll_rad;
    out_.attitude_ref.pitch_rad = ref.pitch_rad;
    return;
  }
  // Eq. (14), z up: θ_hd = g⁻¹ A_ψ⁻¹ (p̈_hd + K_D ė_h + K_P e_h), A_ψ = R(ψ) [[0, 1], [-1, 0]],
  // A_ψ orthogonal so A_ψ⁻¹ = A_ψᵀ.
  const double ax = ref.a_W.x() + g.kd_xy_1_s * e_v.x() + g.kp_xy_1_s2 * e_p.x();
  const double ay = ref.a_W.y() + g.kd_xy_1_s * e_v.y() + g.kp_xy_1_s2 * e_p.y();
  const double s = std::sin(m.attitude.yaw_rad), c = std::cos(m.attitude.yaw_rad);
  double roll = (s * ax - c * ay) / gravity_;
  double pitch = (c * ax + s * ay) / gravity_;
  const double tilt = std::hypot(roll, pitch), max_tilt = DegToRad(g.max_tilt_deg);
  if (tilt > max_tilt) {
    roll *= max_tilt / tilt;
    pitch *= max_tilt / tilt;
  }
  out_.tilt_demand_rad[0] = roll;
  out_.tilt_demand_rad[1] = pitch;
}

void FlightController::AttitudeLoop(const References& ref, const Measurements& m) {
  if (ref.mode == FlightMode::kPosition || ref.mode == FlightMode::kEmulate) {
    const double k = tilt_gain_;
    out_.attitude_ref.roll_rad += k * (out_.tilt_demand_rad[0] - out_.attitude_ref.roll_rad);
    out_.attitude_ref.pitch_rad += k * (out_.tilt_demand_rad[1] - out_.attitude_ref.pitch_rad);
  }
  // Eq. (18), Euler-angle error as body-rate demand (the paper's small-angle form).
  const Euler& r = out_.attitude_ref;
  const Vec3 e(r.roll_rad - m.attitude.roll_rad, r.pitch_rad - m.attitude.pitch_rad,
               WrapAngle(r.yaw_rad - m.attitude.yaw_rad));
  const auto& kp = spec_.attitude.kp_1_s;
  const double max_rate = DegToRad(spec_.attitude.max_rate_deg_s);
  // The yaw rate's feedforward as body rates (Euler rates (0, 0, ψ̇) through the measured roll
  // and pitch).
  const double sr = std::sin(m.attitude.roll_rad), cr = std::cos(m.attitude.roll_rad);
  const double sp = std::sin(m.attitude.pitch_rad), cp = std::cos(m.attitude.pitch_rad);
  const Vec3 ff = ref.yaw_rate_rad_s * Vec3(-sp, sr * cp, cr * cp);
  for (int i = 0; i < 3; ++i) {
    out_.rate_ref_B[i] = std::clamp(kp[i] * e[i] + ff[i], -max_rate, max_rate);
  }
}

void FlightController::RateLoop(const References& ref, const Measurements& m) {
  const RateGainsSpec& g = spec_.rate;
  const double dt = dt_rate_s_;
  const double lp = derivative_gain_;

  // Eq. (19): PID on e_ω = ω_d − ω, derivative low-passed, integral clamped and frozen while
  // the mixer saturates (conditional integration).
  const Vec3 e = out_.rate_ref_B - m.rate_B;
  const Vec3 d_input = g.derivative_on_measurement ? Vec3(-m.rate_B) : e;
  if (first_rate_tick_) prev_error_ = d_input;
  derivative_ += lp * ((d_input - prev_error_) / dt - derivative_);
  prev_error_ = d_input;
  if (!out_.mix.saturated()) {
    for (int i = 0; i < 3; ++i) {
      integral_Nm_[i] = std::clamp(integral_Nm_[i] + g.ki_Nm_rad[i] * e[i] * dt,
                                   -g.integral_limit_Nm, g.integral_limit_Nm);
    }
  }
  Vec3 torque;
  for (int i = 0; i < 3; ++i) {
    torque[i] = g.kp_Nm_s_rad[i] * e[i] + integral_Nm_[i] + g.kd_Nm_s2_rad[i] * derivative_[i];
  }

  // Eq. (20): the servos' torques estimated by their own PID law on the encoder readings.
  // Servo 1 acts about B's y, servo 2 about the inner ring's x = Ry(α) x̂ in B; the rotors must
  // supply what the servos take from the fuselage. The paper's [M_servoX, M_servoY, 0] is the
  // α = 0 case of this vector.
  const double tau1 =
      servo_model_[0].Update(ref.servo_rad[0], m.servo_rad[0], m.servo_rate_rad_s[0], dt);
  const double tau2 =
      servo_model_[1].Update(ref.servo_rad[1], m.servo_rad[1], m.servo_rate_rad_s[1], dt);
  const double a = m.servo_rad[0];
  Vec3 ff = tau1 * Vec3::UnitY() + tau2 * Vec3(std::cos(a), 0.0, -std::sin(a));
  if (spec_.feedforward_model == FeedforwardModel::kLagCompensated) {
    // Lead T_m d/dt: the rotor torque lags its command by T_m (eq. 10, linearised).
    const Vec3 raw = ff;
    if (first_rate_tick_) prev_feedforward_B_ = raw;
    ff_rate_ += lp * ((raw - prev_feedforward_B_) / dt - ff_rate_);
    prev_feedforward_B_ = raw;
    ff = raw + rotor_time_constant_s_ * ff_rate_;
  }
  if (!spec_.servo_feedforward) ff.setZero();
  first_rate_tick_ = false;

  out_.feedforward_B = ff;
  out_.torque_B = torque + ff;
  out_.mix = mixer_.Mix(out_.thrust_N, out_.torque_B);
  out_.throttle = out_.mix.throttle;

  const double tau = spec_.motor_lag_compensation_s;
  if (tau > 0.0) {
    // y = x + (T_m / τ)(u − x), x = u low-passed with τ: exactly (1 + T_m s)/(1 + τ s).
    const double k = lead_gain_;
    for (int i = 0; i < 4; ++i) {
      const double u = rotors_.SteadyOmega(out_.mix.throttle[i]);
      lead_state_rad_s_[i] += k * (u - lead_state_rad_s_[i]);
      const double y =
          lead_state_rad_s_[i] + rotor_time_constant_s_ / tau * (u - lead_state_rad_s_[i]);
      const double throttle = rotors_.ThrottleFor(y);
      if (throttle < 0.0 || throttle > 1.0) out_.mix.thrust_limited = true;
      out_.throttle[i] = std::clamp(throttle, 0.0, 1.0);
    }
  }
}

}  // namespace zerog
