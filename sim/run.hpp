// One call for a run of a scene in any mode (DESIGN §4, §7):
//   emulated  the drone emulates the target (sim/trial.hpp)
//   ideal     the target as a free rigid body in zero g (sim/ideal.hpp)
//   both      both, into DIR/emulated and DIR/ideal, and DIR/summary.json with fidelity.*
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "sim/run_writer.hpp"
#include "sim/scene.hpp"

namespace zerog {

enum class RunMode { kEmulated, kIdeal, kBoth };
inline const EnumNames<RunMode> kRunModeNames = {
    {"emulated", RunMode::kEmulated}, {"ideal", RunMode::kIdeal}, {"both", RunMode::kBoth}};

struct RunResult {
  Json summary;
  bool diverged{false};
  std::string status;
};

RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir = std::nullopt);

}  // namespace zerog
