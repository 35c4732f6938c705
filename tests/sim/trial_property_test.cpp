// A property over whole trials: a scene that validation accepts runs to an end without taking
// the process down. Random valid scenes: a shipped scene with a few numeric keys set to their
// default times 10^U(-2, 2) (or negated), kept when the loader accepts them. Each trial runs
// in a child process, so that an abort deep in a library (FCL's assertions were one) is a
// reported case with the overrides that reproduce it, not a dead test binary.
//
// ZEROG_PROPERTY_CASES (default 60) and ZEROG_PROPERTY_SEED (default 1) widen the search:
//   ZEROG_PROPERTY_CASES=2000 build/tests/sim_tests --gtest_filter='TrialProperty.*'
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "sim/run.hpp"
#include "sim/scene/key_reference.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

long EnvOr(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v ? std::strtol(v, nullptr, 10) : fallback;
}

// The numeric keys a scene may set directly (not entries of lists, not the two that set the
// trial's length, which the property fixes short).
std::vector<std::pair<std::string, double>> NumericKeys() {
  std::vector<std::pair<std::string, double>> out;
  for (const KeyRow& row : SceneKeys()) {
    if (row.type != "number" || row.key.find("[]") != std::string::npos) continue;
    if (row.key == "duration_s" || row.key == "physics.dt_s") continue;
    char* end = nullptr;
    const double v = std::strtod(row.value.c_str(), &end);
    if (end && *end == '\0') out.push_back({row.key, v});
  }
  return out;
}

TEST(TrialProperty, AValidSceneNeverTakesTheProcessDown) {
  const std::vector<std::pair<std::string, double>> keys = NumericKeys();
  ASSERT_GT(keys.size(), 100u);
  // Three bases: free flight, a probe strike early in the trial, the arm with its gripper.
  const std::vector<std::pair<const char*, std::vector<std::string>>> bases = {
      {"hover.yaml", {"duration_s=1.5"}},
      {"probe_impact.yaml",
       {"duration_s=1.5", "script=[{t_s: 0.2, mode: emulate}]", "probe.start_s=0.3"}},
      {"capture_static.yaml", {"duration_s=1.5", "arm.start_s=0.1", "arm.observe_s=0.1"}}};
  const long cases = EnvOr("ZEROG_PROPERTY_CASES", 60), first = EnvOr("ZEROG_PROPERTY_SEED", 1);
  int ran = 0;
  for (long c = first; c < first + cases; ++c) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(c));
    const auto& [base, fixed] = bases[static_cast<std::size_t>(c) % bases.size()];
    std::vector<std::string> sets = fixed;
    for (int k = 0; k < 3; ++k) {
      const auto& [key, v] =
          keys[std::uniform_int_distribution<std::size_t>(0, keys.size() - 1)(rng)];
      const double scale = std::pow(10.0, std::uniform_real_distribution<double>(-2.0, 2.0)(rng));
      const double value = (v == 0.0 ? 0.1 : v) * scale * (rng() % 8 == 0 ? -1.0 : 1.0);
      sets.push_back(key + "=" + std::to_string(value));
    }
    std::string repro = std::string("zerog run scenes/") + base;
    for (const std::string& s : sets) repro += " --set '" + s + "'";
    SceneSpec scene;
    try {
      scene = LoadScene(test::ScenePath(base), sets);
    } catch (const SceneError&) {
      continue;  // refused by validation: not a case of the property
    }
    ++ran;
    const RunMode mode = c % 2 == 0 ? RunMode::kEmulated : RunMode::kIdeal;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        RunScene(scene, mode, std::nullopt);
      } catch (const std::exception&) {
        ::_exit(11);  // validation passed and the trial threw: check and run disagree
      }
      ::_exit(0);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "case " << c << ": "
        << (WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                : "threw (exit " + std::to_string(WEXITSTATUS(status)) + ")")
        << "\n  " << repro << (mode == RunMode::kIdeal ? " --mode ideal" : "");
  }
  // Most draws are valid scenes: the property was tested, not skipped.
  EXPECT_GT(ran, cases / 4);
  std::printf("%d of %ld random scenes valid and run\n", ran, cases);
}

}  // namespace
}  // namespace zerog
