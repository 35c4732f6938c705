// Sweep files: the expansion is pinned (batch outputs depend on every trial's seed and
// parameter text), and every input of the fuzz corpus either loads or is a SceneError.
#include "sim/scene/sweep.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace zerog {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string Scenes() { return std::string(ZEROG_SOURCE_DIR) + "/scenes/"; }

// What an expanded sweep says of its trials (a batch's outputs depend on it), except the absolute
// path of the base scene (it depends on where the source tree is) and the costs (they depend on
// the base scene's contents): FNV-1a over its text.
std::string Digest(const Sweep& s) {
  // Appended piece by piece: GCC 12 reports a false -Wrestrict on chains of operator+.
  std::string all;
  auto add = [&all](const std::string& piece) {
    all.append(piece);
    all.push_back('|');
  };
  add(s.name);
  add(fs::path(s.base_path).filename().string());
  add(std::to_string(static_cast<int>(s.mode)));
  add(std::to_string(s.seed));
  add(std::to_string(s.repeats));
  for (const auto& o : s.set) add(o);
  for (const auto& k : s.axis_keys) add(k);
  for (const auto& t : s.trials) {
    add(std::to_string(t.index));
    add(std::to_string(t.seed));
    for (const auto& [k, v] : t.params) {
      add(k);
      add(v);
    }
  }
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : all) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::to_string(s.trials.size()) + ":" + hex;
}

// Pinned from the expansion of the hand-written parser that the SweepSpec replaced: the trials,
// their seeds, parameter texts and costs must not change (a resumed batch checks them). The
// `normal` sweep's digest was renewed when the normals went from Box–Muller to the polar method
// (Rng::Normal): its draws changed; every other expansion is the same.
TEST(SweepExpansion, IsPinned) {
  const std::string here = Scenes() + "inline_sweep.yaml";
  const std::string base = "base: probe_impact.yaml\n";
  const std::vector<std::pair<std::string, Sweep>> sweeps = {
      {"sweep_contact", LoadSweep(Scenes() + "sweep_contact.yaml")},
      {"sweep_small", LoadSweep(std::string(ZEROG_SOURCE_DIR) + "/tests/data/sweep_small.yaml")},
      {"uniform_vector",
       LoadSweepFromString(base + "seed: 11\nrandom:\n  count: 4\n  axes:\n"
                                  "    - {key: probe.speed_m_s, low: 0.02, high: 0.22}\n"
                                  "    - {key: probe.start_m, low: [0.5, -0.05, 0.95], high: "
                                  "[0.5, 0.05, 1.05]}\n",
                           here)},
      {"latin", LoadSweepFromString(
                    base + "seed: 9\nrandom:\n  count: 6\n  method: latin_hypercube\n"
                           "  axes:\n    - {key: probe.speed_m_s, low: 0.02, high: 0.22}\n"
                           "    - {key: probe.start_m, low: [0.2, 0, 0.9], high: [0.3, 0, 1.1]}\n",
                    here)},
      {"normal", LoadSweepFromString("base: hover.yaml\nseed: 1e3\nrepeats: 2.0\nrandom: {count: "
                                     "3, method: normal, axes: [{key: drone.airframe.mass_kg, "
                                     "mean: 0.9, std: 0.05}]}\n",
                                     here)},
      {"grid_and_random",
       LoadSweepFromString(base +
                               "mode: both\nseed: 18446744073709551615\nset: [\"duration_s=2\"]\n"
                               "grid:\n  - {key: probe.speed_m_s, values: [0.1, \"0.2\", 3e-1]}\n"
                               "  - {key: contact.stiffness_N_m, range: {from: 2000, to: 1000, "
                               "steps: 4.0}}\n  - {key: probe.start_m, values: [[0.25, 0, 1], "
                               "[0.3, 0.0, 1.0]]}\nrandom: {count: 2, axes: [{key: "
                               "contact.friction, low: 0.1, high: 0.9}]}\n",
                           here)},
      {"one_step_log",
       LoadSweepFromString(base + "name: one\nmode: ideal\ngrid:\n  - {key: probe.speed_m_s, "
                                  "range: {from: 0.07, to: 0.2, steps: 1, log: true}}\n",
                           here)},
  };
  const std::map<std::string, std::string> pinned = {
      {"sweep_contact", "54:6d9f21eb5b61f25b"}, {"sweep_small", "8:147d1b3d0b2fb732"},
      {"uniform_vector", "4:7eec1ee9b4b47b53"}, {"latin", "6:d2a1fcc866d46bf9"},
      {"normal", "6:bbb7695eacc9408a"},         {"grid_and_random", "48:f5f46e5b78557a29"},
      {"one_step_log", "1:f16999cca3dc5c88"},
  };
  for (const auto& [name, s] : sweeps) EXPECT_EQ(Digest(s), pinned.at(name)) << name;
}

// The property of tests/fuzz/sweep_fuzz.cpp over its corpus, without the libFuzzer build: each
// input loads (and its last trial's scene loads on its own) or is a SceneError, nothing else.
TEST(SweepFuzzCorpus, EveryInputLoadsOrIsASceneError) {
  const fs::path corpus = fs::path(ZEROG_SOURCE_DIR) / "tests/fuzz/corpus/sweep";
  int inputs = 0;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    if (!entry.is_regular_file()) continue;
    ++inputs;
    const std::string text = Read(entry.path());
    try {
      const Sweep s = LoadSweepFromString(text, Scenes() + "fuzz_sweep.yaml", 500);
      EXPECT_FALSE(s.trials.empty()) << entry.path();
      if (!s.trials.empty()) s.SceneOf(s.trials.back());
    } catch (const SceneError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": not a SceneError: " << e.what();
    } catch (...) {
      ADD_FAILURE() << entry.path() << ": not a SceneError";
    }
  }
  EXPECT_GT(inputs, 5);
}

}  // namespace
}  // namespace zerog
