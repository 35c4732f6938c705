// Batch throughput, in one process: `build/bench/zerog_batch_bench [SWEEP]`.
//  1. trials/s of RunBatch with 1 and with 2 jobs on the same sweep (scenes/sweep_contact.yaml,
//     54 captures in mode both, or the sweep file given), and their ratio (the thread pool's
//     scaling; 2.0 is perfect on two free cores);
//  2. how a trial's cost grows with its duration (probe_impact at 2, 4, 8, 16 s);
//  3. how a step's cost grows with the primitives in the cage's contact world: cage sphere only
//     (free_drift), + probe (probe_impact), + grasp fixture (probe_impact with
//     drone.fixture.enabled), + arm (capture_static).
// Wall-clock times; each single-trial figure is the best of three runs.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/batch/batch.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

std::string Scenes() { return std::string(ZEROG_SOURCE_DIR) + "/scenes/"; }

double BatchTrialsPerSecond(const zerog::Sweep& sweep, int jobs) {
  const fs::path dir = fs::temp_directory_path() / ("zerog_batch_bench_" + std::to_string(jobs));
  fs::remove_all(dir);
  zerog::BatchOptions opt;
  opt.jobs = jobs;
  opt.progress = false;
  const zerog::BatchReport r = zerog::RunBatch(sweep, dir, opt);
  fs::remove_all(dir);
  return r.trials_per_s;
}

// Seconds of one whole trial (no files), best of three; `steps`, `shapes` of the last run.
double TrialSeconds(const zerog::SceneSpec& scene, std::int64_t* steps, int* shapes) {
  double best = 1e300;
  for (int r = 0; r < 3; ++r) {
    zerog::Trial trial(scene);
    const auto t0 = Clock::now();
    while (trial.Step()) {
    }
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    *steps = trial.steps();
    *shapes = trial.contacts().shape_count();
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const zerog::Sweep sweep =
      zerog::LoadSweep(argc > 1 ? std::string(argv[1]) : Scenes() + "sweep_contact.yaml");
  std::printf("batch %s: %zu trials\n", sweep.name.c_str(), sweep.trials.size());
  const double one = BatchTrialsPerSecond(sweep, 1);
  const double two = BatchTrialsPerSecond(sweep, 2);
  std::printf("  1 job %.3f trials/s, 2 jobs %.3f trials/s, ratio %.2f\n", one, two, two / one);

  std::printf("\ntrial cost against duration (probe_impact):\n  %10s %10s %12s %14s\n",
              "duration_s", "wall_s", "wall/sim", "us/step");
  for (const double d : {2.0, 4.0, 8.0, 16.0}) {
    const zerog::SceneSpec s =
        zerog::LoadScene(Scenes() + "probe_impact.yaml", {"duration_s=" + std::to_string(d)});
    std::int64_t steps = 0;
    int shapes = 0;
    const double wall = TrialSeconds(s, &steps, &shapes);
    std::printf("  %10.1f %10.3f %12.4f %14.2f\n", d, wall, wall / d, 1e6 * wall / steps);
  }

  struct Case {
    const char* label;
    const char* scene;
    std::vector<std::string> set;
  };
  const std::vector<Case> cases = {
      {"cage sphere (free_drift)", "free_drift", {"duration_s=8"}},
      {"+ probe (probe_impact)", "probe_impact", {"duration_s=8"}},
      {"+ probe + fixture", "probe_impact", {"duration_s=8", "drone.fixture.enabled=true"}},
      {"+ fixture + arm (capture_static)", "capture_static", {"duration_s=8"}},
  };
  std::printf("\nstep cost against contact primitives (8 s trials):\n  %-34s %7s %10s\n",
              "contact world", "shapes", "us/step");
  for (const Case& c : cases) {
    const zerog::SceneSpec s = zerog::LoadScene(Scenes() + c.scene + ".yaml", c.set);
    std::int64_t steps = 0;
    int shapes = 0;
    const double wall = TrialSeconds(s, &steps, &shapes);
    std::printf("  %-34s %7d %10.2f\n", c.label, shapes, 1e6 * wall / steps);
  }
  return 0;
}
