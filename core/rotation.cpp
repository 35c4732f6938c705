#include "core/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

Mat3 RotationFromEuler(const Euler& e) {
  const double cf = std::cos(e.roll_rad), sf = std::sin(e.roll_rad);
  const double ct = std::cos(e.pitch_rad), st = std::sin(e.pitch_rad);
  const double cp = std::cos(e.yaw_rad), sp = std::sin(e.yaw_rad);
  Mat3 R;
  R << ct * cp, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      ct * sp, sp * st * sf + cp * cf, sp * st * cf - cp * sf,   //
      -st, sf * ct, cf * ct;
  return R;
}

Euler EulerFromRotation(const Mat3& R) {
  Euler e;
  e.pitch_rad = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  e.roll_rad = std::atan2(R(2, 1), R(2, 2));
  e.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  return e;
}

Mat3 RotX(double a) { return RotX(std::cos(a), std::sin(a)); }
Mat3 RotY(double a) { return RotY(std::cos(a), std::sin(a)); }
Mat3 RotZ(double a) { return RotZ(std::cos(a), std::sin(a)); }

double WrapAngle(double a) {
  // remainder(a, 2π) is a itself for |a| ≤ π (the quotient rounds to 0, a tie to even at π),
  // which most arguments are (differences of nearby angles): skipping the call there, 3 %
  // of an emulation step, changes no result.
  if (!(std::abs(a) <= kPi)) a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

Eigen::Isometry3d Isometry(const Vec3& p, const Quat& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

Quat QuatFromRotationVector(const Vec3& phi) {
  const double a2 = phi.squaredNorm();  // angle²
  double c, k;                          // cos(a/2), sin(a/2)/a
  if (a2 < 1e-6) {
    c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    k = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
  } else {
    const double a = std::sqrt(a2);
    c = std::cos(0.5 * a);
    k = std::sin(0.5 * a) / a;
  }
  return Quat(c, k * phi.x(), k * phi.y(), k * phi.z());
}

Vec3 RotationVectorFromQuat(const Quat& q) {
  // angle = 2 atan2(n, |w|) about vec / n, with the sign of w: φ = 2 atan(x) / n · sign(w) vec,
  // x = n / |w|, which is 2 (atan(x) / x) / w · vec.
  const double n2 = q.vec().squaredNorm(), w2 = q.w() * q.w();
  if (n2 < 1e-4 * w2) {  // x < 0.01: an angle below 0.02 rad
    const double x2 = n2 / w2;
    const double s = 1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0 - x2 / 9.0)));
    return (2.0 * s / q.w()) * q.vec();
  }
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

Eigen::AngleAxisd RotationVector(const Vec3& phi) {
  const double angle = phi.norm();
  return angle > 0.0 ? Eigen::AngleAxisd(angle, phi / angle)
                     : Eigen::AngleAxisd(0.0, Vec3::UnitX());
}

}  // namespace zerog
