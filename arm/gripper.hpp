// The parallel-jaw gripper: geometry in the tool frame T and the drive of its opening.
//
// Tool frame: z the approach direction (out of the palm), y the closing direction, x along the
// fingers' width (the axis a grasped bar lies along). The opening w is the gap between the two
// pad faces; finger k ∈ {0, 1} sits on the ±y side. The bar is grasped at depth grasp_depth_m()
// along z, in the middle of the fingers' length.
//
// Drive: the opening closes at closing_speed_m_s, slowing as the mean pad force approaches
// grip_force_N, and stops there; the drive is self-locking (a lead screw), so a load that
// squeezes the pads harder does not open them:
//   ẇ = −v_close · clamp(1 − F_pad / F_grip, 0, 1)   while closing,   ẇ = +v_close   opening.
// (A back-drivable force source instead lets a held bar rock freely from pad edge to pad edge.)
#pragma once

#include "arm/arm_spec.hpp"
#include "core/rotation.hpp"

namespace zerog {

class Gripper {
 public:
  explicit Gripper(const GripperSpec& spec) : spec_(spec), opening_m_(spec.stroke_m) {}

  void Command(bool close) { closing_ = close; }
  bool closing() const { return closing_; }
  // Advances the drive over dt given the mean normal force on the two pads.
  void Step(double dt_s, double pad_force_N);

  double opening_m() const { return opening_m_; }
  void set_opening_m(double w) { opening_m_ = w; }
  bool fully_closed() const { return opening_m_ <= 0.0; }
  const GripperSpec& spec() const { return spec_; }

  // Geometry in T: finger k's box (centre, half extents), the palm box, and the enclosure
  // region — the space between the pads, from the palm to the finger tips.
  Vec3 FingerCentre_T(int k) const;
  Vec3 FingerHalfExtents() const;
  Vec3 PalmCentre_T() const;
  Vec3 PalmHalfExtents() const;
  Vec3 RegionCentre_T() const;
  Vec3 RegionHalfExtents() const;
  double grasp_depth_m() const { return spec_.palm_depth_m + 0.5 * spec_.finger_length_m; }

 private:
  GripperSpec spec_;
  double opening_m_;
  bool closing_{false};
};

}  // namespace zerog
