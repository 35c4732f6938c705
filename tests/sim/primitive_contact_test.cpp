#include "sim/primitive_contact.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>

#include "sim/contact.hpp"

namespace zerog {
namespace {

// The distance from the box [−h, h] to the segment's point at t.
double PointBoxDistance(const Vec3& h, const Vec3& p) {
  return (p - p.cwiseMax(-h).cwiseMin(h)).norm();
}

// Golden-section search of the convex distance along the segment: an independent minimiser.
double SearchedDistance(const Vec3& h, const Vec3& c, const Vec3& u, double l) {
  double a = -l, b = l;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 200; ++i) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (PointBoxDistance(h, c + x1 * u) < PointBoxDistance(h, c + x2 * u)) {
      b = x2;
    } else {
      a = x1;
    }
  }
  return PointBoxDistance(h, c + 0.5 * (a + b) * u);
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

TEST(PrimitiveContact, SegmentBoxClosestIsTheSegmentsNearestPoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 h(0.01 + 0.02 * std::abs(uni(rng)), 0.02 * std::abs(uni(rng)) + 1e-3, 0.003);
    const Vec3 c(0.04 * uni(rng), 0.04 * uni(rng), 0.04 * uni(rng));
    Vec3 u = RandomUnit(rng);
    if (k % 4 == 0) u = Vec3(u.x(), u.y(), 0.0).normalized();  // parallel to the z faces
    const double l = 0.002 + 0.02 * std::abs(uni(rng));
    const SegmentBoxClosest s = ClosestSegmentBox(h, c, u, l);
    // Golden section converges to ~1e-16 m along t; the distance is flat at its minimum, so
    // both agree to round-off of the 1e-2 m coordinates.
    EXPECT_NEAR(s.distance_m, SearchedDistance(h, c, u, l), 1e-12) << k;
    EXPECT_NEAR(s.distance_m, PointBoxDistance(h, c + s.t * u), 1e-15) << k;
    EXPECT_LE(std::abs(s.t), l);
  }
}

TEST(PrimitiveContact, ALineContactIsCentredOnItsOverlap) {
  // A bar segment along x lying flat on the box's +z face, over the face's x ∈ [−0.01, 0.01]
  // from x = 0.004 to 0.024: closest over [0.004, 0.01], centred at x = 0.007.
  const Vec3 h(0.01, 0.02, 0.003);
  const double r = 0.005, depth = 2e-4;
  const Vec3 c(0.014, 0.0, h.z() + r - depth);
  PrimitiveContact k;
  ASSERT_EQ(BoxCylinderContact(h, c, Vec3::UnitX(), 0.01, r, &k), PrimitiveAnswer::kContact);
  EXPECT_NEAR(k.depth_m, depth, 1e-15);
  EXPECT_LT((k.normal - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(k.point.x(), 0.007, 1e-12);
  EXPECT_NEAR(k.point.z(), h.z() - 0.5 * depth, 1e-15);
}

TEST(PrimitiveContact, ATiltedBarTouchesWithItsRim) {
  // Tilted by 3° about y, its −x end lower: the rim at that end is the deepest point.
  const Vec3 h(0.01, 0.02, 0.003);
  const double r = 0.005, l = 0.008, a = 3.0 * M_PI / 180.0;
  const Vec3 u(std::cos(a), 0.0, std::sin(a));
  const double rim_depth = 3e-4;
  // The −l end's rim lowest point: c − l u − r (−sin a, 0, cos a) at z = h_z − rim_depth.
  const Vec3 w(-std::sin(a), 0.0, std::cos(a));
  const Vec3 c = Vec3(0.0, 0.0, h.z() - rim_depth) + l * u + r * w;
  PrimitiveContact k;
  ASSERT_EQ(BoxCylinderContact(h, c, u, l, r, &k), PrimitiveAnswer::kContact);
  EXPECT_NEAR(k.depth_m, rim_depth, 1e-15);
  EXPECT_LT((k.normal - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(k.point.x(), 0.0, 1e-15);
  // Lifted clear by 0.1 mm, the face's plane separates it at that gap.
  double d = 0.0;
  EXPECT_EQ(BoxCylinderDistance(h, c + Vec3(0, 0, rim_depth + 1e-4), u, l, r, &d),
            PrimitiveAnswer::kSeparated);
  EXPECT_NEAR(d, 1e-4, 1e-15);
}

// The overlap of the box [−h, h] and the cylinder or capsule along n: how far the latter must
// move along n to be free, from the shapes' support functions. The penetration depth is its
// minimum over all directions (the origin's distance to the boundary of the difference set).
double Overlap(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r, bool capsule,
               const Vec3& n) {
  const double box = h.dot(n.cwiseAbs());
  const double un = u.dot(n);
  const double side = capsule ? r : r * std::sqrt(std::max(0.0, 1.0 - un * un));
  return box - (n.dot(c) - l * std::abs(un) - side);
}

// An independent minimiser of the overlap: a grid of directions, then a shrinking local search.
double SearchedDepth(const Vec3& h, const Vec3& c, const Vec3& u, double l, double r,
                     bool capsule) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_n = Vec3::UnitZ();
  const int grid = 4000;
  for (int i = 0; i < grid; ++i) {  // a Fibonacci sphere
    const double z = 1.0 - 2.0 * (i + 0.5) / grid;
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const Vec3 n(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    const double o = Overlap(h, c, u, l, r, capsule, n);
    if (o < best) best = o, best_n = n;
  }
  for (double step = 0.05; step > 1e-9; step *= 0.7) {
    for (int tries = 0; tries < 40; ++tries) {
      bool better = false;
      for (int axis = 0; axis < 6; ++axis) {
        const Vec3 d = (axis < 3 ? 1.0 : -1.0) * Vec3::Unit(axis % 3);
        const Vec3 n = (best_n + step * d).normalized();
        const double o = Overlap(h, c, u, l, r, capsule, n);
        if (o < best) best = o, best_n = n, better = true;
      }
      if (!better) break;
    }
  }
  // The twelve face and axis directions, where the minimum often sits exactly.
  for (int i = 0; i < 3; ++i) {
    for (const double s : {1.0, -1.0}) {
      best = std::min(best, Overlap(h, c, u, l, r, capsule, s * Vec3::Unit(i)));
    }
  }
  return best;
}

// The box [−h, h] at the origin and the cylinder or capsule (radius r, half length l) as FCL
// objects, the latter placed with its axis u through c.
struct FclShapes {
  FclShapes(const Vec3& h, double r, double l, bool capsule)
      : box(std::make_shared<fcl::Box<double>>(2 * h.x(), 2 * h.y(), 2 * h.z())),
        other(capsule ? std::shared_ptr<fcl::CollisionGeometry<double>>(
                            std::make_shared<fcl::Capsule<double>>(r, 2 * l))
                      : std::make_shared<fcl::Cylinder<double>>(r, 2 * l)) {}
  void Place(const Vec3& c, const Vec3& u) {
    Eigen::Isometry3d X_bo = Eigen::Isometry3d::Identity();
    X_bo.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), u).toRotationMatrix();
    X_bo.translation() = c;
    box.setTransform(Eigen::Isometry3d::Identity());
    other.setTransform(X_bo);
    box.computeAABB();
    other.computeAABB();
  }
  fcl::CollisionObject<double> box, other;
};

// Random poses of a finger's pad (a thin box) against a bar segment (a cylinder) or a stem (a
// capsule), from 1 mm clear to 1 mm deep, the axis mostly along the pad's face as in a grasp.
struct Stats {
  int total = 0, decided = 0, contacts = 0, fcl_agrees = 0;
  int candidates = 0, candidate_minimal = 0, false_contacts = 0;
  double worst_excess_m = 0.0, worst_false_depth_m = 0.0;
};

Stats CheckOnRandomPoses(bool capsule, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vec3 h(0.012, 0.02, 0.003);
  const double r = 0.006, l = 0.0075;
  FclShapes fcl_shapes(h, r, l, capsule);
  Stats st;
  for (int k = 0; k < n; ++k) {
    Vec3 u = RandomUnit(rng);
    if (k % 3 != 0) u = Vec3(u.x(), u.y(), 0.15 * u.z()).normalized();
    const Vec3 n_perp = (Vec3::UnitZ() - u.z() * u).normalized();
    const double reach = l * std::abs(u.z()) + r * n_perp.z();
    const double z = h.z() + reach - 1e-3 * uni(rng);
    const Vec3 c(0.015 * uni(rng), 0.022 * uni(rng), (k % 2 ? 1.0 : -1.0) * z);
    fcl_shapes.Place(c, u);
    fcl::CollisionRequest<double> req(4, true);
    fcl::CollisionResult<double> res;
    fcl::collide(&fcl_shapes.box, &fcl_shapes.other, req, res);
    PrimitiveContact pc;
    const PrimitiveAnswer a =
        capsule ? BoxCapsuleContact(h, c, u, l, r, &pc) : BoxCylinderContact(h, c, u, l, r, &pc);
    ++st.total;
    if (a == PrimitiveAnswer::kUndecided) continue;
    ++st.decided;
    // FCL's MPR stops within its tolerance of 1e-6 (its default), so a touch that shallow may
    // be called either way.
    const double fcl_depth = res.numContacts() > 0 ? res.getContact(0).penetration_depth : 0.0;
    if (a == PrimitiveAnswer::kSeparated) {
      EXPECT_LT(fcl_depth, 1e-6) << "FCL finds a contact where the closed form proves none, " << k;
      continue;
    }
    // Moving along the normal by the depth frees the shapes, to round-off (the support
    // functions say so), exact or not.
    EXPECT_NEAR(Overlap(h, c, u, l, r, capsule, pc.normal), pc.depth_m, 1e-15) << k;
    const double searched = SearchedDepth(h, c, u, l, r, capsule);
    if (!pc.exact) {
      // The smallest candidate: an upper bound on the depth, measured against the searched
      // minimum where FCL finds the two touching; where FCL finds them apart, a direction the
      // candidates missed parts them (a false contact).
      ++st.candidates;
      if (res.numContacts() == 0) {
        ++st.false_contacts;
        st.worst_false_depth_m = std::max(st.worst_false_depth_m, pc.depth_m);
        continue;
      }
      const double excess = pc.depth_m - searched;
      st.worst_excess_m = std::max(st.worst_excess_m, excess);
      if (excess < 1e-9) ++st.candidate_minimal;
      ++st.contacts;
      continue;
    }
    ++st.contacts;
    EXPECT_GT(res.numContacts(), 0u) << "FCL finds no contact at " << pc.depth_m << " m, " << k;
    // The exact depth is the minimum translation: no direction of an independent search frees
    // them sooner (the search can only find more).
    EXPECT_GE(searched, pc.depth_m - 1e-12) << k;
    // FCL's MPR gives the penetration along the direction its portal settles on, never less than
    // the minimum; on most poses it settles on the minimum's.
    EXPECT_LE(pc.depth_m, fcl_depth + 1e-6) << k;
    if (std::abs(fcl_depth - pc.depth_m) < 1e-6) ++st.fcl_agrees;
  }
  return st;
}

TEST(PrimitiveContact, BoxCylinderIsTheMinimumTranslationAndFclAgrees) {
  const Stats s = CheckOnRandomPoses(false, 11, 3000);
  std::printf(
      "box-cylinder: %d poses, %d decided here, %d contacts, FCL's depth within 1e-6 m on "
      "%d; %d by the smallest candidate, %d of them the searched minimum, at most %.3g m above "
      "it; %d false contacts, at most %.3g m deep\n",
      s.total, s.decided, s.contacts, s.fcl_agrees, s.candidates, s.candidate_minimal,
      s.worst_excess_m, s.false_contacts, s.worst_false_depth_m);
  EXPECT_EQ(s.decided, s.total);  // complete: FCL is never asked
  // Most of these poses are a face against the side or the rim, proven exact; edges and corners
  // against the side take the smallest candidate.
  EXPECT_GT(s.contacts - s.candidates, s.contacts / 2);
  EXPECT_GT(s.fcl_agrees, (s.contacts - s.candidates) * 9 / 10);
  // The candidates, the edge-against-rim family searched along its circle of directions, are
  // the searched minimum on every one of these poses (measured: 360 of 360, at most 5e-18 m
  // above it), and no pose the candidates call touching is apart.
  EXPECT_EQ(s.candidate_minimal, s.candidates);
  EXPECT_LT(s.worst_excess_m, 1e-12);
  EXPECT_EQ(s.false_contacts, 0);
}

TEST(PrimitiveContact, BoxCapsuleIsTheMinimumTranslationAndFclAgrees) {
  const Stats s = CheckOnRandomPoses(true, 12, 3000);
  std::printf(
      "box-capsule: %d poses, %d decided here, %d contacts, FCL's depth within 1e-6 m on "
      "%d\n",
      s.total, s.decided, s.contacts, s.fcl_agrees);
  EXPECT_GE(s.decided, s.total - 5);  // all but the axis inside the box
  EXPECT_GT(s.fcl_agrees, s.contacts * 3 / 4);
}

TEST(PrimitiveContact, DistancesAreFclsWhereSeparated) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vec3 h(0.012, 0.02, 0.003);
  const double r = 0.006, l = 0.0075;
  for (const bool capsule : {false, true}) {
    FclShapes fcl_shapes(h, r, l, capsule);
    int decided = 0;
    double worst = 0.0;
    int close = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec3 u = RandomUnit(rng);
      const Vec3 c(0.03 * uni(rng), 0.04 * uni(rng), 0.03 * uni(rng));
      double d = 0.0;
      const PrimitiveAnswer a =
          capsule ? BoxCapsuleDistance(h, c, u, l, r, &d) : BoxCylinderDistance(h, c, u, l, r, &d);
      if (a != PrimitiveAnswer::kSeparated) continue;
      ++decided;
      fcl_shapes.Place(c, u);
      fcl::DistanceRequest<double> req(true, false);
      fcl::DistanceResult<double> res;
      fcl::distance(&fcl_shapes.box, &fcl_shapes.other, req, res);
      // Between two independent bounds: for separated convex shapes minus the overlap along any
      // direction is a lower bound on the distance (the searched direction's is the best found),
      // and GJK's distance, between two points of the shapes, an upper bound (libccd stops at a
      // relative tolerance, from above). Round-off of the 1e-2 m coordinates: 1e-12.
      EXPECT_LE(-SearchedDepth(h, c, u, l, r, capsule), d + 1e-12) << k;
      EXPECT_LE(d, res.min_distance + 1e-12) << k;
      worst = std::max(worst, res.min_distance - d);
      if (res.min_distance - d < 1e-6) ++close;
    }
    EXPECT_GT(decided, 500) << capsule;
    std::printf("%s distance: %d decided, FCL's within 1e-6 m on %d, at most %.3g m above\n",
                capsule ? "box-capsule" : "box-cylinder", decided, close, worst);
    // GJK's distance stops early on some poses (by up to a millimetre here; 81–85 % of these
    // poses agree to 1e-6 m, measured), always above the closed form, as the bounds require.
    EXPECT_GT(close, decided * 3 / 4);
  }
}

// The distance between two segments by an independent route: a golden-section search over the
// first's parameter of the distance to the second (convex in s), that distance a golden-section
// search over the second's.
double SearchedSegmentDistance(const Vec3& c1, const Vec3& u1, double l1, const Vec3& c2,
                               const Vec3& u2, double l2) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  auto golden = [g](double a, double b, auto f) {
    for (int i = 0; i < 120; ++i) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (f(x1) < f(x2)) {
        b = x2;
      } else {
        a = x1;
      }
    }
    return f(0.5 * (a + b));
  };
  auto to_second = [&](double s) {
    const Vec3 p = c1 + s * u1;
    return golden(-l2, l2, [&](double t) { return (p - c2 - t * u2).norm(); });
  };
  return golden(-l1, l1, to_second);
}

TEST(PrimitiveContact, SegmentSegmentClosestIsTheNearestPair) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 u1 = RandomUnit(rng);
    // A third of the pairs parallel (or nearly), where the closest pair is not unique.
    Vec3 u2 = RandomUnit(rng);
    if (k % 3 == 0) u2 = (k % 2 ? 1.0 : -1.0) * (u1 + 1e-9 * u2).normalized();
    const Vec3 c1(0.05 * uni(rng), 0.05 * uni(rng), 0.05 * uni(rng));
    const Vec3 c2(0.05 * uni(rng), 0.05 * uni(rng), 0.05 * uni(rng));
    const double l1 = 0.04 * (1.0 + uni(rng)) + 1e-3, l2 = 0.04 * (1.0 + uni(rng)) + 1e-3;
    const SegmentSegmentClosest got = ClosestSegmentSegment(c1, u1, l1, c2, u2, l2);
    ASSERT_LE(std::abs(got.s), l1);
    ASSERT_LE(std::abs(got.t), l2);
    // The distance of the pair it names, and no pair nearer (the search only finds more).
    // Golden-section search on 1e-2 m segments: 1e-10.
    EXPECT_NEAR(got.distance_m, (c1 + got.s * u1 - c2 - got.t * u2).norm(), 1e-15) << k;
    EXPECT_NEAR(got.distance_m, SearchedSegmentDistance(c1, u1, l1, c2, u2, l2), 1e-10) << k;
  }
}

// Two round shapes (cylinders or capsules) as FCL objects placed with axes u1, u2 through c1, c2.
struct FclRound {
  static std::shared_ptr<fcl::CollisionGeometry<double>> Make(bool capsule, double r, double l) {
    if (capsule) return std::make_shared<fcl::Capsule<double>>(r, 2 * l);
    return std::make_shared<fcl::Cylinder<double>>(r, 2 * l);
  }
  static Eigen::Isometry3d Pose(const Vec3& c, const Vec3& u) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), u).toRotationMatrix();
    X.translation() = c;
    return X;
  }
};

TEST(PrimitiveContact, RoundShapesApartAreApartAndTheBoundIsBelowTheDistance) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double r1 = 0.03, l1 = 0.06, r2 = 0.025, l2 = 0.04;  // arm links, as in the shipped arms
  for (const bool capsules : {false, true}) {
    fcl::CollisionObject<double> a(FclRound::Make(capsules, r1, l1));
    fcl::CollisionObject<double> b(FclRound::Make(capsules, r2, l2));
    int separated = 0, contacts = 0, bounded = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec3 u1 = RandomUnit(rng), u2 = RandomUnit(rng);
      const Vec3 c1 = Vec3::Zero(), c2(0.12 * uni(rng), 0.12 * uni(rng), 0.12 * uni(rng));
      a.setTransform(FclRound::Pose(c1, u1));
      b.setTransform(FclRound::Pose(c2, u2));
      a.computeAABB();
      b.computeAABB();
      PrimitiveContact pc;
      double bound = 0.0;
      const PrimitiveAnswer got =
          RoundRoundContact(c1, u1, l1, r1, capsules, c2, u2, l2, r2, capsules, &pc, &bound);
      fcl::CollisionRequest<double> creq(4, true);
      fcl::CollisionResult<double> cres;
      fcl::collide(&a, &b, creq, cres);
      if (got == PrimitiveAnswer::kSeparated) {
        ++separated;
        EXPECT_EQ(cres.numContacts(), 0u) << "FCL finds a contact where none can be, " << k;
        // A lower bound on the distance: at most FCL's (GJK stops above the distance, within
        // its tolerance; the capsules' distance is exact, FCL's capsule pair too).
        fcl::DistanceRequest<double> dreq(true, false);
        fcl::DistanceResult<double> dres;
        fcl::distance(&a, &b, dreq, dres);
        EXPECT_LE(bound, dres.min_distance + 1e-9) << k;
        if (capsules) {
          EXPECT_NEAR(bound, dres.min_distance, 1e-9) << k;
        }
        if (!capsules && bound > ClosestSegmentSegment(c1, u1, l1, c2, u2, l2).distance_m - r1 - r2)
          ++bounded;  // a plane parted them by more than the capsules do
      } else if (got == PrimitiveAnswer::kContact) {
        ASSERT_TRUE(capsules);
        ++contacts;
        ASSERT_GT(cres.numContacts(), 0u) << k;
        // Two capsules: exact. FCL's depth (MPR's, along the portal it settles on) is never
        // less; moving the second along the normal by the depth leaves them just touching.
        EXPECT_LE(pc.depth_m, cres.getContact(0).penetration_depth + 1e-6) << k;  // its tolerance
        const SegmentSegmentClosest moved =
            ClosestSegmentSegment(c1, u1, l1, c2 + pc.depth_m * pc.normal, u2, l2);
        EXPECT_NEAR(moved.distance_m, r1 + r2, 1e-12) << k;
      }
    }
    EXPECT_GT(separated, 1000) << capsules;
    if (capsules) {
      EXPECT_GT(contacts, 100);
    } else {
      EXPECT_GT(bounded, 100);  // the planes do serve
    }
    std::printf("%s: %d separated, %d contacts, the planes' bound above the capsules' on %d\n",
                capsules ? "capsule-capsule" : "cylinder-cylinder", separated, contacts, bounded);
  }
}

// The overlap of a sphere (centre p, radius r) with a box, a cylinder or a capsule along n, from
// the support functions; the depth is its minimum over directions.
double SphereOverlap(int kind, const Vec3& h, double l, double radius, const Vec3& p, double r,
                     const Vec3& n) {
  const double nz = std::abs(n.z());
  const double support = kind == 0   ? h.dot(n.cwiseAbs())
                         : kind == 1 ? l * nz + radius * std::sqrt(std::max(0.0, 1.0 - nz * nz))
                                     : l * nz + radius;
  return support - (n.dot(p) - r);
}

TEST(PrimitiveContact, SphereAgainstBoxCylinderAndCapsuleIsFclsAndTheMinimumTranslation) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vec3 h(0.02, 0.03, 0.01);
  const double l = 0.03, radius = 0.02, r = 0.015;
  for (int kind = 0; kind < 3; ++kind) {
    std::shared_ptr<fcl::CollisionGeometry<double>> g;
    if (kind == 0) g = std::make_shared<fcl::Box<double>>(2 * h.x(), 2 * h.y(), 2 * h.z());
    if (kind == 1) g = std::make_shared<fcl::Cylinder<double>>(radius, 2 * l);
    if (kind == 2) g = std::make_shared<fcl::Capsule<double>>(radius, 2 * l);
    fcl::CollisionObject<double> shape(g);
    fcl::CollisionObject<double> ball(std::make_shared<fcl::Sphere<double>>(r));
    shape.computeAABB();
    int contacts = 0, separated = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec3 p(0.06 * uni(rng), 0.06 * uni(rng), 0.06 * uni(rng));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = p;
      ball.setTransform(X);
      ball.computeAABB();
      PrimitiveContact pc;
      double d = 0.0;
      const PrimitiveAnswer got = kind == 0   ? SphereBoxContact(h, p, r, &pc, &d)
                                  : kind == 1 ? SphereCylinderContact(l, radius, p, r, &pc, &d)
                                              : SphereCapsuleContact(l, radius, p, r, &pc, &d);
      ASSERT_NE(got, PrimitiveAnswer::kUndecided) << k;  // never on an axis at random
      if (got == PrimitiveAnswer::kSeparated) {
        ++separated;
        fcl::DistanceRequest<double> req(true, false);
        fcl::DistanceResult<double> res;
        fcl::distance(&shape, &ball, req, res);
        // The sphere's distance is its centre's less r: against FCL's (GJK within its 1e-6
        // tolerance where it has no closed form of its own).
        EXPECT_NEAR(d, res.min_distance, 1e-6) << kind << " " << k;
        EXPECT_GT(d, 0.0);
        continue;
      }
      ++contacts;
      EXPECT_NEAR(d, -pc.depth_m, 1e-15);
      // Moving the sphere along the normal by the depth frees it exactly, and no direction of
      // a dense search frees it sooner.
      EXPECT_NEAR(SphereOverlap(kind, h, l, radius, p, r, pc.normal), pc.depth_m, 1e-12)
          << kind << " " << k;
      double searched = std::numeric_limits<double>::infinity();
      const int grid = 20000;
      for (int i = 0; i < grid; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / grid;
        const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
        const Vec3 n(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
        searched = std::min(searched, SphereOverlap(kind, h, l, radius, p, r, n));
      }
      for (int i = 0; i < 3; ++i) {
        for (const double sgn : {1.0, -1.0}) {
          searched =
              std::min(searched, SphereOverlap(kind, h, l, radius, p, r, sgn * Vec3::Unit(i)));
        }
      }
      EXPECT_GE(searched, pc.depth_m - 1e-12) << kind << " " << k;
      fcl::CollisionRequest<double> req(1, true);
      fcl::CollisionResult<double> res;
      fcl::collide(&shape, &ball, req, res);
      EXPECT_GT(res.numContacts(), 0u) << kind << " " << k;
    }
    EXPECT_GT(contacts, 300) << kind;
    EXPECT_GT(separated, 300) << kind;
  }
}

// A pad pressed flat on a bar of slices, slid along it: the slices' depths, each weighted by its
// length, add up to the pad's depth times the length of bar it covers, whatever the pad's place
// against the slices' ends, and every normal is square to the bar.
TEST(PrimitiveContact, ABarOfSlicesPressesAsOneBarWhereverAPadLies) {
  const Vec3 h(0.00625, 0.006, 0.035);  // a finger pad's box: 12.5 mm along the bar
  const double r = 0.01, l = 0.00625;   // the bar's slices, each 12.5 mm long
  const int slices = 8;
  const double depth = 2e-3;
  const Vec3 u = Vec3::UnitX();
  double previous = -1.0;
  for (int k = 0; k <= 400; ++k) {
    // The pad's centre moves 25 mm along the bar in 0.0625 mm steps, over slice ends and
    // beyond the bar's last slice.
    const double slide = -0.0125 + 0.025 * k / 400.0;
    double weighted = 0.0;  // Σ depth × slice length
    for (int i = 0; i < slices; ++i) {
      const double x = -0.05 + (i + 0.5) * 2 * l - slide;  // the slice's centre, pad frame
      const Vec3 c(x, -(h.y() + r - depth), 0.0);
      PrimitiveContact pc;
      const PrimitiveAnswer a = BoxBarSliceContact(h, c, u, l, r, true, true, &pc);
      if (a != PrimitiveAnswer::kContact) continue;
      EXPECT_LT(std::abs(pc.normal.dot(u)), 1e-12) << k << " " << i;  // square to the bar
      EXPECT_LT((pc.normal + Vec3::UnitY()).norm(), 1e-12) << k << " " << i;
      weighted += pc.depth_m * 2 * l;
    }
    // The length of bar the pad covers: its 12.5 mm, less what lies past the bar's end (at
    // +0.05 m in the bar's frame, the pad's centre at slide).
    const double covered =
        std::max(0.0, std::min(h.x(), 0.05 - slide) - std::max(-h.x(), -0.05 - slide));
    EXPECT_NEAR(weighted, depth * covered, 1e-15) << k;
    // No step of the force as the pad's edge crosses a slice's end: at most the change of the
    // covered length, 0.0625 mm, times the depth.
    if (previous >= 0.0) {
      EXPECT_LE(std::abs(weighted - previous), depth * 0.0625e-3 + 1e-15) << k;
    }
    previous = weighted;
  }
}

TEST(PrimitiveContact, AnOpenSliceNeverPushesAlongTheBarAndAClosedOneIsTheCylinder) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Vec3 h(0.00625, 0.006, 0.035);
  const double r = 0.01, l = 0.00625;
  int contacts = 0, beyond = 0;
  double beyond_depth = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 u = RandomUnit(rng);
    const Vec3 c(0.02 * uni(rng), 0.02 * uni(rng), 0.04 * uni(rng));
    PrimitiveContact open, closed, cylinder;
    const PrimitiveAnswer a = BoxBarSliceContact(h, c, u, l, r, true, true, &open);
    const PrimitiveAnswer b = BoxBarSliceContact(h, c, u, l, r, false, false, &closed);
    EXPECT_EQ(b, BoxCylinderContact(h, c, u, l, r, &cylinder)) << k;
    if (b == PrimitiveAnswer::kContact) {
      EXPECT_EQ(closed.depth_m, cylinder.depth_m) << k;
    }
    if (a != PrimitiveAnswer::kContact) continue;
    ++contacts;
    EXPECT_LT(std::abs(open.normal.dot(u)), 1e-12) << k;
    // No deeper than the box's overlap with the bar along the normal.
    EXPECT_LE(open.depth_m, Overlap(h, c, u, l, r, false, open.normal) + 1e-15) << k;
    // The slice answers for the box's reach along the whole bar's radius within its stretch of
    // the axis: a box tilted across the bar whose penetrating corner lies over the next slice is
    // counted here too (the slice's own cylinder is clear of it).
    if (b != PrimitiveAnswer::kContact) {
      ++beyond;
      beyond_depth = std::max(beyond_depth, open.depth_m);
    }
  }
  std::printf(
      "open slice: %d contacts, %d of them where the slice's own cylinder is clear (at "
      "most %.3g m deep)\n",
      contacts, beyond, beyond_depth);
  EXPECT_GT(contacts, 300);
  // Measured: 24 of 1,769, at most 2.2 mm (a box 70 mm long tilted across the bar).
  EXPECT_LE(beyond, contacts / 40);
  EXPECT_LT(beyond_depth, 3e-3);
}

}  // namespace
}  // namespace zerog
