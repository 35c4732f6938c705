#include "arm/mesh_geometry.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "mesh_files.hpp"

namespace zerog {
namespace {

constexpr double kR = 0.05, kL = 0.20;
constexpr int kN = 64;

// The N-gon prism's volume: N triangles of area r² sin(2π/N) / 2, times the length.
double PrismVolume(double r, double l, int n) {
  return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n) * l;
}

// assimp holds coordinates as floats (6e-8 relative), and the hull's vertices are the mesh's own
// (arm/mesh_geometry.cpp moves them back from Bullet's grid): volumes, cubic in the coordinates,
// agree with the exact ones to ~2e-7 relative; 1e-6 is that with margin.
constexpr double kHullRelative = 1e-6;

TEST(MeshGeometry, StlAndObjCylindersGiveTheSameCheckedHull) {
  test::ScratchDir dir("mesh_geometry");
  const test::TestMesh m = test::CylinderMesh(kR, kL, kN);
  test::WriteStl(dir.path() / "c.stl", m);
  test::WriteObj(dir.path() / "c.obj", m);
  for (const char* name : {"c.stl", "c.obj"}) {
    SCOPED_TRACE(name);
    const auto g = LoadMeshGeometry(dir.path() / name, Vec3::Ones());
    EXPECT_TRUE(g->closed);
    EXPECT_EQ(g->mesh.vertices_M.size(), 2u * kN + 2u);  // welded
    EXPECT_EQ(g->mesh.triangles.size(), 4u * kN);
    const double v = PrismVolume(kR, kL, kN);
    EXPECT_NEAR(g->mesh_volume_m3, v, kHullRelative * v);
    EXPECT_NEAR(g->hull.volume_m3, v, kHullRelative * v);
    EXPECT_GE(g->hull.volume_m3, g->mesh_volume_m3 * (1.0 - kHullRelative));
    // N side faces and two caps (the centre vertices are not hull vertices).
    EXPECT_EQ(g->hull.face_count, kN + 2);
    EXPECT_EQ(g->hull.vertices_M->size(), 2u * kN);
    EXPECT_LE(g->max_vertex_outside_m, kHullRelative * kL);
  }
}

// COLLADA as URDF tools show it: in the file's <unit>, and with its coordinates as written
// whatever its <up_axis> (rviz and Gazebo do not turn a Z_UP file to y-up).
TEST(MeshGeometry, ColladaIsReadInItsUnitAsWritten) {
  test::ScratchDir dir("mesh_dae");
  for (const char* up : {"Z_UP", "Y_UP"}) {
    SCOPED_TRACE(up);
    const std::string name = std::string("c_") + up + ".dae";
    test::WriteDae(dir.path() / name, test::CylinderMesh(kR, kL, kN), 0.01, up);
    const auto g = LoadMeshGeometry(dir.path() / name, Vec3::Ones());
    EXPECT_TRUE(g->closed);
    EXPECT_NEAR(g->hull.volume_m3, PrismVolume(kR, kL, kN), kHullRelative * g->hull.volume_m3);
    Vec3 hi = Vec3::Constant(-1.0);
    for (const Vec3& v : *g->hull.vertices_M) hi = hi.cwiseMax(v);
    EXPECT_NEAR(hi.z(), 0.5 * kL, kHullRelative * kL);  // the axis stays along z
    EXPECT_NEAR(hi.x(), kR, kHullRelative * kL);
  }
}

TEST(MeshGeometry, ScaleAppliesPerAxisAndIsCachedPerFileAndScale) {
  test::ScratchDir dir("mesh_scale");
  test::WriteStl(dir.path() / "c.stl", test::CylinderMesh(kR, kL, kN));
  const auto a = LoadMeshGeometry(dir.path() / "c.stl", Vec3(2, 2, 0.5));
  const auto b = LoadMeshGeometry(dir.path() / "c.stl", Vec3(2, 2, 0.5));
  const auto c = LoadMeshGeometry(dir.path() / "c.stl", Vec3::Ones());
  EXPECT_EQ(a.get(), b.get());  // read once
  EXPECT_NE(a.get(), c.get());
  // Volume scales with the product of the factors: 2 · 2 · 0.5.
  EXPECT_NEAR(a->hull.volume_m3, 2.0 * c->hull.volume_m3, kHullRelative * a->hull.volume_m3);
  double z_max = 0.0;
  for (const Vec3& v : *a->hull.vertices_M) z_max = std::max(z_max, v.z());
  EXPECT_NEAR(z_max, 0.25 * kL, kHullRelative * kL);
}

TEST(MeshGeometry, FacesWindOutward) {
  // Every face plane has the whole hull on its inner side: the centre is inside all of them.
  test::ScratchDir dir("mesh_winding");
  test::WriteObj(dir.path() / "c.obj", test::CylinderMesh(kR, kL, 12));
  const auto g = LoadMeshGeometry(dir.path() / "c.obj", Vec3::Ones());
  EXPECT_LT(MaxOutside(g->hull, {Vec3::Zero()}), -0.9 * kR * std::cos(std::numbers::pi / 12));
}

TEST(MeshGeometry, AFlatOrUnreadableMeshIsAnErrorNamingTheFile) {
  test::ScratchDir dir("mesh_bad");
  test::TestMesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  flat.triangles = {{{0, 1, 2}}, {{1, 3, 2}}};
  test::WriteObj(dir.path() / "flat.obj", flat);
  test::WriteText(dir.path() / "junk.stl", "not a mesh at all");
  test::WriteText(dir.path() / "model.ply", "ply");
  for (const char* name : {"flat.obj", "junk.stl", "model.ply"}) {
    try {
      LoadMeshGeometry(dir.path() / name, Vec3::Ones());
      ADD_FAILURE() << name << " loaded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(LoadMeshGeometry(dir.path() / "flat.obj", Vec3(1, 0, 1)), std::runtime_error);
}

TEST(MeshGeometry, AnOpenMeshStillGetsAContainingHull) {
  // A cylinder without its caps is not closed (no volume check) but its hull is the same prism.
  test::ScratchDir dir("mesh_open");
  test::TestMesh m = test::CylinderMesh(kR, kL, kN);
  std::vector<std::array<int, 3>> sides;
  for (std::size_t i = 0; i < m.triangles.size(); i += 4) {
    sides.push_back(m.triangles[i]);
    sides.push_back(m.triangles[i + 1]);
  }
  m.triangles = sides;
  test::WriteStl(dir.path() / "tube.stl", m);
  const auto g = LoadMeshGeometry(dir.path() / "tube.stl", Vec3::Ones());
  EXPECT_FALSE(g->closed);
  EXPECT_NEAR(g->hull.volume_m3, PrismVolume(kR, kL, kN), kHullRelative * g->hull.volume_m3);
}

}  // namespace
}  // namespace zerog
