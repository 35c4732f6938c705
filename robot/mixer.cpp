#include "robot/mixer.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

Mixer::Mixer(const RotorSet& rotors) : rotors_(rotors), inverse_(rotors.allocation().inverse()) {}

Eigen::Vector4d Mixer::OmegaSquared(double thrust_N, const Vec3& torque_B) const {
  return inverse_ * Eigen::Vector4d(thrust_N, torque_B.x(), torque_B.y(), torque_B.z());
}

MixerOutput Mixer::Mix(double thrust_N, const Vec3& torque_B) const {
  MixerOutput out;
  const double lo = rotors_.omega_idle_rad_s() * rotors_.omega_idle_rad_s();
  const double hi = rotors_.omega_max_rad_s() * rotors_.omega_max_rad_s();
  // Tolerance for "inside the range": round-off of the 4x4 inverse, far below one throttle LSB.
  const double eps = 1e-9 * hi;

  const Eigen::Vector4d collective = inverse_.col(0) * thrust_N;
  Eigen::Vector4d rp = inverse_.col(1) * torque_B.x() + inverse_.col(2) * torque_B.y();
  const Eigen::Vector4d yaw = inverse_.col(3) * torque_B.z();

  // Step 1: thrust + roll/pitch. The collective column is uniform (all entries equal).
  const double spread = rp.maxCoeff() - rp.minCoeff();
  Eigen::Vector4d w;
  if (spread > hi - lo + eps) {
    rp *= (hi - lo) / spread;
    out.roll_pitch_limited = true;
    w = rp.array() + (0.5 * (hi + lo) - 0.5 * (rp.maxCoeff() + rp.minCoeff()));
    out.thrust_limited = true;
  } else {
    w = collective + rp;
    double shift = 0.0;
    if (w.maxCoeff() > hi + eps) shift = hi - w.maxCoeff();
    if (w.minCoeff() < lo - eps) shift = lo - w.minCoeff();
    if (shift != 0.0) {
      w.array() += shift;
      out.thrust_limited = true;
    }
  }

  // Step 2: yaw, scaled by the largest s ∈ [0, 1] that keeps every rotor in [lo, hi].
  double s = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (yaw[i] > 0.0) s = std::min(s, std::max(0.0, (hi - w[i]) / yaw[i]));
    if (yaw[i] < 0.0) s = std::min(s, std::max(0.0, (lo - w[i]) / yaw[i]));
  }
  if (s < 1.0 - 1e-12) out.yaw_limited = true;
  w += s * yaw;

  for (int i = 0; i < 4; ++i) {
    const double omega = std::sqrt(std::clamp(w[i], lo, hi));
    out.throttle[i] = std::clamp(rotors_.ThrottleFor(omega), 0.0, 1.0);
  }
  return out;
}

}  // namespace zerog
