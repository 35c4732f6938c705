// Sweep files (docs/design.md §7, §9): a base scene and parameter axes, expanded into a numbered
// list of trials, each a set of `--set` overrides of the base scene and its own seed.
//
//   name: sweep_contact
//   base: capture_tumble.yaml     # relative to the sweep file
//   mode: emulated                # emulated | ideal | both
//   seed: 7                       # the sweep's seed
//   repeats: 2                    # trials per design point, each with its own seed
//   set: ["duration_s=16"]        # overrides common to every trial
//   grid:                         # the Cartesian product of these axes...
//     - {key: arm.approach_speed_m_s, values: [0.01, 0.02, 0.04]}
//     - {key: contact.stiffness_N_m, range: {from: 1.0e3, to: 1.0e4, steps: 3, log: true}}
//   random:                       # ...and/or sampled points
//     count: 10
//     method: latin_hypercube     # uniform | normal | latin_hypercube
//     axes:
//       - {key: target.velocity_m_s.0, low: 0.0, high: 0.05}
//       - {key: target.mass_kg, mean: 0.9, std: 0.05}   # normal only
//
// The keys and their rules: SweepSpec (sim/scene/sweep_spec.hpp), read by the scenes' archive.
//
// Trial k (0-based) is design point k / repeats, repeat k % repeats; its seed is derived from
// (sweep seed, k) alone and its random samples from the sweep seed, so a trial's scene never
// depends on how many jobs run it or in which order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/run.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

struct SweepTrial {
  std::int64_t index{0};
  std::uint64_t seed{0};
  std::vector<std::pair<std::string, std::string>> params;  // axis key → YAML value text
  // Estimated cost, for handing out the longest trials first: physics steps (duration_s /
  // physics.dt_s), twice that in mode both (an emulated and an ideal run). Only the order of
  // hand-out depends on it, never a result.
  double cost{0.0};
  Json ParamsJson() const;
};

struct Sweep {
  std::string name;
  std::string path;       // of the sweep file
  std::string base_path;  // resolved
  RunMode mode{RunMode::kEmulated};
  std::uint64_t seed{1};
  int repeats{1};
  std::vector<std::string> set;
  std::vector<std::string> axis_keys;  // grid then random, in file order
  std::vector<SweepTrial> trials;
  std::string fingerprint;  // hash of the expanded trials: a resumed batch must match it

  // The scene of trial k: the base scene with the common overrides, the trial's parameters
  // and its seed. Throws SceneError naming the sweep file and the axis.
  SceneSpec SceneOf(const SweepTrial& t) const;
};

// Loads and expands a sweep file; checks every trial's scene loads. Throws SceneError with
// "file:line: key: why". A sweep has at most `max_trials` trials (grid points times random
// points times repeats): beyond that it is an error, before anything is expanded.
inline constexpr std::int64_t kMaxSweepTrials = 1000000;
Sweep LoadSweep(const std::string& path);
Sweep LoadSweepFromString(const std::string& yaml, const std::string& path,
                          std::int64_t max_trials = kMaxSweepTrials);

// Whether a YAML file is a sweep (it names a base scene) rather than a scene.
bool IsSweepFile(const std::string& path);

// The seed of trial k of a sweep seeded `sweep_seed` (SplitMix64 of both).
std::uint64_t TrialSeed(std::uint64_t sweep_seed, std::int64_t index);

}  // namespace zerog
