// Where the files a URDF names are: `package://NAME/REST`, `file://PATH` and plain paths
// (relative ones from the URDF's own folder), resolved through a package search path as ROS
// users expect (docs/arms.md).
//
// A package NAME is looked for in each folder D of the search path, in order, as D/NAME and as
// D itself when D's last component is NAME (a folder named after the package, as ROS workspaces
// lay them out); no package.xml is read. The search path is the scene's arm.package_path, then
// the entries of the environment variable ROS_PACKAGE_PATH (colon-separated).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace zerog {

struct SearchDir {
  std::filesystem::path dir;
  std::string origin;  // where the entry came from, for messages: "arm.package_path", ...
};

struct ResourcePaths {
  std::filesystem::path urdf_dir;       // plain relative paths and file:// relative ones
  std::vector<SearchDir> package_path;  // package:// URIs
};

// The search path of an arm: the scene key's folders (already absolute, or relative to the
// working directory), then those of `ros_package_path` (the value of ROS_PACKAGE_PATH, or null),
// empty entries skipped.
ResourcePaths MakeResourcePaths(const std::filesystem::path& urdf_file,
                                const std::vector<std::string>& package_path_key,
                                const char* ros_package_path);
// The same with ROS_PACKAGE_PATH read from the environment.
ResourcePaths MakeResourcePaths(const std::filesystem::path& urdf_file,
                                const std::vector<std::string>& package_path_key);

// The existing regular file `uri` names, or nothing; `tried` receives every candidate looked at
// (each "PATH (ORIGIN)"), or the reason when the URI itself is refused.
std::optional<std::filesystem::path> ResolveResource(const std::string& uri,
                                                     const ResourcePaths& paths,
                                                     std::vector<std::string>* tried);

}  // namespace zerog
