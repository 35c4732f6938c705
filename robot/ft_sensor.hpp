// Six-axis force/torque sensor between outer ring and cage. It reports the contact wrench on
// the cage in the cage frame, about the cage centre: delayed, biased (what is left after the
// tare before release), noisy, low-passed, sampled at its rate, with a deadband below which it
// reports zero — the usual guard of admittance zero-g simulators against integrating noise and
// residual bias into drift. The cage's own inertial wrench is taken as compensated (the sensor
// sees the external wrench only). With sensors disabled it is exact and undelayed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/random.hpp"
#include "core/rotation.hpp"
#include "core/settings.hpp"

namespace zerog {

struct ForceTorqueSpec {
  double rate_hz{1000.0};
  double delay_s{0.001};
  double noise_N{0.02};  // 1σ per axis
  double noise_Nm{1e-3};
  double bias_N{0.01};  // residual after tare, 1σ per axis, drawn once
  double bias_Nm{5e-4};
  double filter_hz{200.0};    // first-order low-pass on the output
  double deadband_N{0.15};    // |F| below this reads as zero
  double deadband_Nm{0.006};  // |τ| below this reads as zero
  // While the rig reports a contact (the gripper's pads or the probe's own sensing: the rig's
  // equipment, not the sensor, knows it), the reading passes without the deadband, less the
  // bias averaged over the last tare_s with nothing touching. A deadband in contact hides the
  // held target's small forces from the virtual body, which then keeps the velocity they would
  // have taken out and drifts from the cage the arm holds (docs/fidelity_levers.md).
  bool open_in_contact{true};
  double tare_s{1.0};
};

template <class A>
void Visit(A& a, ForceTorqueSpec& s) {
  a.Field("rate_hz", s.rate_hz, Check::Positive());
  a.Field("delay_s", s.delay_s, Check::Range(0, 1));
  a.Field("noise_N", s.noise_N, Check::NonNegative());
  a.Field("noise_Nm", s.noise_Nm, Check::NonNegative());
  a.Field("bias_N", s.bias_N, Check::NonNegative());
  a.Field("bias_Nm", s.bias_Nm, Check::NonNegative());
  a.Field("filter_hz", s.filter_hz, Check::Positive());
  a.Field("deadband_N", s.deadband_N, Check::NonNegative());
  a.Field("deadband_Nm", s.deadband_Nm, Check::NonNegative());
  a.Field("open_in_contact", s.open_in_contact);
  a.Field("tare_s", s.tare_s, Check::Positive());
}

class ForceTorqueSensor {
 public:
  ForceTorqueSensor(const ForceTorqueSpec& spec, bool enabled, std::uint64_t seed, double dt_s);
  // Once per physics step with the true wrench on the cage (cage frame).
  void Update(std::int64_t step, const Vec3& force_C, const Vec3& torque_C);
  // Whether the rig reports a contact this step (ForceTorqueSpec::open_in_contact).
  void SetInContact(bool in_contact) { in_contact_ = in_contact; }
  const Vec3& force_C() const { return force_; }
  const Vec3& torque_C() const { return torque_; }
  // How late the reading follows the wrench: the delay, the low-pass's group delay 1/(2π f_c),
  // and half of a sample period longer than the physics step (0 when disabled: exact).
  double lag_s() const;
  // Injected faults (sim/faults.hpp). Held: no new samples, the output keeps its last value
  // (a dropout or a frozen reading look the same here). Bias: a constant wrench (cage frame)
  // added to the raw reading, before filter and deadband, as a drifted tare would be.
  void SetHeld(bool held) { held_ = held; }
  void SetFaultBias(const Vec3& force_C, const Vec3& torque_C) {
    fault_bias_f_ = force_C;
    fault_bias_t_ = torque_C;
    has_fault_bias_ = !force_C.isZero(0.0) || !torque_C.isZero(0.0);
  }

 private:
  ForceTorqueSpec spec_;
  bool enabled_;
  double dt_s_;
  int every_, delay_steps_;
  double filter_gain_, tare_gain_;  // per sample: the output filter's and the tare average's
  Rng rng_;
  Vec3 bias_f_{Vec3::Zero()}, bias_t_{Vec3::Zero()};
  Vec3 filt_f_{Vec3::Zero()}, filt_t_{Vec3::Zero()};
  Vec3 tare_f_{Vec3::Zero()}, tare_t_{Vec3::Zero()};  // the idle reading's average
  bool in_contact_{false};
  std::vector<Vec3> hist_f_, hist_t_;
  std::int64_t count_{0};
  Vec3 force_{Vec3::Zero()}, torque_{Vec3::Zero()};
  bool held_{false}, has_fault_bias_{false};
  Vec3 fault_bias_f_{Vec3::Zero()}, fault_bias_t_{Vec3::Zero()};
};

}  // namespace zerog
