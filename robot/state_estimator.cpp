#include "robot/state_estimator.hpp"

#include <cmath>

namespace zerog {

StateEstimator::StateEstimator(const StateEstimatorSpec& spec, double imu_dt_s)
    : spec_(spec), dt_s_(imu_dt_s) {
  const double dt = dt_s_;
  F_ << 1.0, dt, -0.5 * dt * dt,  //
      0.0, 1.0, -dt,              //
      0.0, 0.0, 1.0;
  B_ << 0.5 * dt * dt, dt, 0.0;
  // White acceleration of density q over a held sample: variance q²/dt on the sample, through
  // B; the bias walks by q_b² dt.
  const double qa2 = spec_.accel_noise_m_s2_rt_hz * spec_.accel_noise_m_s2_rt_hz +
                     spec_.accel_model_noise_m_s2_rt_hz * spec_.accel_model_noise_m_s2_rt_hz;
  Q_ = B_ * B_.transpose() * (qa2 / dt);
  Q_(2, 2) += spec_.accel_bias_walk_m_s3_rt_hz * spec_.accel_bias_walk_m_s3_rt_hz * dt;
  const auto n = static_cast<std::size_t>(std::ceil(spec_.history_s / dt_s_)) + 2;
  history_.resize(n);
  Reset(0.0, Vec3::Zero());
}

void StateEstimator::Reset(double t_s, const Vec3& p_W, const Vec3& v_W) {
  t_s_ = t_s;
  for (int i = 0; i < 3; ++i) {
    Axis& a = now_[i];
    a.x << p_W[i], v_W[i], 0.0;
    a.P.setZero();
    a.P(0, 0) = spec_.initial_position_sigma_m * spec_.initial_position_sigma_m;
    a.P(1, 1) = spec_.initial_velocity_sigma_m_s * spec_.initial_velocity_sigma_m_s;
    a.P(2, 2) = spec_.accel_bias_m_s2 * spec_.accel_bias_m_s2;
  }
  head_ = 0;
  size_ = 0;
}

void StateEstimator::Step(std::array<Axis, 3>& axes, const Vec3& accel_W) const {
  // x = F x + B a and P = F P Fᵀ + Q with F's known structure (unit diagonal, zeros below):
  // the dense products were a third of the sensors' step. The terms kept are the dense
  // products' nonzero ones, summed in the order Eigen sums them (F P left to right, (F P) Fᵀ
  // the last two first), so the values are the dense ones to the bit; a term dropped is an
  // exact 0 · x, and a factor dropped an exact 1.
  const double f01 = F_(0, 1), f02 = F_(0, 2), f12 = F_(1, 2);
  for (int i = 0; i < 3; ++i) {
    Axis& a = axes[i];
    const Eigen::Vector3d x = a.x;
    a.x[0] = ((x[0] + f01 * x[1]) + f02 * x[2]) + B_[0] * accel_W[i];
    a.x[1] = (x[1] + f12 * x[2]) + B_[1] * accel_W[i];
    a.x[2] = x[2] + B_[2] * accel_W[i];
    Eigen::Matrix3d FP;
    for (int j = 0; j < 3; ++j) {
      FP(0, j) = (a.P(0, j) + f01 * a.P(1, j)) + f02 * a.P(2, j);
      FP(1, j) = a.P(1, j) + f12 * a.P(2, j);
      FP(2, j) = a.P(2, j);
    }
    for (int r = 0; r < 3; ++r) {
      a.P(r, 0) = (FP(r, 0) + (FP(r, 1) * f01 + FP(r, 2) * f02)) + Q_(r, 0);
      a.P(r, 1) = (FP(r, 1) + FP(r, 2) * f12) + Q_(r, 1);
      a.P(r, 2) = FP(r, 2) + Q_(r, 2);
    }
  }
}

void StateEstimator::Propagate(const Vec3& accel_W) {
  // Keep the state this sample starts from, and the sample, for re-propagation.
  const std::size_t cap = history_.size();
  const std::size_t slot = (head_ + size_) % cap;
  history_[slot] = Entry{t_s_, now_, accel_W};
  if (size_ < cap) {
    ++size_;
  } else {
    head_ = (head_ + 1) % cap;
  }
  Step(now_, accel_W);
  t_s_ += dt_s_;
}

bool StateEstimator::CorrectPosition(double t_meas_s, const Vec3& p_W) {
  const double half = 0.5 * dt_s_;
  if (t_meas_s > t_s_ + half) return false;
  const double r = spec_.mocap_noise_m * spec_.mocap_noise_m;
  auto update = [&](std::array<Axis, 3>& axes) {
    for (int i = 0; i < 3; ++i) {
      Axis& a = axes[i];
      // H = (1, 0, 0): innovation variance P₀₀ + R, gain P(:, 0) / S.
      const double s = a.P(0, 0) + r;
      const Eigen::Vector3d k = a.P.col(0) / s;
      a.x += k * (p_W[i] - a.x[0]);
      // Joseph form, for symmetry and positivity at small R.
      Eigen::Matrix3d ikh = Eigen::Matrix3d::Identity();
      ikh.col(0) -= k;
      a.P = ikh * a.P * ikh.transpose() + r * k * k.transpose();
    }
  };
  if (t_meas_s > t_s_ - half) {  // no latency: the state now
    update(now_);
    return true;
  }
  // The stored state at the sample's time stamp (the history is in time order).
  const std::size_t cap = history_.size();
  std::size_t found = size_;
  for (std::size_t j = 0; j < size_; ++j) {
    if (std::abs(history_[(head_ + j) % cap].t_s - t_meas_s) <= half) {
      found = j;
      break;
    }
  }
  if (found == size_) return false;  // older than the history
  Entry& e = history_[(head_ + found) % cap];
  update(e.axes);
  // Re-propagate to now with the stored accelerations, refreshing the later entries.
  std::array<Axis, 3> axes = e.axes;
  for (std::size_t j = found; j < size_; ++j) {
    Entry& ej = history_[(head_ + j) % cap];
    ej.axes = axes;
    Step(axes, ej.accel_W);
  }
  now_ = axes;
  return true;
}

Vec3 StateEstimator::p_W() const { return Vec3(now_[0].x[0], now_[1].x[0], now_[2].x[0]); }
Vec3 StateEstimator::v_W() const { return Vec3(now_[0].x[1], now_[1].x[1], now_[2].x[1]); }
Vec3 StateEstimator::accel_bias_W() const { return Vec3(now_[0].x[2], now_[1].x[2], now_[2].x[2]); }
Vec3 StateEstimator::v_sigma_m_s() const {
  return Vec3(std::sqrt(now_[0].P(1, 1)), std::sqrt(now_[1].P(1, 1)), std::sqrt(now_[2].P(1, 1)));
}

Vec3 StateEstimator::GravityFreeAccel_W(const Mat3& R_WB, const Vec3& f_B, double gravity_m_s2) {
  return R_WB * f_B - Vec3(0.0, 0.0, gravity_m_s2);
}

}  // namespace zerog
