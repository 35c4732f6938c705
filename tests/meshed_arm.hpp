// The shipped space_arm7 with its cylinders written as mesh files, as a lab's URDF would name
// them: the even-numbered cylinders' meshes in a package (package://meshed_arm7/meshes/...), the
// odd ones' beside the URDF (meshes/...), all `segments`-sided cylinders of the primitive's
// radius and length. As collision geometry (the primitives replaced), or as visual geometry
// beside the primitives, scaled by `visual_scale` across the axis (so a picture tells them apart).
#pragma once

#include <filesystem>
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
  // Each <collision> element whose geometry is a cylinder: its origin (kept), the cylinder's
  // radius and length. (A plain scan, not std::regex: GCC 12 warns falsely inside <regex> in
  // the sanitizer build.)
  std::string out;
  std::size_t last = 0;
  int k = 0;
  const std::string open = "<collision>", close = "</collision>";
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
    const std::size_t end = xml.find(close, at);
    const std::size_t g0 = xml.find("<geometry>", at), g1 = xml.find("</geometry>", at);
    const std::size_t cyl = xml.find("<cylinder radius=\"", at);
    if (end == std::string::npos || g0 > end || g1 > end || cyl > g1) continue;
    const std::size_t r0 = cyl + std::string("<cylinder radius=\"").size();
    const std::size_t l0 = xml.find("length=\"", r0) + std::string("length=\"").size();
    const double radius = std::stod(xml.substr(r0, xml.find('"', r0) - r0));
    const double length = std::stod(xml.substr(l0, xml.find('"', l0) - l0));
    const std::string before_geometry = xml.substr(at + open.size(), g0 - at - open.size());
    const std::size_t g1_end = g1 + std::string("</geometry>").size();
    const std::string after_geometry = xml.substr(g1_end, end - g1_end);
    const std::size_t block_end = end + close.size();
    const TestMesh mesh = CylinderMesh(radius, length, segments);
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
    out += xml.substr(last, at - last);
    if (as == MeshedAs::kCollision) {
      out +=
          open + before_geometry + "<geometry>" + mesh_xml + "</geometry>" + after_geometry + close;
    } else {
      out += xml.substr(at, block_end - at) + "\n    <visual>" + before_geometry + "<geometry>" +
             mesh_xml + "</geometry>" + after_geometry + "</visual>";
    }
    last = block_end;
    ++k;
  }
  out += xml.substr(last);
  WriteText(f.urdf, out);
  return f;
}

}  // namespace zerog::test
