// Contact pipeline (docs/design.md §6): FCL answers the geometric queries, a compliant law turns
// each contact into forces.
//
// Geometry is convex only (spheres, boxes, capsules, cylinders, and convex polytopes: the hulls
// of arm meshes): FCL's mesh–mesh penetration depth is not meaningful. Broadphase: every pair of
// shapes of different bodies and groups, in shape-index order, whose world AABBs overlap goes to
// the narrowphase, which gives point, normal and depth: the project's closed forms for the pairs
// a capture meets (sim/primitive_contact.hpp), FCL (libccd GJK/MPR) for the rest. A scene has a few
// dozen shapes, and only target–other pairs survive the groups: a pair loop over cached boxes costs
// less than refitting and rebalancing FCL's dynamic AABB tree every step (a third of a capture
// trial's time went there), and its order is fixed by construction.
//
// Contact law, per contact, with penetration δ ≥ 0 and its rate δ̇:
//   F_n = max(0, k δ + c s(δ) δ̇),  s(δ) = min(1, δ / δ_ramp)
// the Hunt–Crossley property — damping grows with penetration, so the force is continuous at
// touch-down and never pulls at separation — with k (N/m) and c (N·s/m) as the scene names them;
// and one of two friction models (contact.friction_model):
//   anchored     (default) elasto-plastic Coulomb: at touch-down each contact pins an anchor on
//                both bodies; the tangential force is a spring-damper on the anchors' tangential
//                separation s, F_t = −k s − c ṡ_t, capped at μ F_n (the anchor slides when it
//                would exceed the cap). It sticks for real, and it is as stable under explicit
//                stepping as the normal spring, so a grasp holds without creep or chatter.
//   regularized  F_t = −μ F_n tanh(|v_t| / v_slip) v̂_t, stateless. Its slope μ F_n / v_slip is
//                a stiff viscous damper: with a grip of a few newtons and v_slip = 1 mm/s it
//                makes the explicit step unstable for light bodies (dt μ F_n / (v_slip m) > 2),
//                so it only suits brief impacts.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/rotation.hpp"
#include "core/settings.hpp"

namespace fcl {
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace zerog {

enum class PrimitiveAnswer;

enum class FrictionModel { kAnchored, kRegularized };
inline const EnumNames<FrictionModel> kFrictionModelNames = {
    {"anchored", FrictionModel::kAnchored}, {"regularized", FrictionModel::kRegularized}};

struct ContactSpec {
  double stiffness_N_m{1e4};       // k
  double damping_Ns_m{20.0};       // c
  double friction{0.3};            // μ
  double damping_ramp_m{1e-3};     // δ_ramp
  double friction_slip_m_s{1e-3};  // v_slip (regularized model)
  FrictionModel friction_model{FrictionModel::kAnchored};
};

template <class A>
void Visit(A& a, ContactSpec& s) {
  a.Field("stiffness_N_m", s.stiffness_N_m, Check::Positive());
  a.Field("damping_Ns_m", s.damping_Ns_m, Check::NonNegative());
  a.Field("friction", s.friction, Check::NonNegative());
  a.Field("damping_ramp_m", s.damping_ramp_m, Check::Positive());
  a.Field("friction_slip_m_s", s.friction_slip_m_s, Check::Positive());
  a.Enum("friction_model", s.friction_model, kFrictionModelNames);
}

struct ContactPoint {
  int body_a{-1}, body_b{-1};    // body ids as given to ContactWorld::Add*
  int shape_a{-1}, shape_b{-1};  // shape indices (Add* return values) of the two bodies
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
  // Cylinder and capsule axes are the shape's z axis.
  int AddCylinder(int body, double radius_m, double length_m, const Vec3& p_body = Vec3::Zero(),
                  const Quat& q_body = Quat::Identity());
  // A convex polytope (a mesh's hull, arm/mesh_geometry.hpp): vertices in the shape's frame and
  // faces in FCL's encoding (per face its vertex count, then its indices, counter-clockwise seen
  // from outside). The arrays are shared, not copied: a cached hull serves every trial.
  int AddConvex(int body, std::shared_ptr<const std::vector<Vec3>> vertices, int face_count,
                std::shared_ptr<const std::vector<int>> faces, const Vec3& p_body = Vec3::Zero(),
                const Quat& q_body = Quat::Identity());
  // A cylinder that is a slice of a longer one: its ends at −length/2 (lo) and +length/2 (hi)
  // along its axis continue into the next slice (sim/primitive_contact.hpp, BoxBarSliceContact).
  void SetOpenEnds(int shape, bool open_lo, bool open_hi);
  // Bodies of the same group never touch each other (the links of one arm; a cage and the
  // fixture bolted to it). By default every body is its own group.
  void SetGroup(int body, int group);

  // Moves every shape of `body` with the body's pose (placed on the shapes by the next query).
  void SetBodyPose(int body, const Vec3& p_W, const Quat& q_W);
  void SetBodyPose(int body, const Eigen::Isometry3d& X_W_body);  // as given: no quaternion

  // All contacts between shapes of different bodies.
  const std::vector<ContactPoint>& Collide();
  // What a shape is, for drawing it: kind, size (sphere: (r, 0, 0); box: half extents; capsule
  // and cylinder: (r, length, 0), axis along the shape's z; convex: zero, with its vertices and
  // faces as AddConvex took them) and its pose in its body's frame.
  struct ShapeInfo {
    enum class Kind { kSphere, kBox, kCapsule, kCylinder, kConvex };
    int body;
    Kind kind;
    Vec3 size;
    Eigen::Isometry3d X_body_shape;
    std::shared_ptr<const std::vector<Vec3>> vertices{};
    std::shared_ptr<const std::vector<int>> faces{};
  };
  std::vector<ShapeInfo> Shapes() const;
  int shape_count() const { return static_cast<int>(shapes_.size()); }
  // Radius about the body's origin of a sphere holding all its shapes (0 for no shapes).
  double BoundingRadius(int body) const;
  // Smallest distance between two bodies and the nearest points; ≤ 0 when they touch or overlap
  // (no penetration depth here: Collide() gives depths).
  double Distance(int body_a, int body_b, Vec3* point_a = nullptr, Vec3* point_b = nullptr) const;
  // For a query that only asks whether two bodies come within threshold_m: their distance where
  // it is at most threshold_m, else some value above it. A pair that cannot be that near (by the
  // gap of the world boxes, or the closed forms' bound) is not asked of FCL.
  double DistanceAtMost(int body_a, int body_b, double threshold_m) const;

 private:
  struct Shape;
  struct Query;
  int Add(int body, std::unique_ptr<Shape> shape);
  int GroupOf(int body) const;
  // The closed-form answer for a box against a cylinder or a capsule (sim/primitive_contact.hpp):
  // the contact (distance_m null) or the distance; kUndecided for other pairs and for the
  // configurations the closed forms leave to FCL, with *distance_m then a lower bound (−∞ for
  // other pairs).
  PrimitiveAnswer ClosedForm(const Shape* s1, const Shape* s2, ContactPoint* contact,
                             double* distance_m) const;
  std::vector<int> group_;  // by body id; -1: the body's own
  std::vector<std::unique_ptr<Shape>> shapes_;
  std::vector<std::vector<Shape*>> by_body_;  // shapes of each body id
  std::vector<ContactPoint> contacts_;        // reserved: no allocation while a capture is held
  std::vector<std::pair<const Shape*, const Shape*>> pairs_;  // Collide's candidates
  // pairs_ grouped by body pair: [begin, end) of bodies a and b; each body's bounding sphere.
  struct BodyPair {
    int a, b;
    std::size_t begin, end;
  };
  std::vector<BodyPair> body_pairs_;
  struct BodyBound {
    Vec3 centre_body{Vec3::Zero()};
    double radius_m{0.0};
    mutable Vec3 centre_W{Vec3::Zero()};
    mutable bool shape_centres_stale{true};  // its shapes' bound_centre_W not yet at its pose
  };
  std::vector<BodyBound> body_bound_;
  void ListPairs();
  // The poses SetBodyPose was given, placed by the next query: first each moved body's
  // bounding sphere (its centre in the world), then the spheres of the shapes of bodies that
  // come near another (PlaceShapeCentres), then, for the shapes a query reaches, the FCL
  // object's transform and box (PlaceObject).
  void PlaceCenters() const;
  void PlaceShapeCentres(int body) const;
  void PlaceObject(const Shape* s) const;
  void PlaceBody(int body) const;
  std::vector<Eigen::Isometry3d> pose_;
  mutable std::vector<char> stale_;
  mutable bool any_stale_{false};
  std::unique_ptr<Query> query_;
};

// The force on body b at one contact (equal and opposite on a), from the relative velocity of
// the two material points at the contact.
struct ContactForce {
  Vec3 force_on_b_W{Vec3::Zero()};
  double normal_N{0.0};
};
ContactForce ContactLaw(const ContactSpec& spec, const ContactPoint& c, const Vec3& v_a_W,
                        const Vec3& v_b_W);

// The relative velocity (of b against a) that the law's dampers see at contact c, integrated
// implicitly over the step dt: body a (the target) answers a force at the contact through its
// point mobility P_a (core/mobility.hpp), b is kinematic. The dampers D (c s(δ) along the
// normal; for the anchored friction also c across it) act on the velocity at the end of the
// step, v' = (1 + dt P_a D)⁻¹ v, which is stable for any mobility. The explicit law, which
// damps with the velocity at the start, overshoots once dt c nᵀP n nears 2: a light cage held
// between two pads, whose rotation about the servo axes carries 60 g at 0.2 m, rang at the
// step's Nyquist rate and spiked the contact force tenfold (docs/contact.md). For a heavy body
// (nᵀ P n → 0) this is the explicit law. The regularized friction's tangential velocity is
// passed through unchanged.
Vec3 ImplicitDampingVelocity(const ContactSpec& spec, const ContactPoint& c, const Vec3& v_rel_W,
                             const Mat3& P_a, double dt_s);

// The anchors of the anchored friction model: one per contact, kept from step to step while the
// contact lasts. A contact is known by its pair of bodies and its rank among that pair's points.
class FrictionAnchors {
 public:
  FrictionAnchors() { anchors_.reserve(64); }  // a held grasp's points: no allocation
  // The force on body b at contact c (rank `rank` of its pair), for bodies at poses X_a, X_b
  // whose material points at the contact move with v_a, v_b. Creates, keeps or slides the
  // anchor; a contact without normal force lets go of it. `rank` tells apart the points of one
  // pair of shapes (in the order FCL gives them).
  ContactForce Force(const ContactSpec& spec, const ContactPoint& c, int rank,
                     const Eigen::Isometry3d& X_Wa, const Eigen::Isometry3d& X_Wb,
                     const Vec3& v_a_W, const Vec3& v_b_W);
  // Drops the anchors of contacts not seen since the last call (separated pairs).
  void EndStep();
  std::size_t size() const { return anchors_.size(); }

 private:
  struct Anchor {
    int shape_a, shape_b, rank;
    Vec3 p_a;  // material point on a, in a's frame
    Vec3 p_b;  // material point on b, in b's frame
    bool seen;
  };
  std::vector<Anchor> anchors_;
};

// FCL builds function-local tables on its first queries of each shape pair: one query of each
// kind, once per process (later calls return at once), before threads or forked workers query.
void WarmUpContactQueries();

}  // namespace zerog
