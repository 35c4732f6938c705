#include "sim/primitive_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

// A cylinder's reach across a plane of normal e_i from its axis: r √(1 − u_i²).
auto CylinderAcross(double r) {
  return [r](double ui) { return r * std::sqrt(std::max(0.0, 1.0 - ui * ui)); };
}

// The stretch [lo, hi] of the axis t ∈ [−l, l] that the box's extent along the axis covers (the
// overlap of the two along it; empty where lo > hi).
std::pair<double, double> CoveredStretch(const Vec3& h, const Vec3& c, const Vec3& u, double l) {
  const double t_box = -c.dot(u), reach = h.dot(u.cwiseAbs());
  return {std::max(-l, t_box - reach), std::min(l, t_box + reach)};
}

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

namespace {

// How far the cylinder must move along the unit n to be clear of the box: the box's support
// along n plus the cylinder's along −n (both shapes' extents, read from their support functions).
double CylinderOverlap(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                       const Vec3& n) {
  const double un = u.dot(n);
  return h.dot(n.cwiseAbs()) - n.dot(c) + l * std::abs(un) +
         r * std::sqrt(std::max(0.0, 1.0 - un * un));
}

// The smallest of the translations along the directions where the penetration depth of a box and
// a cylinder is found (docs/contact.md): the box's face normals, the axis, the line between the
// closest points and square to the axis, square to the axis towards each vertex of the box (a
// vertex against the side), square to the axis and to each edge (an edge against the side), and
// the best on each circle of directions square to an edge (an edge against the rim, searched).
// Each frees the two, so the smallest is an upper bound on the depth, and the depth itself where
// the search finds that family's minimum (tests/sim/primitive_contact_test.cpp: on every one of
// its random poses). Point: the cylinder's deepest point along the normal moved half the depth
// back, as the proven answers place it.
PrimitiveAnswer SmallestCandidate(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                  const SegmentBoxClosest& s, PrimitiveContact* out) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_n = Vec3::UnitX();
  auto offer = [&](const Vec3& v) {
    const double norm = v.norm();
    if (norm < 1e-9) return;
    for (const double sign : {1.0, -1.0}) {
      const Vec3 n = (sign / norm) * v;
      const double o = CylinderOverlap(h, c, u, l, r, n);
      if (o < best) {
        best = o;
        best_n = n;
      }
    }
  };
  for (int i = 0; i < 3; ++i) offer(Vec3::Unit(i));
  offer(u);
  const Vec3 across = c + s.t * u - s.x_box;
  offer(across);
  offer(across - across.dot(u) * u);
  for (int k = 0; k < 8; ++k) {
    const Vec3 v((k & 1 ? 1.0 : -1.0) * h.x(), (k & 2 ? 1.0 : -1.0) * h.y(),
                 (k & 4 ? 1.0 : -1.0) * h.z());
    const Vec3 to_axis = c - v;
    offer(to_axis - to_axis.dot(u) * u);
  }
  for (int i = 0; i < 3; ++i) offer(Vec3::Unit(i).cross(u));
  // An edge of the box against the rim: the normal lies square to the edge, where the overlap is
  // the support function of the two shapes' shadows along it, minimised over that circle of
  // directions (sampled, then a golden-section search about the best sample).
  for (int i = 0; i < 3; ++i) {
    const Vec3 p = Vec3::Unit((i + 1) % 3), q = Vec3::Unit((i + 2) % 3);
    auto along = [&](double phi) {
      return CylinderOverlap(h, c, u, l, r, std::cos(phi) * p + std::sin(phi) * q);
    };
    constexpr int kSamples = 24;
    constexpr double kStep = 2.0 * M_PI / kSamples;
    int m = 0;
    double m_o = along(0.0);
    for (int k = 1; k < kSamples; ++k) {
      const double o = along(k * kStep);
      if (o < m_o) m_o = o, m = k;
    }
    double a = (m - 1) * kStep, b = (m + 1) * kStep;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = along(x1), f2 = along(x2);
    for (int it = 0; it < 40 && b - a > 1e-9; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = along(x1);
      } else {
        a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = along(x2);
      }
    }
    const double phi = 0.5 * (a + b);
    offer(std::cos(phi) * p + std::sin(phi) * q);
  }
  if (best <= 0.0) return PrimitiveAnswer::kSeparated;  // a direction that parts them
  // The point: the cylinder's deepest point along −n moved half the depth back. Where the
  // deepest feature is a whole cap or a whole line of the side (n along or square to the axis)
  // the point is taken continuously in n, so that it does not jump between the ends of a line or
  // around a rim as n turns by round-off: within kFlat of the degenerate direction it slides to
  // the cap's point nearest the box's centre, or to the axis's point nearest the box.
  constexpr double kFlat = 0.05;  // |sin| of the angle: about 3 degrees
  const Vec3& n = best_n;
  const double un = u.dot(n);
  const double along = std::min(1.0, std::abs(un) / kFlat);  // 0: side, 1: an end leads
  const double t_end = (un > 0.0 ? -l : l);
  // Along a line of the side: the middle of the stretch of the axis that the box's extent along
  // it covers (the overlap of the two along the axis).
  const auto [lo, hi] = CoveredStretch(h, c, u, l);
  const double t_mid = lo <= hi ? 0.5 * (lo + hi) : s.t;
  const Vec3 end = c + (t_mid + along * (t_end - t_mid)) * u;
  const Vec3 w = n - un * u;
  const double w_norm = w.norm();
  const Vec3 toward = -end + end.dot(u) * u;  // the box centre's foot on the cap's plane
  const double toward_norm = toward.norm();
  const Vec3 on_cap = toward_norm > r ? Vec3(end + (r / toward_norm) * toward) : Vec3(end + toward);
  const double rim = std::min(1.0, w_norm / kFlat);  // 0: the cap flat, 1: its rim leads
  const Vec3 y =
      w_norm > 0.0 ? Vec3((1.0 - rim) * on_cap + rim * (end - (r / w_norm) * w)) : on_cap;
  out->normal = n;
  out->depth_m = best;
  out->point = y + 0.5 * best * n;
  out->exact = false;
  return PrimitiveAnswer::kContact;
}

// The answers that can be proven the minimum translation (BoxCylinderContact's comment), else
// kUndecided.
PrimitiveAnswer ProvenBoxCylinder(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                  const SegmentBoxClosest& s, PrimitiveContact* out);

}  // namespace

PrimitiveAnswer BoxCylinderContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   PrimitiveContact* out) {
  if (FacePlaneParts(h, c, u, l, CylinderAcross(r))) {
    return PrimitiveAnswer::kSeparated;
  }
  const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
  if (s.distance_m >= r) return PrimitiveAnswer::kSeparated;  // the capsule holds the cylinder
  const PrimitiveAnswer proven = ProvenBoxCylinder(h, c, u, l, r, s, out);
  if (proven != PrimitiveAnswer::kUndecided) return proven;
  return SmallestCandidate(h, c, u, l, r, s, out);
}

namespace {

PrimitiveAnswer ProvenBoxCylinder(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                  const SegmentBoxClosest& s, PrimitiveContact* out) {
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
      out->exact = true;
      out->exact = true;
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
  out->exact = true;
  out->point = y + 0.5 * depth * n;
  return PrimitiveAnswer::kContact;
}

}  // namespace

PrimitiveAnswer BoxBarSliceContact(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                                   bool open_lo, bool open_hi, PrimitiveContact* out) {
  if (!open_lo || !open_hi) return BoxCylinderContact(h, c, u, l, r, out);
  if (FacePlaneParts(h, c, u, l, CylinderAcross(r))) {
    return PrimitiveAnswer::kSeparated;
  }
  // The stretch of the slice's axis that the box's extent along the bar covers, and the bar's
  // radial overlap with the box at its middle: the box's distance from that point of the axis,
  // square to the axis (a pad along the bar, pressed by d, overlaps it by r − d there).
  const auto [lo, hi] = CoveredStretch(h, c, u, l);
  if (hi <= lo) return PrimitiveAnswer::kSeparated;
  const Vec3 p = c + 0.5 * (lo + hi) * u;
  const Vec3 q = p.cwiseMax(-h).cwiseMin(h);
  const double d = (p - q).norm();
  if (d >= r) return PrimitiveAnswer::kSeparated;
  double overlap = r - d;
  Vec3 radial = (p - q) - (p - q).dot(u) * u;
  const double radial_norm = radial.norm();
  if (radial_norm > 1e-9 * r) {
    radial /= radial_norm;
  } else {
    // The axis inside the box there: out along the smallest of the radial translations.
    overlap = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Vec3::Unit(i) - u[i] * u;
      const double e_norm = e.norm();
      if (e_norm < 1e-9) continue;
      for (const double sign : {1.0, -1.0}) {
        const Vec3 n = (sign / e_norm) * e;
        const double o = CylinderOverlap(h, c, u, l, r, n);
        if (o < overlap) overlap = o, radial = n;
      }
    }
  }
  const double depth = overlap * (hi - lo) / (2.0 * l);
  out->normal = radial;
  out->depth_m = depth;
  out->point = p - r * radial + 0.5 * depth * radial;
  out->exact = false;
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
    if (BoxCylinderContact(h, c, u, l, r, &contact) != PrimitiveAnswer::kContact ||
        !contact.exact) {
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

SegmentSegmentClosest ClosestSegmentSegment(const Vec3& c1, const Vec3& u1, double l1,
                                            const Vec3& c2, const Vec3& u2, double l2) {
  // Minimise |d + s u1 − t u2|², d = c1 − c2.
  const Vec3 d = c1 - c2;
  const double b = u1.dot(u2), d1 = u1.dot(d), d2 = u2.dot(d);
  const double det = 1.0 - b * b;  // |u1 × u2|²
  SegmentSegmentClosest out;
  double s = 0.0;
  if (det > 1e-12) {
    s = std::clamp((b * d2 - d1) / det, -l1, l1);
  } else {
    // Parallel: every s of the overlap is as near; its middle. The overlap, in s: where the
    // second's projection −d1 + b t, t ∈ [−l2, l2], meets [−l1, l1].
    const double lo = std::max(-l1, -d1 - l2), hi = std::min(l1, -d1 + l2);
    s = lo <= hi ? 0.5 * (lo + hi) : std::clamp(-d1, -l1, l1);
  }
  // The second's nearest point to it; where that is clamped, the first's nearest to that.
  double t = d2 + s * b;
  if (t < -l2 || t > l2) {
    t = std::clamp(t, -l2, l2);
    s = std::clamp(t * b - d1, -l1, l1);
  }
  out.s = s;
  out.t = t;
  out.distance_m = (d + s * u1 - t * u2).norm();
  return out;
}

PrimitiveAnswer RoundRoundContact(const Vec3& c1, const Vec3& u1, double l1, double r1,
                                  bool capsule1, const Vec3& c2, const Vec3& u2, double l2,
                                  double r2, bool capsule2, PrimitiveContact* out,
                                  double* distance_m) {
  const SegmentSegmentClosest k = ClosestSegmentSegment(c1, u1, l1, c2, u2, l2);
  const double gap = k.distance_m - r1 - r2;
  if (distance_m) {
    *distance_m = gap;
    if (!capsule1 || !capsule2) {
      // A cylinder's flat ends lie inside its capsule's: planes square to the axes, and across
      // the line between the axes' closest points, may part the two by more. Along a unit n the
      // shapes are apart by at least n·(c2 − c1) less each one's reach along n (its support).
      auto reach = [](const Vec3& u, double l, double r, bool capsule, const Vec3& n) {
        const double un = std::abs(u.dot(n));
        return l * un + (capsule ? r : r * std::sqrt(std::max(0.0, 1.0 - un * un)));
      };
      const Vec3 d = c2 - c1;
      const Vec3 across = (c2 + k.t * u2) - (c1 + k.s * u1);
      for (const Vec3& axis : {u1, u2, across}) {
        const double norm = axis.norm();
        if (norm < 1e-12) continue;
        Vec3 n = axis / norm;
        if (n.dot(d) < 0.0) n = -n;
        *distance_m = std::max(*distance_m, n.dot(d) - reach(u1, l1, r1, capsule1, n) -
                                                reach(u2, l2, r2, capsule2, n));
      }
    }
  }
  if (gap > 0.0) return PrimitiveAnswer::kSeparated;
  if (!capsule1 || !capsule2 || k.distance_m <= 1e-9 * (r1 + r2)) {
    return PrimitiveAnswer::kUndecided;
  }
  if (out) {
    const Vec3 p1 = c1 + k.s * u1, p2 = c2 + k.t * u2;
    out->normal = (p2 - p1) / k.distance_m;  // from the first into the second
    out->depth_m = -gap;
    out->point = p1 + (r1 - 0.5 * out->depth_m) * out->normal;
  }
  return PrimitiveAnswer::kContact;
}

namespace {

// The answer for a sphere whose centre p lies `signed_m` from the shape's surface (negative
// inside) along n (unit, out of the shape), the surface's nearest point being p − signed_m n.
PrimitiveAnswer SphereAnswer(const Vec3& p, double r, double signed_m, const Vec3& n,
                             PrimitiveContact* out, double* distance_m) {
  const double gap = signed_m - r;
  if (distance_m) *distance_m = gap;
  if (gap > 0.0) return PrimitiveAnswer::kSeparated;
  if (out) {
    out->normal = n;
    out->depth_m = -gap;
    // Midway between the shape's surface point and the sphere's deepest point.
    out->point = p - 0.5 * (signed_m + r) * n;
  }
  return PrimitiveAnswer::kContact;
}

}  // namespace

PrimitiveAnswer SphereBoxContact(const Vec3& h, const Vec3& p, double r, PrimitiveContact* out,
                                 double* distance_m) {
  const Vec3 q = p.cwiseMax(-h).cwiseMin(h);
  const double d = (p - q).norm();
  if (d > 0.0) return SphereAnswer(p, r, d, (p - q) / d, out, distance_m);
  // Inside: out of the nearest face.
  int face = 0;
  double inside = h[0] - std::abs(p[0]);
  for (int i = 1; i < 3; ++i) {
    if (h[i] - std::abs(p[i]) < inside) {
      inside = h[i] - std::abs(p[i]);
      face = i;
    }
  }
  const Vec3 n = (p[face] < 0.0 ? -1.0 : 1.0) * Vec3::Unit(face);
  return SphereAnswer(p, r, -inside, n, out, distance_m);
}

PrimitiveAnswer SphereCylinderContact(double l, double radius, const Vec3& p, double r,
                                      PrimitiveContact* out, double* distance_m) {
  const double rho = std::hypot(p.x(), p.y());
  const double z = std::clamp(p.z(), -l, l);
  // The nearest point: on the side where the centre is out of the radius, else square below it
  // (the centre's own x and y, not rescaled, so that a centre inside is exactly inside).
  const double scale = rho > radius ? radius / rho : 1.0;
  const Vec3 q(p.x() * scale, p.y() * scale, z);
  const double d = (p - q).norm();
  if (d > 0.0) return SphereAnswer(p, r, d, (p - q) / d, out, distance_m);
  // Inside: out through the nearer of the end and the side.
  const double to_end = l - std::abs(p.z()), to_side = radius - rho;
  if (to_end <= to_side) {
    return SphereAnswer(p, r, -to_end, Vec3(0, 0, p.z() < 0.0 ? -1.0 : 1.0), out, distance_m);
  }
  if (rho <= 0.0) {
    if (distance_m) *distance_m = -(r + to_side);
    return PrimitiveAnswer::kUndecided;
  }
  return SphereAnswer(p, r, -to_side, Vec3(p.x() / rho, p.y() / rho, 0.0), out, distance_m);
}

PrimitiveAnswer SphereCapsuleContact(double l, double radius, const Vec3& p, double r,
                                     PrimitiveContact* out, double* distance_m) {
  const Vec3 axis(0.0, 0.0, std::clamp(p.z(), -l, l));
  const double d = (p - axis).norm();
  if (d <= 0.0) {
    if (distance_m) *distance_m = -(r + radius);
    return PrimitiveAnswer::kUndecided;
  }
  return SphereAnswer(p, r, d - radius, (p - axis) / d, out, distance_m);
}

}  // namespace zerog
