// Shared by the fuzz targets. Inputs are named as files in the shipped scenes folder, so that a
// relative `extends:` or `base:` resolves there (a missing file is a clean SceneError).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"

namespace zerog::fuzz {

inline std::string ScenesDir() { return std::string(ZEROG_SOURCE_DIR) + "/scenes"; }

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "zerog fuzz finding: %s\n", what.c_str());
  std::abort();
}

// A scene that loads echoes (SceneToYaml) to YAML that loads back to the same echo: the
// property `zerog run` relies on when it writes scene.yaml beside the results.
inline void CheckEcho(const SceneSpec& scene, const std::string& name) {
  const std::string yaml = SceneToYaml(scene);
  std::string again;
  try {
    again = SceneToYaml(LoadSceneFromString(yaml, name));
  } catch (const SceneError& e) {
    Finding(std::string("the echo of a valid scene does not load: ") + e.what() + "\n" + yaml);
  }
  if (again != yaml) Finding("the echo does not read back to itself:\n" + yaml + "\n---\n" + again);
}

}  // namespace zerog::fuzz
