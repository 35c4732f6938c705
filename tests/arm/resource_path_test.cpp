#include "arm/resource_path.hpp"

#include <gtest/gtest.h>

#include "mesh_files.hpp"

namespace zerog {
namespace {

namespace fs = std::filesystem;

std::string Joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}

TEST(ResourcePath, PackageUrisSearchTheKeyThenRosPackagePath) {
  test::ScratchDir dir("resource_pkg");
  const fs::path a = dir.path() / "a", b = dir.path() / "b";
  test::WriteText(b / "pkg/meshes/x.stl", "solid");
  std::string env = a.string();  // with empty entries, which are skipped
  env.insert(0, 1, ':');
  env += "::";
  env += b.string();
  const ResourcePaths paths = MakeResourcePaths(dir.path() / "arm.urdf", {a.string()}, env.c_str());
  ASSERT_EQ(paths.package_path.size(), 3u);
  EXPECT_EQ(paths.package_path[0].origin, "arm.package_path");
  EXPECT_EQ(paths.package_path[2].origin, "ROS_PACKAGE_PATH");
  std::vector<std::string> tried;
  const auto found = ResolveResource("package://pkg/meshes/x.stl", paths, &tried);
  ASSERT_TRUE(found) << Joined(tried);
  EXPECT_EQ(*found, (b / "pkg/meshes/x.stl").lexically_normal());
  // A folder named after the package is the package itself.
  const ResourcePaths own = MakeResourcePaths("arm.urdf", {(b / "pkg").string()}, nullptr);
  EXPECT_EQ(ResolveResource("package://pkg/meshes/x.stl", own, &tried),
            (b / "pkg/meshes/x.stl").lexically_normal());
}

TEST(ResourcePath, PlainAndFilePathsAreFromTheUrdfFolder) {
  test::ScratchDir dir("resource_rel");
  test::WriteText(dir.path() / "urdf/meshes/x.obj", "v 0 0 0");
  const ResourcePaths paths = MakeResourcePaths(dir.path() / "urdf/arm.urdf", {}, nullptr);
  std::vector<std::string> tried;
  const fs::path want = dir.path() / "urdf/meshes/x.obj";
  EXPECT_EQ(ResolveResource("meshes/x.obj", paths, &tried), want);
  EXPECT_EQ(ResolveResource("../urdf/meshes/./x.obj", paths, &tried), want);
  EXPECT_EQ(ResolveResource("file://" + want.string(), paths, &tried), want);
  EXPECT_EQ(ResolveResource(want.string(), paths, &tried), want);
}

TEST(ResourcePath, AMissingFileListsEveryPlaceLooked) {
  test::ScratchDir dir("resource_missing");
  const fs::path a = dir.path() / "a", b = dir.path() / "pkg";
  const std::string env = b.string();
  const ResourcePaths paths = MakeResourcePaths(dir.path() / "arm.urdf", {a.string()}, env.c_str());
  std::vector<std::string> tried;
  EXPECT_FALSE(ResolveResource("package://pkg/m/x.stl", paths, &tried));
  ASSERT_EQ(tried.size(), 3u) << Joined(tried);
  EXPECT_EQ(tried[0], (a / "pkg/m/x.stl").string() + " (arm.package_path)");
  EXPECT_EQ(tried[1], (b / "pkg/m/x.stl").string() + " (ROS_PACKAGE_PATH)");
  EXPECT_EQ(tried[2], (b / "m/x.stl").string() + " (ROS_PACKAGE_PATH)");

  // A folder in both lists is looked in once.
  const std::string both = a.string();
  EXPECT_FALSE(ResolveResource("package://pkg/m/x.stl",
                               MakeResourcePaths("u", {a.string()}, both.c_str()), &tried));
  ASSERT_EQ(tried.size(), 1u) << Joined(tried);
  EXPECT_EQ(tried[0], (a / "pkg/m/x.stl").string() + " (arm.package_path)");

  EXPECT_FALSE(ResolveResource("m/x.stl", paths, &tried));
  ASSERT_EQ(tried.size(), 1u);
  EXPECT_EQ(tried[0], (dir.path() / "m/x.stl").string() + " (the URDF's folder)");

  EXPECT_FALSE(ResolveResource("package://pkg/x.stl", MakeResourcePaths("u", {}, nullptr), &tried));
  EXPECT_NE(Joined(tried).find("set arm.package_path or ROS_PACKAGE_PATH"), std::string::npos);
  EXPECT_FALSE(ResolveResource("http://example.org/x.stl", paths, &tried));
  EXPECT_NE(Joined(tried).find("only package://"), std::string::npos);
  EXPECT_FALSE(ResolveResource("package://pkg", paths, &tried));
  EXPECT_NE(Joined(tried).find("not package://NAME/PATH"), std::string::npos);
}

TEST(ResourcePath, ADirectoryIsNotAFile) {
  test::ScratchDir dir("resource_dir");
  fs::create_directories(dir.path() / "meshes/x.stl");
  std::vector<std::string> tried;
  EXPECT_FALSE(ResolveResource("meshes/x.stl",
                               MakeResourcePaths(dir.path() / "a.urdf", {}, nullptr), &tried));
}

}  // namespace
}  // namespace zerog
