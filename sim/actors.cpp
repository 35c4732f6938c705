#include "sim/actors.hpp"

#include <algorithm>

namespace zerog {

Actors::Actors(const SceneSpec& scene, ContactWorld& world) : arm_spec_(scene.arm), world_(&world) {
  if (scene.probe.enabled) {
    probe_.emplace(scene.probe);
    world.AddSphere(kProbe, scene.probe.radius_m);
  }
  if (scene.arm.enabled) arm_ = std::make_unique<ArmRig>(scene, world);
}

Actors::~Actors() = default;

const std::string& Actors::abort_reason() const {
  static const std::string none;
  return arm_ ? arm_->planner().abort_reason() : none;
}

std::optional<double> Actors::captured_s() const {
  return arm_ ? arm_->planner().captured_s() : std::nullopt;
}

void Actors::Step(double t, double dt, const Eigen::Isometry3d& X_WF) {
  if (probe_) {
    probe_->At(t, probe_p_, probe_v_);
    world_->SetBodyPose(kProbe, probe_p_, Quat::Identity());
  }
  if (arm_) arm_->Step(t, dt, X_WF, feedback_);
}

void Actors::AfterContact(const ContactFindings& found, const Vec3& cage_force_W,
                          const Vec3& cage_torque_W, bool in_contact, const Vec3& p, const Vec3& v,
                          const Vec3& w, const Eigen::Isometry3d& X_WF, const ContactWorld& world) {
  last_v_W_ = v;
  last_w_W_ = w;
  if (!arm_) return;
  const double* pad = found.pad_normal_N;
  pad_force_N_[0] = pad[0];
  pad_force_N_[1] = pad[1];
  const CapturePhase phase = arm_->planner().phase();
  enclosed_ = false;
  if (phase >= CapturePhase::kGrasp && phase <= CapturePhase::kRest) {
    double d[2];
    // Overlapping shapes are at distance ≤ 0, within any tolerance: the distance query (GJK,
    // a sixth of a held step's time) only for a finger that does not touch.
    for (int k = 0; k < 2; ++k) {
      d[k] = found.pad_touches[k] ? 0.0
                                  : world.DistanceAtMost(arm_->finger_body(k), kFixture,
                                                         arm_spec_.gripper.touch_tolerance_m);
    }
    enclosed_ =
        arm_->enclosure().Enclosed(arm_->X_WT(), X_WF, d, arm_spec_.gripper.touch_tolerance_m);
  }
  feedback_.enclosed = enclosed_;
  feedback_.pad_force_N = 0.5 * (pad[0] + pad[1]);
  feedback_.force_on_tool_W = found.force_on_arm_W;
  feedback_.torque_on_tool_W = found.torque_on_arm_W;
  feedback_.cage_force_N = cage_force_W.norm();
  feedback_.cage_torque_Nm = cage_torque_W.norm();
  feedback_.in_contact = in_contact;
  peak_grip_N_ = std::max(peak_grip_N_, feedback_.pad_force_N);

  if (phase == CapturePhase::kHold) {
    // Relative motion of the fixture against the tool while held.
    const Vec3 p_T = arm_->X_WT().translation();
    const Vec3 v_F = v + w.cross(X_WF.translation() - p);
    const Vec6& V_T = arm_->V_WT();
    const Vec3 v_T_at_F = V_T.head<3>() + V_T.tail<3>().cross(X_WF.translation() - p_T);
    hold_rel_v_sum_ += (v_F - v_T_at_F).norm();
    hold_rel_w_sum_ += (w - V_T.tail<3>()).norm();
    ++hold_samples_;
  }
}

void Actors::Account(std::vector<ContactRecord>& events) {
  if (!arm_) return;
  for (const CaptureLaw::Transition& tr : arm_->planner().TakeTransitions()) {
    PhaseEvent e{tr.t_s, PhaseEventType::kPhase, PhaseName(tr.from), PhaseName(tr.to), tr.note};
    if (tr.from == tr.to) e.type = PhaseEventType::kPlanner;
    if (tr.to == CapturePhase::kHold && tr.from == CapturePhase::kGrasp) {
      e.type = PhaseEventType::kCapture;
    }
    if (tr.to == CapturePhase::kAborted) e.type = PhaseEventType::kAbort;
    events.push_back(std::move(e));
  }
}

CaptureSummary Actors::Capture() const {
  CaptureSummary c;
  if (!arm_) return c;
  c.arm = true;
  const CaptureLaw& p = arm_->planner();
  const auto captured = p.captured_s();
  c.captured = captured.has_value();
  if (captured) {
    c.time_s = *captured - arm_spec_.start_s;
    c.captured_at_s = *captured;
  }
  if (hold_samples_ > 0) {
    c.residual_lin_vel_m_s = hold_rel_v_sum_ / hold_samples_;
    c.residual_ang_vel_deg_s = RadToDeg(hold_rel_w_sum_ / hold_samples_);
  }
  c.phase = PhaseName(p.phase());
  if (!p.abort_reason().empty()) c.abort_reason = p.abort_reason();
  // Detumbled: the planner saw the target come to rest, and it really ends below both rest
  // thresholds (the planner decides on its noisy estimate; this is the truth).
  const bool at_rest = last_v_W_.norm() < arm_spec_.rest_speed_m_s &&
                       RadToDeg(last_w_W_.norm()) < arm_spec_.rest_rate_deg_s;
  if (captured) {
    c.detumbled = p.rest_s().has_value() && at_rest;
    c.final_speed_m_s = last_v_W_.norm();
    c.final_rate_deg_s = RadToDeg(last_w_W_.norm());
    c.peak_grip_N = peak_grip_N_;
  }
  c.rest_at_s = p.rest_s();
  c.arm_singular_time_s = arm_->singular_time_s();
  return c;
}

}  // namespace zerog
