// How a body answers a force applied at one of its points: its mobility (inverse inertia)
// about its centre of mass, world frame. A wrench (τ about the centre, f) changes the body's
// twist at the rate (inv_inertia_W τ, inv_mass f); a force f at the point r from the centre
// accelerates that point at AtPoint(r) f. A kinematic body, or one held in place, has zero
// mobility. The contact law uses it to integrate its dampers implicitly (sim/contact.hpp).
#pragma once

#include "core/rotation.hpp"

namespace zerog {

struct Mobility {
  double inv_mass_1_kg{0.0};
  Mat3 inv_inertia_W{Mat3::Zero()};  // 1/(kg·m²)

  // The point mobility at r_W (from the centre): a = (1/m) f + (I⁻¹ (r × f)) × r, which is
  // (1/m) 1 − [r]× I⁻¹ [r]×, symmetric and positive semi-definite.
  Mat3 AtPoint(const Vec3& r_W) const {
    Mat3 r_x;
    r_x << 0.0, -r_W.z(), r_W.y(), r_W.z(), 0.0, -r_W.x(), -r_W.y(), r_W.x(), 0.0;
    return inv_mass_1_kg * Mat3::Identity() - r_x * inv_inertia_W * r_x;
  }
};

}  // namespace zerog
