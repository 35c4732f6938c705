// Closed-form narrowphase for the primitive pairs a capture meets most: a finger's box against
// the fixture's bar (a cylinder) and stem (a capsule), and the gripper's enclosure box against
// the bar's axis (docs/contact.md, "Closed-form contacts"). Each answer is exact where it is
// given; where a configuration is not one this code can prove exact it says so, and the caller
// asks FCL (libccd's GJK/MPR), which it replaces otherwise.
//
// Everything is computed in the box's frame. A cylinder or capsule is its axis segment
// c + t u, t ∈ [−l, l] (u unit, l half the length) and its radius r.
#pragma once

#include "core/rotation.hpp"

namespace zerog {

// The points of a segment closest to an axis-aligned box [−h, h]: the segment parameter t
// (the middle of the closest interval where a whole interval is closest, as for a segment
// parallel to a face), the box's closest point and the distance (0 where the segment meets the
// box). Exact: the squared distance is a convex piecewise quadratic in t, minimised between its
// breakpoints (where a coordinate of the segment crosses a face plane).
struct SegmentBoxClosest {
  double t{0.0};
  Vec3 x_box{Vec3::Zero()};
  double distance_m{0.0};
};
SegmentBoxClosest ClosestSegmentBox(const Vec3& h, const Vec3& c, const Vec3& u, double l);

// The answer of a closed-form query: no contact (proven), a contact (exact), or not decided
// here (the caller falls back to the general narrowphase).
enum class PrimitiveAnswer { kSeparated, kContact, kUndecided };

// A contact in the box's frame: normal from the box into the other shape, penetration depth
// (the smallest translation that separates the two), and the point midway between the two
// surfaces along the normal.
struct PrimitiveContact {
  Vec3 point{Vec3::Zero()};
  Vec3 normal{Vec3::UnitX()};
  double depth_m{0.0};
};

// Box [−h, h] against the cylinder (c, u, l, r). Decided here:
// - separated when the axis is farther than r from the box (the cylinder lies in the capsule of
//   the same axis and radius), or a box face's plane separates the two;
// - a contact where the cylinder's deepest point y (its rim point or, with the axis parallel to
//   a face, a point of its side) lies inside the box, nearer to the face it crossed than to any
//   other face. Then the depth is exact: a translation shorter than y's distance to the box's
//   boundary leaves y inside, and the translation along the normal by the depth separates them.
// Everything else (edges and corners of the box against the side, a cap flat on a face, the
// axis inside the box) is kUndecided.
PrimitiveAnswer BoxCylinderContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   PrimitiveContact* out);

// Box [−h, h] against the capsule (c, u, l, r): exact in every configuration but the axis
// meeting the box. A capsule is its axis grown by r, so the distance is the axis's less r and
// the depth r less the axis's distance, along the line between the closest points.
PrimitiveAnswer BoxCapsuleContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                  PrimitiveContact* out);

// Distances for the same pairs (≤ 0 where they touch or overlap: then −depth), kUndecided where
// no exact answer is at hand; the box–cylinder distance is then a lower bound (the capsule's).
// Box–cylinder is exact where the axis's closest point is an inner one (the side is the capsule's)
// or the rim's nearest point lies over a face (that face's plane separates the two at the gap).
PrimitiveAnswer BoxCylinderDistance(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                    double* distance_m);
PrimitiveAnswer BoxCapsuleDistance(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   double* distance_m);

// The closest points of two segments c1 + s u1, s ∈ [−l1, l1], and c2 + t u2, t ∈ [−l2, l2]
// (u1, u2 unit): their parameters and distance. Exact: the unconstrained minimum of the squared
// distance, clamped to the first segment, the second's nearest point to it clamped, and the
// first's nearest point to that (a convex quadratic on a rectangle, minimised on its boundary
// when not inside); parallel segments take the middle of their overlap.
struct SegmentSegmentClosest {
  double s{0.0}, t{0.0};
  double distance_m{0.0};
};
SegmentSegmentClosest ClosestSegmentSegment(const Vec3& c1, const Vec3& u1, double l1,
                                            const Vec3& c2, const Vec3& u2, double l2);

// Two round shapes about axis segments — cylinders or capsules, radii r1, r2 — against each
// other. Each lies inside the capsule of its axis and radius, so the two are apart by at least
// the axes' distance less r1 + r2: separated where that is positive (kSeparated, the bound in
// *distance_m). Two capsules are exact everywhere but crossing axes (the contact along the line
// between the closest points, depth r1 + r2 less their distance); a cylinder in contact is left
// to the caller (kUndecided, with the bound). Where a cylinder is one of them the bound in
// *distance_m is also the gap along the axes and the line between their closest points, where
// a plane square to one of those parts them by more.
PrimitiveAnswer RoundRoundContact(const Vec3& c1, const Vec3& u1, double l1, double r1,
                                  bool capsule1, const Vec3& c2, const Vec3& u2, double l2,
                                  double r2, bool capsule2, PrimitiveContact* out,
                                  double* distance_m);

// A sphere (centre p in the other shape's frame, radius r) against a box [−h, h], a cylinder or
// a capsule (axis z, half length l, radius `radius`). Exact in every configuration: a sphere is
// its centre grown by r, so the distance is the centre's less r, and the depth r plus how deep
// the centre lies (r less its distance where it is outside), along the line from the shape's
// nearest point, or out of the nearest face where the centre is inside. kUndecided only where
// that direction is not defined (a centre on a cylinder's or capsule's axis, nearest the side).
// The normal points from the shape into the sphere; *distance_m, if asked, is ≤ 0 in contact.
PrimitiveAnswer SphereBoxContact(const Vec3& h, const Vec3& p, double r, PrimitiveContact* out,
                                 double* distance_m);
PrimitiveAnswer SphereCylinderContact(double l, double radius, const Vec3& p, double r,
                                      PrimitiveContact* out, double* distance_m);
PrimitiveAnswer SphereCapsuleContact(double l, double radius, const Vec3& p, double r,
                                     PrimitiveContact* out, double* distance_m);

}  // namespace zerog
