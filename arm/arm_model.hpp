// An arm described in URDF, read with urdfdom and turned into a KDL chain from a base link to a
// tool link, with the joints' limits and the links' collision primitives.
//
// Frames: B the arm base (the base link's frame), L_i the frame of chain segment i (the child
// link of its joint), T the tool frame (the chain's last segment). Only revolute, continuous and
// fixed joints are accepted; collision geometry is boxes, cylinders, spheres (convex primitives,
// docs/design.md §6) or meshes, each mesh standing in by its convex hull (arm/mesh_geometry.hpp,
// docs/arms.md). Mesh files are found through `ResourcePaths` (arm/resource_path.hpp).
#pragma once

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <memory>
#include <string>
#include <vector>

#include "arm/mesh_geometry.hpp"
#include "arm/resource_path.hpp"
#include "core/rotation.hpp"

namespace zerog {

struct LinkShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind{Kind::kSphere};
  // box: half extents; cylinder: (radius, length, 0); sphere: (r, 0, 0); mesh: its scale
  Vec3 size{Vec3::Zero()};
  std::shared_ptr<const MeshGeometry> mesh;  // kMesh: the mesh and its hull, scaled
  Vec3 p_L{Vec3::Zero()};  // pose of the shape in its link frame (cylinder axis: shape z)
  Quat q_L{Quat::Identity()};
};

struct ArmModel {
  std::string name;
  KDL::Chain chain;  // base link → tool link; segment i carries link `link_names[i]`
  std::vector<std::string> link_names;              // per segment
  std::vector<std::vector<LinkShape>> link_shapes;  // per segment
  std::vector<LinkShape> base_shapes;               // of the base link itself (fixed in the world)
  // What the links look like (<visual>), for drawing: meshes without hulls, and primitives. Empty
  // for a link without visual elements: it is drawn by its collision shapes.
  std::vector<std::vector<LinkShape>> link_visuals;  // per segment
  std::vector<LinkShape> base_visuals;
  std::vector<std::string> joint_names;  // movable joints, in chain order
  Eigen::VectorXd q_min_rad, q_max_rad, qd_max_rad_s;
  // Sum of the segment lengths after the first movable joint: no tool position farther than this
  // from `shoulder_B` is reachable.
  double reach_m{0.0};
  Vec3 shoulder_B{Vec3::Zero()};  // the first movable joint's origin in B at q = 0
  int dof() const { return static_cast<int>(joint_names.size()); }
};

// Parses URDF text. `where` names the source in messages. Empty link names choose the root link
// and the single leaf below it; mesh files are resolved through `paths`. Throws
// std::runtime_error with a message naming `where`; the problems of links and joints (geometry,
// mesh files, limits) are all listed, each as "where:LINE: link 'NAME' ...".
ArmModel LoadArmUrdf(const std::string& xml, const std::string& where,
                     const std::string& base_link = "", const std::string& tool_link = "",
                     const ResourcePaths& paths = {});
// The shipped space_arm7 (arm/models/space_arm7.urdf, compiled into the program).
const std::string& ShippedArmUrdf();

}  // namespace zerog
