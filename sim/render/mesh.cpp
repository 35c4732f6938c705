#include "sim/render/mesh.hpp"

#include <cmath>
#include <numbers>

namespace zerog::render {

namespace {

constexpr double kPi = std::numbers::pi;

void Vertex(Mesh& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  m.vertices.insert(m.vertices.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                       static_cast<float>(p.z()), static_cast<float>(n.x()),
                                       static_cast<float>(n.y()), static_cast<float>(n.z())});
}

void Quad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
}

// A surface of revolution about z from a profile of (radius, z, normal radial, normal z) rows;
// rows are joined in order, each row a ring of `slices` + 1 vertices.
struct ProfilePoint {
  double r, z, nr, nz;
};
Mesh Revolve(const std::vector<ProfilePoint>& profile, int slices) {
  Mesh m;
  for (const ProfilePoint& p : profile) {
    for (int i = 0; i <= slices; ++i) {
      const double a = 2.0 * kPi * i / slices;
      const double c = std::cos(a), s = std::sin(a);
      Vertex(m, {p.r * c, p.r * s, p.z}, Eigen::Vector3d(p.nr * c, p.nr * s, p.nz).normalized());
    }
  }
  const std::uint32_t row = static_cast<std::uint32_t>(slices) + 1;
  for (std::uint32_t k = 0; k + 1 < profile.size(); ++k) {
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(slices); ++i) {
      const std::uint32_t a = k * row + i, b = a + 1, c = a + 1 + row, d = a + row;
      // Profile rows go up z (or inward): wind so that the normal side faces out.
      Quad(m, a, b, c, d);
    }
  }
  // Every profile used here starts and ends on the axis or closes on itself.
  m.closed = true;
  return m;
}

}  // namespace

void Mesh::Append(const Mesh& o, const Eigen::Isometry3d& X) {
  closed = (indices.empty() || closed) && o.closed;
  const std::uint32_t base = static_cast<std::uint32_t>(vertex_count());
  const Eigen::Matrix3d R = X.linear();
  for (std::size_t i = 0; i < o.vertex_count(); ++i) {
    const float* v = &o.vertices[6 * i];
    Vertex(*this, X * Eigen::Vector3d(v[0], v[1], v[2]), R * Eigen::Vector3d(v[3], v[4], v[5]));
  }
  for (std::uint32_t idx : o.indices) indices.push_back(base + idx);
}

Mesh Triangles(const std::vector<Eigen::Vector3d>& p, const std::vector<std::array<int, 3>>& t) {
  Mesh m;
  for (const auto& tri : t) {
    const Eigen::Vector3d n = (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
    if (!(n.norm() > 0.0)) continue;  // a sliver: nothing to see, no normal
    const std::uint32_t base = static_cast<std::uint32_t>(m.vertex_count());
    for (int k = 0; k < 3; ++k) Vertex(m, p[tri[k]], n.normalized());
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
  }
  return m;
}

Mesh Polytope(const std::vector<Eigen::Vector3d>& v, const std::vector<int>& faces) {
  std::vector<std::array<int, 3>> t;
  for (std::size_t i = 0; i < faces.size(); i += faces[i] + 1) {
    for (int k = 1; k + 1 < faces[i]; ++k) {
      t.push_back({faces[i + 1], faces[i + 1 + k], faces[i + 2 + k]});
    }
  }
  return Triangles(v, t);
}

Mesh Box(const Eigen::Vector3d& h) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const std::uint32_t base = static_cast<std::uint32_t>(m.vertex_count());
      const double su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3d p;
        p[axis] = sign * h[axis];
        p[u] = su[k] * h[u];
        p[v] = sv[k] * h[v];
        Vertex(m, p, n);
      }
      // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
      if (sign > 0) {
        Quad(m, base, base + 1, base + 2, base + 3);
      } else {
        Quad(m, base, base + 3, base + 2, base + 1);
      }
    }
  }
  m.closed = true;
  return m;
}

Mesh Sphere(double r, int slices, int stacks) {
  std::vector<ProfilePoint> p;
  for (int k = 0; k <= stacks; ++k) {
    const double phi = -0.5 * kPi + kPi * k / stacks;
    p.push_back({r * std::cos(phi), r * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  return Revolve(p, slices);
}

Mesh Cylinder(double r, double len, int slices) {
  const double h = 0.5 * len;
  // Separate rows for the caps so their normals are flat.
  return Revolve(
      {{0, -h, 0, -1}, {r, -h, 0, -1}, {r, -h, 1, 0}, {r, h, 1, 0}, {r, h, 0, 1}, {0, h, 0, 1}},
      slices);
}

Mesh Tube(double ro, double ri, double len, int slices) {
  const double h = 0.5 * len;
  return Revolve({{ri, -h, 0, -1},
                  {ro, -h, 0, -1},
                  {ro, -h, 1, 0},
                  {ro, h, 1, 0},
                  {ro, h, 0, 1},
                  {ri, h, 0, 1},
                  {ri, h, -1, 0},
                  {ri, -h, -1, 0}},
                 slices);
}

Mesh Capsule(double r, double len, int slices) {
  std::vector<ProfilePoint> p;
  const int cap = slices / 4;
  for (int k = 0; k <= cap; ++k) {  // bottom hemisphere
    const double phi = -0.5 * kPi + 0.5 * kPi * k / cap;
    p.push_back({r * std::cos(phi), -0.5 * len + r * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  for (int k = 0; k <= cap; ++k) {  // top hemisphere
    const double phi = 0.5 * kPi * k / cap;
    p.push_back({r * std::cos(phi), 0.5 * len + r * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  return Revolve(p, slices);
}

Mesh Torus(double R, double r, int segments, int sides) {
  Mesh m;
  for (int i = 0; i <= segments; ++i) {
    const double a = 2.0 * kPi * i / segments;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    for (int j = 0; j <= sides; ++j) {
      const double b = 2.0 * kPi * j / sides;
      const Eigen::Vector3d n = std::cos(b) * radial + std::sin(b) * Eigen::Vector3d::UnitZ();
      Vertex(m, R * radial + r * n, n);
    }
  }
  const std::uint32_t row = static_cast<std::uint32_t>(sides) + 1;
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(segments); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(sides); ++j) {
      const std::uint32_t a = i * row + j, b = a + row, c = b + 1, d = a + 1;
      Quad(m, a, b, c, d);
    }
  }
  m.closed = true;
  return m;
}

Mesh Cone(double r, double height, int slices) {
  const double s = std::hypot(r, height);
  return Revolve(
      {{0, 0, 0, -1}, {r, 0, 0, -1}, {r, 0, height / s, r / s}, {0, height, height / s, r / s}},
      slices);
}

Mesh Arrow(double shaft_radius, double head_radius, double head_length) {
  Mesh m = Cylinder(shaft_radius, 1.0 - head_length, 12);
  Mesh out;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.5 * (1.0 - head_length));
  out.Append(m, X);
  X.translation() = Eigen::Vector3d(0, 0, 1.0 - head_length);
  out.Append(Cone(head_radius, head_length, 16), X);
  return out;
}

Mesh Lattice(double R, double wire, int meridians, int parallels, int great_segments,
             int parallel_segments, int sides) {
  Mesh m;
  const Mesh great = Torus(R, wire, great_segments, sides);
  for (int i = 0; i < meridians; ++i) {
    const double a = kPi * i / meridians;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    m.Append(great, X);
  }
  for (int k = 1; k <= parallels; ++k) {
    const double phi = -0.5 * kPi + kPi * k / (parallels + 1);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0, 0, R * std::sin(phi));
    m.Append(Torus(R * std::cos(phi), wire, parallel_segments, sides), X);
  }
  return m;
}

}  // namespace zerog::render
