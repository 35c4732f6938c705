// Mixer: inverts eq. (8) for the squared rotor speeds, then maps them to throttles through
// eq. (10) at steady state, saturating to δ ∈ [0, 1].
//
// Saturation priority, highest first: roll and pitch torque, then collective thrust, then yaw
// torque. Attitude is what keeps the vehicle upright, so it is never traded for thrust; yaw is
// the weakest-coupled axis and is given up first.
//   1. Ω² for (f, Mx, My) alone. If its spread exceeds the admissible range, the roll/pitch
//      part is scaled down until it fits, centred in the range (thrust is lost).
//      Otherwise the collective is shifted by the least amount that brings every rotor inside.
//   2. The yaw part is added, scaled by the largest factor in [0, 1] that keeps every rotor in.
#pragma once

#include <array>

#include "robot/rotors.hpp"

namespace zerog {

struct MixerOutput {
  std::array<double, 4> throttle{};  // δ_i ∈ [0, 1]
  bool thrust_limited{false};        // collective shifted or lost
  bool roll_pitch_limited{false};    // roll/pitch torque scaled down
  bool yaw_limited{false};           // yaw torque scaled down
  bool saturated() const { return thrust_limited || roll_pitch_limited || yaw_limited; }
};

class Mixer {
 public:
  explicit Mixer(const RotorSet& rotors);
  // thrust_N along +z_B; torque_B about the body axes (z up), N·m.
  MixerOutput Mix(double thrust_N, const Vec3& torque_B) const;
  // Squared rotor speeds for the wrench, unsaturated (exact inverse of eq. 8).
  Eigen::Vector4d OmegaSquared(double thrust_N, const Vec3& torque_B) const;

 private:
  const RotorSet& rotors_;
  Eigen::Matrix4d inverse_;
};

}  // namespace zerog
