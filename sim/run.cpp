#include "sim/run.hpp"

#include <algorithm>

#include "sim/ideal.hpp"
#include "sim/trial.hpp"

namespace zerog {

namespace {
std::optional<std::filesystem::path> Sub(const std::optional<std::filesystem::path>& dir,
                                         const char* name) {
  if (!dir) return std::nullopt;
  return *dir / name;
}
}  // namespace

RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir) {
  RunResult r;
  if (mode == RunMode::kEmulated) {
    Trial trial(scene, out_dir);
    r.summary = trial.Run();
    r.diverged = trial.diverged();
    r.status = trial.status();
    return r;
  }
  if (mode == RunMode::kIdeal) {
    IdealTrial ideal(scene, out_dir);
    r.summary = ideal.Run();
    r.status = r.summary["status"];
    return r;
  }

  Trial trial(scene, Sub(out_dir, "emulated"));
  const Json emulated = trial.Run();
  IdealTrial ideal(scene, Sub(out_dir, "ideal"));
  const Json ideal_summary = ideal.Run();

  // Before contact (there is none yet: the whole run after the release), from metrics.from_s.
  const double from = std::max(scene.metrics.from_s, ideal.release_s());
  const PoseComparison c =
      CompareCageLogs(trial.cage_log(), ideal.cage_log(), from, scene.duration_s + 1.0);
  Json j;
  j["status"] = trial.status();
  j["mode"] = "both";
  j["scene"] = scene.name;
  j["seed"] = scene.seed;
  j["sim_time_s"] = trial.time_s();
  j["wall_time_s"] =
      emulated["wall_time_s"].get<double>() + ideal_summary["wall_time_s"].get<double>();
  j["steps"] = trial.steps();
  j["fidelity"] = {
      {"window_s", {from, trial.time_s()}},
      {"samples", c.samples},
      {"pre_contact_pos_err_rms_m", c.samples ? Json(c.pos_err_rms_m) : Json(nullptr)},
      {"pre_contact_att_err_rms_deg", c.samples ? Json(c.att_err_rms_deg) : Json(nullptr)},
      {"pre_contact_pos_err_max_m", c.samples ? Json(c.pos_err_max_m) : Json(nullptr)},
      {"pre_contact_att_err_max_deg", c.samples ? Json(c.att_err_max_deg) : Json(nullptr)},
      {"delta_v_err_rel", nullptr},
      {"delta_w_err_rel", nullptr},
      {"impulse_err_rel", nullptr},
      {"energy_injected_J", nullptr},
      {"outcomes_agree", nullptr}};
  j["emulated"] = emulated;
  j["ideal"] = ideal_summary;
  if (out_dir) {
    RunWriter::WriteJson(*out_dir / "summary.json", j);
  }
  r.summary = j;
  r.diverged = trial.diverged();
  r.status = trial.status();
  return r;
}

}  // namespace zerog
