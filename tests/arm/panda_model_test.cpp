// The second shipped arm, arm/models/panda: its URDF against the published modified
// Denavit–Hartenberg table it was written from, and its meshes as contact hulls.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "arm/arm_model.hpp"
#include "arm/kinematics.hpp"
#include "arm/mesh_geometry.hpp"
#include "arm/resource_path.hpp"
#include "core/random.hpp"

namespace zerog {
namespace {

const std::filesystem::path kUrdf =
    std::filesystem::path(ZEROG_SOURCE_DIR) / "arm" / "models" / "panda" / "panda.urdf";

ArmModel LoadPanda() {
  std::ifstream in(kUrdf);
  std::stringstream xml;
  xml << in.rdbuf();
  return LoadArmUrdf(xml.str(), kUrdf.string(), "", "", MakeResourcePaths(kUrdf, {}));
}

// Craig's modified DH: frame i-1 to frame i is RotX(α) TransX(a) TransZ(d) RotZ(q). The table is
// the one scripts/make_panda_arm.py holds (Franka's published parameters), written out again here
// so that the URDF the script derived from it is checked against the convention, not against
// itself.
Eigen::Isometry3d DhForward(const Eigen::VectorXd& q) {
  struct Row {
    double a_m, d_m, alpha_rad;
  };
  const double h = M_PI / 2;
  const Row rows[7] = {{0, 0.333, 0},        {0, 0, -h}, {0, 0.316, h}, {0.0825, 0, h},
                       {-0.0825, 0.384, -h}, {0, 0, h},  {0.088, 0, h}};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    X = X * Eigen::AngleAxisd(rows[i].alpha_rad, Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(rows[i].a_m, 0, 0) * Eigen::Translation3d(0, 0, rows[i].d_m) *
        Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
  }
  // Flange 0.107 m along z7, then the tool frame turned −45° about it.
  return X * Eigen::Translation3d(0, 0, 0.107) *
         Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ());
}

TEST(PandaArm, LoadsWithThePublishedLimitsAndRates) {
  const ArmModel m = LoadPanda();
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.joint_names.front(), "panda_joint1");
  // Franka's datasheet: joint 4 only bends one way, joint 6 mostly the other.
  EXPECT_DOUBLE_EQ(m.q_max_rad[3], -0.0698);
  EXPECT_DOUBLE_EQ(m.q_min_rad[5], -0.0175);
  EXPECT_DOUBLE_EQ(m.qd_max_rad_s[0], 2.175);
  EXPECT_DOUBLE_EQ(m.qd_max_rad_s[6], 2.61);
  // Every link but the flange and the tool frame has collision hulls and a visual mesh.
  int meshed = 0;
  for (std::size_t i = 0; i < m.link_shapes.size(); ++i) {
    for (const LinkShape& s : m.link_shapes[i]) meshed += s.kind == LinkShape::Kind::kMesh;
  }
  EXPECT_EQ(meshed, 10);  // links 1..7: 2, 1, 2, 1, 2, 1, 1 collision elements
  ASSERT_EQ(m.base_shapes.size(), 1u);
  EXPECT_EQ(m.base_visuals.size(), 1u);
}

// At random joint vectors the URDF's tool frame (through KDL) is the DH product's, to round-off
// of a few dozen operations on metre-sized numbers (1e-12 m, 1e-12 rad).
TEST(PandaArm, ForwardKinematicsIsThePublishedDhTable) {
  ArmKinematics arm(LoadPanda());
  const ArmModel& m = arm.model();
  Rng rng(11);
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = m.q_min_rad[i] + (m.q_max_rad[i] - m.q_min_rad[i]) * rng.Uniform();
    }
    const Eigen::Isometry3d urdf = arm.Forward(q);
    const Eigen::Isometry3d dh = DhForward(q);
    EXPECT_LT((urdf.translation() - dh.translation()).norm(), 1e-12) << k;
    EXPECT_LT(Eigen::AngleAxisd(urdf.linear().transpose() * dh.linear()).angle(), 1e-12) << k;
  }
  // The zero pose in numbers a user can check against the datasheet's drawing: the flange 0.088 m
  // out along x, 0.926 m up (0.333 + 0.316 + 0.384 − 0.107), facing down.
  const Eigen::Isometry3d zero = arm.Forward(Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(zero.translation().x(), 0.088, 1e-12);
  EXPECT_NEAR(zero.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(zero.translation().z(), 0.926, 1e-12);
  EXPECT_NEAR(zero.linear().col(2).z(), -1.0, 1e-12);
}

// Each collision element is a capsule or cylinder written as a closed convex mesh, so its hull is
// the mesh itself: no vertex outside it beyond round-off (the mesh is stored in single precision,
// 1e-7 m on a 0.5 m link), and the same volume. Link 2's capsule (r 0.06 m, 0.137 m between the
// centres) as 12 sides and 2 rings per cap holds 93.1 % of the round capsule's volume (the
// polyhedron's volume by the divergence theorem, computed with the script's own generator).
TEST(PandaArm, CollisionMeshesAreTheirOwnHulls) {
  const ArmModel m = LoadPanda();
  for (const auto& link : m.link_shapes) {
    for (const LinkShape& s : link) {
      ASSERT_EQ(s.kind, LinkShape::Kind::kMesh);
      EXPECT_TRUE(s.mesh->closed) << s.mesh->file;
      EXPECT_LT(s.mesh->max_vertex_outside_m, 1e-6) << s.mesh->file;
      EXPECT_NEAR(s.mesh->hull.volume_m3, s.mesh->mesh_volume_m3, 1e-6 * s.mesh->mesh_volume_m3)
          << s.mesh->file;
    }
  }
  const LinkShape& s = m.link_shapes[1].front();  // segment 1 carries panda_link2
  const double r = 0.06, len = 0.47 - 0.333;
  const double capsule = M_PI * r * r * len + 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(s.mesh->hull.volume_m3 / capsule, 0.9313, 1e-3);
}

}  // namespace
}  // namespace zerog
