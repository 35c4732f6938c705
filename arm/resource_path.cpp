#include "arm/resource_path.hpp"

#include <cstdlib>
#include <system_error>

namespace zerog {

namespace fs = std::filesystem;

ResourcePaths MakeResourcePaths(const fs::path& urdf_file,
                                const std::vector<std::string>& package_path_key,
                                const char* ros_package_path) {
  ResourcePaths paths;
  paths.urdf_dir = urdf_file.parent_path();
  for (const std::string& d : package_path_key) {
    if (!d.empty()) paths.package_path.push_back({d, "arm.package_path"});
  }
  if (ros_package_path) {
    const std::string value(ros_package_path);
    for (std::size_t start = 0; start <= value.size();) {
      const std::size_t colon = std::min(value.find(':', start), value.size());
      const std::string entry = value.substr(start, colon - start);
      if (!entry.empty()) paths.package_path.push_back({entry, "ROS_PACKAGE_PATH"});
      start = colon + 1;
    }
  }
  return paths;
}

ResourcePaths MakeResourcePaths(const fs::path& urdf_file,
                                const std::vector<std::string>& package_path_key) {
  return MakeResourcePaths(urdf_file, package_path_key, std::getenv("ROS_PACKAGE_PATH"));
}

namespace {

bool IsRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// Tries one candidate: the file when it exists, else it joins the list (once: a folder named both
// in arm.package_path and in ROS_PACKAGE_PATH is listed where it came first).
std::optional<fs::path> Try(const fs::path& p, const std::string& origin,
                            std::vector<std::string>* tried) {
  const fs::path n = p.lexically_normal();
  if (IsRegularFile(n)) return n;
  const std::string prefix = n.string() + " (";
  for (const std::string& t : *tried) {
    if (t.rfind(prefix, 0) == 0) return std::nullopt;
  }
  tried->push_back(prefix + origin + ")");
  return std::nullopt;
}

}  // namespace

std::optional<fs::path> ResolveResource(const std::string& uri, const ResourcePaths& paths,
                                        std::vector<std::string>* tried) {
  tried->clear();
  const std::string package = "package://";
  const std::string file = "file://";
  if (uri.rfind(package, 0) == 0) {
    const std::string rest = uri.substr(package.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
      tried->push_back("'" + uri + "' is not package://NAME/PATH");
      return std::nullopt;
    }
    const std::string name = rest.substr(0, slash);
    const fs::path relative = rest.substr(slash + 1);
    if (paths.package_path.empty()) {
      tried->push_back("no package folders: set arm.package_path or ROS_PACKAGE_PATH");
      return std::nullopt;
    }
    for (const SearchDir& d : paths.package_path) {
      if (auto p = Try(d.dir / name / relative, d.origin, tried)) return p;
      const fs::path dir = d.dir.lexically_normal();
      const fs::path last = dir.has_filename() ? dir.filename() : dir.parent_path().filename();
      if (last == name) {
        if (auto p = Try(dir / relative, d.origin, tried)) return p;
      }
    }
    return std::nullopt;
  }
  fs::path p;
  if (uri.rfind(file, 0) == 0) {
    p = uri.substr(file.size());
  } else if (uri.find("://") != std::string::npos) {
    tried->push_back("'" + uri + "': only package://, file:// and plain paths are read");
    return std::nullopt;
  } else {
    p = uri;
  }
  if (p.empty()) {
    tried->push_back("an empty file name");
    return std::nullopt;
  }
  if (p.is_absolute()) return Try(p, "absolute", tried);
  return Try(paths.urdf_dir / p, "the URDF's folder", tried);
}

}  // namespace zerog
