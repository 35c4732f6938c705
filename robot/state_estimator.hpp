// Translational state estimator for the position loop: a Kalman filter per world axis on
// (position, velocity, accelerometer bias), propagated by the 1 kHz accelerometer (rotated into
// the world frame with the attitude estimate, gravity removed) and corrected by motion capture,
// whose samples arrive with latency. The latency is compensated by keeping a short history of
// the IMU-propagated states: a sample taken at t_meas corrects the state stored at t_meas, and
// the stored accelerations re-propagate it to now. What it replaces is the mocap velocity of
// robot/sensors.hpp (the difference of delayed samples, low-passed at 8 Hz): that one lags by
// the latency plus the filter's group delay; this one lags by neither.
//
//   state x = (p, v, b) per axis, a_true = a_meas − b (b: accelerometer bias in the world frame,
//   a random walk: valid while the attitude changes slowly against the bias's own change)
//   p⁺ = p + v dt + ½ (a − b) dt²,  v⁺ = v + (a − b) dt,  b⁺ = b
//   z = p(t_meas) + noise
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <vector>

#include "core/rotation.hpp"

namespace zerog {

struct StateEstimatorSpec {
  // Accelerometer white noise density (robot/sensors.hpp ImuSpec), and what else the
  // world-frame acceleration carries unmodelled, as a white-noise density: the attitude
  // estimate's error × g (0.05° 1σ, correlated over 0.05 s: 8.6e-3 m/s² · √(2 · 0.05 s) ≈
  // 2.7e-3 m/s²/√Hz), doubled for vibration and the rotation of the bias with the body.
  double accel_noise_m_s2_rt_hz{2e-3};
  double accel_model_noise_m_s2_rt_hz{5e-3};
  double accel_bias_m_s2{2e-2};             // initial 1σ of the bias, per axis
  double accel_bias_walk_m_s3_rt_hz{3e-3};  // bias random walk (and its frame's turning)
  double mocap_noise_m{1e-4};               // 1σ per axis
  double initial_position_sigma_m{1e-2};    // before the first mocap sample
  double initial_velocity_sigma_m_s{1e-1};
  double history_s{0.05};  // how far back a mocap sample may be stamped (≥ the latency)
};

class StateEstimator {
 public:
  StateEstimator(const StateEstimatorSpec& spec, double imu_dt_s);

  // Starts (or restarts) the filter at t_s from a pose and velocity; the history is cleared.
  void Reset(double t_s, const Vec3& p_W, const Vec3& v_W = Vec3::Zero());

  // One IMU sample: the world-frame acceleration over [now, now + imu_dt_s), gravity removed.
  void Propagate(const Vec3& accel_W);

  // A motion-capture position taken at t_meas_s (its arrival time minus the latency). Samples
  // older than the history, or newer than now, are ignored (returns false).
  bool CorrectPosition(double t_meas_s, const Vec3& p_W);

  double t_s() const { return t_s_; }
  Vec3 p_W() const;
  Vec3 v_W() const;
  Vec3 accel_bias_W() const;
  // 1σ of the velocity estimate per axis (from the covariance).
  Vec3 v_sigma_m_s() const;

  // The accelerometer's specific force f_B (body frame) as a world-frame acceleration with
  // gravity removed, through the attitude estimate R_WB: a_W = R_WB f_B − g ẑ.
  static Vec3 GravityFreeAccel_W(const Mat3& R_WB, const Vec3& f_B, double gravity_m_s2);

 private:
  struct Axis {
    Eigen::Vector3d x{Eigen::Vector3d::Zero()};  // p, v, b
    Eigen::Matrix3d P{Eigen::Matrix3d::Zero()};
  };
  struct Entry {
    double t_s;                // time of the state below
    std::array<Axis, 3> axes;  // state and covariance at t_s
    Vec3 accel_W;              // acceleration applied from t_s to t_s + dt
  };

  void Step(std::array<Axis, 3>& axes, const Vec3& accel_W) const;

  StateEstimatorSpec spec_;
  double dt_s_;
  Eigen::Matrix3d F_, Q_;  // F_: unit upper triangular, which Step relies on
  Eigen::Vector3d B_;
  double t_s_{0.0};
  std::array<Axis, 3> now_;
  std::vector<Entry> history_;  // ring buffer, oldest at head_
  std::size_t head_{0}, size_{0};
};

}  // namespace zerog
