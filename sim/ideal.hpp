// The ideal reference (docs/design.md §4): the same scene with the cage as one free rigid body of
// the target's mass and inertia in zero g: what the emulation imitates. The body rests at the
// target's initial pose until the release (the first script entry `mode: emulate`; t = 0 when
// there is none), then moves from the target's initial velocities.
// The body is the project's FreeBody (robot/free_body.hpp), stepped as symplectic Euler: the
// step's contact wrench, sampled once at the start of the step, is a kick to the momenta, then
// the body moves torque-free over the step under RK4, sub-stepped kSubsteps times. The
// translation is then Bullet's semi-implicit Euler, the step of the emulated trial's real cage
// (probe_impact's logged cage states are those of Bullet's body to the last of the 10 digits
// logged, at 1e3 and 1e4 N/m), and the rotation between the kicks is fourth order: a Bullet
// btRigidBody, with its first-order implicit gyroscopic step, drifted the angular momentum of
// an intermediate-axis tumble by 3.3e-4 in 36 s; this body keeps it to round-off
// (tests/sim/ideal_test.cpp).
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "robot/free_body.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/cage_shadow.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial_base.hpp"

namespace zerog {

class IdealTrial : public TrialBase {
 public:
  explicit IdealTrial(const SceneSpec& scene,
                      const std::optional<std::filesystem::path>& out_dir = std::nullopt);
  ~IdealTrial() override;

  // RK4 sub-steps of the torque-free motion per physics step (measured in sim/ideal.cpp).
  static constexpr int kSubsteps = 4;

  // The contact twin (sim/cage_shadow.hpp): the body moves along `path`, one state a step from
  // step 0, and is free from its last state on (before Run; the path outlives the trial).
  void Follow(std::span<const CageShadowSample> path) { path_ = path; }
  // And leaves the path's last state turning faster by dw_W (world frame, rad/s): the grasp's
  // sensitivity to a difference at the touch (fidelity.sensitivity, sim/comparison.hpp).
  void Follow(std::span<const CageShadowSample> path, const Vec3& dw_W) {
    path_ = path;
    kick_w_W_ = dw_W;
  }
  bool following() const { return step_ < static_cast<std::int64_t>(path_.size()); }

  bool Step() override;
  Json Run() override;
  // summary.json as Run wrote it.
  const IdealSummary& summary() const { return summary_; }
  RunSummary record() const override { return summary_; }

  double release_s() const { return release_s_; }
  FreeBodyState state() const;
  Vec3 AngularMomentum_W() const;
  double KineticEnergy_J() const;

 private:
  void Log();
  // The free body's state and the contact wrench finite and below runaway speeds, every step.
  void CheckDivergence();

  double release_s_{0.0};
  bool released_{false};
  double energy_J_{0.0};                    // work of the contact on the body
  FreeBody body_;                           // at rest at the initial pose until the release
  std::span<const CageShadowSample> path_;  // the contact twin's path to the first touch
  Vec3 kick_w_W_{Vec3::Zero()};             // added to the path's last angular velocity
  Vec3 H0_W_{Vec3::Zero()};
  double T0_J_{0.0};
  double max_h_drift_{0.0}, max_t_drift_{0.0};
  IdealSummary summary_;
};

// Cage pose error between two logs sampled at the same instants, over [from_s, to_s).
struct PoseComparison {
  double pos_err_rms_m{0.0};
  double att_err_rms_deg{0.0};
  double pos_err_max_m{0.0};
  double att_err_max_deg{0.0};
  int samples{0};
};
PoseComparison CompareCageLogs(const std::vector<CageSample>& a, const std::vector<CageSample>& b,
                               double from_s, double to_s);
// The mean over [t0, t1] of how far log a's angular velocity was off log b's (the same instants,
// index by index, as CompareCageLogs), °/s, world frame; null where none is inside.
std::optional<Vec3> MeanRateDiff_Wdeg_s(const std::vector<CageSample>& a,
                                        const std::vector<CageSample>& b, double t0, double t1);

}  // namespace zerog
