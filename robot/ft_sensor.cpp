#include "robot/ft_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "robot/sensors.hpp"

namespace zerog {

ForceTorqueSensor::ForceTorqueSensor(const ForceTorqueSpec& spec, bool enabled, std::uint64_t seed,
                                     double dt_s)
    : spec_(spec),
      enabled_(enabled),
      dt_s_(dt_s),
      every_(StepsPerSample(spec.rate_hz, dt_s, "sensors.force_torque.rate_hz")),
      delay_steps_(enabled ? static_cast<int>(std::lround(spec.delay_s / dt_s)) : 0),
      filter_gain_(LowPassGain(spec.filter_hz, every_ * dt_s)),
      // τ = tare_s: a first-order average of the idle reading (the bias, and what noise is left).
      tare_gain_(LowPassGain(1.0 / (2.0 * kPi * spec.tare_s), every_ * dt_s)),
      rng_(seed, 5) {
  if (enabled) {
    for (int i = 0; i < 3; ++i) bias_f_[i] = spec.bias_N * rng_.Normal();
    for (int i = 0; i < 3; ++i) bias_t_[i] = spec.bias_Nm * rng_.Normal();
  }
  hist_f_.assign(static_cast<std::size_t>(delay_steps_ + 1), Vec3::Zero());
  hist_t_.assign(static_cast<std::size_t>(delay_steps_ + 1), Vec3::Zero());
}

double ForceTorqueSensor::lag_s() const {
  if (!enabled_) return 0.0;
  return spec_.delay_s + 1.0 / (2.0 * kPi * spec_.filter_hz) +
         0.5 * std::max(0.0, 1.0 / spec_.rate_hz - dt_s_);
}

void ForceTorqueSensor::Update(std::int64_t step, const Vec3& f, const Vec3& t) {
  const auto n = static_cast<std::int64_t>(hist_f_.size());
  hist_f_[static_cast<std::size_t>(count_ % n)] = f;
  hist_t_[static_cast<std::size_t>(count_ % n)] = t;
  ++count_;
  if (step % every_ != 0 || held_) return;
  if (!enabled_) {
    force_ = f;
    torque_ = t;
    if (has_fault_bias_) {
      force_ += fault_bias_f_;
      torque_ += fault_bias_t_;
    }
    return;
  }
  const std::int64_t back = std::min<std::int64_t>(delay_steps_, count_ - 1);
  const auto idx = static_cast<std::size_t>((count_ - 1 - back) % n);
  Vec3 fm = hist_f_[idx] + bias_f_, tm = hist_t_[idx] + bias_t_;
  if (has_fault_bias_) {
    fm += fault_bias_f_;
    tm += fault_bias_t_;
  }
  for (int i = 0; i < 3; ++i) {
    fm[i] += spec_.noise_N * rng_.Normal();
    tm[i] += spec_.noise_Nm * rng_.Normal();
  }
  filt_f_ += filter_gain_ * (fm - filt_f_);
  filt_t_ += filter_gain_ * (tm - filt_t_);
  if (in_contact_ && spec_.open_in_contact) {
    force_ = filt_f_ - tare_f_;
    torque_ = filt_t_ - tare_t_;
    return;
  }
  if (!in_contact_) {
    tare_f_ += tare_gain_ * (filt_f_ - tare_f_);
    tare_t_ += tare_gain_ * (filt_t_ - tare_t_);
  }
  force_ = filt_f_.norm() < spec_.deadband_N ? Vec3::Zero() : filt_f_;
  torque_ = filt_t_.norm() < spec_.deadband_Nm ? Vec3::Zero() : filt_t_;
}

}  // namespace zerog
