// Closed-form narrowphase for the primitive pairs a capture meets: a finger's box against the
// fixture's bar (cylinder slices) and stem (a capsule), the gripper's enclosure box against the
// bar's axis, the cage's sphere against boxes, cylinders and capsules, and the arm's round links
// against each other (docs/contact.md, "Closed-form contacts"). Each answer says whether it is
// the exact minimum translation; where a pair has no complete answer here it says kUndecided,
// and the caller asks FCL (libccd's GJK/MPR).
//
// Everything is computed in one shape's frame. A cylinder or capsule is its axis segment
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
  bool exact{true};  // proven the minimum translation (else the smallest candidate's)
};

// Box [−h, h] against the cylinder (c, u, l, r), answered in every configuration:
// - separated when the axis is farther than r from the box (the cylinder lies in the capsule of
//   the same axis and radius), or a box face's plane, or one of the candidate directions below,
//   separates the two;
// - exact (out->exact) where the cylinder's deepest point y (its rim point or, with the axis
//   parallel to a face, a point of its side) lies inside the box, nearer to the face it crossed
//   than to any other face: a translation shorter than y's distance to the box's boundary leaves
//   y inside, and the translation along the normal by the depth separates them; or where the
//   closest point of the axis lies on the axis of the capsule the cylinder holds;
// - else the smallest translation along the directions the penetration depth takes (the box's
//   face normals, the axis, square to the axis towards the box's vertices and its edges, the
//   line between the closest points in closed form; an edge of the box against the rim by a
//   search over the circle of directions square to the edge): an upper bound on the depth, and
//   the depth on every random pose of tests/sim/primitive_contact_test.cpp.
PrimitiveAnswer BoxCylinderContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   PrimitiveContact* out);

// Box [−h, h] against a slice of a longer cylinder: the cylinder (c, u, l, r) whose ends at
// t = −l (open_lo) or t = l (open_hi) continue into the next slice rather than end. A slice with
// both ends open is answered as part of one bar, a Winkler foundation of slices: the normal square
// to the axis (an open end pushes nothing along it), the depth the bar's overlap with the box at
// the middle of the stretch of the slice that the box's extent along the axis covers (r less the
// box's distance from that axis point), times that stretch's share of the slice's length. A box
// sliding along a bar of slices then meets a force that grows with the length it covers, not one
// that jumps as its edge crosses a slice's end (docs/contact.md). Not a minimum translation
// (out->exact false). A slice with a closed end is BoxCylinderContact's.
PrimitiveAnswer BoxBarSliceContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   bool open_lo, bool open_hi, PrimitiveContact* out);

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
