// A scripted kinematic probe: a padded sphere on a prescribed straight path, for contact
// experiments without the arm. From start_s it advances along `direction` at speed_m_s for
// travel_m, waits hold_s, and withdraws the same way at the same speed. Its motion is exact
// (a stiff position-controlled rig); only contact forces connect it to the cage.
#pragma once

#include <array>

#include "core/rotation.hpp"
#include "core/settings.hpp"

namespace zerog {

struct ProbeSpec {
  bool enabled{false};
  double radius_m{0.03};
  std::array<double, 3> start_m{0.5, 0.0, 1.0};
  std::array<double, 3> direction{-1.0, 0.0, 0.0};  // normalised on use
  double speed_m_s{0.1};
  double start_s{6.0};
  double travel_m{0.3};
  double hold_s{0.5};
};

template <class A>
void Visit(A& a, ProbeSpec& s) {
  a.Field("enabled", s.enabled);
  a.Field("radius_m", s.radius_m, Check::Positive());
  a.Field("start_m", s.start_m);
  a.Field("direction", s.direction);
  a.Field("speed_m_s", s.speed_m_s, Check{0.0, 5.0, true, false});
  a.Field("start_s", s.start_s, Check::NonNegative());
  a.Field("travel_m", s.travel_m, Check::Positive());
  a.Field("hold_s", s.hold_s, Check::NonNegative());
  const auto& d = s.direction;
  a.Require(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 1e-12, "direction", "must not be zero");
}

class Probe {
 public:
  explicit Probe(const ProbeSpec& spec);
  // Position and velocity of the probe centre at time t.
  void At(double t, Vec3& p_W, Vec3& v_W) const;
  const ProbeSpec& spec() const { return spec_; }
  const Vec3& direction() const { return dir_; }

 private:
  ProbeSpec spec_;
  Vec3 p0_, dir_;
};

}  // namespace zerog
