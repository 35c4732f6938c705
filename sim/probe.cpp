#include "sim/probe.hpp"

namespace zerog {

Probe::Probe(const ProbeSpec& spec)
    : spec_(spec),
      p0_(spec.start_m[0], spec.start_m[1], spec.start_m[2]),
      dir_(Vec3(spec.direction[0], spec.direction[1], spec.direction[2]).normalized()) {}

void Probe::At(double t, Vec3& p, Vec3& v) const {
  const double T = spec_.travel_m / spec_.speed_m_s;  // duration of each stroke
  const double t0 = spec_.start_s, t1 = t0 + T, t2 = t1 + spec_.hold_s, t3 = t2 + T;
  double s = 0.0, ds = 0.0;
  if (t <= t0 || t >= t3) {
    s = 0.0;
  } else if (t < t1) {
    s = spec_.speed_m_s * (t - t0);
    ds = spec_.speed_m_s;
  } else if (t < t2) {
    s = spec_.travel_m;
  } else {
    s = spec_.travel_m - spec_.speed_m_s * (t - t2);
    ds = -spec_.speed_m_s;
  }
  p = p0_ + s * dir_;
  v = ds * dir_;
}

}  // namespace zerog
