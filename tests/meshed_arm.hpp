// The shipped space_arm7 with its cylinders written as mesh files, as a lab's URDF would name
// them: the even-numbered cylinders' meshes in a package (package://meshed_arm7/meshes/...), the
// odd ones' beside the URDF (meshes/...), all `segments`-sided cylinders of the primitive's
// radius and length. As collision geometry (the primitives replaced), or as visual geometry
// beside the primitives, scaled by `visual_scale` across the axis (so a picture tells them apart).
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

enum class MeshedAs { kCollision, kVisual };

inline MeshedArmFiles WriteMeshedArm(const std::filesystem::path& root, int segments = 32,
                                     MeshedAs as = MeshedAs::kCollision,
                                     double visual_scale = 1.0) {
  MeshedArmFiles f{root / "robot/meshed_arm7.urdf", root / "src"};
  const std::string xml = ShippedArmUrdf();
  const std::regex element(
      R"re(<collision>((?:\s*<origin[^>]*/>)?\s*)<geometry>(<cylinder radius="([0-9.]+)" length="([0-9.]+)"/>)</geometry>(\s*)</collision>)re");
  std::string out;
  std::size_t last = 0;
  int k = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), element);
       it != std::sregex_iterator(); ++it, ++k) {
    const std::smatch& m = *it;
    const TestMesh mesh = CylinderMesh(std::stod(m[3]), std::stod(m[4]), segments);
    const std::string name = "cylinder" + std::to_string(k);
    std::string uri;
    if (k % 2 == 0) {
      WriteStl(f.package_root / "meshed_arm7/meshes" / (name + ".stl"), mesh);
      uri = "package://meshed_arm7/meshes/" + name + ".stl";
    } else {
      WriteObj(f.urdf.parent_path() / "meshes" / (name + ".obj"), mesh);
      uri = "meshes/" + name + ".obj";
    }
    const std::string s = std::to_string(visual_scale);
    const std::string mesh_xml =
        "<mesh filename=\"" + uri + "\"" +
        (as == MeshedAs::kVisual ? " scale=\"" + s + " " + s + " 1\"" : std::string()) + "/>";
    out += xml.substr(last, m.position(0) - last);
    if (as == MeshedAs::kCollision) {
      out += "<collision>" + m[1].str() + "<geometry>" + mesh_xml + "</geometry>" + m[5].str() +
             "</collision>";
    } else {
      out += m[0].str() + "\n    <visual>" + m[1].str() + "<geometry>" + mesh_xml + "</geometry>" +
             m[5].str() + "</visual>";
    }
    last = m.position(0) + m.length(0);
  }
  out += xml.substr(last);
  WriteText(f.urdf, out);
  return f;
}

}  // namespace zerog::test
