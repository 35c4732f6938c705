// Triangle meshes generated from the simulation's own geometry (the drone's, the contact
// shapes', the arm's): positions and outward normals, indexed triangles, counter-clockwise seen
// from outside. Curved surfaces use as many segments as a 1280-pixel frame needs to look round.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace zerog::render {

struct Mesh {
  std::vector<float> vertices;  // x, y, z, nx, ny, nz per vertex
  std::vector<std::uint32_t> indices;
  // A closed surface wound outward (the generated solids): from outside its back faces are
  // hidden by its front faces and its light-facing triangles cast its whole shadow, so the
  // renderer culls the others. Meshes read from files may be open or wound either way: false.
  bool closed{false};
  std::size_t vertex_count() const { return vertices.size() / 6; }
  std::size_t triangle_count() const { return indices.size() / 3; }
  // Adds `other` moved by X (normals rotated); the sum is closed where both parts are.
  void Append(const Mesh& other, const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity());
};

Mesh Box(const Eigen::Vector3d& half_extents_m);
Mesh Sphere(double radius_m, int slices = 24, int stacks = 12);
// Axis along z, centred on the origin, closed with flat caps.
Mesh Cylinder(double radius_m, double length_m, int slices = 24);
// An open duct: outer and inner wall and the two annular rims; axis z, centred.
Mesh Tube(double outer_radius_m, double inner_radius_m, double length_m, int slices = 40);
// Axis z, centred: a cylinder of `length_m` with hemispherical ends.
Mesh Capsule(double radius_m, double length_m, int slices = 16);
// Ring in the x–y plane about the z axis: radius of the centre line and of the tube.
Mesh Torus(double radius_m, double tube_radius_m, int segments = 96, int sides = 8);
// A cone on the x–y plane pointing up z (base at 0, tip at height).
Mesh Cone(double radius_m, double height_m, int slices = 24);
// An arrow along +z from the origin: shaft and head, total length 1 (scaled when drawn).
Mesh Arrow(double shaft_radius, double head_radius, double head_length);
// Flat-shaded triangles from a list of positions and triangles (counter-clockwise from outside):
// a mesh read from a file, or a convex hull's faces after fanning.
Mesh Triangles(const std::vector<Eigen::Vector3d>& positions_m,
               const std::vector<std::array<int, 3>>& triangles);
// A convex polytope in FCL's face encoding (per face its vertex count, then its indices,
// counter-clockwise seen from outside), each face flat.
Mesh Polytope(const std::vector<Eigen::Vector3d>& vertices_m, const std::vector<int>& faces);
// A spherical lattice: `meridians` great circles through the z axis and `parallels` circles of
// latitude, each a thin torus of tube radius `wire_m`, with `great_segments` and
// `parallel_segments` along the circles and `sides` around the wire.
Mesh Lattice(double radius_m, double wire_m, int meridians, int parallels, int great_segments = 40,
             int parallel_segments = 32, int sides = 4);

}  // namespace zerog::render
