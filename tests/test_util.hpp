// Shared test helpers: paths of shipped scenes and tolerances used across the suite.
#pragma once

#include <string>

#include "sim/scene.hpp"

namespace zerog::test {

inline std::string ScenePath(const std::string& name) {
  return std::string(ZEROG_SOURCE_DIR) + "/scenes/" + name;
}

// Round-off tolerance for quantities computed by a few dozen double operations (relative).
constexpr double kRoundOff = 1e-12;

}  // namespace zerog::test
