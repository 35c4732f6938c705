#include "arm/straight_line_planner.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

StraightLinePlanner::StraightLinePlanner(const CaptureLawContext& context) : c_(context) {}

void StraightLinePlanner::StartLine(const PlannerInputs& in, const Eigen::Isometry3d& X_to) {
  X_from_ = in.X_WT;
  line_start_s_ = in.t_s;
  line_length_m_ = (X_to.translation() - X_from_.translation()).norm();
}

bool StraightLinePlanner::AlongLine(const PlannerInputs& in, const Eigen::Isometry3d& X_to,
                                    const Vec6& V_to, double speed_m_s, PlannerCommand& cmd) {
  const ArmSpec& spec = c_.spec;
  const double travelled = (in.t_s - line_start_s_) * speed_m_s;
  const double f = line_length_m_ > 1e-9 ? std::min(1.0, travelled / line_length_m_) : 1.0;
  Eigen::Isometry3d X_des = Eigen::Isometry3d::Identity();
  X_des.translation() = (1.0 - f) * X_from_.translation() + f * X_to.translation();
  X_des.linear() =
      Quat(X_from_.linear()).slerp(f, Quat(X_to.linear())).normalized().toRotationMatrix();
  const Vec3 e_p = X_des.translation() - in.X_WT.translation();
  const Vec3 e_r = RotationError(X_des.linear(), in.X_WT.linear());
  SetTracking(X_des, e_p.norm(), RadToDeg(e_r.norm()));
  // Feedforward: the far end's motion, and the line's own speed while on it.
  Vec6 V = f * V_to;
  if (f < 1.0 && line_length_m_ > 1e-9) {
    V.head<3>() += (X_to.translation() - X_from_.translation()) / line_length_m_ * speed_m_s;
  }
  V.head<3>() += spec.position_gain_1_s * e_p;
  V.tail<3>() += spec.attitude_gain_1_s * e_r;
  const double v = V.head<3>().norm(), w = V.tail<3>().norm();
  const double w_max = DegToRad(spec.max_tool_rate_deg_s);
  if (v > spec.max_tool_speed_m_s) V.head<3>() *= spec.max_tool_speed_m_s / v;
  if (w > w_max) V.tail<3>() *= w_max / w;
  cmd.V_WT = V;
  return f >= 1.0 && e_p.norm() < spec.match_tolerance_m;
}

PlannerCommand StraightLinePlanner::Tick(const PlannerInputs& in) {
  const ArmSpec& spec = c_.spec;
  const double t = in.t_s;
  PlannerCommand cmd;
  if (phase_ == CapturePhase::kAborted) return cmd;
  if (phase_ == CapturePhase::kIdle) {
    if (t < spec.start_s) return cmd;
    ChangePhase(t, CapturePhase::kObserve);
  }
  const bool held = captured_s_.has_value();
  if (!in.fixture.valid && t - spec.start_s > spec.sensing.lost_after_s) {
    Abort(t, "lost target: no fixture estimate");
    return {};
  }
  if (in.cage_force_N > spec.max_contact_force_N) {
    Abort(t, "excessive contact force: " +
                 FormatExceeds(in.cage_force_N, spec.max_contact_force_N, "N"));
    return {};
  }
  if (in.cage_torque_Nm > spec.max_contact_torque_Nm) {
    Abort(t, "excessive contact torque: " +
                 FormatExceeds(in.cage_torque_Nm, spec.max_contact_torque_Nm, "N m"));
    return {};
  }
  if (!held && t - spec.start_s > spec.timeout_s) {
    Abort(t, std::string("timeout in ") + PhaseName(phase_));
    return {};
  }
  Eigen::Isometry3d X_standoff, X_grasp;
  Vec6 V_standoff, V_grasp;
  GraspPoseOf(in.fixture, c_.grasp_depth_m, spec.standoff_m, X_standoff, V_standoff);
  GraspPoseOf(in.fixture, c_.grasp_depth_m, 0.0, X_grasp, V_grasp);
  switch (phase_) {
    case CapturePhase::kObserve:
      if (t - phase_start_s_ >= spec.observe_s && in.fixture.valid) {
        ChangePhase(t, CapturePhase::kApproach);
        StartLine(in, X_standoff);
      }
      return cmd;
    case CapturePhase::kApproach:
      if (AlongLine(in, X_standoff, V_standoff, spec.straight_line.speed_m_s, cmd)) {
        ChangePhase(t, CapturePhase::kCloseIn);
        StartLine(in, X_grasp);
      }
      return cmd;
    case CapturePhase::kCloseIn:
      if (AlongLine(in, X_grasp, V_grasp, spec.straight_line.close_in_speed_m_s, cmd)) {
        if (at_grasp_s_ < 0) at_grasp_s_ = t;
        if (t - at_grasp_s_ >= spec.straight_line.dwell_s) ChangePhase(t, CapturePhase::kGrasp);
      }
      return cmd;
    case CapturePhase::kGrasp:
      AlongLine(in, X_grasp, V_grasp, spec.straight_line.close_in_speed_m_s, cmd);
      cmd.close_gripper = true;
      if (t - phase_start_s_ >= spec.straight_line.grasp_s) {
        if (in.enclosed && in.pad_force_N >= 0.5 * spec.gripper.grip_force_N) {
          X_hold_ = in.X_WT;
          ChangePhase(t, CapturePhase::kHold, "captured at the fixed grasp time");
        } else {
          Abort(t, "missed: the fixture is not held at the fixed grasp time");
          return {};
        }
      }
      return cmd;
    case CapturePhase::kHold: {
      // Compliant about the pose where it caught.
      const Vec3 e_p = X_hold_.translation() - in.X_WT.translation();
      const Vec3 e_r = RotationError(X_hold_.linear(), in.X_WT.linear());
      SetTracking(X_hold_, e_p.norm(), RadToDeg(e_r.norm()));
      cmd.V_WT.head<3>() = spec.hold_gain_1_s * e_p + in.force_on_tool_W / spec.compliance_Ns_m;
      cmd.V_WT.tail<3>() = spec.hold_gain_1_s * e_r + in.torque_on_tool_W / spec.compliance_Nms_rad;
      cmd.close_gripper = true;
      return cmd;
    }
    default:
      return cmd;
  }
}

}  // namespace zerog
