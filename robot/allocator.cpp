#include "robot/allocator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zerog {

AttitudeAllocator::AttitudeAllocator(const ServoSpec& servo1, const ServoSpec& servo2,
                                     double lock_threshold_rad)
    : servo_{servo1, servo2}, sin_lock_(std::sin(lock_threshold_rad)) {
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
  // Every other representative is at least π from the previous command: an in-range `near`
  // closer than that is the search's answer.
  if (InRange(j, near) && std::abs(near - previous) < kPi) return near;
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
  return Solve(M, TiltFrame(roll, pitch), prev, true);
}

Allocation AttitudeAllocator::Solve(const Mat3& M, const Mat3& A, const Allocation& prev,
                                    bool residual) const {
  const Vec3 b = A * Vec3::UnitY();
  const Vec3 m = M * Vec3::UnitX();
  const double P = m.x() * b.x() + m.y() * b.y();
  const double Q = m.y() * b.x() - m.x() * b.y();
  const double R = std::hypot(P, Q);

  // (α, β) for a given ψ (with its cosine and sine): K = Aᵀ Rz(−ψ) M should be Ry(α) Rx(β)
  //   = [[cα, sα sβ, sα cβ], [0, cβ, −sβ], [−sα, cα sβ, cα cβ]].
  auto servo_angles = [&](double psi, double cos_psi, double sin_psi, Allocation& out, Mat3& K) {
    K = A.transpose() * RotZ(cos_psi, -sin_psi) * M;
    out.yaw_rad = psi;
    out.alpha_rad = Nearest(0, std::atan2(-K(2, 0), K(0, 0)), prev.alpha_rad);
    out.beta_rad = Nearest(1, std::atan2(-K(1, 2), K(1, 1)), prev.beta_rad);
    out.within_limits = InRange(0, out.alpha_rad) && InRange(1, out.beta_rad);
  };

  Allocation best;
  Mat3 K_best;
  if (R < sin_lock_) {
    servo_angles(prev.yaw_rad, std::cos(prev.yaw_rad), std::sin(prev.yaw_rad), best, K_best);
    best.near_lock = true;
  } else {
    const double base = std::atan2(Q, P);
    const double cos_delta = -m.z() * b.z() / R;
    const bool unreachable = std::abs(cos_delta) > 1.0 + 1e-12;
    const double cd = std::clamp(cos_delta, -1.0, 1.0);
    const double delta = std::acos(cd);
    // ψ = base ± δ: cos ψ and sin ψ from cos base = P/R, sin base = Q/R, cos δ and sin δ ≥ 0.
    const double cb = P / R, sb = Q / R, sd = std::sqrt(std::max(0.0, 1.0 - cd * cd));
    // The candidate with the smaller yaw step first: its cost bounds the other's, which is at
    // least its own yaw step, so the other (a K and two atan2) is only worked out when that
    // step does not already exceed the first's whole cost. The choice is the same as
    // evaluating both: the lower cost, ψ = base + δ on a tie.
    double yaw[2], cos_psi[2], sin_psi[2], cost[2];
    Allocation cand[2];
    Mat3 K[2];
    for (int i = 0; i < 2; ++i) {
      const double sign = i == 0 ? 1.0 : -1.0;
      const double psi = base + sign * delta;
      yaw[i] = prev.yaw_rad + WrapAngle(psi - prev.yaw_rad);
      cos_psi[i] = cb * cd - sign * sb * sd;
      sin_psi[i] = sb * cd + sign * cb * sd;
      cost[i] = std::numeric_limits<double>::infinity();
    }
    const int first = std::abs(yaw[1] - prev.yaw_rad) < std::abs(yaw[0] - prev.yaw_rad) ? 1 : 0;
    for (const int i : {first, 1 - first}) {
      if (i != first && std::abs(yaw[i] - prev.yaw_rad) > cost[first]) continue;
      servo_angles(yaw[i], cos_psi[i], sin_psi[i], cand[i], K[i]);
      cost[i] = (cand[i].within_limits ? 0.0 : 1e3) + std::abs(yaw[i] - prev.yaw_rad) +
                std::abs(cand[i].alpha_rad - prev.alpha_rad) +
                std::abs(cand[i].beta_rad - prev.beta_rad);
    }
    double best_cost = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 2; ++i) {
      if (cost[i] < best_cost) {
        best_cost = cost[i];
        best = cand[i];
        best.unreachable = unreachable;
        K_best = K[i];
      }
    }
  }
  if (!best.within_limits) {
    for (int j = 0; j < 2; ++j) {
      double& q = j == 0 ? best.alpha_rad : best.beta_rad;
      q = std::clamp(q, DegToRad(servo_[j].angle_min_deg), DegToRad(servo_[j].angle_max_deg));
    }
  }
  // Reachable, away from the lock and inside the ranges, the solution is exact: what it leaves
  // is round-off (below 1e-15 rad), reported as 0.
  if (residual && (!best.within_limits || best.near_lock || best.unreachable)) {
    // The allocated orientation is Rz(ψ) A Ry(α) Rx(β), so its rotation to M is
    // (Ry(α) Rx(β))ᵀ K. Unclamped, α and β are K's own angles (up to whole turns), whose
    // cosines and sines K holds.
    Mat3 servos;
    if (best.within_limits) {
      const double ha = std::hypot(K_best(0, 0), K_best(2, 0));
      const double hb = std::hypot(K_best(1, 1), K_best(1, 2));
      servos = ha > 0.0 && hb > 0.0 ? Mat3(RotY(K_best(0, 0) / ha, -K_best(2, 0) / ha) *
                                           RotX(K_best(1, 1) / hb, -K_best(1, 2) / hb))
                                    : Mat3(RotY(best.alpha_rad) * RotX(best.beta_rad));
    } else {
      servos = RotY(best.alpha_rad) * RotX(best.beta_rad);
    }
    best.residual_rad = Eigen::AngleAxisd(servos.transpose() * K_best).angle();
  }
  return best;
}

}  // namespace zerog
