// The actors that touch the target (docs/design.md §5, §6): the kinematic probe of the strike
// scenes, or the arm with its gripper, fixture observer and capture planner. A stage of the
// step of its own: Step() advances them and puts their poses into the contact world; the
// contact pipeline (sim/cage_contacts.hpp) then computes the wrench; AfterContact() turns what
// the contact found into the capture's bookkeeping (pad forces, enclosure) and the planner's
// feedback for its next tick. Shared by the emulated and the ideal trial, so that both face the
// same probe or arm with the same noise sequence.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/arm_rig.hpp"
#include "sim/contact.hpp"
#include "sim/events.hpp"
#include "sim/probe.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

// What the contact pipeline found this step that the arm's bookkeeping needs.
struct ContactFindings {
  double pad_normal_N[2]{0.0, 0.0};   // normal force of each finger pad on the fixture
  bool pad_touches[2]{false, false};  // a finger's shape overlaps the fixture
  Vec3 force_on_arm_W{Vec3::Zero()};  // contact wrench of the target on the arm, about the tool
  Vec3 torque_on_arm_W{Vec3::Zero()};
};

// capture.* of summary.json. Without an arm, six nulls (captured, time_s, the residual
// velocities, phase, abort_reason) and no other key.
struct CaptureSummary {
  bool arm{false};
  std::optional<bool> captured;
  std::optional<double> time_s;         // from arm.start_s to the confirmed grasp
  std::optional<double> captured_at_s;  // arm only
  std::optional<double> residual_lin_vel_m_s, residual_ang_vel_deg_s;
  std::optional<std::string> phase, abort_reason;
  // Arm only.
  std::optional<bool> detumbled;
  std::optional<double> rest_at_s, final_speed_m_s, final_rate_deg_s, peak_grip_N;
  double arm_singular_time_s{0.0};
};

template <class A>
void Visit(A& a, CaptureSummary& s) {
  a.Field("captured", s.captured);
  a.Field("time_s", s.time_s);
  if (s.arm) a.Field("captured_at_s", s.captured_at_s);
  a.Field("residual_lin_vel_m_s", s.residual_lin_vel_m_s);
  a.Field("residual_ang_vel_deg_s", s.residual_ang_vel_deg_s);
  a.Field("phase", s.phase);
  a.Field("abort_reason", s.abort_reason);
  if (!s.arm) return;
  a.Field("detumbled", s.detumbled);
  a.Field("rest_at_s", s.rest_at_s);
  a.Field("final_speed_m_s", s.final_speed_m_s);
  a.Field("final_rate_deg_s", s.final_rate_deg_s);
  a.Field("peak_grip_N", s.peak_grip_N);
  a.Field("arm_singular_time_s", s.arm_singular_time_s);
}

class Actors {
 public:
  // Body ids in the contact world (the cage is 0, its fixture 2; the arm's from ArmRig::kBase).
  static constexpr int kCage = 0;
  static constexpr int kProbe = 1;
  static constexpr int kFixture = 2;

  // Adds the probe's sphere and the arm's bodies to `world`, in that order.
  Actors(const SceneSpec& scene, ContactWorld& world);
  ~Actors();

  // Whether the emulator is inside its envelope (the arm may abort on a violation), and which
  // limit it left; set before Step.
  void SetEnvelope(bool ok, std::string_view what) {
    feedback_.envelope_ok = ok;
    feedback_.envelope_what.assign(what);  // in place: no allocation once it has the length
  }
  // Advances the probe or the arm to time t (the arm's planner on the last step's feedback)
  // and puts their poses into the contact world. X_WF: the true fixture pose.
  void Step(double t_s, double dt_s, const Eigen::Isometry3d& X_WF);
  // The capture's view of this step's contact, the target at (p, v, w) with its fixture at X_WF.
  void AfterContact(const ContactFindings& found, const Vec3& cage_force_W,
                    const Vec3& cage_torque_W, bool in_contact, const Vec3& p_W, const Vec3& v_W,
                    const Vec3& w_W, const Eigen::Isometry3d& X_WF, const ContactWorld& world);
  // Phase and planner events since the last call.
  void Account(std::vector<ContactRecord>& events);

  bool any() const { return probe_.has_value() || arm_ != nullptr; }
  bool has_probe() const { return probe_.has_value(); }
  const Vec3& probe_p_W() const { return probe_p_; }
  const Vec3& probe_v_W() const { return probe_v_; }
  bool has_arm() const { return arm_ != nullptr; }
  const ArmRig* arm() const { return arm_.get(); }
  ArmRig* arm() { return arm_.get(); }
  // The capture ended the trial (aborted): the reason, empty while it goes on.
  const std::string& abort_reason() const;
  // When the grasp closed on the target (no arm, or not yet: nullopt).
  std::optional<double> captured_s() const;

  // capture.* of the summary (nulls without an arm).
  CaptureSummary Capture() const;
  // Extra timeseries columns of the arm (none without one): col(name, value).
  template <class F>
  void Columns(F&& col) const;

 private:
  ArmSpec arm_spec_;
  std::optional<Probe> probe_;
  std::unique_ptr<ArmRig> arm_;
  Vec3 probe_p_{Vec3::Zero()}, probe_v_{Vec3::Zero()};
  ContactWorld* world_;
  PlannerInputs feedback_;  // of the last step, for the planner's next tick
  double pad_force_N_[2]{0.0, 0.0};
  bool enclosed_{false};
  // Capture figures.
  double hold_rel_v_sum_{0.0}, hold_rel_w_sum_{0.0};
  std::int64_t hold_samples_{0};
  Vec3 last_v_W_{Vec3::Zero()}, last_w_W_{Vec3::Zero()};
  double peak_grip_N_{0.0};
};

template <class F>
void Actors::Columns(F&& col) const {
  if (!arm_) return;
  static const char* kJoint[] = {"arm_q1_rad", "arm_q2_rad", "arm_q3_rad", "arm_q4_rad",
                                 "arm_q5_rad", "arm_q6_rad", "arm_q7_rad", "arm_q8_rad",
                                 "arm_q9_rad", "arm_q10_rad"};
  const Eigen::VectorXd& q = arm_->q();
  for (int i = 0; i < q.size() && i < 10; ++i) col(kJoint[i], q[i]);
  const Eigen::Isometry3d& X = arm_->X_WT();
  col("tool_x_m", X.translation().x());
  col("tool_y_m", X.translation().y());
  col("tool_z_m", X.translation().z());
  col("tool_vx_m_s", arm_->V_WT()[0]);
  col("tool_vy_m_s", arm_->V_WT()[1]);
  col("tool_vz_m_s", arm_->V_WT()[2]);
  col("tool_err_m", arm_->planner().position_err_m());
  col("tool_err_deg", arm_->planner().attitude_err_deg());
  col("grip_opening_m", arm_->gripper().opening_m());
  col("pad1_force_N", pad_force_N_[0]);
  col("pad2_force_N", pad_force_N_[1]);
  col("enclosed", enclosed_ ? 1.0 : 0.0);
  col("capture_phase", static_cast<double>(arm_->planner().phase()));
  col("arm_sigma_min", arm_->min_singular_value());
}

}  // namespace zerog
