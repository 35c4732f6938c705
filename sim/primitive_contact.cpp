#include "sim/primitive_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace zerog {

namespace {

// The box's half-derivative of the squared distance along the segment at t: Σ u_i e_i(t), where
// e_i is how far coordinate i of the segment point lies outside the slab |x_i| ≤ h_i (signed).
double Slope(const Vec3& h, const Vec3& c, const Vec3& u, double t) {
  double g = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double x = c[i] + t * u[i];
    if (x > h[i]) {
      g += u[i] * (x - h[i]);
    } else if (x < -h[i]) {
      g += u[i] * (x + h[i]);
    }
  }
  return g;
}

}  // namespace

SegmentBoxClosest ClosestSegmentBox(const Vec3& h, const Vec3& c, const Vec3& u, double l) {
  // Breakpoints of the piecewise quadratic: where a coordinate crosses a face plane.
  std::array<double, 8> t{};
  int n = 0;
  t[n++] = -l;
  for (int i = 0; i < 3; ++i) {
    if (u[i] == 0.0) continue;
    for (const double face : {h[i], -h[i]}) {
      const double tb = (face - c[i]) / u[i];
      if (tb > -l && tb < l) t[n++] = tb;
    }
  }
  t[n++] = l;
  for (int i = 1; i < n; ++i) {  // insertion sort of at most eight
    for (int j = i; j > 0 && t[j - 1] > t[j]; --j) std::swap(t[j - 1], t[j]);
  }
  std::array<double, 8> g{};
  for (int k = 0; k < n; ++k) g[k] = Slope(h, c, u, t[k]);
  // The slope is non-decreasing (the function is convex): the minimum is where it crosses
  // zero. Within a round-off of zero it is flat (a segment parallel to a face, or inside the
  // box): the middle of that flat stretch is taken, so that a line contact is centred.
  const double flat = 1e-12 * (h.norm() + c.norm() + l);
  int k = 0;
  while (k < n && g[k] < -flat) ++k;
  double t_lo = 0.0, t_hi = 0.0;
  if (k == n) {
    t_lo = t_hi = l;
  } else {
    t_lo = t[k];
    if (k > 0 && g[k] > flat) {
      // Linear between breakpoints: its root.
      t_lo = t[k - 1] + (-g[k - 1]) * (t[k] - t[k - 1]) / (g[k] - g[k - 1]);
    }
    int j = k;
    while (j + 1 < n && std::abs(g[j]) <= flat && std::abs(g[j + 1]) <= flat) ++j;
    t_hi = std::abs(g[k]) <= flat ? t[j] : t_lo;
  }
  SegmentBoxClosest out;
  out.t = std::clamp(0.5 * (t_lo + t_hi), -l, l);
  const Vec3 p = c + out.t * u;
  out.x_box = p.cwiseMax(-h).cwiseMin(h);
  out.distance_m = (p - out.x_box).norm();
  return out;
}

namespace {

// A box face's plane that parts the box from the shape around the axis (c, u, l) whose extent
// across the plane at a point of the axis is `across(u_i)`: the cheap test first.
template <class Across>
bool FacePlaneParts(const Vec3& h, const Vec3& c, const Vec3& u, double l, Across across) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(c[i]) > h[i] + l * std::abs(u[i]) + across(u[i])) return true;
  }
  return false;
}

}  // namespace

PrimitiveAnswer BoxCylinderContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   PrimitiveContact* out) {
  // The cylinder's reach across a plane of normal e_i from its axis: r √(1 − u_i²).
  if (FacePlaneParts(h, c, u, l,
                     [r](double ui) { return r * std::sqrt(std::max(0.0, 1.0 - ui * ui)); })) {
    return PrimitiveAnswer::kSeparated;
  }
  const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
  if (s.distance_m >= r) return PrimitiveAnswer::kSeparated;  // the capsule holds the cylinder
  if (s.distance_m <= 1e-9 * r) return PrimitiveAnswer::kUndecided;  // the axis meets the box
  const Vec3 p = c + s.t * u;
  Vec3 n = (p - s.x_box) / s.distance_m;
  Vec3 y;  // the cylinder's deepest point
  double depth = 0.0;
  if (s.t > -l && s.t < l) {
    // Closest at an inner point of the axis: the line to the box is square to the axis (the
    // slope is zero there), so the cylinder's side is the capsule's, and moving the cylinder
    // by r − d along it separates the capsule and with it the cylinder.
    if (std::abs(n.dot(u)) > 1e-9) return PrimitiveAnswer::kUndecided;
    y = p - r * n;
    depth = r - s.distance_m;
    // No shorter translation frees it where the closest point lies on the axis of the capsule
    // the cylinder holds (radius r, the axis r shorter at each end): that capsule's depth is
    // the same r − d. This decides a box's edge across the side, as a pad's edge across the bar.
    if (std::abs(s.t) <= l - r) {
      out->normal = n;
      out->depth_m = depth;
      out->point = y + 0.5 * depth * n;
      return PrimitiveAnswer::kContact;
    }
  } else {
    // Closest at an end of the axis: a box face against the rim, where the box's closest point
    // lies on exactly one face.
    int face = -1;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(s.x_box[i]) < h[i]) continue;
      if (face >= 0) return PrimitiveAnswer::kUndecided;  // an edge or a corner
      face = i;
    }
    if (face < 0) return PrimitiveAnswer::kUndecided;
    const double sign = p[face] > 0.0 ? 1.0 : -1.0;
    const Vec3 e = sign * Vec3::Unit(face);  // the face's outward normal
    const Vec3 w = e - e.dot(u) * u;         // the rim's direction towards the face
    const double w_norm = w.norm();
    if (w_norm < 1e-9) return PrimitiveAnswer::kUndecided;  // the cap flat on the face
    const double ue = u.dot(e);
    const double t_end = ue > 0.0 ? -l : (ue < 0.0 ? l : s.t);  // the end nearer the face
    y = c + t_end * u - (r / w_norm) * w;
    depth = h[face] - sign * y[face];
    if (depth <= 0.0) return PrimitiveAnswer::kSeparated;  // the face's plane separates them
    n = e;
  }
  // The certificate: y inside the box and no nearer to another face than the depth, so that no
  // shorter translation frees it.
  const double inside = (h - y.cwiseAbs()).minCoeff();
  if (inside < depth * (1.0 - 1e-9)) return PrimitiveAnswer::kUndecided;
  out->normal = n;
  out->depth_m = depth;
  out->point = y + 0.5 * depth * n;
  return PrimitiveAnswer::kContact;
}

PrimitiveAnswer BoxCapsuleContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                  PrimitiveContact* out) {
  if (FacePlaneParts(h, c, u, l, [r](double) { return r; })) return PrimitiveAnswer::kSeparated;
  const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
  if (s.distance_m >= r) return PrimitiveAnswer::kSeparated;
  if (s.distance_m <= 1e-9 * r) return PrimitiveAnswer::kUndecided;
  const Vec3 p = c + s.t * u;
  const Vec3 n = (p - s.x_box) / s.distance_m;
  const double depth = r - s.distance_m;
  out->normal = n;
  out->depth_m = depth;
  out->point = p - r * n + 0.5 * depth * n;
  return PrimitiveAnswer::kContact;
}

PrimitiveAnswer BoxCylinderDistance(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                    double* distance_m) {
  const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
  *distance_m = s.distance_m - r;  // the capsule's: a lower bound, where undecided
  if (s.distance_m < r) {
    PrimitiveContact contact;
    if (BoxCylinderContact(h, c, u, l, r, &contact) != PrimitiveAnswer::kContact) {
      return PrimitiveAnswer::kUndecided;
    }
    *distance_m = -contact.depth_m;
    return PrimitiveAnswer::kContact;
  }
  const Vec3 p = c + s.t * u;
  const Vec3 n = (p - s.x_box) / s.distance_m;
  if (s.t > -l && s.t < l) {
    if (std::abs(n.dot(u)) > 1e-9) return PrimitiveAnswer::kUndecided;
    *distance_m = s.distance_m - r;
    return PrimitiveAnswer::kSeparated;
  }
  int face = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(s.x_box[i]) < h[i]) continue;
    if (face >= 0) return PrimitiveAnswer::kUndecided;
    face = i;
  }
  if (face < 0) return PrimitiveAnswer::kUndecided;
  const double sign = p[face] > 0.0 ? 1.0 : -1.0;
  const Vec3 e = sign * Vec3::Unit(face);
  const Vec3 w = e - e.dot(u) * u;
  const double w_norm = w.norm();
  if (w_norm < 1e-9) return PrimitiveAnswer::kUndecided;
  const double ue = u.dot(e);
  const double t_end = ue > 0.0 ? -l : (ue < 0.0 ? l : s.t);
  const Vec3 y = c + t_end * u - (r / w_norm) * w;
  // y over the face: the face's point below it is the box's nearest, and the face's plane
  // keeps the whole cylinder at least that far.
  for (int j = 0; j < 3; ++j) {
    if (j != face && std::abs(y[j]) > h[j]) return PrimitiveAnswer::kUndecided;
  }
  const double gap = sign * y[face] - h[face];
  if (gap <= 0.0) return PrimitiveAnswer::kUndecided;
  *distance_m = gap;
  return PrimitiveAnswer::kSeparated;
}

PrimitiveAnswer BoxCapsuleDistance(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   double* distance_m) {
  const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
  *distance_m = s.distance_m - r;
  return *distance_m > 0.0 ? PrimitiveAnswer::kSeparated : PrimitiveAnswer::kContact;
}

}  // namespace zerog
