// The ducted-fan drone as a Bullet multibody (Featherstone):
//   base   B  fuselage, ducts, motors, battery, electronics (floating, or clamped on a stand)
//   link 0 I  inner carbon ring, revolute about the fuselage's y axis (servo 1, angle α)
//   link 1 C  outer carbon ring + resin cage, revolute about the inner ring's x axis (servo 2, β)
// so R_WC = R_WB · Ry(α) · Rx(β). All three centres of mass sit at the cage centre for every
// servo angle (the paper's balanced design), which is also the origin of every frame.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mobility.hpp"
#include "core/rotation.hpp"
#include "core/settings.hpp"
#include "robot/rotors.hpp"
#include "robot/servo.hpp"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyLinkCollider;
class btCollisionShape;

namespace zerog {

// Mass and geometry. The totals are the paper's (Tables I–II); the split between the bodies is
// zerog's estimate for the materials the paper names: the rings are thin carbon hoops in the
// body x–y plane at zero servo angles (I = m r²/2 about a diameter, m r² about the axis), the
// resin cage a thin spherical lattice (I = 2/3 m r² about every axis). The fuselage gets the
// rest of the mass and of the inertia; it must come out physical (positive, triangle inequality).
struct AirframeSpec {
  double mass_kg{0.898};                                           // whole vehicle (Table I)
  std::array<double, 3> inertia_kg_m2{3.65e-3, 5.08e-3, 6.61e-3};  // whole vehicle, at α = β = 0
  double arm_length_m{0.115};  // l: centre to rotor axis (Table II)
  double duct_radius_m{0.03};
  double duct_height_m{0.05};
  double inner_ring_mass_kg{0.030};
  double inner_ring_radius_m{0.150};
  double outer_ring_mass_kg{0.030};
  double outer_ring_radius_m{0.170};
  double cage_mass_kg{0.060};
  double cage_radius_m{0.180};  // also the collision sphere of the cage
};

// A grasp fixture bolted to the cage: a handle bar on a stem. Its frame F, given in the cage
// frame, has x pointing outward (the side a gripper comes from) and z along the bar; the bar's
// centre is at position_m. The stem runs from the cage sphere to the bar along −x_F. Its mass
// (tens of grams) is taken as part of the cage's.
struct FixtureSpec {
  bool enabled{false};
  std::array<double, 3> position_m{0.235, 0.0, 0.0};
  std::array<double, 3> attitude_deg{0.0, 0.0, 0.0};  // roll, pitch, yaw of F in C (ZYX)
  double radius_m{0.010};
  double length_m{0.100};
  double stem_radius_m{0.008};
};

struct DroneSpec {
  AirframeSpec airframe;
  FixtureSpec fixture;
  RotorSpec rotor;
  ServoSpec servo1;        // inner ring about the fuselage y axis
  ServoSpec servo2;        // outer ring + cage about the inner ring x axis
  bool fixed_base{false};  // clamped to the world (thrust stand)
  // Initial cage centre; unset: resting on the floor, cage touching it.
  std::optional<std::array<double, 3>> initial_position_m;
  double initial_yaw_deg{0.0};
};

struct MassSplit {
  double base_mass_kg, inner_mass_kg, cage_mass_kg;
  Vec3 base_inertia_kg_m2, inner_inertia_kg_m2, cage_inertia_kg_m2;  // principal, own frames
};

// The split of AirframeSpec; `error` says why it is not physical (empty when it is).
MassSplit SplitMass(const AirframeSpec& a, std::string* error = nullptr);

template <class A>
void Visit(A& a, AirframeSpec& s) {
  a.Field("mass_kg", s.mass_kg, Check::Positive());
  a.Field("inertia_kg_m2", s.inertia_kg_m2, Check::Positive());
  a.Field("arm_length_m", s.arm_length_m, Check::Positive());
  a.Field("duct_radius_m", s.duct_radius_m, Check::Positive());
  a.Field("duct_height_m", s.duct_height_m, Check::Positive());
  a.Field("inner_ring_mass_kg", s.inner_ring_mass_kg, Check::Positive());
  a.Field("inner_ring_radius_m", s.inner_ring_radius_m, Check::Positive());
  a.Field("outer_ring_mass_kg", s.outer_ring_mass_kg, Check::Positive());
  a.Field("outer_ring_radius_m", s.outer_ring_radius_m, Check::Positive());
  a.Field("cage_mass_kg", s.cage_mass_kg, Check::Positive());
  a.Field("cage_radius_m", s.cage_radius_m, Check::Positive());
  const auto& J = s.inertia_kg_m2;
  a.Require(J[0] + J[1] >= J[2] && J[1] + J[2] >= J[0] && J[0] + J[2] >= J[1], "inertia_kg_m2",
            "principal moments violate the triangle inequality (not a rigid body)");
  a.Require(
      s.inner_ring_radius_m < s.outer_ring_radius_m && s.outer_ring_radius_m <= s.cage_radius_m,
      "outer_ring_radius_m", "rings must nest: inner < outer <= cage radius");
  a.Require(s.arm_length_m + s.duct_radius_m < s.inner_ring_radius_m, "arm_length_m",
            "ducts must fit inside the inner ring (arm_length_m + duct_radius_m < inner radius)");
  std::string why;
  SplitMass(s, &why);
  a.Require(why.empty(), "mass_kg", why);
}

template <class A>
void Visit(A& a, FixtureSpec& s) {
  a.Field("enabled", s.enabled);
  a.Field("position_m", s.position_m, Check::Range(-2, 2));
  a.Field("attitude_deg", s.attitude_deg, Check::Range(-360, 360));
  a.Field("radius_m", s.radius_m, Check::Positive());
  a.Field("length_m", s.length_m, Check::Positive());
  a.Field("stem_radius_m", s.stem_radius_m, Check::Positive());
}

template <class A>
void Visit(A& a, DroneSpec& s) {
  a.Section("airframe", s.airframe);
  a.Section("fixture", s.fixture);
  a.Section("rotor", s.rotor);
  a.Section("servo1", s.servo1);
  a.Section("servo2", s.servo2);
  a.Field("fixed_base", s.fixed_base);
  a.Field("initial_position_m", s.initial_position_m);
  a.Field("initial_yaw_deg", s.initial_yaw_deg, Check::Range(-360, 360));
}

// Kinematic state of the drone, read from the multibody.
struct DroneState {
  Vec3 p_W;          // cage centre = vehicle COM = fuselage origin, m
  Mat3 R_WB;         // fuselage attitude
  Vec3 v_W;          // m/s
  Vec3 w_W;          // fuselage angular velocity, world frame, rad/s
  Vec3 w_B;          // fuselage angular velocity, body frame, rad/s
  double alpha_rad;  // servo 1 (inner ring about B's y)
  double beta_rad;   // servo 2 (outer ring about I's x)
  double alpha_rate_rad_s;
  double beta_rate_rad_s;
  Mat3 R_WC() const { return R_WB * RotY(alpha_rad) * RotX(beta_rad); }
  Vec3 w_cage_W() const;  // cage angular velocity, world frame
};

// The rings' frames and the cage's rate in a state, each built once: R_WC() and w_cage_W()
// build Ry(α) and Rx(β) again on every call, and a trial step wants them about ten times. The
// same expressions in the same order, so the same values to the bit.
struct RingFrames {
  explicit RingFrames(const DroneState& s);
  Mat3 R_WI;      // inner ring
  Mat3 R_WC;      // cage, = s.R_WC()
  Vec3 w_cage_W;  // cage angular velocity, world frame, rad/s, = s.w_cage_W()
};

class DroneBody {
 public:
  DroneBody(const DroneSpec& spec, btMultiBodyDynamicsWorld* world);
  ~DroneBody();
  DroneBody(const DroneBody&) = delete;
  DroneBody& operator=(const DroneBody&) = delete;

  DroneState State() const;
  // Forces for the next physics step (cleared by Bullet after it).
  void AddForceAtPoint_B(const Vec3& f_B, const Vec3& point_B);  // at a point of the fuselage
  void AddTorque_B(const Vec3& tau_B);
  // The same with the world-frame vectors in hand (a caller that holds the state's R_WB need
  // not have the multibody build it again for every rotor).
  void AddBaseForce_W(const Vec3& f_W);
  void AddBaseTorque_W(const Vec3& tau_W);
  void AddServoTorques(double tau1_Nm, double tau2_Nm);
  // An external wrench on the cage (world frame; torque about the cage centre).
  void AddCageWrench_W(const Vec3& force_W, const Vec3& torque_W);

  // Total angular momentum of the three bodies about the common COM, world frame, N·m·s.
  Vec3 AngularMomentum_W() const;
  // Angular momentum of the fuselage alone, world frame.
  Vec3 BaseAngularMomentum_W() const;
  // Kinetic energy of the three bodies in state s (translation of the common COM plus each
  // body's spin), J.
  double KineticEnergy_J(const DroneState& s) const;
  double KineticEnergy_J(const DroneState& s, const RingFrames& f) const;  // f = RingFrames(s)
  // The cage's mobility about its centre in state s: how it answers a wrench on it through the
  // whole vehicle (the fuselage and both rings, joined by the servo joints, which are free on
  // a contact's time scale). The centres of mass coincide, so translation (the whole mass) and
  // rotation decouple; a clamped fuselage leaves the two servo angles only.
  Mobility CageMobility(const DroneState& s) const;

  const MassSplit& mass_split() const { return split_; }
  btMultiBody* multibody() { return mb_.get(); }
  double total_mass_kg() const { return spec_.airframe.mass_kg; }

 private:
  DroneSpec spec_;
  MassSplit split_;
  btMultiBodyDynamicsWorld* world_;
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
};

}  // namespace zerog
