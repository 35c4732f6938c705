// The ideal reference (docs/design.md §4): the same scene with the cage as one free rigid body of
// the target's mass and inertia in a zero-g Bullet world: what the emulation imitates. The body
// rests at the target's initial pose until the release (the first script entry `mode:
// emulate`; t = 0 when there is none), then moves from the target's initial velocities.
// Bullet's btRigidBody integrates the gyroscopic term only with
// BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY set, which is set here.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "robot/free_body.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene.hpp"
#include "sim/trial_base.hpp"
#include "sim/world.hpp"

class btCollisionShape;
class btRigidBody;

namespace zerog {

class IdealTrial : public TrialBase {
 public:
  explicit IdealTrial(const SceneSpec& scene,
                      const std::optional<std::filesystem::path>& out_dir = std::nullopt);
  ~IdealTrial() override;

  bool Step() override;
  Json Run() override;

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
  double energy_J_{0.0};  // work of the contact on the body
  Vec3 inertia_kg_m2_;
  std::unique_ptr<World> world_;
  std::unique_ptr<btCollisionShape> shape_;
  std::unique_ptr<btRigidBody> body_;
  Vec3 H0_W_{Vec3::Zero()};
  double T0_J_{0.0};
  double max_h_drift_{0.0}, max_t_drift_{0.0};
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

}  // namespace zerog
