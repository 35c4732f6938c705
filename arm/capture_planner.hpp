// The capture planner: an explicit state machine that drives the arm's tool and the gripper.
//
//   idle ──start_s──▶ observe ──estimate ready, in reach──▶ approach ──at the stand-off,
//   matched──▶ match ──held match_s──▶ close_in ──at the grasp pose (or first touch)──▶ grasp
//   ──fixture enclosed and gripped for capture_confirm_s──▶ hold ──hold_s──▶ detumble
//   ──relative motion at rest──▶ rest
// and from any active phase ──▶ aborted, with a reason: timeout, excessive contact force or
// torque, lost target, fixture out of reach, a target faster than the arm, an envelope
// violation of the emulator, or fingers closed on nothing.
//
// Before capture the tool tracks a pose attached to the fixture estimate (the pre-grasp pose at
// distance s along the fixture's outward axis, s shrinking from standoff_m to 0 at
// approach_speed_m_s during close_in) with the fixture's predicted twist as feedforward plus
// proportional pose feedback. After capture the arm turns compliant: the tool twist is the
// reference motion of the held target plus the contact wrench on the gripper divided by a
// damping, so pulls and pushes of the emulated body move the arm rather than build up force;
// detumbling ramps the reference motion of the target's centre to rest at the force and torque
// budgets (a ≤ F/m, α ≤ τ/J_max).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm_spec.hpp"
#include "arm/capture_law.hpp"
#include "arm/kinematics.hpp"
#include "arm/target_observer.hpp"

namespace zerog {

class CapturePlanner : public CaptureLaw {
 public:
  CapturePlanner(const ArmSpec& spec, const CaptureTarget& target, const Vec3& shoulder_W,
                 double reach_m);

  PlannerCommand Tick(const PlannerInputs& in) override;

 private:
  // The tool pose at distance s from the grasp pose along the fixture's outward axis, and its
  // twist if the fixture keeps its estimated twist.
  void GraspPose(const FixtureEstimate& f, double s, Eigen::Isometry3d& X, Vec6& V) const;
  Vec6 Track(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_des, const Vec6& V_ff);
  Vec6 Clip(Vec6 V) const;

  // Tick's steps: the aborts every active phase checks (true: aborted now), then one method
  // per phase, each returning the tick's command.
  bool AbortOnCommonConditions(const PlannerInputs& in);
  PlannerCommand Observe(const PlannerInputs& in);
  // No progress toward the pre-grasp pose for arm.stall_s: aborts with the phase and the
  // remaining errors (returns true).
  bool Stalled(double t_s);
  PlannerCommand Approach(const PlannerInputs& in);
  PlannerCommand Match(const PlannerInputs& in);
  PlannerCommand CloseIn(const PlannerInputs& in);
  PlannerCommand Grasp(const PlannerInputs& in);
  PlannerCommand Hold(const PlannerInputs& in);
  PlannerCommand Detumble(const PlannerInputs& in);
  PlannerCommand Rest(const PlannerInputs& in);
  // Observe: aborts (true) if the fixture turns or moves faster than the arm can follow.
  bool AbortIfTooFast(double t, const FixtureEstimate& f, const Vec6& V_ff);
  // Approach and match: tracks the pre-grasp pose at the stand-off; V_ff its twist.
  PlannerCommand TrackStandoff(const PlannerInputs& in, Vec6& V_ff);
  // Grasp confirmed: the held body's reference motion is frozen and the hold begins.
  void Capture(const PlannerInputs& in);
  // Hold, detumble and rest: the compliant tracking of the reference motion.
  PlannerCommand Compliant(const PlannerInputs& in);

  ArmSpec spec_;
  CaptureTarget target_;
  Vec3 shoulder_W_;
  double reach_m_;
  double grasp_depth_m_;
  double matched_since_s_{-1.0};
  // Stall detection in the approach: the best errors so far and when they were reached.
  std::optional<double> best_s_;
  double best_pos_err_m_{1e300}, best_att_err_deg_{1e300};
  double close_in_s_{0.0};
  double confirm_since_s_{-1.0};
  double rest_since_s_{-1.0};
  bool waiting_noted_{false};
  bool ever_valid_{false};
  Vec3 v_ref_{Vec3::Zero()}, w_ref_{Vec3::Zero()};           // reference motion of the held target
  Vec3 p_C_ref_{Vec3::Zero()};                               // and of its centre
  Eigen::Isometry3d X_hold_{Eigen::Isometry3d::Identity()};  // the tool's reference pose
};

}  // namespace zerog
