#include "robot/drone.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <gtest/gtest.h>

#include "core/random.hpp"
#include "robot/bullet_eigen.hpp"
#include "sim/world.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

// A drone in a world of its own; gravity off unless asked for.
struct DroneFixture {
  explicit DroneFixture(double gravity = 0.0, DroneSpec spec = {}) : world(Physics(gravity)) {
    if (!spec.initial_position_m) spec.initial_position_m = std::array<double, 3>{0, 0, 2};
    drone = std::make_unique<DroneBody>(spec, world.bullet());
  }
  static PhysicsSpec Physics(double g) {
    PhysicsSpec p;
    p.gravity_m_s2 = g;
    return p;
  }
  World world;
  std::unique_ptr<DroneBody> drone;
};

TEST(Drone, TotalMassAndInertiaAreThePapers) {
  DroneFixture f;
  btMultiBody* mb = f.drone->multibody();
  const double mass = mb->getBaseMass() + mb->getLinkMass(0) + mb->getLinkMass(1);
  EXPECT_NEAR(mass, 0.898, 0.898 * test::kRoundOff);
  // All frames coincide at zero servo angles and every COM is at the origin, so the vehicle's
  // inertia is the plain sum of the three diagonal inertias.
  const Vec3 J =
      FromBt(mb->getBaseInertia()) + FromBt(mb->getLinkInertia(0)) + FromBt(mb->getLinkInertia(1));
  EXPECT_NEAR(J.x(), 3.65e-3, 1e-15);
  EXPECT_NEAR(J.y(), 5.08e-3, 1e-15);
  EXPECT_NEAR(J.z(), 6.61e-3, 1e-15);
  // Every body physical.
  const MassSplit& s = f.drone->mass_split();
  for (const Vec3& j : {s.base_inertia_kg_m2, s.inner_inertia_kg_m2, s.cage_inertia_kg_m2}) {
    EXPECT_GT(j.minCoeff(), 0.0);
    EXPECT_GE(j.x() + j.y(), j.z());
    EXPECT_GE(j.y() + j.z(), j.x());
    EXPECT_GE(j.x() + j.z(), j.y());
  }
}

TEST(Drone, ComStaysAtCageCentreAndKinematicsMatchBullet) {
  DroneFixture f;
  btMultiBody* mb = f.drone->multibody();
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const double a = (rng.Uniform() * 2 - 1) * kPi, b = (rng.Uniform() * 2 - 1) * kPi;
    mb->setJointPos(0, a);
    mb->setJointPos(1, b);
    const Vec3 base = FromBt(mb->getBasePos());
    Vec3 com = mb->getBaseMass() * base;
    for (int l = 0; l < 2; ++l)
      com += mb->getLinkMass(l) * FromBt(mb->localPosToWorld(l, btVector3(0, 0, 0)));
    com /= 0.898;
    EXPECT_LT((com - base).norm(), 1e-12);
    // R_WC = R_WB Ry(α) Rx(β), against Bullet's own link frame.
    const Mat3 R_WC = f.drone->State().R_WC();
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k);
      EXPECT_LT((FromBt(mb->localDirToWorld(1, ToBt(e))) - R_WC * e).norm(), 1e-12);
    }
  }
}

TEST(Drone, ServoReactionIsEqualAndOppositeOnFuselage) {
  DroneFixture f;  // zero g, floating
  const double tau = 0.01, dt = f.world.dt_s();
  const int steps = 200;
  for (int k = 0; k < steps; ++k) {
    f.drone->AddServoTorques(tau, 0.0);
    f.world.Step();
  }
  const Vec3 H = f.drone->AngularMomentum_W();
  const Vec3 H_base = f.drone->BaseAngularMomentum_W();
  // No external torque: the total stays zero to round-off of 200 steps.
  EXPECT_LT(H.norm(), 1e-12);
  // The rings gained +τ t about y; the fuselage −τ t. Relative 1e-9: the rotation stays about y,
  // so the only error is Bullet's integration round-off.
  EXPECT_NEAR(H_base.y(), -tau * steps * dt, 1e-9 * tau * steps * dt);
  EXPECT_LT(f.drone->State().w_B.y(), 0.0);
  EXPECT_GT(f.drone->State().alpha_rate_rad_s, 0.0);
}

// The cage's mobility, computed in closed form from the three bodies and the two servo joints,
// against Bullet's Featherstone step: a wrench on the cage for one step changes the cage's
// velocity and angular velocity by dt times the mobility. Random servo angles and fuselage
// attitude, the bodies at rest (no gyroscopic terms). Both computations are exact; what is left
// is that the step's end reads the joint rates in frames that turned by ω dt over the step
// (1e-5 rad here), so the angular figure agrees to that order (1e-4 relative) and the linear
// one, which no rotation touches, to round-off.
TEST(Drone, CageMobilityMatchesBulletsStep) {
  for (const bool fixed : {false, true}) {
    Rng rng(fixed ? 11 : 7);
    for (int i = 0; i < 20; ++i) {
      DroneSpec spec;
      spec.fixed_base = fixed;
      DroneFixture f(0.0, spec);
      btMultiBody* mb = f.drone->multibody();
      mb->setJointPos(0, (rng.Uniform() * 2 - 1) * 2.0);
      mb->setJointPos(1, (rng.Uniform() * 2 - 1) * 2.0);
      const Quat q = Quat(Eigen::AngleAxisd(rng.Uniform() * kPi, Vec3(1, 2, 3).normalized()));
      mb->setWorldToBaseRot(ToBt(q.conjugate()));
      const DroneState s0 = f.drone->State();
      const Mobility m = f.drone->CageMobility(s0);
      const Vec3 force(0.3, -0.2, 0.5), torque(0.01, 0.02, -0.015);
      f.drone->AddCageWrench_W(force, torque);
      f.world.Step();
      const DroneState s1 = f.drone->State();
      const double dt = f.world.dt_s();
      const Vec3 dw = s1.w_cage_W() - s0.w_cage_W();
      const Vec3 dv = s1.v_W - s0.v_W;
      const Vec3 dw_expected = dt * m.inv_inertia_W * torque;
      EXPECT_LT((dw - dw_expected).norm(), 1e-4 * dw_expected.norm()) << "fixed " << fixed;
      const Vec3 dv_expected = dt * m.inv_mass_1_kg * force;
      EXPECT_LT((dv - dv_expected).norm(), 1e-9 * force.norm() * dt) << "fixed " << fixed;
    }
  }
}

TEST(Drone, ThrustAndTorqueSigns) {
  RotorSpec rs;
  RotorSet rotors(rs, 0.115);
  // Climb: thrust above weight at the rotor positions accelerates upward.
  {
    DroneFixture f(9.81);
    for (int k = 0; k < 100; ++k) {
      for (int i = 0; i < 4; ++i) f.drone->AddForceAtPoint_B(Vec3(0, 0, 3.0), rotors.position_B(i));
      f.world.Step();
    }
    const double a = (4 * 3.0 - 0.898 * 9.81) / 0.898;
    EXPECT_NEAR(f.drone->State().v_W.z(), a * 0.1, 1e-9);
  }
  // In the z-up frame (x forward, y left) positive roll lifts the left side and positive pitch
  // lowers the nose: more thrust on the left rotors (2, 3) rolls positive, more on the rear
  // rotors (3, 4) pitches positive.
  for (const auto& [left_or_front, axis] :
       {std::pair{std::array{0, 1, 1, 0}, 0}, std::pair{std::array{0, 0, 1, 1}, 1}}) {
    DroneFixture f;
    for (int k = 0; k < 50; ++k) {
      for (int i = 0; i < 4; ++i) {
        f.drone->AddForceAtPoint_B(Vec3(0, 0, left_or_front[i] ? 0.1 : 0.0), rotors.position_B(i));
      }
      f.world.Step();
    }
    EXPECT_GT(f.drone->State().w_B[axis], 0.0);
  }
}

}  // namespace
}  // namespace zerog
