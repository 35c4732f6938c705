// Shared test helpers: paths of shipped scenes and tolerances used across the suite.
#pragma once

#include <string>

#include "sim/outcome.hpp"
#include "sim/scene/scene.hpp"

namespace zerog::test {

inline std::string ScenePath(const std::string& name) {
  return std::string(ZEROG_SOURCE_DIR) + "/scenes/" + name;
}

// The trial ran to its end: status ok, or unfaithful (the emulation departed from the free
// body, which the verdict's own tests pin; tests of other behaviour accept either).
inline bool RanToEnd(const std::string& status) {
  const Outcome o = TrialStatus::FromText(status).outcome;
  return o == Outcome::kOk || o == Outcome::kUnfaithful;
}

// Round-off tolerance for quantities computed by a few dozen double operations (relative).
constexpr double kRoundOff = 1e-12;

}  // namespace zerog::test
