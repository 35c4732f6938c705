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

// `both` runs the ideal reference on a second thread while the emulated trial runs on the
// calling one when `concurrent` is true (the two are independent until they are compared, and
// each writes only its own folder): the same outputs, byte for byte, in the wall time of the
// longer of the two. A batch, whose workers already fill the cores, leaves it false.
RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir = std::nullopt,
                   bool concurrent = false);

}  // namespace zerog
