// zerog: command-line front end. Subcommands:
//   zerog run SCENE --out DIR [--mode emulated|ideal|both] [--seed N] [--set KEY=VALUE]...
//   zerog check SCENE [--set KEY=VALUE]...
// Exit status: 0 when the trial ran, 1 when it diverged, 2 for bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"

namespace {

void PrintHeadline(const zerog::Json& s, const std::string& out) {
  const bool both = s["mode"] == "both";
  std::printf("zerog: %s (%s) -> %s/%s\n", s["scene"].get<std::string>().c_str(),
              s["mode"].get<std::string>().c_str(), out.c_str(),
              both ? "{summary.json,emulated/,ideal/}"
                   : "{summary.json,timeseries.csv,events.jsonl,scene.yaml}");
  const double sim = s["sim_time_s"].get<double>(), wall = s["wall_time_s"].get<double>();
  std::printf("  status %s | %.1f s simulated in %.2f s wall (%.0fx real time, %lld steps)\n",
              s["status"].get<std::string>().c_str(), sim, wall, wall > 0 ? sim / wall : 0.0,
              static_cast<long long>(s["steps"].get<std::int64_t>()));
  // Every figure the scene produced (nulls are figures that do not apply).
  for (const char* group : {"tracking", "thrust", "saturation", "cage", "envelope", "contact",
                            "passivity", "fidelity", "ideal"}) {
    if (!s.contains(group) || !s[group].is_object()) continue;
    if (both && std::string(group) == "ideal") continue;  // the nested ideal run's summary
    std::string line;
    for (const auto& [key, value] : s[group].items()) {
      if (value.is_null() || key.find("_each") != std::string::npos) continue;
      line += "  " + key + "=" + value.dump();
    }
    if (!line.empty()) std::printf("  %s:%s\n", group, line.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zerog: simulation testbed for space-capture experiments with a ducted-fan drone"};
  app.require_subcommand(1);

  std::string scene_path, out_dir;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;

  auto* run = app.add_subcommand("run", "Run one trial of a scene and write its outputs");
  run->add_option("scene", scene_path, "Scene file (YAML)")->required();
  run->add_option("--out", out_dir, "Output folder")->required();
  run->add_option("--seed", seed, "Seed (overrides the scene's)");
  std::string mode_name = "emulated";
  run->add_option("--mode", mode_name,
                  "emulated: the drone emulates the target; ideal: the target as a free rigid "
                  "body; both: both, with fidelity figures")
      ->check(CLI::IsMember({"emulated", "ideal", "both"}));
  run->add_option("--set", sets, "Override a scene key: --set drone.airframe.mass_kg=0.9")
      ->take_all();

  auto* check = app.add_subcommand("check", "Validate a scene and print its effective form");
  check->add_option("scene", scene_path, "Scene file (YAML)")->required();
  check->add_option("--set", sets, "Override a scene key")->take_all();

  CLI11_PARSE(app, argc, argv);

  try {
    zerog::SceneSpec scene = zerog::LoadScene(scene_path, sets);
    if (seed) scene.seed = *seed;
    if (*check) {
      std::cout << zerog::SceneToYaml(scene);
      std::fprintf(stderr, "zerog: %s is valid\n", scene_path.c_str());
      return 0;
    }
    zerog::RunMode mode = zerog::RunMode::kEmulated;
    for (const auto& [name, m] : zerog::kRunModeNames) {
      if (mode_name == name) mode = m;
    }
    const zerog::RunResult r = zerog::RunScene(scene, mode, std::filesystem::path(out_dir));
    PrintHeadline(r.summary, out_dir);
    if (r.diverged) {
      std::fprintf(stderr, "zerog: %s\n", r.status.c_str());
      return 1;
    }
    return 0;
  } catch (const zerog::SceneError& e) {
    std::fprintf(stderr, "zerog: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zerog: error: %s\n", e.what());
    return 2;
  }
}
