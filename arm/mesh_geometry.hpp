// Mesh geometry of an arm link: a mesh file (STL, OBJ or COLLADA .dae) read with assimp, scaled
// as the URDF element says, and the convex hull of its vertices that stands in for it in contact
// queries (FCL's mesh penetration depth is not meaningful; a convex shape's is).
//
// One hull per mesh file: every mesh of every node in the file, with the nodes' transforms, goes
// into one point set. A URDF link with several collision elements gets one hull per element, so a
// link that one hull would fill in too coarsely (an L-shaped bracket, a fork) is written as several
// collision elements, one per convex part (docs/arms.md).
//
// Frames: M the mesh file's frame, scaled (the URDF collision or visual element's frame).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/rotation.hpp"

namespace zerog {

struct TriangleMesh {
  std::vector<Vec3> vertices_M;  // welded: equal positions share one index
  std::vector<std::array<int, 3>> triangles;
};

struct ConvexHull {
  std::shared_ptr<const std::vector<Vec3>> vertices_M;
  // FCL's face encoding: per face its vertex count, then its vertex indices, counter-clockwise
  // seen from outside.
  std::shared_ptr<const std::vector<int>> faces;
  int face_count{0};
  double volume_m3{0.0};
};

struct MeshGeometry {
  std::string file;  // the resolved path
  Vec3 scale{Vec3::Ones()};
  TriangleMesh mesh;
  // Closed: every edge is shared by exactly two triangles, so the mesh bounds a volume.
  bool closed{false};
  double mesh_volume_m3{0.0};  // |signed volume|, meaningful when closed
  ConvexHull hull;
  // The check of the hull against the mesh: the farthest a mesh vertex lies outside the hull's
  // face planes (≤ the tolerance, or the load fails).
  double max_vertex_outside_m{0.0};
};

// Reads `file` with assimp, scales it, builds and checks its hull. Cached per (file, scale) for
// the life of the process: every trial of a batch reads a mesh once. Throws std::runtime_error
// with a message that names the file.
// For drawing only (with_hull false), the mesh is read and scaled without a hull or its check:
// visual meshes are often open and far finer than collision ones.
std::shared_ptr<const MeshGeometry> LoadMeshGeometry(const std::filesystem::path& file,
                                                     const Vec3& scale, bool with_hull = true);

// The pieces, for tests: the hull of a point set (Bullet's btConvexHullComputer), a mesh's
// closedness and volume. ComputeConvexHull throws std::runtime_error for a flat or empty set.
ConvexHull ComputeConvexHull(const std::vector<Vec3>& points_M);
bool IsClosed(const TriangleMesh& mesh);
double MeshVolume(const TriangleMesh& mesh);
// The largest signed distance of a point outside the hull's face planes (≤ 0: all inside).
double MaxOutside(const ConvexHull& hull, const std::vector<Vec3>& points_M);
// The hull as triangles (fans of its faces), for drawing.
TriangleMesh HullTriangles(const ConvexHull& hull);

}  // namespace zerog
