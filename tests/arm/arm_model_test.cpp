#include "arm/arm_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "meshed_arm.hpp"

namespace zerog {
namespace {

namespace fs = std::filesystem;

// A two-joint arm whose links are meshes: the base through package://, the first link by a
// path relative to the URDF, the tool link a primitive.
std::string MeshedUrdf(const std::string& base_mesh, const std::string& link_mesh) {
  return R"(<?xml version="1.0"?>
<robot name="meshed">
  <link name="base_link">
    <collision><geometry><mesh filename=")" +
         base_mesh + R"("/></geometry></collision>
  </link>
  <link name="link1">
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><mesh filename=")" +
         link_mesh + R"(" scale="1 1 2"/></geometry>
    </collision>
  </link>
  <link name="tool0">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="tool0"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/>
  </joint>
</robot>
)";
}

struct MeshedArm {
  test::ScratchDir dir{"arm_model"};
  fs::path urdf = dir.path() / "robot/urdf/meshed.urdf";
  MeshedArm() {
    const test::TestMesh c = test::CylinderMesh(0.05, 0.1, 32);
    test::WriteStl(dir.path() / "src/pkg/meshes/base.stl", c);
    test::WriteObj(dir.path() / "robot/urdf/meshes/link1.obj", c);
  }
  ResourcePaths Paths() const {
    return MakeResourcePaths(urdf, {(dir.path() / "src").string()}, nullptr);
  }
};

TEST(ArmModel, MeshLinksLoadThroughPackageAndRelativePaths) {
  MeshedArm a;
  const ArmModel m = LoadArmUrdf(MeshedUrdf("package://pkg/meshes/base.stl", "meshes/link1.obj"),
                                 a.urdf.string(), "", "", a.Paths());
  ASSERT_EQ(m.base_shapes.size(), 1u);
  EXPECT_EQ(m.base_shapes[0].kind, LinkShape::Kind::kMesh);
  EXPECT_EQ(m.base_shapes[0].mesh->file, (a.dir.path() / "src/pkg/meshes/base.stl").string());
  ASSERT_EQ(m.link_shapes.size(), 2u);
  const LinkShape& s = m.link_shapes[0][0];
  EXPECT_EQ(s.kind, LinkShape::Kind::kMesh);
  EXPECT_EQ(s.size, Vec3(1, 1, 2));
  EXPECT_NEAR(s.p_L.z(), 0.1, 1e-15);
  double z_max = 0.0;  // scale 2 along z: the 0.1 m cylinder spans ±0.1 m
  for (const Vec3& v : *s.mesh->hull.vertices_M) z_max = std::max(z_max, v.z());
  EXPECT_NEAR(z_max, 0.1, 1e-6 * 0.2);  // the hull's rounding (arm/mesh_geometry.cpp)
  EXPECT_EQ(m.link_shapes[1][0].kind, LinkShape::Kind::kSphere);
  EXPECT_EQ(m.dof(), 2);
}

// <visual> meshes are read for drawing (no hull), beside the collision shapes they leave alone.
TEST(ArmModel, VisualMeshesAreReadForDrawing) {
  test::ScratchDir dir("arm_visuals");
  const test::MeshedArmFiles f = test::WriteMeshedArm(dir.path(), 16, test::MeshedAs::kVisual, 1.5);
  std::string xml;
  {
    std::ifstream in(f.urdf);
    xml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const ArmModel m = LoadArmUrdf(xml, f.urdf.string(), "", "",
                                 MakeResourcePaths(f.urdf, {f.package_root.string()}, nullptr));
  ASSERT_EQ(m.base_visuals.size(), 1u);
  EXPECT_EQ(m.base_shapes[0].kind, LinkShape::Kind::kCylinder);
  const LinkShape& v = m.base_visuals[0];
  EXPECT_EQ(v.kind, LinkShape::Kind::kMesh);
  EXPECT_EQ(v.mesh->hull.vertices_M, nullptr);  // drawing only
  EXPECT_EQ(v.p_L, m.base_shapes[0].p_L);
  double r_max = 0.0;  // the base cylinder's 0.08 m radius, scaled by 1.5
  for (const Vec3& p : v.mesh->mesh.vertices_M) r_max = std::max(r_max, p.head<2>().norm());
  EXPECT_NEAR(r_max, 0.12, 1e-6);  // float coordinates (assimp)
  ASSERT_EQ(m.link_visuals.size(), m.link_shapes.size());
  int with_visuals = 0;
  for (const auto& l : m.link_visuals) with_visuals += !l.empty();
  EXPECT_EQ(with_visuals,
            7);  // the seven links after the base with a cylinder; the flange has none
}

TEST(ArmModel, EveryOffendingLinkIsListedWithItsLine) {
  MeshedArm a;
  std::string xml = MeshedUrdf("package://pkg/meshes/nothere.stl", "meshes/gone.obj");
  // A third problem, in a joint: it is listed with the links'.
  xml.replace(xml.find("velocity=\"1\""), 12, "velocity=\"0\"");
  try {
    LoadArmUrdf(xml, a.urdf.string(), "", "", a.Paths());
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    const std::string u = a.urdf.string();
    EXPECT_NE(what.find("3 problems:"), std::string::npos) << what;
    EXPECT_NE(
        what.find(u +
                  ":3: link 'base_link' collision 1: mesh "
                  "'package://pkg/meshes/nothere.stl' not found; looked in " +
                  (a.dir.path() / "src/pkg/meshes/nothere.stl").string() + " (arm.package_path)"),
        std::string::npos)
        << what;
    EXPECT_NE(
        what.find(u +
                  ":6: link 'link1' collision 1: mesh 'meshes/gone.obj' not found; "
                  "looked in " +
                  (a.urdf.parent_path() / "meshes/gone.obj").string() + " (the URDF's folder)"),
        std::string::npos)
        << what;
    EXPECT_NE(what.find(u + ":15: joint 'j1' needs a positive <limit velocity"), std::string::npos)
        << what;
  }
}

TEST(ArmModel, XacroTextIsToldToBeExpanded) {
  const std::string xml =
      "<robot xmlns:xacro='http://www.ros.org/wiki/xacro' name='x'><xacro:macro name='m'/>"
      "<link name='a'/><xacro:m/>";
  try {
    LoadArmUrdf(xml, "panda.urdf");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("uses xacro macros: expand it first"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace zerog
