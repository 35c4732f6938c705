// zerog: command-line front end. Subcommands:
//   zerog run SCENE --out DIR [--mode emulated|ideal|both] [--seed N] [--set KEY=VALUE]...
//   zerog check SCENE [--set KEY=VALUE]...
//   zerog batch SWEEP --out DIR [--jobs N] [--resume] [--shard K/N]
//   zerog merge SHARD_DIR... --out DIR
//   zerog plot RUN_DIR|BATCH_DIR [--out DIR] [--axes KEY1,KEY2]   (sim/plots/zerog_plot.py)
//   zerog render SCENE|RUN_DIR --out DIR [--fps F] [--size WxH] [--camera NAME]  (sim/render/)
// Exit status: 0 when the trial ran, 1 when it diverged, 2 for bad input.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "sim/batch.hpp"
#include "sim/render/render_run.hpp"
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
                            "capture", "passivity", "fidelity", "ideal"}) {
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

// The plotting script: next to the program (the build copies it there), else in the source tree.
std::string PlotScript(const char* argv0) {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) self = argv0;
  const std::filesystem::path beside = self.parent_path() / "zerog_plot.py";
  if (std::filesystem::exists(beside)) return beside.string();
  return ZEROG_PLOT_SCRIPT_SOURCE;
}

// Plots are matplotlib's (Debian's python3-matplotlib), in a Python script this replaces itself
// with; its exit status is the command's.
int Plot(const char* argv0, const std::string& dir, const std::string& out,
         const std::string& axes) {
  const char* env = std::getenv("ZEROG_PYTHON");
  const std::string python = env                                           ? env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                           : "python3";
  const std::string script = PlotScript(argv0);
  std::vector<std::string> args = {python, script, dir};
  if (!out.empty()) args.insert(args.end(), {"--out", out});
  if (!axes.empty()) args.insert(args.end(), {"--axes", axes});
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::fflush(stdout);
  ::execvp(cargs[0], cargs.data());
  std::fprintf(stderr, "zerog: error: cannot run %s (install python3-matplotlib): %s\n",
               python.c_str(), std::strerror(errno));
  return 2;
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

  std::string sweep_path, shard;
  int jobs = 1;
  bool resume = false, quiet = false;
  auto* batch = app.add_subcommand("batch", "Run every trial of a sweep file");
  batch->add_option("sweep", sweep_path, "Sweep file (YAML)")->required();
  batch->add_option("--out", out_dir, "Output folder")->required();
  batch->add_option("--jobs", jobs, "Trials run at once (threads)")->check(CLI::Range(1, 1024));
  batch->add_flag("--resume", resume, "Go on with a batch in --out, running only missing trials");
  batch->add_option("--shard", shard, "K/N: run only trials with index % N == K (job arrays)");
  batch->add_flag("--quiet", quiet, "No progress output");
  std::vector<std::string> shard_dirs;
  auto* merge = app.add_subcommand("merge", "Combine the results of batch shards");
  merge->add_option("shards", shard_dirs, "Shard output folders")->required();
  merge->add_option("--out", out_dir, "Output folder")->required();

  std::string plot_dir, plot_out, plot_axes;
  auto* plot = app.add_subcommand("plot", "Figures and report.html from a run or batch folder");
  plot->add_option("dir", plot_dir, "A zerog run or batch output folder")->required();
  plot->add_option("--out", plot_out, "Where the figures go (default: DIR/plots)");
  plot->add_option("--axes", plot_axes, "Batch heat map axes: KEY1,KEY2");

  std::string render_input, render_size, render_camera, render_backend = "auto";
  std::string render_mode = "emulated";
  std::optional<double> render_fps, render_until;
  bool no_video = false, no_png = false;
  auto* render = app.add_subcommand(
      "render", "Frames (PNG) and a video (MP4, with ffmpeg) of a scene or of a recorded run");
  render->add_option("input", render_input, "Scene file (simulated while drawn) or run folder")
      ->required();
  render->add_option("--out", out_dir, "Output folder")->required();
  render->add_option("--fps", render_fps, "Frames per second (default: the scene's render.fps)");
  render->add_option("--size", render_size, "WxH, e.g. 1280x720 (default: render.width/height)");
  render->add_option("--camera", render_camera,
                     "overview, follow, gripper or one of the scene's render.cameras");
  render->add_option("--mode", render_mode, "Which trial: emulated or ideal")
      ->check(CLI::IsMember({"emulated", "ideal"}));
  render->add_option("--gl", render_backend, "GL backend: auto, osmesa or egl")
      ->check(CLI::IsMember({"auto", "osmesa", "egl"}));
  render->add_option("--until", render_until, "Stop at this time, s");
  render->add_option("--seed", seed, "Seed (a scene only)");
  render->add_option("--set", sets, "Override a scene key (a scene only)")->take_all();
  render->add_flag("--no-video", no_video, "PNG frames only");
  render->add_flag("--no-png", no_png, "Video only");
  render->add_flag("--quiet", quiet, "No progress output");

  CLI11_PARSE(app, argc, argv);
  if (*plot) return Plot(argv[0], plot_dir, plot_out, plot_axes);

  try {
    if (*render) {
      zerog::render::RenderRequest req;
      req.input = render_input;
      req.out = out_dir;
      req.overrides = sets;
      req.seed = seed;
      req.fps = render_fps;
      req.until_s = render_until;
      req.mode = render_mode;
      req.backend = zerog::render::ParseBackend(render_backend);
      req.video = !no_video;
      req.png = !no_png;
      req.quiet = quiet;
      if (!render_camera.empty()) req.camera = render_camera;
      if (!render_size.empty()) {
        int w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(render_size.c_str(), "%dx%d%c", &w, &h, &tail) != 2) {
          throw std::invalid_argument("--size " + render_size + ": expected WxH, e.g. 640x480");
        }
        req.width = w;
        req.height = h;
      }
      const zerog::Json j = zerog::render::Render(req);
      const double wall = j["wall_time_s"].get<double>();
      std::printf("zerog: render %s (%s, %s camera) -> %s/{frames/,%s,render.json}\n",
                  render_input.c_str(), j["source"].get<std::string>().c_str(),
                  j["camera"].get<std::string>().c_str(), out_dir.c_str(),
                  j["video"].is_null() ? "no video" : j["video"].get<std::string>().c_str());
      std::printf(
          "  %lld frames %dx%d at %.4g fps of %.2f s in %.2f s wall (%.1f frames/s; %s, %s)\n",
          static_cast<long long>(j["frames"].get<long>()), j["width"].get<int>(),
          j["height"].get<int>(), j["fps"].get<double>(), j["sim_time_s"].get<double>(), wall,
          wall > 0 ? j["frames"].get<double>() / wall : 0.0,
          j["gl_backend"].get<std::string>().c_str(), j["gl_renderer"].get<std::string>().c_str());
      if (!j["trial_status"].is_null()) {
        std::printf("  trial status %s (its files: %s/run/)\n",
                    j["trial_status"].get<std::string>().c_str(), out_dir.c_str());
      }
      return 0;
    }
    if (*batch) {
      zerog::BatchOptions opt;
      opt.jobs = jobs;
      opt.resume = resume;
      opt.progress = !quiet;
      if (!shard.empty()) {
        int k = -1, n = 0;
        char tail = 0;
        if (std::sscanf(shard.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 0 || k >= n) {
          throw zerog::SceneError("--shard " + shard + ": expected K/N with 0 <= K < N");
        }
        opt.shard_index = k;
        opt.shard_count = n;
      }
      const zerog::Sweep sweep = zerog::LoadSweep(sweep_path);
      if (zerog::LaunchedUnderMpi()) {
        zerog::StartMpi(&argc, &argv);
        zerog::BatchReport r;
        std::string error;
        try {
          r = zerog::RunBatchMpi(sweep, out_dir, opt);
        } catch (const std::exception& e) {
          error = e.what();
        }
        const int rank = zerog::MpiRank();
        zerog::StopMpi();
        if (!error.empty()) throw std::runtime_error(error);
        if (rank != 0) return 0;
        std::printf("zerog: batch %s (MPI) -> %s/{results.jsonl,results.csv,summary.json}\n",
                    sweep.name.c_str(), out_dir.c_str());
        std::printf(
            "  %lld trials: %lld run now in %.1f s (%.2f trials/s), %lld already done, "
            "%lld not ok\n",
            static_cast<long long>(r.trials), static_cast<long long>(r.ran), r.wall_s,
            r.trials_per_s, static_cast<long long>(r.already), static_cast<long long>(r.failed));
        return 0;
      }
      const zerog::BatchReport r = zerog::RunBatch(sweep, out_dir, opt);
      std::printf("zerog: batch %s -> %s/{results.jsonl,results.csv,summary.json}\n",
                  sweep.name.c_str(), out_dir.c_str());
      std::printf(
          "  %lld trials: %lld run now in %.1f s (%.2f trials/s, %d jobs), %lld already done, %lld "
          "not ok\n",
          static_cast<long long>(r.trials), static_cast<long long>(r.ran), r.wall_s, r.trials_per_s,
          jobs, static_cast<long long>(r.already), static_cast<long long>(r.failed));
      return 0;
    }
    if (*merge) {
      std::vector<std::filesystem::path> dirs(shard_dirs.begin(), shard_dirs.end());
      const std::int64_t n = zerog::MergeBatches(dirs, out_dir);
      std::printf("zerog: merged %lld trials from %zu shards -> %s\n", static_cast<long long>(n),
                  dirs.size(), out_dir.c_str());
      return 0;
    }
    if (*check && zerog::IsSweepFile(scene_path)) {
      const zerog::Sweep sweep = zerog::LoadSweep(scene_path);
      std::fprintf(stderr, "zerog: %s is a valid sweep: %zu trials of %s\n", scene_path.c_str(),
                   sweep.trials.size(), sweep.base_path.c_str());
      return 0;
    }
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
