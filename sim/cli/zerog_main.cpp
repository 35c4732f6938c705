// zerog: command-line front end. Subcommands:
//   zerog run SCENE --out DIR [--mode emulated|ideal|both] [--seed N] [--set KEY=VALUE]...
//   zerog check SCENE [--set KEY=VALUE]...
//   zerog batch SWEEP --out DIR [--jobs N] [--resume] [--shard K/N]
//   zerog merge SHARD_DIR... --out DIR
//   zerog plot RUN_DIR|BATCH_DIR [RUN_DIR...] [--out DIR] [--axes KEY1,KEY2] [--metric KEY]...
//   (sim/plots/zerog_plot.py) zerog render SCENE|RUN_DIR --out DIR [--fps F] [--size WxH] [--camera
//   NAME]  (sim/render/) zerog keys [--markdown]   every scene and sweep key (docs/scene_keys.md is
//   --markdown's)
// Exit status: 0 when the trial ran (whatever its status: ok, unfaithful, envelope, faulted,
// aborted, crashed), 1 when it diverged, 2 for bad input; with `run --strict`, 3 when it ran but
// its status is not ok (docs/verdicts.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "sim/arm_check.hpp"
#include "sim/batch/batch.hpp"
#include "sim/feasibility.hpp"
#include "sim/file_io.hpp"
#include "sim/render/render_run.hpp"
#include "sim/run.hpp"
#include "sim/scene/key_reference.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial.hpp"

namespace {

// A figure as the console shows it: six significant digits (summary.json keeps every digit).
std::string Brief(const zerog::Json& v) {
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  if (v.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + Brief(v[i]);
    return out + "]";
  }
  return v.dump();
}

void PrintHeadline(const zerog::Json& s, const std::string& out) {
  const bool both = s["mode"] == "both";
  const bool twin = both && s.contains("contact_twin") && !s["contact_twin"].is_null();
  std::printf("zerog: %s (%s) -> %s/%s\n", s["scene"].get<std::string>().c_str(),
              s["mode"].get<std::string>().c_str(), out.c_str(),
              twin   ? "{summary.json,emulated/,ideal/,contact_twin/}"
              : both ? "{summary.json,emulated/,ideal/}"
                     : "{summary.json,timeseries.csv,events.jsonl,scene.yaml}");
  const double sim = s["sim_time_s"].get<double>(), wall = s["wall_time_s"].get<double>();
  std::printf("  status %s | %.1f s simulated in %.2f s wall (%.0fx real time, %lld steps)\n",
              s["status"].get<std::string>().c_str(), sim, wall, wall > 0 ? sim / wall : 0.0,
              static_cast<long long>(s["steps"].get<std::int64_t>()));
  // Every figure the scene produced (nulls are figures that do not apply), to six digits.
  for (const char* group : {"tracking", "thrust", "saturation", "cage", "envelope", "contact",
                            "capture", "passivity", "fidelity", "ideal"}) {
    if (!s.contains(group) || !s[group].is_object()) continue;
    if (both && std::string(group) == "ideal") continue;  // the nested ideal run's summary
    std::string line;
    for (const auto& [key, value] : s[group].items()) {
      if (value.is_null() || key.find("_each") != std::string::npos) continue;
      if (key == "reasons") continue;  // one line each, below
      line += "  " + key + "=" + Brief(value);
    }
    if (!line.empty()) std::printf("  %s:%s\n", group, line.c_str());
  }
  // The verdict, and whether the trial succeeded as an experiment.
  const zerog::Json& f = s.contains("fidelity") ? s["fidelity"] : zerog::Json();
  if (f.is_object() && f["faithful"].is_boolean()) {
    const bool faithful = f["faithful"].get<bool>();
    std::printf("  verdict: %s", faithful ? "faithful" : "UNFAITHFUL");
    if (s.contains("success")) std::printf(" | success %s", s["success"].dump().c_str());
    std::printf("\n");
    for (const auto& r : f["reasons"]) {
      std::printf("    - %s (t = %g s)\n", r["reason"].get<std::string>().c_str(),
                  r["t_s"].get<double>());
    }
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

// zerog plot: figures of a run or a batch.
struct PlotOptions {
  std::vector<std::string> dirs;  // one run or batch; two or more runs are compared
  std::string out, axes;
  std::vector<std::string> metrics;
};

CLI::App* AddPlot(CLI::App& app, PlotOptions& o) {
  auto* plot = app.add_subcommand("plot", "Figures and report.html from a run or batch folder");
  plot->add_option("dir", o.dirs, "A zerog run or batch output folder; two or more runs compared")
      ->required();
  plot->add_option("--out", o.out, "Where the figures go (default: DIR/plots)");
  plot->add_option("--axes", o.axes, "Batch heat map axes: KEY1,KEY2");
  plot->add_option(
      "--metric", o.metrics,
      "A batch figure (a results.csv column) to map and plot over the axes; repeatable");
  return plot;
}

// Plots are matplotlib's (Debian's python3-matplotlib), in a Python script this replaces itself
// with; its exit status is the command's.
int Plot(const char* argv0, const PlotOptions& o) {
  const char* env = std::getenv("ZEROG_PYTHON");
  const std::string python = env                                           ? env
                             : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                                           : "python3";
  const std::string script = PlotScript(argv0);
  std::vector<std::string> args = {python, script};
  args.insert(args.end(), o.dirs.begin(), o.dirs.end());
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.axes.empty()) args.insert(args.end(), {"--axes", o.axes});
  for (const std::string& m : o.metrics) args.insert(args.end(), {"--metric", m});
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::fflush(stdout);
  ::execvp(cargs[0], cargs.data());
  std::fprintf(stderr, "zerog: error: cannot run %s (install python3-matplotlib): %s\n",
               python.c_str(), std::strerror(errno));
  return 2;
}

// What the scene asks of the vehicle: every note (check), or only the warnings (run), on stderr.
void PrintFeasibility(const std::vector<zerog::FeasibilityNote>& notes, bool all) {
  for (const zerog::FeasibilityNote& n : notes) {
    if (!all && !n.warning) continue;
    std::fprintf(stderr, "zerog: %s %s: %s\n", n.warning ? "warning:" : "note:", n.what.c_str(),
                 n.text.c_str());
  }
}

// A seed is digits, 0 to 2^64 - 1: "-1" or "2^64" are errors, not wrapped or clamped.
const CLI::Validator kSeedText(
    [](std::string& text) -> std::string {
      std::uint64_t v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
        return "'" + text + "' is not an integer from 0 to 18446744073709551615";
      }
      return "";
    },
    "SEED");

// zerog run: one trial of a scene, its outputs in --out.
struct RunOptions {
  std::string scene, out, mode = "emulated";
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  bool strict{false}, force{false};
};

CLI::App* AddRun(CLI::App& app, RunOptions& o) {
  auto* run = app.add_subcommand("run", "Run one trial of a scene and write its outputs");
  run->add_option("scene", o.scene, "Scene file (YAML)")->required();
  run->add_option("--out", o.out, "Output folder")->required();
  run->add_option("--seed", o.seed, "Seed (overrides the scene's)")->check(kSeedText);
  run->add_option("--mode", o.mode,
                  "emulated: the drone emulates the target; ideal: the target as a free rigid "
                  "body; both: both, with fidelity figures")
      ->check(CLI::IsMember({"emulated", "ideal", "both"}));
  run->add_option("--set", o.sets, "Override a scene key: --set drone.airframe.mass_kg=0.9")
      ->take_all();
  run->add_flag("--force", o.force,
                "Write into an --out folder that holds files that are not a zerog output");
  run->add_flag("--strict", o.strict,
                "Exit 3 when the trial ran but its status is not ok (unfaithful, envelope, ...)");
  return run;
}

int Run(const RunOptions& o) {
  zerog::SceneSpec scene = zerog::LoadScene(o.scene, o.sets);
  if (o.seed) scene.seed = *o.seed;
  zerog::RunMode mode = zerog::RunMode::kEmulated;
  for (const auto& [name, m] : zerog::kRunModeNames) {
    if (o.mode == name) mode = m;
  }
  PrintFeasibility(zerog::CheckFeasibility(scene), false);
  zerog::PrepareOutputFolder(o.out, o.force);
  // --mode both: the ideal reference on the second core, where there is one.
  const zerog::RunResult r = zerog::RunScene(scene, mode, std::filesystem::path(o.out),
                                             std::thread::hardware_concurrency() > 1);
  PrintHeadline(r.summary, o.out);
  if (r.diverged) {
    std::fprintf(stderr, "zerog: %s\n", r.status.c_str());
    return 1;
  }
  return o.strict && !r.outcome.ok() ? 3 : 0;
}

// zerog check: a scene's effective form on stdout, or a sweep's trial count.
struct CheckOptions {
  std::string scene;
  std::vector<std::string> sets;
};

CLI::App* AddCheck(CLI::App& app, CheckOptions& o) {
  auto* check = app.add_subcommand("check", "Validate a scene and print its effective form");
  check->add_option("scene", o.scene, "Scene file (YAML)")->required();
  check->add_option("--set", o.sets, "Override a scene key")->take_all();
  return check;
}

int Check(const CheckOptions& o) {
  if (zerog::IsSweepFile(o.scene)) {
    const zerog::Sweep sweep = zerog::LoadSweep(o.scene);
    std::fprintf(stderr, "zerog: %s is a valid sweep: %zu trials of %s\n", o.scene.c_str(),
                 sweep.trials.size(), sweep.base_path.c_str());
    return 0;
  }
  const zerog::SceneSpec scene = zerog::LoadScene(o.scene, o.sets);
  std::cout << zerog::SceneToYaml(scene);
  std::fprintf(stderr, "zerog: %s is valid\n", o.scene.c_str());
  PrintFeasibility(zerog::CheckFeasibility(scene), true);
  return 0;
}

// zerog arm check: the scene's arm against its target (sim/arm_check.hpp). Exit 0 when it found
// no problem, 3 when it did (as --strict for a trial that is not ok), 2 for bad input.
struct ArmCheckOptions {
  std::string scene;
  std::vector<std::string> sets;
};

CLI::App* AddArm(CLI::App& app, ArmCheckOptions& o) {
  auto* arm = app.add_subcommand("arm", "Questions about the scene's arm");
  arm->require_subcommand(1);
  auto* check = arm->add_subcommand(
      "check",
      "The arm's chain, limits and tool frame, its reach and manipulability along the target's "
      "path, and an initial pose that faces the target");
  check->add_option("scene", o.scene, "Scene file (YAML)")->required();
  check->add_option("--set", o.sets, "Override a scene key")->take_all();
  return arm;
}

int ArmCheckCommand(const ArmCheckOptions& o) {
  const zerog::ArmCheck c = zerog::CheckArm(zerog::LoadScene(o.scene, o.sets));
  std::cout << c.text;
  return c.ok() ? 0 : 3;
}

// zerog batch: every trial of a sweep, on threads or, under mpirun, on MPI ranks.
struct BatchCommandOptions {
  std::string sweep, out, shard;
  int jobs = 1;
  double trial_timeout_s = 3600.0;
  bool resume = false, retry_failed = false, quiet = false;
};

CLI::App* AddBatch(CLI::App& app, BatchCommandOptions& o) {
  auto* batch = app.add_subcommand("batch", "Run every trial of a sweep file");
  batch->add_option("sweep", o.sweep, "Sweep file (YAML)")->required();
  batch->add_option("--out", o.out, "Output folder")->required();
  batch->add_option("--jobs", o.jobs, "Trials run at once (each in a process of its own)")
      ->check(CLI::Range(1, 1024));
  batch->add_flag("--resume", o.resume, "Go on with a batch in --out, running only missing trials");
  batch->add_flag("--retry-failed", o.retry_failed,
                  "With --resume: run again the trials recorded as failed (crashed, timed out)");
  batch
      ->add_option("--trial-timeout", o.trial_timeout_s,
                   "Wall-clock seconds after which a trial is killed and recorded as failed "
                   "(0: none; default 3600)")
      ->check(CLI::Range(0.0, 1e7));
  batch->add_option("--shard", o.shard, "K/N: run only trials with index % N == K (job arrays)");
  batch->add_flag("--quiet", o.quiet, "No progress output");
  return batch;
}

int BatchMpi(const zerog::Sweep& sweep, const BatchCommandOptions& o,
             const zerog::BatchOptions& opt, int* argc, char*** argv) {
  zerog::StartMpi(argc, argv);
  zerog::BatchReport r;
  std::string error;
  try {
    r = zerog::RunBatchMpi(sweep, o.out, opt);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const int rank = zerog::MpiRank();
  zerog::StopMpi();
  if (!error.empty()) throw std::runtime_error(error);
  if (rank != 0) return 0;
  std::printf("zerog: batch %s (MPI) -> %s/{results.jsonl,results.csv,summary.json}\n",
              sweep.name.c_str(), o.out.c_str());
  std::printf(
      "  %lld trials: %lld run now in %.1f s (%.2f trials/s), %lld already done, "
      "%lld not ok\n",
      static_cast<long long>(r.trials), static_cast<long long>(r.ran), r.wall_s, r.trials_per_s,
      static_cast<long long>(r.already), static_cast<long long>(r.failed));
  return 0;
}

int Batch(const BatchCommandOptions& o, int* argc, char*** argv) {
  zerog::BatchOptions opt;
  opt.jobs = o.jobs;
  opt.resume = o.resume;
  opt.retry_failed = o.retry_failed;
  opt.trial_timeout_s = o.trial_timeout_s;
  opt.progress = !o.quiet;
  if (o.retry_failed && !o.resume) throw zerog::SceneError("--retry-failed needs --resume");
  if (!o.shard.empty()) {
    int k = -1, n = 0;
    char tail = 0;
    if (std::sscanf(o.shard.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 0 || k >= n) {
      throw zerog::SceneError("--shard " + o.shard + ": expected K/N with 0 <= K < N");
    }
    opt.shard_index = k;
    opt.shard_count = n;
  }
  const zerog::Sweep sweep = zerog::LoadSweep(o.sweep);
  if (zerog::LaunchedUnderMpi()) return BatchMpi(sweep, o, opt, argc, argv);
  const zerog::BatchReport r = zerog::RunBatch(sweep, o.out, opt);
  if (r.interrupted) {
    std::fprintf(stderr,
                 "\nzerog: batch interrupted: %lld of %lld trials are kept in %s/results.jsonl "
                 "(%lld run now); go on with: zerog batch %s --out %s --resume\n",
                 static_cast<long long>(r.already + r.ran), static_cast<long long>(r.trials),
                 o.out.c_str(), static_cast<long long>(r.ran), o.sweep.c_str(), o.out.c_str());
    return 130;
  }
  std::printf("zerog: batch %s -> %s/{results.jsonl,results.csv,summary.json}\n",
              sweep.name.c_str(), o.out.c_str());
  std::printf(
      "  %lld trials: %lld run now in %.1f s (%.2f trials/s, %d jobs), %lld already done, %lld "
      "not ok\n",
      static_cast<long long>(r.trials), static_cast<long long>(r.ran), r.wall_s, r.trials_per_s,
      o.jobs, static_cast<long long>(r.already), static_cast<long long>(r.failed));
  return 0;
}

// zerog merge: the results of batch shards as one batch.
struct MergeOptions {
  std::vector<std::string> shards;
  std::string out;
};

CLI::App* AddMerge(CLI::App& app, MergeOptions& o) {
  auto* merge = app.add_subcommand("merge", "Combine the results of batch shards");
  merge->add_option("shards", o.shards, "Shard output folders")->required();
  merge->add_option("--out", o.out, "Output folder")->required();
  return merge;
}

int Merge(const MergeOptions& o) {
  std::vector<std::filesystem::path> dirs(o.shards.begin(), o.shards.end());
  const std::int64_t n = zerog::MergeBatches(dirs, o.out);
  std::printf("zerog: merged %lld trials from %zu shards -> %s\n", static_cast<long long>(n),
              dirs.size(), o.out.c_str());
  return 0;
}

// zerog render: frames and a video of a scene (simulated while drawn) or of a recorded run.
struct RenderOptions {
  std::string input, out, size, camera, backend = "auto", mode = "emulated", layout = "single";
  std::optional<double> fps, from, until;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  bool no_video = false, no_png = false, quiet = false, scale_bar = false, axes = false,
       force = false;
};

CLI::App* AddRender(CLI::App& app, RenderOptions& o) {
  auto* render = app.add_subcommand(
      "render", "Frames (PNG) and a video (MP4, with ffmpeg) of a scene or of a recorded run");
  render->add_option("input", o.input, "Scene file (simulated while drawn) or run folder")
      ->required();
  render->add_option("--out", o.out, "Output folder")->required();
  render->add_option("--fps", o.fps, "Frames per second (default: the scene's render.fps)");
  render->add_option("--size", o.size, "WxH, e.g. 1280x720 (default: render.width/height)");
  render->add_option("--camera", o.camera,
                     "overview, follow, gripper or one of the scene's render.cameras");
  render->add_option("--mode", o.mode, "Which trial: emulated or ideal")
      ->check(CLI::IsMember({"emulated", "ideal"}));
  render->add_option("--gl", o.backend, "GL backend: auto, osmesa or egl")
      ->check(CLI::IsMember({"auto", "osmesa", "egl"}));
  render->add_option("--from", o.from,
                     "Start at this time, s (the trial is still simulated from 0)");
  render->add_option("--until", o.until, "Stop at this time, s");
  render
      ->add_option("--layout", o.layout,
                   "single (the --mode trial) or side-by-side (emulated | ideal in one frame)")
      ->check(CLI::IsMember({"single", "side-by-side"}));
  render->add_option("--seed", o.seed, "Seed (a scene only)")->check(kSeedText);
  render->add_option("--set", o.sets, "Override a scene key (a scene only)")->take_all();
  render->add_flag("--scale-bar", o.scale_bar, "A 0.5 m bar (five 0.1 m segments) on the floor");
  render->add_flag("--axes", o.axes, "World axes at the scale bar's start, body axes on the cage");
  render->add_flag("--no-video", o.no_video, "PNG frames only");
  render->add_flag("--no-png", o.no_png, "Video only");
  render->add_flag("--quiet", o.quiet, "No progress output");
  render->add_flag("--force", o.force,
                   "Write into an --out folder that holds files that are not a zerog output");
  return render;
}

int Render(const RenderOptions& o) {
  zerog::render::RenderRequest req;
  req.input = o.input;
  req.out = o.out;
  req.overrides = o.sets;
  req.seed = o.seed;
  req.fps = o.fps;
  req.from_s = o.from;
  req.until_s = o.until;
  req.side_by_side = o.layout == "side-by-side";
  req.scale_bar = o.scale_bar;
  req.axes = o.axes;
  req.mode = o.mode == "ideal" ? zerog::RunMode::kIdeal : zerog::RunMode::kEmulated;
  req.backend = zerog::render::ParseBackend(o.backend);
  req.video = !o.no_video;
  req.png = !o.no_png;
  req.quiet = o.quiet;
  if (!o.camera.empty()) req.camera = o.camera;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2) {
      throw std::invalid_argument("--size " + o.size + ": expected WxH, e.g. 640x480");
    }
    req.width = w;
    req.height = h;
  }
  {
    // Replaying a run into its own folder (or one above it) would empty the run first.
    namespace fs = std::filesystem;
    const fs::path in = fs::weakly_canonical(o.input), out = fs::weakly_canonical(o.out);
    const auto [mismatch, rest] = std::mismatch(out.begin(), out.end(), in.begin(), in.end());
    if (mismatch == out.end() && fs::is_directory(in)) {
      throw zerog::SceneError("--out " + o.out + ": must not hold the run folder it replays (" +
                              o.input + ")");
    }
  }
  zerog::PrepareOutputFolder(o.out, o.force);
  const zerog::Json j = zerog::render::Render(req);
  const double wall = j["wall_time_s"].get<double>();
  std::printf("zerog: render %s (%s, %s camera) -> %s/{frames/,%s,render.json}\n", o.input.c_str(),
              j["source"].get<std::string>().c_str(), j["camera"].get<std::string>().c_str(),
              o.out.c_str(),
              j["video"].is_null() ? "no video" : j["video"].get<std::string>().c_str());
  std::printf("  %lld frames %dx%d at %.4g fps of %.2f s in %.2f s wall (%.1f frames/s; %s, %s)\n",
              static_cast<long long>(j["frames"].get<long>()), j["width"].get<int>(),
              j["height"].get<int>(), j["fps"].get<double>(), j["sim_time_s"].get<double>(), wall,
              wall > 0 ? j["frames"].get<double>() / wall : 0.0,
              j["gl_backend"].get<std::string>().c_str(),
              j["gl_renderer"].get<std::string>().c_str());
  if (!j["trial_status"].is_null()) {
    std::printf("  trial status %s (its files: %s/run/)\n",
                j["trial_status"].get<std::string>().c_str(), o.out.c_str());
  }
  return 0;
}

// zerog keys: the key reference, generated from the schema (sim/scene/key_reference.hpp).
struct KeysOptions {
  bool markdown = false;
};

CLI::App* AddKeys(CLI::App& app, KeysOptions& o) {
  auto* keys = app.add_subcommand(
      "keys", "Every scene and sweep key: type, default, admissible range, unit and rules");
  keys->add_flag("--markdown", o.markdown, "As Markdown (docs/scene_keys.md)");
  return keys;
}

int Keys(const KeysOptions& o) {
  std::cout << (o.markdown ? zerog::KeysMarkdown() : zerog::KeysText());
  return 0;
}

// Bad input (a scene, a sweep, an option's value) exits 2 with its message.
template <class F>
int ReportingErrors(F&& command) {
  try {
    return command();
  } catch (const zerog::SceneError& e) {
    std::fprintf(stderr, "zerog: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zerog: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zerog: simulation testbed for space-capture experiments with a ducted-fan drone"};
  app.require_subcommand(1);
  RunOptions run;
  CheckOptions check;
  BatchCommandOptions batch;
  MergeOptions merge;
  PlotOptions plot;
  RenderOptions render;
  KeysOptions keys;
  ArmCheckOptions arm;
  AddRun(app, run);
  const CLI::App* check_cmd = AddCheck(app, check);
  const CLI::App* batch_cmd = AddBatch(app, batch);
  const CLI::App* merge_cmd = AddMerge(app, merge);
  const CLI::App* plot_cmd = AddPlot(app, plot);
  const CLI::App* render_cmd = AddRender(app, render);
  const CLI::App* keys_cmd = AddKeys(app, keys);
  const CLI::App* arm_cmd = AddArm(app, arm);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command line error is bad input: 2, as documented.
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (*plot_cmd) return Plot(argv[0], plot);
  return ReportingErrors([&] {
    if (*render_cmd) return Render(render);
    if (*batch_cmd) return Batch(batch, &argc, &argv);
    if (*merge_cmd) return Merge(merge);
    if (*check_cmd) return Check(check);
    if (*keys_cmd) return Keys(keys);
    if (*arm_cmd) return ArmCheckCommand(arm);
    return Run(run);  // the one left
  });
}
