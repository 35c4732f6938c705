// The shipped space_arm7 with its cylinders written as mesh files, as a lab's URDF would name
// them: the odd links' meshes in a package (package://meshed_arm7/meshes/...), the even links'
// beside the URDF (meshes/...), both 32-sided cylinders of the primitive's radius and length.
#pragma once

#include <filesystem>
#include <regex>
#include <string>

#include "arm/arm_model.hpp"
#include "mesh_files.hpp"

namespace zerog::test {

struct MeshedArmFiles {
  std::filesystem::path urdf;          // <root>/robot/meshed_arm7.urdf
  std::filesystem::path package_root;  // <root>/src, holding meshed_arm7/meshes/
};

inline MeshedArmFiles WriteMeshedArm(const std::filesystem::path& root, int segments = 32) {
  MeshedArmFiles f{root / "robot/meshed_arm7.urdf", root / "src"};
  std::string xml = ShippedArmUrdf();
  const std::regex cylinder(R"re(<cylinder radius="([0-9.]+)" length="([0-9.]+)"/>)re");
  std::string out;
  int k = 0;
  auto begin = std::sregex_iterator(xml.begin(), xml.end(), cylinder);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it, ++k) {
    const std::smatch& m = *it;
    const TestMesh mesh = CylinderMesh(std::stod(m[1]), std::stod(m[2]), segments);
    const std::string name = "cylinder" + std::to_string(k);
    std::string uri;
    if (k % 2 == 0) {
      WriteStl(f.package_root / "meshed_arm7/meshes" / (name + ".stl"), mesh);
      uri = "package://meshed_arm7/meshes/" + name + ".stl";
    } else {
      WriteObj(f.urdf.parent_path() / "meshes" / (name + ".obj"), mesh);
      uri = "meshes/" + name + ".obj";
    }
    out += xml.substr(last, m.position(0) - last);
    out += "<mesh filename=\"" + uri + "\"/>";
    last = m.position(0) + m.length(0);
  }
  out += xml.substr(last);
  WriteText(f.urdf, out);
  return f;
}

}  // namespace zerog::test
