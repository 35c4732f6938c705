// Contact pipeline (DESIGN §6): FCL answers the geometric queries, a compliant law turns each
// contact into forces.
//
// Geometry is convex primitives only (spheres, boxes, capsules, cylinders): FCL's mesh–mesh
// penetration depth is not meaningful. Objects live in one FCL dynamic AABB tree
// (broadphase); pairs of objects of different bodies whose boxes overlap go to the narrowphase
// (libccd GJK/EPA, or FCL's closed forms for sphere pairs), which gives point, normal and depth.
//
// Contact law, per contact, with penetration δ ≥ 0 and its rate δ̇:
//   F_n = max(0, k δ + c s(δ) δ̇),  s(δ) = min(1, δ / δ_ramp)
// the Hunt–Crossley property — damping grows with penetration, so the force is continuous at
// touch-down and never pulls at separation — with k (N/m) and c (N·s/m) as the scene names them;
// regularised Coulomb friction F_t = −μ F_n tanh(|v_t| / v_slip) v̂_t.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "robot/rotation.hpp"
#include "robot/settings.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
template <typename S>
class DynamicAABBTreeCollisionManager;
}  // namespace fcl

namespace zerog {

struct ContactSpec {
  double stiffness_N_m{1e4};       // k
  double damping_Ns_m{20.0};       // c
  double friction{0.3};            // μ
  double damping_ramp_m{1e-3};     // δ_ramp
  double friction_slip_m_s{1e-3};  // v_slip
};

template <class A>
void Visit(A& a, ContactSpec& s) {
  a.Field("stiffness_N_m", s.stiffness_N_m, Check::Positive());
  a.Field("damping_Ns_m", s.damping_Ns_m, Check::NonNegative());
  a.Field("friction", s.friction, Check::NonNegative());
  a.Field("damping_ramp_m", s.damping_ramp_m, Check::Positive());
  a.Field("friction_slip_m_s", s.friction_slip_m_s, Check::Positive());
}

struct ContactPoint {
  int body_a{-1}, body_b{-1};  // body ids as given to ContactWorld::Add*
  Vec3 point_W{Vec3::Zero()};
  Vec3 normal_W{Vec3::UnitX()};  // unit, from a into b
  double depth_m{0.0};
};

class ContactWorld {
 public:
  ContactWorld();
  ~ContactWorld();
  ContactWorld(const ContactWorld&) = delete;
  ContactWorld& operator=(const ContactWorld&) = delete;

  // Shapes of a body, placed at a fixed pose in the body's frame. Returns the shape's index.
  int AddSphere(int body, double radius_m, const Vec3& p_body = Vec3::Zero());
  int AddBox(int body, const Vec3& half_extents_m, const Vec3& p_body = Vec3::Zero(),
             const Quat& q_body = Quat::Identity());
  int AddCapsule(int body, double radius_m, double length_m, const Vec3& p_body = Vec3::Zero(),
                 const Quat& q_body = Quat::Identity());

  // Moves every shape of `body` with the body's pose.
  void SetBodyPose(int body, const Vec3& p_W, const Quat& q_W);

  // All contacts between shapes of different bodies.
  const std::vector<ContactPoint>& Collide();
  // Smallest distance between two bodies (negative: penetration depth), and the nearest points.
  double Distance(int body_a, int body_b, Vec3* point_a = nullptr, Vec3* point_b = nullptr) const;

 private:
  struct Shape;
  int Add(int body, std::unique_ptr<Shape> shape);
  std::vector<std::unique_ptr<Shape>> shapes_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManager<double>> manager_;
  std::vector<ContactPoint> contacts_;
  bool dirty_{true};
};

// The force on body b at one contact (equal and opposite on a), from the relative velocity of
// the two material points at the contact.
struct ContactForce {
  Vec3 force_on_b_W{Vec3::Zero()};
  double normal_N{0.0};
};
ContactForce ContactLaw(const ContactSpec& spec, const ContactPoint& c, const Vec3& v_a_W,
                        const Vec3& v_b_W);

}  // namespace zerog
