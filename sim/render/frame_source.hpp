// Where frames come from: a trial simulated while it is drawn (LiveFrames), or a recorded run
// folder replayed without simulating (ReplayFrames: timeseries.csv, contacts.csv, scene.yaml).
// Both hand out FrameStates at the frame times k / fps, so the same run looks the same either
// way up to the log's rounding (10 significant digits).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/ideal.hpp"
#include "sim/probe.hpp"
#include "sim/render/capture_view.hpp"
#include "sim/trial.hpp"

namespace zerog::render {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The state at time t (the latest simulated or logged instant not after t + half a tick).
  // Returns false once t is past the end of the trial (also one that ended early) or of the
  // recording.
  virtual bool At(double t_s, FrameState& frame) = 0;
  // End time of the trial or the recording.
  virtual double end_s() const = 0;
  // Which trial the frames show: emulated (the drone) or ideal (the free body).
  virtual RunMode mode() const = 0;
};

class LiveFrames final : public FrameSource {
 public:
  // mode emulated (the drone trial) or ideal (the free body); both is not one trial and throws
  // std::invalid_argument. With `run_dir`, the trial's own files are written there as by
  // `zerog run`.
  LiveFrames(const SceneSpec& scene, RunMode mode,
             const std::optional<std::filesystem::path>& run_dir);
  bool At(double t_s, FrameState& frame) override;
  double end_s() const override { return scene_.duration_s; }
  RunMode mode() const override { return mode_; }
  // Runs what is left of the trial and writes its summary; returns it.
  Json Finish();

 private:
  SceneSpec scene_;
  RunMode mode_;
  std::unique_ptr<TrialBase> trial_;  // MakeTrial's: stepped, timed and finished alike
  const Trial* drone_{nullptr};       // the same trial where emulated: the drone's state
  std::optional<Probe> probe_;
  std::array<double, 4> rotor_angle_rad_{};
  bool ended_{false};
};

// Reads a run folder: one made by `zerog run` in any mode (for `both`, `mode` picks the
// emulated/ or ideal/ sub-folder). `overrides` (--set) may change how it is drawn (render.*
// keys) and nothing else. Throws std::runtime_error naming what is missing.
class ReplayFrames final : public FrameSource {
 public:
  ReplayFrames(const std::filesystem::path& dir, RunMode mode,
               const std::vector<std::string>& overrides = {});
  const SceneSpec& scene() const { return scene_; }
  const std::filesystem::path& folder() const { return folder_; }
  bool At(double t_s, FrameState& frame) override;
  double end_s() const override;
  RunMode mode() const override { return mode_; }

 private:
  double Get(std::size_t row, const char* column) const;
  void LoadIdeal(const std::filesystem::path& ideal_dir);
  bool Has(const char* column) const;

  std::filesystem::path folder_;
  SceneSpec scene_;
  RunMode mode_;  // what the log holds: emulated where it has the fuselage attitude
  std::optional<Probe> probe_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::vector<std::array<double, 4>> rotor_angle_rad_;  // integrated from the logged speeds
  struct Contact {
    double t_s;
    CageContacts::PointForce pf;
  };
  std::vector<Contact> contacts_;  // in time order
  int arm_dof_{0};
  // The ideal trial's cage (t, x, y, z, qw, qx, qy, qz) from its release, where an emulated
  // trial is replayed from a --mode both folder: drawn as the ideal body's ghost.
  std::vector<std::array<double, 8>> ideal_;
};

// Whether `path` is a run folder ReplayFrames can read (directly or through emulated/, ideal/).
bool IsRunFolder(const std::filesystem::path& path);

}  // namespace zerog::render
