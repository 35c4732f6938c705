// The virtual free body the drone's cage emulates (docs/design.md §4): a rigid body of mass m and
// principal inertia J (principal axes = the cage's axes, centre of mass = the cage centre) in
// zero g, driven only by the contact wrench:
//   m dv/dt = F_W          J dω/dt + ω × J ω = τ_C        (ω = w_C, body frame)
// Integrated with classical Runge–Kutta 4 on (p, v, q, ω), the quaternion renormalised after
// each step: fourth order in dt for pose and rates, energy and angular momentum conserved to
// O(dt⁴) per unit time (tests/robot/free_body_test.cpp measures both).
#pragma once

#include <array>

#include "core/mobility.hpp"
#include "core/rotation.hpp"
#include "core/settings.hpp"

namespace zerog {

struct TargetSpec {
  double mass_kg{0.898};                                           // the emulated body
  std::array<double, 3> inertia_kg_m2{3.65e-3, 5.08e-3, 6.61e-3};  // principal, cage axes
  std::array<double, 3> position_m{0.0, 0.0, 1.0};                 // initial cage centre, world
  std::array<double, 3> attitude_deg{0.0, 0.0, 0.0};               // initial roll, pitch, yaw
  std::array<double, 3> velocity_m_s{0.0, 0.0, 0.0};               // initial, world frame
  std::array<double, 3> angular_velocity_deg_s{0.0, 0.0, 0.0};     // initial, body frame
};

template <class A>
void Visit(A& a, TargetSpec& s) {
  a.Field("mass_kg", s.mass_kg, Check::Positive());
  a.Field("inertia_kg_m2", s.inertia_kg_m2, Check::Positive());
  a.Field("position_m", s.position_m);
  a.Field("attitude_deg", s.attitude_deg, Check::Range(-360, 360));
  a.Field("velocity_m_s", s.velocity_m_s, Check::Range(-10, 10));
  a.Field("angular_velocity_deg_s", s.angular_velocity_deg_s, Check::Range(-3600, 3600));
  const auto& J = s.inertia_kg_m2;
  a.Require(J[0] + J[1] >= J[2] && J[1] + J[2] >= J[0] && J[0] + J[2] >= J[1], "inertia_kg_m2",
            "principal moments violate the triangle inequality (not a rigid body)");
}

struct FreeBodyState {
  Vec3 p_W{Vec3::Zero()};
  Vec3 v_W{Vec3::Zero()};
  Quat q_WC{Quat::Identity()};
  Vec3 w_C{Vec3::Zero()};  // body-frame angular velocity
};

class FreeBody {
 public:
  FreeBody(double mass_kg, const Vec3& inertia_kg_m2, const FreeBodyState& initial);
  static FreeBody FromSpec(const TargetSpec& spec);

  // Advances dt_s with the wrench held constant over the step: force in the world frame,
  // torque in the body frame, about the centre of mass.
  void Step(double dt_s, const Vec3& force_W = Vec3::Zero(), const Vec3& torque_C = Vec3::Zero());
  // Changes the momenta at once by a linear impulse (N s) and an angular one about the centre
  // of mass (N m s), both in the world frame; the pose stays. With Step(dt) after it this is
  // the kick-then-drift (symplectic Euler) step for a wrench sampled once a step, which keeps
  // a stiff contact spring from gaining energy (sim/ideal.cpp); Step with the wrench held
  // instead moves the body by v dt + a dt²/2 and does not.
  void ApplyImpulse(const Vec3& linear_Ns_W, const Vec3& angular_Nms_W);

  const FreeBodyState& state() const { return x_; }
  // Puts the body in state `x` (a twin that follows another body's path).
  void set_state(const FreeBodyState& x) { x_ = x; }
  Vec3 a_W() const { return last_force_W_ / mass_kg_; }  // acceleration over the last step
  Vec3 w_W() const { return x_.q_WC * x_.w_C; }
  Vec3 AngularMomentum_W() const { return x_.q_WC * (J_.asDiagonal() * x_.w_C); }
  double KineticEnergy_J() const;
  double mass_kg() const { return mass_kg_; }
  const Vec3& inertia_kg_m2() const { return J_; }
  // How the body answers a wrench about its centre, world frame, in its present attitude.
  Mobility mobility() const {
    const Mat3 R_WC = x_.q_WC.toRotationMatrix();
    return {1.0 / mass_kg_, R_WC * J_.cwiseInverse().asDiagonal() * R_WC.transpose()};
  }

 private:
  double mass_kg_;
  Vec3 J_;
  FreeBodyState x_;
  Vec3 last_force_W_{Vec3::Zero()};
};

}  // namespace zerog
