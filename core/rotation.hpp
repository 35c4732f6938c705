// Rotations and the project's frame notation.
//
// Frames: W world (z up, ENU-style), B fuselage body (x forward, y left, z up), I inner ring,
// C cage (outer ring + cage). Names follow a monogram notation:
//   R_WB   rotation taking vectors expressed in B to W (world from body)
//   p_W    a position expressed in W;  v_W a linear velocity in W
//   w_B    an angular velocity expressed in B
// The paper writes its equations z-down (NED); zerog converts once, at the mixer (see
// mixer.hpp) and the position loop (controller.cpp), and works z-up everywhere else.
#pragma once

#include <Eigen/Geometry>

namespace zerog {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Roll φ about x, pitch θ about y, yaw ψ about z, applied as R = Rz(ψ) Ry(θ) Rx(φ)
// (intrinsic Z-Y-X), all in radians.
struct Euler {
  double roll_rad{0.0};
  double pitch_rad{0.0};
  double yaw_rad{0.0};
};

// Eq. (1) of the paper, with its erratum fixed: entry (2,2) is sψ sθ sφ + cψ cφ.
Mat3 RotationFromEuler(const Euler& e);

// Inverse of RotationFromEuler on its principal branch (pitch in [-π/2, π/2]).
Euler EulerFromRotation(const Mat3& R);

// Rotations about one axis, by the angle or by its cosine and sine where a caller has them
// without the angle (no trigonometry then).
Mat3 RotX(double angle_rad);
Mat3 RotY(double angle_rad);
Mat3 RotZ(double angle_rad);
inline Mat3 RotX(double c, double s) {
  Mat3 R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}
inline Mat3 RotY(double c, double s) {
  Mat3 R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}
inline Mat3 RotZ(double c, double s) {
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}
// The rigid transform with rotation q (normalised) and translation p.
Eigen::Isometry3d Isometry(const Vec3& p, const Quat& q);
// The rotation by a rotation vector φ (angle |φ| about φ/|φ|); the identity for φ = 0.
Eigen::AngleAxisd RotationVector(const Vec3& phi);
// The same as a unit quaternion, exp(φ/2). Below 1e-3 rad by its Taylor series (to φ⁴, whose
// remainder is under 1e-19 there, below the round-off of the trigonometric form).
Quat QuatFromRotationVector(const Vec3& phi);
// Its inverse: the rotation vector of q (unit or not; the angle in [0, π]), as
// Eigen::AngleAxisd(q) gives it. Below 0.02 rad by the series of atan(x)/x to x⁸ (remainder
// under 1e-20 relative), which spares the atan2 for the small rotations of a step or a short
// window.
Vec3 RotationVectorFromQuat(const Quat& q);

// Wraps an angle to (-π, π].
double WrapAngle(double angle_rad);

constexpr double kPi = 3.14159265358979323846;
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace zerog
