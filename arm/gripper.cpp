#include "arm/gripper.hpp"

#include <algorithm>

namespace zerog {

void Gripper::Step(double dt, double pad_force_N) {
  double rate = spec_.closing_speed_m_s;
  if (closing_) {
    rate = -spec_.closing_speed_m_s * std::clamp(1.0 - pad_force_N / spec_.grip_force_N, 0.0, 1.0);
  }
  opening_m_ = std::clamp(opening_m_ + rate * dt, 0.0, spec_.stroke_m);
}

Vec3 Gripper::FingerCentre_T(int k) const {
  const double side = k == 0 ? 1.0 : -1.0;
  return {0.0, side * 0.5 * (opening_m_ + spec_.finger_thickness_m),
          spec_.palm_depth_m + 0.5 * spec_.finger_length_m};
}

Vec3 Gripper::FingerHalfExtents() const {
  return 0.5 * Vec3(spec_.finger_width_m, spec_.finger_thickness_m, spec_.finger_length_m);
}

Vec3 Gripper::PalmCentre_T() const { return {0.0, 0.0, 0.5 * spec_.palm_depth_m}; }

Vec3 Gripper::PalmHalfExtents() const {
  // As wide as the fully open fingers, at least 2 mm thick.
  return {0.5 * spec_.finger_width_m, 0.5 * spec_.stroke_m + spec_.finger_thickness_m,
          0.5 * std::max(spec_.palm_depth_m, 2e-3)};
}

Vec3 Gripper::RegionCentre_T() const {
  return {0.0, 0.0, spec_.palm_depth_m + 0.5 * spec_.finger_length_m};
}

Vec3 Gripper::RegionHalfExtents() const {
  return {0.5 * spec_.finger_width_m, 0.5 * opening_m_, 0.5 * spec_.finger_length_m};
}

}  // namespace zerog
