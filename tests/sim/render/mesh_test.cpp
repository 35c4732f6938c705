// The generated meshes are closed where they should be, wound outward, and enclose the volume of
// the shape they stand for (divergence theorem over the triangles against the analytic volume).
#include "sim/render/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace zerog::render {
namespace {

Eigen::Vector3d P(const Mesh& m, std::uint32_t i) {
  return {m.vertices[6 * i], m.vertices[6 * i + 1], m.vertices[6 * i + 2]};
}
Eigen::Vector3d N(const Mesh& m, std::uint32_t i) {
  return {m.vertices[6 * i + 3], m.vertices[6 * i + 4], m.vertices[6 * i + 5]};
}

// V = Σ (a · (b × c)) / 6 over the triangles: the enclosed volume for a closed surface wound
// counter-clockwise seen from outside (negative when wound inward).
double Volume(const Mesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    v += P(m, m.indices[t]).dot(P(m, m.indices[t + 1]).cross(P(m, m.indices[t + 2])));
  }
  return v / 6.0;
}

// Every non-degenerate triangle's geometric normal (from its winding) on the side of its vertex
// normals: the shading and the winding agree.
void ExpectWoundOutward(const Mesh& m) {
  int checked = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const auto a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const Eigen::Vector3d g = (P(m, b) - P(m, a)).cross(P(m, c) - P(m, a));
    if (g.norm() < 1e-12) continue;  // poles of a sphere: zero-area triangles
    EXPECT_GT(g.dot(N(m, a) + N(m, b) + N(m, c)), 0.0) << "triangle " << t / 3;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// Closed and consistently wound: every edge between two distinct points is crossed once in each
// direction (points compared at 1 µm, as seams repeat them). The renderer culls the back faces
// of meshes marked closed, which shows through a hole or a flipped triangle.
void ExpectClosed(const Mesh& m) {
  using Key = std::tuple<long, long, long>;
  auto key = [&](std::uint32_t i) {
    const Eigen::Vector3d p = P(m, i) * 1e6;
    return Key{std::lround(p.x()), std::lround(p.y()), std::lround(p.z())};
  };
  std::map<std::pair<Key, Key>, int> edges;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const Key a = key(m.indices[t + k]), b = key(m.indices[t + (k + 1) % 3]);
      if (a != b) ++edges[{a, b}];
    }
  }
  int open = 0;
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    open += back == edges.end() || back->second != n;
  }
  EXPECT_EQ(open, 0);
  EXPECT_TRUE(m.closed);
}

TEST(Mesh, TheSolidsAreClosedAndMeshesFromFilesAreNot) {
  ExpectClosed(Box({0.1, 0.2, 0.3}));
  ExpectClosed(Sphere(0.1));
  ExpectClosed(Cylinder(0.03, 0.5));
  ExpectClosed(Tube(0.033, 0.03, 0.05, 24));
  ExpectClosed(Capsule(0.03, 0.5));
  ExpectClosed(Torus(0.15, 0.005, 64, 6));
  ExpectClosed(Cone(0.05, 0.1));
  ExpectClosed(Arrow(0.06, 0.16, 0.3));
  ExpectClosed(Lattice(0.18, 0.0025, 6, 4));
  // Read from a file: maybe open, maybe wound either way, so drawn with both faces.
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_FALSE(Triangles(p, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}).closed);
  Mesh m = Box({0.1, 0.1, 0.1});
  m.Append(Triangles(p, {{0, 2, 1}}));
  EXPECT_FALSE(m.closed);
}

TEST(Mesh, BoxIsExact) {
  const Mesh m = Box({0.1, 0.2, 0.3});
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_NEAR(Volume(m), 8 * 0.1 * 0.2 * 0.3, 1e-7);  // float vertices: ~1e-7 relative
  ExpectWoundOutward(m);
}

TEST(Mesh, SphereVolumeConvergesToFourThirdsPiRCubed) {
  // A polyhedron inscribed in the sphere: its volume is below 4/3 π r³ by O(1/n²) — about 1 %
  // for 24 × 12 segments, 0.1 % for 96 × 48.
  const double r = 0.18, exact = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double coarse = Volume(Sphere(r, 24, 12)), fine = Volume(Sphere(r, 96, 48));
  EXPECT_LT(coarse, exact);
  EXPECT_NEAR(coarse / exact, 1.0, 0.03);
  EXPECT_NEAR(fine / exact, 1.0, 0.002);
  EXPECT_GT(std::abs(coarse - exact), 8.0 * std::abs(fine - exact));  // second order: ~16×
  ExpectWoundOutward(Sphere(r));
}

TEST(Mesh, CylinderAndCapsuleVolumes) {
  // Inscribed n-gon: area n/2 r² sin(2π/n) of the circle's π r².
  const double r = 0.03, l = 0.5, n = 24;
  const double polygon = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
  EXPECT_NEAR(Volume(Cylinder(r, l, 24)), polygon * l, 1e-9);
  ExpectWoundOutward(Cylinder(r, l));
  const double capsule = std::numbers::pi * r * r * (l + 4.0 / 3.0 * r);
  EXPECT_NEAR(Volume(Capsule(r, l, 64)) / capsule, 1.0, 0.01);
  ExpectWoundOutward(Capsule(r, l));
}

TEST(Mesh, TubeEnclosesTheAnnulus) {
  const double ro = 0.033, ri = 0.03, l = 0.05, n = 40;
  const double k = 0.5 * n * std::sin(2 * std::numbers::pi / n);  // n-gon area per r²
  EXPECT_NEAR(Volume(Tube(ro, ri, l, 40)), k * (ro * ro - ri * ri) * l, 1e-9);
  ExpectWoundOutward(Tube(ro, ri, l));
}

TEST(Mesh, TorusVolumeIsPappus) {
  // Pappus: V = (π r²)(2π R); polygonal in both directions, so within ~1 % at 96 × 16.
  const double R = 0.15, r = 0.005;
  const double exact = std::numbers::pi * r * r * 2 * std::numbers::pi * R;
  EXPECT_NEAR(Volume(Torus(R, r, 96, 16)) / exact, 1.0, 0.03);
  ExpectWoundOutward(Torus(R, r));
}

TEST(Mesh, AppendMovesPointsAndRotatesNormals) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(1, -2, 0.5);
  Mesh m;
  m.Append(Box({0.1, 0.1, 0.1}), X);
  // A rigid motion keeps the volume and the winding; float vertices 2 m from the origin make
  // terms of ~8 m³ that cancel, hence ~1e-5 of round-off.
  EXPECT_NEAR(Volume(m), 0.008, 5e-5);
  ExpectWoundOutward(m);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) EXPECT_NEAR(N(m, i).norm(), 1.0, 1e-6);
}

}  // namespace
}  // namespace zerog::render
