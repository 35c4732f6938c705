#include "robot/zero_g_emulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/drone.hpp"
#include "robot/servo.hpp"

namespace zerog {
namespace {

constexpr double kDt = 0.001;

struct Rig {
  EmulationSpec spec;
  ServoSpec servo;
  TargetSpec target;
  VehicleLimits limits;
  Rig() {
    const MassSplit split = SplitMass(AirframeSpec{});
    limits.servo_speed_rad_s[0] = limits.servo_speed_rad_s[1] = servo.no_load_speed_rad_s;
    limits.yaw_rate_deg_s = 120.0;
    limits.cage_radius_m = 0.18;
    limits.vehicle_mass_kg = 0.898;
    limits.inner_ring_inertia_y_kg_m2 = split.inner_inertia_kg_m2.y();
    limits.cage_inertia_kg_m2 = split.cage_inertia_kg_m2;
  }
  ZeroGEmulator Released(References& refs) const {
    ZeroGEmulator e(spec, servo, servo, limits, kDt);
    e.Release(0.0, target, refs);
    return e;
  }
};

// The torque a servo's position loop gives for the offset o on its command, with the joint
// where the command without the offset puts it: kp o + kd (o − o_prev)/dt, Servo::Update's own
// arithmetic (speed limit and torque-speed curve far away at these sizes).
double LoopTorque(const ServoSpec& spec, double o, double o_prev) {
  Servo s(spec, o_prev);
  return s.Update(o, 0.0, 0.0, kDt);
}

// A torque on the cage about x_C, the axis servo 2 turns (servos at zero, a target at rest).
// The virtual body answers with α = τ/J_x; the cage and outer ring (J_c,x, lighter than the
// target's) would answer the contact alone with τ/J_c,x, so servo 2 must hold back
// τ (1 − J_c,x/J_x): that is the torque its offset asks of its loop, and servo 1 is asked none.
TEST(ZeroGEmulator, ServoTorqueFeedforwardAsksWhatTheContactDoesNotGive) {
  Rig rig;
  References refs;
  ZeroGEmulator e = rig.Released(refs);
  const Vec3 tau_C(0.05, 0.0, 0.0);
  const double Jx = rig.target.inertia_kg_m2[0];
  const double asked = rig.limits.cage_inertia_kg_m2.x() * tau_C.x() / Jx - tau_C.x();
  double o_prev = 0.0;
  for (int k = 0; k < 5; ++k) {
    References r = refs;
    e.SetReferences(Vec3::Zero(), tau_C, Euler{}, /*held=*/false, r);
    const double o = r.servo_rad[1];
    // Exact but for round-off: the offset is solved from the same two gains.
    EXPECT_NEAR(LoopTorque(rig.servo, o, o_prev), asked, 1e-12) << "step " << k;
    EXPECT_NEAR(r.servo_rad[0], 0.0, 1e-15);
    o_prev = o;
  }
  EXPECT_LT(o_prev, 0.0);  // it holds the cage back
}

// Tilted servo 2 (β = 30°): servo 1 turns about y_I = (0, cos β, −sin β) in the cage frame, with
// the inner ring and the cage's inertia about that axis; a torque about z_C loads it by its
// component −sin β τ_z.
TEST(ZeroGEmulator, ServoOneIsAskedForItsAxisAtATiltedCage) {
  Rig rig;
  rig.target.attitude_deg = {30.0, 0.0, 0.0};  // roll 30°: the allocator puts it on servo 2
  References refs;
  refs.servo_rad = {0.0, DegToRad(30.0)};
  ZeroGEmulator e = rig.Released(refs);
  References r = refs;
  const Vec3 tau_C(0.0, 0.0, 0.04);
  e.SetReferences(Vec3::Zero(), tau_C, Euler{}, false, r);
  References r0 = refs;
  ZeroGEmulator plain = [&] {
    Rig off = rig;
    off.spec.servo_torque_feedforward = false;
    References q = refs;
    return off.Released(q);
  }();
  plain.SetReferences(Vec3::Zero(), tau_C, Euler{}, false, r0);
  const double beta = r0.servo_rad[1];
  ASSERT_NEAR(beta, DegToRad(30.0), 1e-9);
  const Vec3 a1(0.0, std::cos(beta), -std::sin(beta));
  const Vec3& Jc = rig.limits.cage_inertia_kg_m2;
  const double J1 = rig.limits.inner_ring_inertia_y_kg_m2 + a1.dot(Jc.cwiseProduct(a1));
  const Vec3 J(rig.target.inertia_kg_m2[0], rig.target.inertia_kg_m2[1],
               rig.target.inertia_kg_m2[2]);
  const Vec3 alpha_C = tau_C.cwiseQuotient(J);  // the target starts at rest: no gyroscopic term
  const double asked1 = J1 * a1.dot(alpha_C) - a1.dot(tau_C);
  EXPECT_NEAR(LoopTorque(rig.servo, r.servo_rad[0] - r0.servo_rad[0], 0.0), asked1, 1e-12);
  EXPECT_NEAR(LoopTorque(rig.servo, r.servo_rad[1] - r0.servo_rad[1], 0.0), 0.0, 1e-12);
}

// Held by a gripper, the cage goes where the arm takes it: the feedforward asks no torque, and
// its offset fades out through the loop without a kick (kp o + kd ȯ = 0 each step).
TEST(ZeroGEmulator, AHeldCageFadesTheFeedforwardOutWithoutTorque) {
  Rig rig;
  References refs;
  ZeroGEmulator e = rig.Released(refs);
  const Vec3 tau_C(0.05, 0.0, 0.0);
  References r = refs;
  for (int k = 0; k < 20; ++k) {
    r = refs;
    e.SetReferences(Vec3::Zero(), tau_C, Euler{}, false, r);
  }
  const double o0 = r.servo_rad[1];
  double o_prev = o0;
  ASSERT_LT(o0, -1e-3);
  for (int k = 0; k < 200; ++k) {
    r = refs;
    e.SetReferences(Vec3::Zero(), tau_C, Euler{}, /*held=*/true, r);
    EXPECT_NEAR(LoopTorque(rig.servo, r.servo_rad[1], o_prev), 0.0, 1e-12);
    o_prev = r.servo_rad[1];
  }
  // Geometric decay by (kd/dt)/(kp + kd/dt) a step, the loop's time constant kd/kp (67 ms).
  const double kd_dt = rig.servo.kd_Nm_s_rad / kDt;
  EXPECT_NEAR(o_prev, o0 * std::pow(kd_dt / (rig.servo.kp_Nm_rad + kd_dt), 200), 1e-12);
  EXPECT_LT(std::abs(o_prev), 0.06 * std::abs(o0));
}

}  // namespace
}  // namespace zerog
