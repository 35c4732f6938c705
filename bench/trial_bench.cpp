// Whole-trial throughput against its floor, in one process: `build/bench/zerog_trial_bench`.
// For each scene it runs the trial (physics, sensing, control, contacts, emulation; no files
// written) and then steps a bare Bullet world holding the same drone multibody, with constant
// rotor forces, for the same number of steps. Reports steps per second of each and the ratio.
// Each measurement is the best of three runs (the least disturbed by the other core).
// `capture_static_meshed` is capture_static with the arm's cylinders as 32-sided mesh files
// (tests/meshed_arm.hpp), each link a convex hull in the contact world: the cost of a meshed arm
// against the primitive one.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "meshed_arm.hpp"
#include "robot/drone.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double TrialSeconds(const zerog::SceneSpec& scene, std::int64_t* steps) {
  zerog::Trial trial(scene);
  const auto t0 = Clock::now();
  while (trial.Step()) {
  }
  *steps = trial.steps();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double BareBulletSeconds(const zerog::SceneSpec& scene, std::int64_t steps) {
  zerog::World world(scene.physics);
  zerog::DroneSpec spec = scene.drone;
  spec.initial_position_m = std::array<double, 3>{0, 0, 1};
  zerog::DroneBody drone(spec, world.bullet());
  const zerog::RotorSet rotors(spec.rotor, spec.airframe.arm_length_m);
  const double f = spec.airframe.mass_kg * scene.physics.gravity_m_s2 / 4.0;
  const auto t0 = Clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    for (int i = 0; i < 4; ++i) drone.AddForceAtPoint_B(zerog::Vec3(0, 0, f), rotors.position_B(i));
    world.Step();
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  // Arguments: [--reps N] [SCENE...] (default: three repetitions of every scene below). One
  // repetition of one scene is what a callgrind profile wants:
  //   valgrind --tool=callgrind build/bench/zerog_trial_bench --reps 1 capture_tumble
  int reps = 3;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else {
      names.emplace_back(argv[i]);
    }
  }
  if (names.empty()) {
    names = {
        "hover",          "cage_rotation",         "free_drift",   "probe_impact", "capture_static",
        "capture_tumble", "capture_static_meshed", "capture_panda"};
  }
  std::printf("%-22s %10s %14s %14s %8s %10s\n", "scene", "steps", "trial steps/s",
              "bullet steps/s", "ratio", "x realtime");
  for (const std::string& name : names) {
    const std::string meshed = "_meshed";
    const bool is_meshed = name.size() > meshed.size() &&
                           name.compare(name.size() - meshed.size(), meshed.size(), meshed) == 0;
    const std::string file = std::string(ZEROG_SOURCE_DIR) + "/scenes/" +
                             (is_meshed ? name.substr(0, name.size() - meshed.size()) : name) +
                             ".yaml";
    zerog::test::ScratchDir dir("trial_bench");
    std::vector<std::string> sets;
    if (is_meshed) {
      const zerog::test::MeshedArmFiles arm = zerog::test::WriteMeshedArm(dir.path());
      sets = {"arm.urdf=" + arm.urdf.string(),
              "arm.package_path=[" + arm.package_root.string() + "]"};
    }
    const zerog::SceneSpec scene = zerog::LoadScene(file, sets);
    std::int64_t steps = 0;
    double trial = 1e300, bare = 1e300;
    for (int r = 0; r < reps; ++r) trial = std::min(trial, TrialSeconds(scene, &steps));
    for (int r = 0; r < reps; ++r) bare = std::min(bare, BareBulletSeconds(scene, steps));
    std::printf("%-22s %10lld %14.0f %14.0f %8.2f %10.0f\n", name.c_str(),
                static_cast<long long>(steps), steps / trial, steps / bare, trial / bare,
                scene.duration_s / trial);
  }
  return 0;
}
