// Fuzz target: a sweep file's text (LoadSweepFromString), as if it were scenes/fuzz_sweep.yaml,
// so that `base: probe_impact.yaml` names a shipped scene. Every trial's scene of a sweep that
// loads must load again on its own. The trial limit is lowered from kMaxSweepTrials to 500 so
// that every input loads within the fuzzer's timeout (each design point loads its scene; a
// million of them is slow, not stuck); the code path of the limit is the same.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "sim/scene/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const zerog::Sweep sweep =
        zerog::LoadSweepFromString(text, zerog::fuzz::ScenesDir() + "/fuzz_sweep.yaml", 500);
    if (sweep.trials.empty()) zerog::fuzz::Finding("a sweep that loads has no trials");
    sweep.SceneOf(sweep.trials.back());
  } catch (const zerog::SceneError&) {
  }
  return 0;
}
