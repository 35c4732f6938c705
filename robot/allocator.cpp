#include "robot/allocator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zerog {

AttitudeAllocator::AttitudeAllocator(const ServoSpec& servo1, const ServoSpec& servo2,
                                     double lock_threshold_rad)
    : servo_{servo1, servo2}, lock_threshold_rad_(lock_threshold_rad) {
  const double eps = 1e-12;
  for (int j = 0; j < 2; ++j) {
    range_lo_rad_[j] = DegToRad(servo_[j].angle_min_deg) - eps;
    range_hi_rad_[j] = DegToRad(servo_[j].angle_max_deg) + eps;
  }
}

Mat3 AttitudeAllocator::CageFrom(double yaw, double roll, double pitch, double alpha, double beta) {
  return RotationFromEuler({roll, pitch, yaw}) * RotY(alpha) * RotX(beta);
}

Mat3 AttitudeAllocator::TiltFrame(double roll, double pitch) { return RotY(pitch) * RotX(roll); }

bool AttitudeAllocator::InRange(int j, double angle) const {
  if (servo_[j].continuous) return true;
  return angle >= range_lo_rad_[j] && angle <= range_hi_rad_[j];
}

// The representative of `angle` (mod 2π) to command: for a continuous joint the one nearest the
// previous command; otherwise the one inside the range nearest the previous command, or the
// wrapped value when none is inside.
double AttitudeAllocator::Nearest(int j, double angle, double previous) const {
  const double near = previous + WrapAngle(angle - previous);
  if (servo_[j].continuous) return near;
  double best = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (int k = -2; k <= 2; ++k) {
    const double c = near + 2.0 * kPi * k;
    if (InRange(j, c) && std::abs(c - previous) < best_d) {
      best = c;
      best_d = std::abs(c - previous);
    }
  }
  // best_d stays infinite only when no candidate is in range (|c − previous| is finite
  // otherwise, or NaN, which no candidate passes either).
  return best_d == std::numeric_limits<double>::infinity() ? WrapAngle(angle) : best;
}

Allocation AttitudeAllocator::Solve(const Mat3& M, double roll, double pitch,
                                    const Allocation& prev) const {
  return Solve(M, TiltFrame(roll, pitch), roll, pitch, prev, true);
}

Allocation AttitudeAllocator::Solve(const Mat3& M, const Mat3& A, double roll, double pitch,
                                    const Allocation& prev, bool residual) const {
  const Vec3 b = A * Vec3::UnitY();
  const Vec3 m = M * Vec3::UnitX();
  const double P = m.x() * b.x() + m.y() * b.y();
  const double Q = m.y() * b.x() - m.x() * b.y();
  const double R = std::hypot(P, Q);

  // (α, β) for a given ψ: K = Aᵀ Rz(−ψ) M should be Ry(α) Rx(β)
  //   = [[cα, sα sβ, sα cβ], [0, cβ, −sβ], [−sα, cα sβ, cα cβ]].
  auto servo_angles = [&](double psi, Allocation& out) {
    const Mat3 K = A.transpose() * RotZ(-psi) * M;
    out.yaw_rad = psi;
    out.alpha_rad = Nearest(0, std::atan2(-K(2, 0), K(0, 0)), prev.alpha_rad);
    out.beta_rad = Nearest(1, std::atan2(-K(1, 2), K(1, 1)), prev.beta_rad);
    out.within_limits = InRange(0, out.alpha_rad) && InRange(1, out.beta_rad);
  };

  Allocation best;
  if (R < std::sin(lock_threshold_rad_)) {
    servo_angles(prev.yaw_rad, best);
    best.near_lock = true;
  } else {
    const double base = std::atan2(Q, P);
    const double cos_delta = -m.z() * b.z() / R;
    const bool unreachable = std::abs(cos_delta) > 1.0 + 1e-12;
    const double delta = std::acos(std::clamp(cos_delta, -1.0, 1.0));
    double best_cost = std::numeric_limits<double>::infinity();
    for (const double psi : {base + delta, base - delta}) {
      Allocation c;
      const double yaw = prev.yaw_rad + WrapAngle(psi - prev.yaw_rad);
      servo_angles(yaw, c);
      const double cost = (c.within_limits ? 0.0 : 1e3) + std::abs(yaw - prev.yaw_rad) +
                          std::abs(c.alpha_rad - prev.alpha_rad) +
                          std::abs(c.beta_rad - prev.beta_rad);
      if (cost < best_cost) {
        best_cost = cost;
        best = c;
        best.unreachable = unreachable;
      }
    }
  }
  if (!best.within_limits) {
    for (int j = 0; j < 2; ++j) {
      double& q = j == 0 ? best.alpha_rad : best.beta_rad;
      q = std::clamp(q, DegToRad(servo_[j].angle_min_deg), DegToRad(servo_[j].angle_max_deg));
    }
  }
  if (residual) {
    const Mat3 got = CageFrom(best.yaw_rad, roll, pitch, best.alpha_rad, best.beta_rad);
    best.residual_rad = Eigen::AngleAxisd(got.transpose() * M).angle();
  }
  return best;
}

}  // namespace zerog
