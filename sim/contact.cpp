#include "sim/contact.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "sim/primitive_contact.hpp"

namespace zerog {

struct ContactWorld::Shape {
  int body;
  int index;
  // What the closed forms (sim/primitive_contact.hpp) need: a box's half extents, a sphere's
  // radius, a cylinder's or capsule's radius and half length (axis along the shape's z).
  ShapeInfo::Kind kind{ShapeInfo::Kind::kSphere};
  Vec3 half{Vec3::Zero()};
  double radius_m{0.0}, half_length_m{0.0};
  bool open_lo{false}, open_hi{false};  // a cylinder slice's ends that continue (SetOpenEnds)
  Eigen::Isometry3d X_body_shape;
  std::unique_ptr<fcl::CollisionObject<double>> object;
  // The sphere about the shape's local box that FCL bounds it with (centre in the body frame,
  // radius), its centre in the world as last placed, and whether `object` still has an older
  // pose than that.
  Vec3 bound_centre_body{Vec3::Zero()};
  double bound_radius_m{0.0};
  mutable Vec3 bound_centre_W{Vec3::Zero()};
  mutable bool object_stale{false};
  std::shared_ptr<const std::vector<Vec3>> vertices;  // a convex shape's, for Shapes()
  std::shared_ptr<const std::vector<int>> faces;
};

// The narrowphase's request and result, kept: a result's contact vector keeps its capacity.
struct ContactWorld::Query {
  fcl::CollisionRequest<double> request{4, true};
  fcl::CollisionResult<double> result;
};

ContactWorld::ContactWorld() : query_(std::make_unique<Query>()) { contacts_.reserve(64); }
ContactWorld::~ContactWorld() = default;

int ContactWorld::Add(int body, std::unique_ptr<Shape> shape) {
  shape->body = body;
  shape->index = static_cast<int>(shapes_.size());
  shape->object->setUserData(shape.get());
  shape->object->computeAABB();
  const auto& g = shape->object->collisionGeometry();
  shape->bound_centre_body = shape->X_body_shape * g->aabb_center;
  shape->bound_radius_m = g->aabb_radius;
  if (body >= static_cast<int>(by_body_.size())) {
    by_body_.resize(body + 1);
    pose_.resize(body + 1, Eigen::Isometry3d::Identity());  // here, not in the step
    stale_.resize(body + 1, 0);
  }
  by_body_[body].push_back(shape.get());
  shapes_.push_back(std::move(shape));
  ListPairs();
  return static_cast<int>(shapes_.size()) - 1;
}

int ContactWorld::AddSphere(int body, double r, const Vec3& p) {
  auto s = std::make_unique<Shape>();
  s->X_body_shape = Isometry(p, Quat::Identity());
  s->radius_m = r;
  s->object =
      std::make_unique<fcl::CollisionObject<double>>(std::make_shared<fcl::Sphere<double>>(r));
  return Add(body, std::move(s));
}

int ContactWorld::AddBox(int body, const Vec3& half, const Vec3& p, const Quat& q) {
  auto s = std::make_unique<Shape>();
  s->X_body_shape = Isometry(p, q);
  s->kind = ShapeInfo::Kind::kBox;
  s->half = half;
  s->object = std::make_unique<fcl::CollisionObject<double>>(
      std::make_shared<fcl::Box<double>>(2 * half.x(), 2 * half.y(), 2 * half.z()));
  return Add(body, std::move(s));
}

int ContactWorld::AddCapsule(int body, double r, double length, const Vec3& p, const Quat& q) {
  auto s = std::make_unique<Shape>();
  s->X_body_shape = Isometry(p, q);
  s->kind = ShapeInfo::Kind::kCapsule;
  s->radius_m = r;
  s->half_length_m = 0.5 * length;
  s->object = std::make_unique<fcl::CollisionObject<double>>(
      std::make_shared<fcl::Capsule<double>>(r, length));
  return Add(body, std::move(s));
}

int ContactWorld::AddCylinder(int body, double r, double length, const Vec3& p, const Quat& q) {
  auto s = std::make_unique<Shape>();
  s->X_body_shape = Isometry(p, q);
  s->kind = ShapeInfo::Kind::kCylinder;
  s->radius_m = r;
  s->half_length_m = 0.5 * length;
  s->object = std::make_unique<fcl::CollisionObject<double>>(
      std::make_shared<fcl::Cylinder<double>>(r, length));
  return Add(body, std::move(s));
}

int ContactWorld::AddConvex(int body, std::shared_ptr<const std::vector<Vec3>> vertices,
                            int face_count, std::shared_ptr<const std::vector<int>> faces,
                            const Vec3& p, const Quat& q) {
  auto s = std::make_unique<Shape>();
  s->X_body_shape = Isometry(p, q);
  s->kind = ShapeInfo::Kind::kConvex;
  s->vertices = std::move(vertices);
  s->faces = std::move(faces);
  s->object = std::make_unique<fcl::CollisionObject<double>>(
      std::make_shared<fcl::Convex<double>>(s->vertices, face_count, s->faces));
  return Add(body, std::move(s));
}

std::vector<ContactWorld::ShapeInfo> ContactWorld::Shapes() const {
  std::vector<ShapeInfo> out;
  for (const auto& s : shapes_) {
    ShapeInfo info{s->body, ShapeInfo::Kind::kSphere, Vec3::Zero(), s->X_body_shape};
    const auto* g = s->object->collisionGeometry().get();
    if (const auto* sp = dynamic_cast<const fcl::Sphere<double>*>(g)) {
      info.size = Vec3(sp->radius, 0, 0);
    } else if (const auto* b = dynamic_cast<const fcl::Box<double>*>(g)) {
      info.kind = ShapeInfo::Kind::kBox;
      info.size = 0.5 * b->side;
    } else if (const auto* c = dynamic_cast<const fcl::Capsule<double>*>(g)) {
      info.kind = ShapeInfo::Kind::kCapsule;
      info.size = Vec3(c->radius, c->lz, 0);
    } else if (const auto* y = dynamic_cast<const fcl::Cylinder<double>*>(g)) {
      info.kind = ShapeInfo::Kind::kCylinder;
      info.size = Vec3(y->radius, y->lz, 0);
    } else if (s->vertices) {
      info.kind = ShapeInfo::Kind::kConvex;
      info.vertices = s->vertices;
      info.faces = s->faces;
    }
    out.push_back(info);
  }
  return out;
}

void ContactWorld::SetOpenEnds(int shape, bool open_lo, bool open_hi) {
  shapes_.at(static_cast<std::size_t>(shape))->open_lo = open_lo;
  shapes_.at(static_cast<std::size_t>(shape))->open_hi = open_hi;
}

void ContactWorld::SetGroup(int body, int group) {
  if (body >= static_cast<int>(group_.size())) group_.resize(body + 1, -1);
  group_[body] = group;
  ListPairs();
}

void ContactWorld::ListPairs() {
  // The pairs that may touch (different bodies and groups), in shape-index order: fixed once the
  // shapes and groups are set, so listed as they are (not in the step, which allocates nothing).
  pairs_.clear();
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const Shape* s1 = shapes_[i].get();
    const int g1 = GroupOf(s1->body);
    for (std::size_t j = i + 1; j < shapes_.size(); ++j) {
      const Shape* s2 = shapes_[j].get();
      if (s1->body != s2->body && g1 != GroupOf(s2->body)) pairs_.push_back({s1, s2});
    }
  }
  // Grouped by body pair (shape order kept within each), so that two bodies whose spheres are
  // apart skip all their shape pairs at once. Collide sorts what it finds, so the order in which
  // pairs are visited does not reach its answer.
  std::stable_sort(pairs_.begin(), pairs_.end(), [](const auto& x, const auto& y) {
    return std::pair(x.first->body, x.second->body) < std::pair(y.first->body, y.second->body);
  });
  body_pairs_.clear();
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const int a = pairs_[k].first->body, b = pairs_[k].second->body;
    if (body_pairs_.empty() || body_pairs_.back().a != a || body_pairs_.back().b != b) {
      body_pairs_.push_back({a, b, k, k});
    }
    body_pairs_.back().end = k + 1;
  }
  // Each body's sphere holds its shapes' spheres: about their mean centre, in the body frame.
  const std::size_t bodies = by_body_.size();
  body_bound_.assign(bodies, BodyBound{});
  for (std::size_t body = 0; body < bodies; ++body) {
    const auto& list = by_body_[body];
    if (list.empty()) continue;
    BodyBound& bb = body_bound_[body];
    for (const Shape* sh : list) bb.centre_body += sh->bound_centre_body;
    bb.centre_body /= static_cast<double>(list.size());
    for (const Shape* sh : list) {
      bb.radius_m = std::max(bb.radius_m,
                             (sh->bound_centre_body - bb.centre_body).norm() + sh->bound_radius_m);
    }
    bb.centre_W = pose_[body] * bb.centre_body;
    bb.shape_centres_stale = true;
  }
}

int ContactWorld::GroupOf(int body) const {
  const int g = body < static_cast<int>(group_.size()) ? group_[body] : -1;
  // Own groups sit below every explicit one so the two never collide by accident.
  return g >= 0 ? g : -1 - body;
}

void ContactWorld::SetBodyPose(int body, const Vec3& p_W, const Quat& q_W) {
  SetBodyPose(body, Isometry(p_W, q_W));
}

void ContactWorld::SetBodyPose(int body, const Eigen::Isometry3d& X_W_body) {
  if (body < 0 || body >= static_cast<int>(by_body_.size())) return;
  // Kept, and placed on the shapes when a query next needs them: a capture moves a dozen arm
  // bodies every step, and most steps ask nothing of them (the arm far from the target).
  pose_[body] = X_W_body;
  stale_[body] = 1;
  any_stale_ = true;
}

void ContactWorld::PlaceCenters() const {
  if (!any_stale_) return;
  for (std::size_t body = 0; body < stale_.size(); ++body) {
    if (!stale_[body]) continue;
    stale_[body] = 0;
    for (const Shape* s : by_body_[body]) s->object_stale = true;
    const BodyBound& b = body_bound_[body];
    b.centre_W = pose_[body] * b.centre_body;
    b.shape_centres_stale = true;
  }
  any_stale_ = false;
}

void ContactWorld::PlaceShapeCentres(int body) const {
  const BodyBound& b = body_bound_[static_cast<std::size_t>(body)];
  if (!b.shape_centres_stale) return;
  b.shape_centres_stale = false;
  const Eigen::Isometry3d& X = pose_[static_cast<std::size_t>(body)];
  for (const Shape* s : by_body_[static_cast<std::size_t>(body)]) {
    s->bound_centre_W = X * s->bound_centre_body;
  }
}

void ContactWorld::PlaceObject(const Shape* s) const {
  if (!s->object_stale) return;
  s->object_stale = false;
  s->object->setTransform(pose_[static_cast<std::size_t>(s->body)] * s->X_body_shape);
  s->object->computeAABB();  // the world box the broadphase tests
}

void ContactWorld::PlaceBody(int body) const {
  for (const Shape* s : by_body_[static_cast<std::size_t>(body)]) PlaceObject(s);
}

PrimitiveAnswer ContactWorld::ClosedForm(const Shape* s1, const Shape* s2, ContactPoint* contact,
                                         double* distance_m) const {
  using Kind = ShapeInfo::Kind;
  auto round = [](const Shape* s) {
    return s->kind == Kind::kCylinder || s->kind == Kind::kCapsule;
  };
  // Each case answers in a frame of its own (X_W_frame), with the normal from `from` into `into`.
  PrimitiveContact k;
  PrimitiveContact* out = contact ? &k : nullptr;
  PrimitiveAnswer a = PrimitiveAnswer::kUndecided;
  const Shape* from = s1;
  const Shape* into = s2;
  Eigen::Isometry3d X_W_frame = Eigen::Isometry3d::Identity();
  const bool sphere1 = s1->kind == Kind::kSphere, sphere2 = s2->kind == Kind::kSphere;
  if (sphere1 != sphere2 && s1->kind != Kind::kConvex && s2->kind != Kind::kConvex) {
    // A sphere against a box, a cylinder or a capsule, in the other shape's frame.
    into = sphere1 ? s1 : s2;
    from = sphere1 ? s2 : s1;
    X_W_frame = from->object->getTransform();
    const double r = into->radius_m;
    const Vec3 p = X_W_frame.inverse() * into->object->getTransform().translation();
    if (from->kind == Kind::kBox) {
      a = SphereBoxContact(from->half, p, r, out, distance_m);
    } else if (from->kind == Kind::kCylinder) {
      a = SphereCylinderContact(from->half_length_m, from->radius_m, p, r, out, distance_m);
    } else {
      a = SphereCapsuleContact(from->half_length_m, from->radius_m, p, r, out, distance_m);
    }
  } else if (round(s1) && round(s2)) {
    const Eigen::Isometry3d& X1 = s1->object->getTransform();
    const Eigen::Isometry3d& X2 = s2->object->getTransform();
    const bool capsules = s1->kind == Kind::kCapsule && s2->kind == Kind::kCapsule;
    a = RoundRoundContact(X1.translation(), X1.linear().col(2), s1->half_length_m, s1->radius_m,
                          s1->kind == Kind::kCapsule, X2.translation(), X2.linear().col(2),
                          s2->half_length_m, s2->radius_m, s2->kind == Kind::kCapsule, out,
                          distance_m);
    // A distance is exact for two capsules only; for a cylinder the capsules' is a lower bound.
    if (distance_m && !capsules) return PrimitiveAnswer::kUndecided;
  } else {
    const bool first_box = s1->kind == Kind::kBox;
    from = first_box ? s1 : s2;
    into = first_box ? s2 : s1;
    if (from->kind != Kind::kBox || !round(into)) {
      if (distance_m) *distance_m = -std::numeric_limits<double>::infinity();
      return PrimitiveAnswer::kUndecided;
    }
    X_W_frame = from->object->getTransform();
    const Eigen::Isometry3d& X_Wo = into->object->getTransform();
    const Mat3 R_bW = X_W_frame.linear().transpose();
    const Vec3 c = R_bW * (X_Wo.translation() - X_W_frame.translation());
    const Vec3 u = R_bW * X_Wo.linear().col(2);
    const double l = into->half_length_m, r = into->radius_m;
    const bool cylinder = into->kind == Kind::kCylinder;
    if (distance_m) {
      return cylinder ? BoxCylinderDistance(from->half, c, u, l, r, distance_m)
                      : BoxCapsuleDistance(from->half, c, u, l, r, distance_m);
    }
    a = cylinder ? BoxBarSliceContact(from->half, c, u, l, r, into->open_lo, into->open_hi, &k)
                 : BoxCapsuleContact(from->half, c, u, l, r, &k);
  }
  if (a == PrimitiveAnswer::kContact && contact) {
    contact->body_a = from->body;
    contact->body_b = into->body;
    contact->shape_a = from->index;
    contact->shape_b = into->index;
    contact->point_W = X_W_frame * k.point;
    contact->normal_W = X_W_frame.linear() * k.normal;
    contact->depth_m = k.depth_m;
  }
  return a;
}

const std::vector<ContactPoint>& ContactWorld::Collide() {
  PlaceCenters();
  contacts_.clear();
  // The narrowphase in a fixed order (lower shape index first): GJK/EPA are not exactly
  // symmetric, so the order must not depend on anything but the shapes.
  auto narrow = [&](const Shape* s1, const Shape* s2) {
    ContactPoint closed;
    switch (ClosedForm(s1, s2, &closed, nullptr)) {
      case PrimitiveAnswer::kSeparated:
        return;
      case PrimitiveAnswer::kContact:
        if (closed.body_a > closed.body_b) {
          std::swap(closed.body_a, closed.body_b);
          std::swap(closed.shape_a, closed.shape_b);
          closed.normal_W = -closed.normal_W;
        }
        contacts_.push_back(closed);
        return;
      case PrimitiveAnswer::kUndecided:
        break;
    }
    fcl::CollisionObject<double>* o1 = s1->object.get();
    fcl::CollisionObject<double>* o2 = s2->object.get();
    fcl::CollisionResult<double>& result = query_->result;
    result.clear();
    fcl::collide(o1, o2, query_->request, result);
    for (std::size_t i = 0; i < result.numContacts(); ++i) {
      const fcl::Contact<double>& c = result.getContact(i);
      // The normal points from c.o1 to c.o2, and the broadphase may hand the pair over in
      // either order: orient by geometry, not by argument position.
      const bool swapped = c.o1 != o1->collisionGeometry().get();
      ContactPoint p;
      p.body_a = swapped ? s2->body : s1->body;
      p.body_b = swapped ? s1->body : s2->body;
      p.shape_a = swapped ? s2->index : s1->index;
      p.shape_b = swapped ? s1->index : s2->index;
      p.normal_W = c.normal.normalized();
      p.point_W = c.pos;
      p.depth_m = c.penetration_depth;
      // Canonical order (smaller body id first) so results do not depend on the tree.
      if (p.body_a > p.body_b) {
        std::swap(p.body_a, p.body_b);
        std::swap(p.shape_a, p.shape_b);
        p.normal_W = -p.normal_W;
      }
      contacts_.push_back(p);
    }
  };
  // A pair whose bounding spheres are apart cannot touch (FCL's boxes about the same spheres
  // would say so too, or the shapes' exact boxes inside them): only the others are placed.
  // Bodies first: a shape's sphere lies inside its body's, so bodies apart skip all their pairs.
  for (const BodyPair& bp : body_pairs_) {
    const BodyBound &ba = body_bound_[static_cast<std::size_t>(bp.a)],
                    &bb = body_bound_[static_cast<std::size_t>(bp.b)];
    const double body_reach = ba.radius_m + bb.radius_m;
    if ((ba.centre_W - bb.centre_W).squaredNorm() > body_reach * body_reach) continue;
    PlaceShapeCentres(bp.a);  // the shapes' spheres, only for bodies that come this near
    PlaceShapeCentres(bp.b);
    for (std::size_t k = bp.begin; k < bp.end; ++k) {
      const Shape* s1 = pairs_[k].first;
      const Shape* s2 = pairs_[k].second;
      const double reach = s1->bound_radius_m + s2->bound_radius_m;
      if ((s1->bound_centre_W - s2->bound_centre_W).squaredNorm() > reach * reach) continue;
      PlaceObject(s1);
      PlaceObject(s2);
      if (s1->object->getAABB().overlap(s2->object->getAABB())) narrow(s1, s2);
    }
  }
  std::sort(contacts_.begin(), contacts_.end(), [](const ContactPoint& x, const ContactPoint& y) {
    if (x.body_a != y.body_a) return x.body_a < y.body_a;
    if (x.body_b != y.body_b) return x.body_b < y.body_b;
    if (x.shape_a != y.shape_a) return x.shape_a < y.shape_a;
    if (x.shape_b != y.shape_b) return x.shape_b < y.shape_b;
    return std::lexicographical_compare(x.point_W.data(), x.point_W.data() + 3, y.point_W.data(),
                                        y.point_W.data() + 3);
  });
  return contacts_;
}

double ContactWorld::BoundingRadius(int body) const {
  double r = 0.0;
  for (const auto& s : shapes_) {
    if (s->body != body) continue;
    const auto& g = s->object->collisionGeometry();
    r = std::max(r, (s->X_body_shape * g->aabb_center).norm() + g->aabb_radius);
  }
  return r;
}

namespace {

// Unsigned: FCL 0.7's signed-distance EPA throws on shapes that exactly touch ("origin outside
// of the polytope") and leaks on that path; depths come from Collide().
fcl::DistanceResult<double> FclDistance(const fcl::CollisionObject<double>* a,
                                        const fcl::CollisionObject<double>* b) {
  fcl::DistanceRequest<double> request(true, false);
  fcl::DistanceResult<double> result;
  fcl::distance(a, b, request, result);
  return result;
}

}  // namespace

double ContactWorld::Distance(int body_a, int body_b, Vec3* pa, Vec3* pb) const {
  if (!pa && !pb) return DistanceAtMost(body_a, body_b, std::numeric_limits<double>::infinity());
  PlaceCenters();
  double best = std::numeric_limits<double>::infinity();
  const int bodies = static_cast<int>(by_body_.size());
  if (body_a < 0 || body_b < 0 || body_a >= bodies || body_b >= bodies) return best;
  PlaceBody(body_a);
  PlaceBody(body_b);
  // The nearest points are asked for (to name a pair at a stop): FCL's for every pair.
  for (const Shape* sa : by_body_[body_a]) {
    for (const Shape* sb : by_body_[body_b]) {
      const fcl::DistanceResult<double> result = FclDistance(sa->object.get(), sb->object.get());
      if (result.min_distance < best) {
        best = result.min_distance;
        if (pa) *pa = result.nearest_points[0];
        if (pb) *pb = result.nearest_points[1];
      }
    }
  }
  return best;
}

double ContactWorld::DistanceAtMost(int body_a, int body_b, double threshold_m) const {
  PlaceCenters();
  double best = std::numeric_limits<double>::infinity();
  const int bodies = static_cast<int>(by_body_.size());
  if (body_a < 0 || body_b < 0 || body_a >= bodies || body_b >= bodies) return best;
  PlaceBody(body_a);
  PlaceBody(body_b);
  // A pair is skipped with a lower bound above the threshold: if the answer is at most the
  // threshold it comes from a pair computed exactly, and no skipped pair is nearer. With no
  // threshold every pair is computed: the closed form where it decides, else FCL.
  for (const Shape* sa : by_body_[body_a]) {
    for (const Shape* sb : by_body_[body_b]) {
      const double boxes = sa->object->getAABB().distance(sb->object->getAABB());
      if (boxes > threshold_m) {
        best = std::min(best, boxes);
        continue;
      }
      double closed = 0.0;
      if (ClosedForm(sa, sb, nullptr, &closed) != PrimitiveAnswer::kUndecided ||
          closed > threshold_m) {
        best = std::min(best, closed);
        continue;
      }
      best = std::min(best, FclDistance(sa->object.get(), sb->object.get()).min_distance);
    }
  }
  return best;
}

ContactForce FrictionAnchors::Force(const ContactSpec& k, const ContactPoint& c, int rank,
                                    const Eigen::Isometry3d& X_Wa, const Eigen::Isometry3d& X_Wb,
                                    const Vec3& v_a, const Vec3& v_b) {
  ContactSpec normal_only = k;
  normal_only.friction = 0.0;
  ContactForce f = ContactLaw(normal_only, c, v_a, v_b);
  Anchor* anchor = nullptr;
  for (Anchor& x : anchors_) {
    if (x.shape_a == c.shape_a && x.shape_b == c.shape_b && x.rank == rank) anchor = &x;
  }
  if (f.normal_N <= 0.0 || k.friction <= 0.0) {
    if (anchor) anchor->seen = false;  // let go: dropped at EndStep unless seen again
    return f;
  }
  if (!anchor) {
    anchors_.push_back(
        {c.shape_a, c.shape_b, rank, X_Wa.inverse() * c.point_W, X_Wb.inverse() * c.point_W, true});
    anchor = &anchors_.back();
  }
  anchor->seen = true;
  const Vec3& n = c.normal_W;
  const Vec3 sep = X_Wb * anchor->p_b - X_Wa * anchor->p_a;  // of b's anchor from a's
  const Vec3 s = sep - n.dot(sep) * n;
  const Vec3 v_rel = v_b - v_a;
  const Vec3 v_t = v_rel - n.dot(v_rel) * n;
  Vec3 ft = -k.stiffness_N_m * s - k.damping_Ns_m * v_t;
  const double cap = k.friction * f.normal_N;
  if (ft.norm() > cap) {
    // Sliding: the force is the Coulomb cap, and b's anchor moves so that the spring alone
    // would give it.
    ft *= cap / ft.norm();
    const Vec3 s_new = -ft / k.stiffness_N_m;
    const Vec3 p_b_W = X_Wa * anchor->p_a + n.dot(sep) * n + s_new;
    anchor->p_b = X_Wb.inverse() * p_b_W;
  }
  f.force_on_b_W += ft;
  return f;
}

void FrictionAnchors::EndStep() {
  std::erase_if(anchors_, [](const Anchor& x) { return !x.seen; });
  for (Anchor& x : anchors_) x.seen = false;
}

ContactForce ContactLaw(const ContactSpec& k, const ContactPoint& c, const Vec3& v_a,
                        const Vec3& v_b) {
  ContactForce f;
  const Vec3 v_rel = v_b - v_a;                      // of b relative to a
  const double depth_rate = -v_rel.dot(c.normal_W);  // b moving into a deepens the contact
  const double ramp = std::min(1.0, c.depth_m / k.damping_ramp_m);
  f.normal_N = std::max(0.0, k.stiffness_N_m * c.depth_m + k.damping_Ns_m * ramp * depth_rate);
  const Vec3 v_t = v_rel - v_rel.dot(c.normal_W) * c.normal_W;
  const double speed_t = v_t.norm();
  Vec3 friction = Vec3::Zero();
  if (speed_t > 0.0) {
    friction = -k.friction * f.normal_N * std::tanh(speed_t / k.friction_slip_m_s) * v_t / speed_t;
  }
  f.force_on_b_W = f.normal_N * c.normal_W + friction;
  return f;
}

Vec3 ImplicitDampingVelocity(const ContactSpec& k, const ContactPoint& c, const Vec3& v_rel,
                             const Mat3& P_a, double dt_s) {
  const Vec3& n = c.normal_W;
  const double c_n = k.damping_Ns_m * std::min(1.0, c.depth_m / k.damping_ramp_m);
  if (k.friction_model != FrictionModel::kAnchored || k.friction <= 0.0) {
    // The normal damper alone: by Sherman–Morrison its component along n is scaled by
    // 1 / (1 + dt c_n nᵀ P n); the tangential part stays.
    const double v_n = n.dot(v_rel);
    return v_rel + (v_n / (1.0 + dt_s * c_n * n.dot(P_a * n)) - v_n) * n;
  }
  const Mat3 nn = n * n.transpose();
  const Mat3 D = c_n * nn + k.damping_Ns_m * (Mat3::Identity() - nn);
  // I + dt P D: P and D are positive semi-definite, so P D's eigenvalues are real and ≥ 0 and
  // the matrix's are ≥ 1: well conditioned, and the cofactor inverse is as exact as a pivoted LU.
  const Mat3 A = Mat3::Identity() + dt_s * P_a * D;
  return A.inverse() * v_rel;
}

void WarmUpContactQueries() {
  static std::once_flag once;
  std::call_once(once, [] {
    ContactWorld w;
    w.AddSphere(0, 0.1);
    w.AddBox(1, Vec3(0.1, 0.1, 0.1), Vec3(0.15, 0, 0));
    w.AddCylinder(2, 0.05, 0.1, Vec3(0, 0.15, 0));
    w.AddCapsule(3, 0.05, 0.1, Vec3(0, -0.15, 0));
    w.Collide();
    for (int b = 1; b < 4; ++b) w.Distance(0, b);
  });
}

}  // namespace zerog
