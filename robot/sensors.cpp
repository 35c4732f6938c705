#include "robot/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zerog {

int StepsPerSample(double rate_hz, double dt_s, const char* what) {
  const double n = 1.0 / (rate_hz * dt_s);
  const long r = std::lround(n);
  if (r < 1 || std::abs(n - static_cast<double>(r)) > 1e-6 * n) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(rate_hz) +
                                " Hz does not divide the physics rate " +
                                std::to_string(1.0 / dt_s) + " Hz");
  }
  return static_cast<int>(r);
}

double LowPassGain(double fc_hz, double dt_s) { return 1.0 - std::exp(-2.0 * kPi * fc_hz * dt_s); }

namespace {
double Quantize(double v, double step) { return step > 0.0 ? step * std::round(v / step) : v; }
}  // namespace

Sensors::Sensors(const SensorsSpec& spec, std::uint64_t seed, double dt_s, double gravity_m_s2)
    : spec_(spec),
      dt_s_(dt_s),
      gravity_(gravity_m_s2),
      imu_every_(StepsPerSample(spec.imu.rate_hz, dt_s, "sensors.imu.rate_hz")),
      mocap_every_(StepsPerSample(spec.mocap.rate_hz, dt_s, "sensors.mocap.rate_hz")),
      attitude_delay_steps_(
          spec.enabled ? static_cast<int>(std::lround(spec.attitude.delay_s / dt_s)) : 0),
      mocap_delay_steps_(spec.enabled ? static_cast<int>(std::lround(spec.mocap.latency_s / dt_s))
                                      : 0),
      gyro_rng_(seed, 1),
      accel_rng_(seed, 2),
      att_rng_(seed, 3),
      mocap_rng_(seed, 4) {
  gyro_bias_.setZero();
  accel_bias_.setZero();
  if (spec.enabled) {
    for (int i = 0; i < 3; ++i) gyro_bias_[i] = spec.imu.gyro_bias_rad_s * gyro_rng_.Normal();
    for (int i = 0; i < 3; ++i) accel_bias_[i] = spec.imu.accel_bias_m_s2 * accel_rng_.Normal();
    const double s = DegToRad(spec.attitude.noise_deg);
    for (int i = 0; i < 3; ++i) attitude_error_rad_[i] = s * att_rng_.Normal();
  }
  history_.resize(static_cast<size_t>(std::max(attitude_delay_steps_, mocap_delay_steps_) + 1));
  fusing_ = spec.enabled && spec.attitude.gyro_fusion_hz > 0.0;
  if (fusing_) {
    fused_delay_ticks_ = static_cast<std::size_t>(attitude_delay_steps_ / imu_every_);
    fused_history_.resize(std::max<std::size_t>(fused_delay_ticks_, 1));
  }
  if (spec.enabled && spec.estimator.enabled) {
    estimator_ = std::make_unique<StateEstimator>(EstimatorSpecOf(spec), imu_every_ * dt_s);
  }
  // The per-sample constants, once rather than an exp or a sqrt of them on every sample.
  const double dt_imu = imu_every_ * dt_s_;
  const double dt_mocap = mocap_every_ * dt_s_;
  gyro_noise_ = spec_.imu.gyro_noise_rad_s_rt_hz / std::sqrt(dt_imu);
  accel_noise_ = spec_.imu.accel_noise_m_s2_rt_hz / std::sqrt(dt_imu);
  gyro_walk_ = spec_.imu.gyro_bias_walk_rad_s2_rt_hz * std::sqrt(dt_imu);
  attitude_decay_ = std::exp(-dt_imu / spec_.attitude.noise_correlation_s);
  attitude_drive_rad_ =
      std::sqrt(1.0 - attitude_decay_ * attitude_decay_) * DegToRad(spec_.attitude.noise_deg);
  encoder_gain_ = LowPassGain(spec_.encoder.velocity_cutoff_hz, dt_imu);
  mocap_gain_ = LowPassGain(spec_.mocap.velocity_cutoff_hz, dt_mocap);
}

Sensors::~Sensors() = default;

StateEstimatorSpec EstimatorSpecOf(const SensorsSpec& spec) {
  StateEstimatorSpec e;
  e.accel_noise_m_s2_rt_hz = spec.imu.accel_noise_m_s2_rt_hz;
  e.accel_model_noise_m_s2_rt_hz = spec.estimator.accel_model_noise_m_s2_rt_hz;
  e.accel_bias_m_s2 = spec.imu.accel_bias_m_s2;
  e.accel_bias_walk_m_s3_rt_hz = spec.estimator.accel_bias_walk_m_s3_rt_hz;
  // A filter told the samples are exact would divide by zero in its gain; 1 µm stands for
  // "exact" and weights them fully.
  e.mocap_noise_m = std::max(spec.mocap.noise_m, 1e-6);
  // The history must reach back past the latency, with a mocap period to spare.
  e.history_s = spec.mocap.latency_s + 1.0 / spec.mocap.rate_hz + 0.01;
  return e;
}

const Sensors::Sample& Sensors::Past(int delay) const {
  // Entry `delay` steps back, or the oldest one held before the buffer has filled.
  const auto n = static_cast<std::int64_t>(history_.size());
  const std::int64_t back = std::min<std::int64_t>(delay, history_count_ - 1);
  return history_[static_cast<size_t>((history_count_ - 1 - back) % n)];
}

void Sensors::Update(std::int64_t step, const DroneState& truth, const Vec3& accel_W) {
  Update(step, truth, EulerFromRotation(truth.R_WB), accel_W);
}

void Sensors::Update(std::int64_t step, const DroneState& truth, const Euler& truth_attitude,
                     const Vec3& accel_W) {
  const size_t n = history_.size();
  history_[static_cast<size_t>(history_count_ % static_cast<std::int64_t>(n))] = {truth.p_W,
                                                                                  truth_attitude};
  ++history_count_;
  const auto fault = [&](SensorChannel c) { return fault_[static_cast<std::size_t>(c)]; };
  if (step % imu_every_ == 0) {
    if (fault(SensorChannel::kImu) == SensorFault::kNone) SampleImu(truth, accel_W);
    if (fault(SensorChannel::kAttitude) == SensorFault::kNone) SampleAttitude();
    // Without fresh gyro samples (a dropout, or a freeze: a flight stack's stale-sample check
    // sees a noisy MEMS repeat itself) the fusion would integrate a stale rate: the controller
    // reads the estimate as it comes until the gyro is back, and the fusion restarts from it.
    // The estimate's rotation, built once for the fusion and the estimator.
    const bool fuse = fusing_ && fault(SensorChannel::kImu) == SensorFault::kNone;
    const bool propagate = estimator_ && step > 0;
    const Mat3 R_WB_raw = fuse || propagate ? RotationFromEuler(raw_attitude_) : Mat3::Identity();
    if (fusing_) {
      if (fuse) {
        Fuse(R_WB_raw);
      } else {
        fused_started_ = false;
        m_.attitude = raw_attitude_;
      }
    }
    m_.rate_B = fusing_ ? Vec3(m_.gyro_B - fused_gyro_bias_) : m_.gyro_B;
    // The estimator advances on every IMU tick, with the held sample when the IMU is out: its
    // clock must keep the physics' for the mocap time stamps to find their states. The
    // accelerometer is rotated by the attitude estimate carried forward over its delay by the
    // gyro (constant rate over the delay).
    if (propagate) {
      const Mat3 R_WB =
          R_WB_raw *
          QuatFromRotationVector(m_.rate_B * (attitude_delay_steps_ * dt_s_)).toRotationMatrix();
      estimator_->Propagate(StateEstimator::GravityFreeAccel_W(R_WB, m_.accel_B, gravity_));
    }
    // Servo encoders, read with the IMU.
    if (fault(SensorChannel::kEncoder) != SensorFault::kDropout) {
      SampleEncoders(truth, fault(SensorChannel::kEncoder) == SensorFault::kFreeze);
    }
  }
  const SensorFault mocap_fault = fault(SensorChannel::kMocap);
  if (step % mocap_every_ == 0 && mocap_fault != SensorFault::kDropout) {
    SampleMocap(step, truth, mocap_fault == SensorFault::kFreeze);
  }
  if (estimator_) {
    m_.p_W = estimator_->p_W();
    m_.v_W = estimator_->v_W();
  }
}

void Sensors::SampleImu(const DroneState& truth, const Vec3& accel_W) {
  const Vec3 f_B = truth.R_WB.transpose() * (accel_W + Vec3(0, 0, gravity_));
  m_.gyro_B = truth.w_B;
  m_.accel_B = f_B;
  if (!spec_.enabled) return;
  const double sg = gyro_noise_, sa = accel_noise_, walk = gyro_walk_;
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] += walk * gyro_rng_.Normal();
    m_.gyro_B[i] += gyro_bias_[i] + sg * gyro_rng_.Normal();
    m_.accel_B[i] += accel_bias_[i] + sa * accel_rng_.Normal();
  }
}

void Sensors::SampleAttitude() {
  Euler att = Past(attitude_delay_steps_).attitude;
  if (spec_.enabled) {
    // x ← a x + √(1 − a²) σ w keeps the stationary deviation at σ for any sample rate.
    const double a = attitude_decay_, b = attitude_drive_rad_;
    for (int i = 0; i < 3; ++i)
      attitude_error_rad_[i] = a * attitude_error_rad_[i] + b * att_rng_.Normal();
    att.roll_rad += attitude_error_rad_[0];
    att.pitch_rad += attitude_error_rad_[1];
    att.yaw_rad = WrapAngle(att.yaw_rad + attitude_error_rad_[2]);
  }
  m_.attitude = att;
  raw_attitude_ = att;
}

void Sensors::SampleEncoders(const DroneState& truth, bool frozen) {
  const double dt_imu = imu_every_ * dt_s_;
  const std::array<double, 2> q = {truth.alpha_rad, truth.beta_rad};
  const std::array<double, 2> qd = {truth.alpha_rate_rad_s, truth.beta_rate_rad_s};
  for (int j = 0; j < 2; ++j) {
    if (!spec_.enabled) {
      m_.servo_rad[j] = frozen ? frozen_encoder_[j] : q[j];
      m_.servo_rate_rad_s[j] = frozen ? 0.0 : qd[j];
      continue;
    }
    const double meas =
        frozen ? frozen_encoder_[j] : Quantize(q[j], DegToRad(spec_.encoder.resolution_deg));
    if (have_encoder_) {
      const double raw = (meas - last_encoder_[j]) / dt_imu;
      m_.servo_rate_rad_s[j] += encoder_gain_ * (raw - m_.servo_rate_rad_s[j]);
    }
    last_encoder_[j] = meas;
    m_.servo_rad[j] = meas;
  }
  have_encoder_ = true;
}

void Sensors::SampleMocap(std::int64_t step, const DroneState& truth, bool frozen) {
  if (!spec_.enabled) {
    m_.p_W = frozen ? frozen_p_W_ : truth.p_W;
    m_.v_W = frozen ? Vec3::Zero() : truth.v_W;
    return;
  }
  const double dt_mocap = mocap_every_ * dt_s_;
  Vec3 p = Past(mocap_delay_steps_).p_W;
  for (int i = 0; i < 3; ++i) p[i] += spec_.mocap.noise_m * mocap_rng_.Normal();
  if (frozen) p = frozen_p_W_;
  if (estimator_) {
    const double t_meas_s = static_cast<double>(step - mocap_delay_steps_) * dt_s_;
    if (step == 0) {
      estimator_->Reset(0.0, p);
    } else {
      estimator_->CorrectPosition(t_meas_s, p);
    }
  }
  if (have_mocap_) {
    const Vec3 raw = (p - last_mocap_p_) / dt_mocap;
    m_.v_W += mocap_gain_ * (raw - m_.v_W);
  }
  last_mocap_p_ = p;
  have_mocap_ = true;
  m_.p_W = p;
}

void Sensors::Fuse(const Mat3& R_WB_estimate) {
  const Quat q_est(R_WB_estimate);
  const std::size_t n = fused_history_.size();
  if (!fused_started_) {
    fused_started_ = true;
    fused_q_WB_ = q_est;
    fused_count_ = 0;
  } else {
    // Propagate with the bias-corrected gyro over the IMU period.
    const double dt = imu_every_ * dt_s_;
    fused_q_WB_ *= QuatFromRotationVector((m_.gyro_B - fused_gyro_bias_) * dt);
    // The estimate stands for the attitude `delay` ago: compare it with the fused attitude of
    // that time (before the history reaches back so far, the oldest there is).
    const std::size_t D = fused_delay_ticks_;
    const Quat then =
        D == 0 ? fused_q_WB_ : fused_history_[(fused_count_ - std::min(fused_count_, D)) % n];
    Quat d = then.conjugate() * q_est;
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();
    const Vec3 e_B = 2.0 * d.vec();  // small rotation from the fused to the estimate, body
    // Second-order complementary filter: K_P = 2π f_c, K_I = K_P²/4 (critically damped). A
    // change of f_c changes the gains only: attitude and bias carry on.
    const double fc_hz = held_ ? spec_.attitude.held_gyro_fusion_hz : spec_.attitude.gyro_fusion_hz;
    const double kp = 2.0 * kPi * fc_hz, ki = 0.25 * kp * kp;
    fused_q_WB_ *= QuatFromRotationVector(kp * e_B * dt);
    fused_q_WB_.normalize();
    fused_gyro_bias_ -= ki * e_B * dt;
  }
  fused_history_[fused_count_ % n] = fused_q_WB_;
  ++fused_count_;
  m_.attitude = EulerFromRotation(fused_q_WB_.toRotationMatrix());
}

void Sensors::SetFault(SensorChannel channel, SensorFault fault) {
  if (channel == SensorChannel::kForceTorque) return;
  SensorFault& f = fault_[static_cast<std::size_t>(channel)];
  if (fault == SensorFault::kFreeze && f != SensorFault::kFreeze) {
    frozen_p_W_ = m_.p_W;  // stuck at the last reading
    frozen_encoder_ = m_.servo_rad;
  }
  // After a dropout the differencing filters start again from the first new sample.
  if (f == SensorFault::kDropout && fault != SensorFault::kDropout) {
    if (channel == SensorChannel::kMocap) have_mocap_ = false;
    if (channel == SensorChannel::kEncoder) have_encoder_ = false;
  }
  f = fault;
}

}  // namespace zerog
