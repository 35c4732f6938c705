// One call for a run of a scene in any mode (docs/design.md §4, §7):
//   emulated  the drone emulates the target (sim/trial.hpp)
//   ideal     the target as a free rigid body in zero g (sim/ideal.hpp)
//   both      both, into DIR/emulated and DIR/ideal, and DIR/summary.json with fidelity.*
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "sim/outcome.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial_base.hpp"

namespace zerog {

struct RunResult {
  Json summary;       // as summary.json holds it
  RunSummary record;  // the same, typed
  bool diverged{false};
  TrialStatus outcome;  // how the run ended (in mode both: the emulated trial, or the ideal
                        // one's divergence)
  std::string status;   // outcome.Text(), as in summary.json
};

RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir = std::nullopt);

}  // namespace zerog
