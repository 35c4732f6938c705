// Attitude allocator: the cage orientation the drone must present, split into a yaw command for
// the vehicle and two servo angles, given the fuselage tilt the position loop needs:
//   R_WC = Rz(ψ) · Ry(θ) Rx(φ) · Ry(α) · Rx(β)
// with the measured roll φ and pitch θ, solved for (ψ, α, β).
//
// Rx(β) leaves the cage x axis m = R_WC x̂ alone, so Rz(−ψ) m must lie on the great circle
// A·(cos α, 0, −sin α), A = Ry(θ) Rx(φ), i.e. be orthogonal to b = A ŷ:
//   P cos ψ + Q sin ψ = −m_z b_z,  P = m_x b_x + m_y b_y,  Q = m_y b_x − m_x b_y.
// Two branches ψ = atan2(Q, P) ± acos(−m_z b_z / √(P² + Q²)); α and β then follow in closed form.
// The branch is the one that respects the servo ranges and moves least from the previous
// solution. Where √(P² + Q²) is small the cage x axis is near the vehicle's yaw axis (gimbal
// lock): ψ is undetermined and ill-conditioned there, so the previous yaw is held and the best
// (α, β) is reported with the orientation error it leaves — never silently. With the vehicle
// tilted, cage x axes steeper than the tilt allows have no exact solution at all (|m_z b_z| >
// √(P² + Q²)); the nearest yaw is used and the case flagged the same way.
#pragma once

#include "core/rotation.hpp"
#include "robot/servo.hpp"

namespace zerog {

struct Allocation {
  double yaw_rad{0.0};
  double alpha_rad{0.0};     // servo 1
  double beta_rad{0.0};      // servo 2
  bool within_limits{true};  // both servo angles inside their ranges
  bool near_lock{false};     // gimbal-lock neighbourhood: yaw held
  bool unreachable{false};  // |m_z b_z| > √(P² + Q²): with this tilt no yaw gives the cage x axis
  // Angle between the allocated and the requested cage orientation (0 where the solution is
  // exact: no flag above).
  double residual_rad{0.0};
};

class AttitudeAllocator {
 public:
  // lock_threshold_rad: below this value of asin(√(P² + Q²)) the yaw is held.
  AttitudeAllocator(const ServoSpec& servo1, const ServoSpec& servo2, double lock_threshold_rad);

  Allocation Solve(const Mat3& R_WC, double roll_rad, double pitch_rad,
                   const Allocation& previous) const;
  // The same with the tilt's frame A = TiltFrame(roll_rad, pitch_rad) in hand and, with
  // `residual` false, without residual_rad (left 0: the orientation it leaves is a quarter of
  // the solve's cost), for a caller that solves every step at one tilt for the angles alone.
  Allocation Solve(const Mat3& R_WC, const Mat3& tilt_frame, const Allocation& previous,
                   bool residual) const;
  // A = Ry(θ) Rx(φ).
  static Mat3 TiltFrame(double roll_rad, double pitch_rad);

  // The cage orientation an allocation produces with the given tilt.
  static Mat3 CageFrom(double yaw, double roll, double pitch, double alpha, double beta);

 private:
  // Servo j (0: servo 1, 1: servo 2).
  bool InRange(int j, double angle) const;
  double Nearest(int j, double angle, double previous) const;
  ServoSpec servo_[2];
  double sin_lock_;  // sin of the lock threshold, against which √(P² + Q²) is compared
  double range_lo_rad_[2], range_hi_rad_[2];  // each servo's range in rad, widened by 1e-12
};

}  // namespace zerog
