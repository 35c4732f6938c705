// Mesh files the tests write for themselves: a closed cylinder of N flat sides (its polygon's
// vertices on the circle, so its flats lie up to the sagitta r (1 − cos(π/N)) inside it), as
// ASCII STL or OBJ, and a scratch folder to hold them.
#pragma once

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/rotation.hpp"

namespace zerog::test {

// A fresh folder under the system's temporary folder, removed with the object.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() /
              ("zerog_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct TestMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise from outside
};

// Axis z, centred on the origin, caps closed by fans from their centres.
inline TestMesh CylinderMesh(double radius_m, double length_m, int segments) {
  TestMesh m;
  const double h = 0.5 * length_m;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    m.vertices.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), -h);
    m.vertices.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h);
  m.vertices.emplace_back(0, 0, h);
  const int top = bottom + 1;
  for (int k = 0; k < segments; ++k) {
    const int b0 = 2 * k, t0 = 2 * k + 1;
    const int b1 = 2 * ((k + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({top, t0, t1});
  }
  return m;
}

inline void WriteStl(const std::filesystem::path& file, const TestMesh& m) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out.precision(17);
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]])
                       .cross(m.vertices[t[2]] - m.vertices[t[0]])
                       .normalized();
    out << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = m.vertices[t[k]];
      out << "  vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << " endloop\nendfacet\n";
  }
  out << "endsolid test\n";
}

inline void WriteObj(const std::filesystem::path& file, const TestMesh& m) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out.precision(17);
  for (const Vec3& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) {
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
}

// COLLADA 1.4.1 with the mesh's coordinates divided by `unit_m` (the file's <unit meter=...>)
// and the given <up_axis>.
inline void WriteDae(const std::filesystem::path& file, const TestMesh& m, double unit_m,
                     const std::string& up_axis) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  out.precision(17);
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      << "<asset><unit name=\"u\" meter=\"" << unit_m << "\"/><up_axis>" << up_axis
      << "</up_axis></asset>\n<library_geometries><geometry id=\"g\"><mesh>\n"
      << "<source id=\"p\"><float_array id=\"pa\" count=\"" << 3 * m.vertices.size() << "\">";
  for (const Vec3& v : m.vertices)
    out << v.x() / unit_m << " " << v.y() / unit_m << " " << v.z() / unit_m << " ";
  out << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << m.vertices.size()
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
      << "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
      << "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
      << "<triangles count=\"" << m.triangles.size()
      << "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>";
  for (const auto& t : m.triangles) out << t[0] << " " << t[1] << " " << t[2] << " ";
  out << "</p></triangles>\n</mesh></geometry></library_geometries>\n"
      << "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry "
         "url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
      << "<scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
}

inline void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

}  // namespace zerog::test
