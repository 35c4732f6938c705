#include "arm/capture_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace zerog {

namespace {
std::string Fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// Moves x toward 0 by at most step (vector magnitude).
Vec3 Toward0(const Vec3& x, double step) {
  const double n = x.norm();
  if (n <= step) return Vec3::Zero();
  return x * (1.0 - step / n);
}
}  // namespace

CapturePlanner::CapturePlanner(const ArmSpec& spec, const CaptureTarget& target,
                               const Vec3& shoulder_W, double reach_m)
    : spec_(spec),
      target_(target),
      shoulder_W_(shoulder_W),
      reach_m_(reach_m),
      grasp_depth_m_(spec.gripper.palm_depth_m + 0.5 * spec.gripper.finger_length_m) {}

void CapturePlanner::GraspPose(const FixtureEstimate& f, double s, Eigen::Isometry3d& X,
                               Vec6& V) const {
  GraspPoseOf(f, grasp_depth_m_, s, X, V);
}

Vec6 CapturePlanner::Clip(Vec6 V) const {
  const double v = V.head<3>().norm(), w = V.tail<3>().norm();
  const double v_max = spec_.max_tool_speed_m_s, w_max = DegToRad(spec_.max_tool_rate_deg_s);
  if (v > v_max) V.head<3>() *= v_max / v;
  if (w > w_max) V.tail<3>() *= w_max / w;
  return V;
}

Vec6 CapturePlanner::Track(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_des,
                           const Vec6& V_ff) {
  const Vec3 e_p = X_des.translation() - X_WT.translation();
  const Vec3 e_r = RotationError(X_des.linear(), X_WT.linear());
  pos_err_ = e_p.norm();
  att_err_deg_ = RadToDeg(e_r.norm());
  Vec6 V = V_ff;
  V.head<3>() += spec_.position_gain_1_s * e_p;
  V.tail<3>() += spec_.attitude_gain_1_s * e_r;
  return Clip(V);
}

PlannerCommand CapturePlanner::Tick(const PlannerInputs& in) {
  const double t = in.t_s;
  if (phase_ == CapturePhase::kAborted) return {};
  if (phase_ == CapturePhase::kIdle) {
    if (t < spec_.start_s) return {};
    Enter(t, CapturePhase::kObserve);
  }
  if (AbortOnCommonConditions(in)) return {};
  switch (phase_) {
    case CapturePhase::kObserve:
      return Observe(in);
    case CapturePhase::kApproach:
      return Approach(in);
    case CapturePhase::kMatch:
      return Match(in);
    case CapturePhase::kCloseIn:
      return CloseIn(in);
    case CapturePhase::kGrasp:
      return Grasp(in);
    case CapturePhase::kHold:
      return Hold(in);
    case CapturePhase::kDetumble:
      return Detumble(in);
    case CapturePhase::kRest:
      return Rest(in);
    default:
      return {};
  }
}

bool CapturePlanner::AbortOnCommonConditions(const PlannerInputs& in) {
  const double t = in.t_s;
  const FixtureEstimate& f = in.fixture;
  if (f.valid) ever_valid_ = true;
  if (!f.valid && (ever_valid_ || t - spec_.start_s > spec_.sensing.lost_after_s)) {
    Abort(t, ever_valid_ ? Fmt("lost target: no fixture sample for %.3f s", f.age_s)
                         : std::string("lost target: the fixture was never sensed"));
    return true;
  }
  if (in.cage_force_N > spec_.max_contact_force_N) {
    Abort(t, "excessive contact force: " +
                 FormatExceeds(in.cage_force_N, spec_.max_contact_force_N, "N"));
    return true;
  }
  if (in.cage_torque_Nm > spec_.max_contact_torque_Nm) {
    Abort(t, "excessive contact torque: " +
                 FormatExceeds(in.cage_torque_Nm, spec_.max_contact_torque_Nm, "N m"));
    return true;
  }
  const bool before_capture = !captured_s_.has_value();
  if (before_capture && t - spec_.start_s > spec_.timeout_s) {
    Abort(t, std::string("timeout in ") + PhaseName(phase_) +
                 Fmt(": no capture %.1f s after the start (tool %.3f m / %.1f deg from its "
                     "target)",
                     spec_.timeout_s, pos_err_, att_err_deg_));
    return true;
  }
  if (spec_.abort_on_envelope && !in.envelope_ok && phase_ >= CapturePhase::kApproach &&
      phase_ <= CapturePhase::kGrasp) {
    Abort(t, "envelope violation of the emulator: " + in.envelope_what);
    return true;
  }
  return false;
}

PlannerCommand CapturePlanner::Observe(const PlannerInputs& in) {
  const double t = in.t_s;
  const FixtureEstimate& f = in.fixture;
  Eigen::Isometry3d X;
  Vec6 V_ff;
  GraspPose(f, spec_.standoff_m, X, V_ff);
  X_des_ = X;
  if (t - phase_start_s_ < spec_.observe_s) return {};
  if (AbortIfTooFast(t, f, V_ff)) return {};
  const double limit = 0.95 * reach_m_;
  const double dist = (X.translation() - shoulder_W_).norm();
  if (dist <= limit) {
    Enter(t, CapturePhase::kApproach);
    return {};
  }
  // Out of reach now: will the predicted motion bring it in before the timeout?
  const double horizon = spec_.timeout_s - (t - spec_.start_s);
  bool comes_in = false;
  for (double tau = 0.0; tau <= horizon && !comes_in; tau += 0.05) {
    comes_in = (X.translation() + V_ff.head<3>() * tau - shoulder_W_).norm() <= limit;
  }
  if (!comes_in) {
    Abort(t, Fmt("fixture out of reach: the pre-grasp pose is %.2f m from the shoulder "
                 "(reach %.2f m) and its predicted motion does not bring it closer within "
                 "%.1f s",
                 dist, reach_m_, horizon));
    return {};
  }
  if (!waiting_noted_) {
    transitions_.push_back(
        {t, phase_, phase_,
         Fmt("waiting: fixture %.2f m from the shoulder, reach %.2f m", dist, reach_m_)});
    waiting_noted_ = true;
  }
  return {};
}

bool CapturePlanner::AbortIfTooFast(double t, const FixtureEstimate& f, const Vec6& V_ff) {
  // Can the arm keep up with the fixture at all?
  const double w = RadToDeg(f.w_W.norm());
  if (w > 0.8 * spec_.max_tool_rate_deg_s) {
    Abort(t, Fmt("target too fast for the arm: tumble %.1f deg/s against a tool rate limit "
                 "of %.1f deg/s",
                 w, spec_.max_tool_rate_deg_s));
    return true;
  }
  if (V_ff.head<3>().norm() > 0.8 * spec_.max_tool_speed_m_s) {
    Abort(t, Fmt("target too fast for the arm: the pre-grasp pose moves at %.3f m/s against "
                 "a tool speed limit of %.3f m/s",
                 V_ff.head<3>().norm(), spec_.max_tool_speed_m_s));
    return true;
  }
  return false;
}

PlannerCommand CapturePlanner::TrackStandoff(const PlannerInputs& in, Vec6& V_ff) {
  PlannerCommand cmd;
  GraspPose(in.fixture, spec_.standoff_m, X_des_, V_ff);
  cmd.V_WT = Track(in.X_WT, X_des_, V_ff);
  return cmd;
}

bool CapturePlanner::Stalled(double t) {
  // Progress: the tool a millimetre or half a degree closer to the pre-grasp pose than it ever
  // was since the approach began.
  if (!best_s_ || pos_err_ < best_pos_err_m_ - 1e-3 || att_err_deg_ < best_att_err_deg_ - 0.5) {
    best_s_ = t;
    best_pos_err_m_ = std::min(best_pos_err_m_, pos_err_);
    best_att_err_deg_ = std::min(best_att_err_deg_, att_err_deg_);
    return false;
  }
  if (t - *best_s_ < spec_.stall_s) return false;
  Abort(t, std::string("stalled in ") + PhaseName(phase_) +
               Fmt(": no progress toward the pre-grasp pose for %.1f s (tool %.4f m / %.2f deg "
                   "from it)",
                   spec_.stall_s, pos_err_, att_err_deg_));
  return true;
}

PlannerCommand CapturePlanner::Approach(const PlannerInputs& in) {
  Vec6 V_ff;
  PlannerCommand cmd = TrackStandoff(in, V_ff);
  if (Stalled(in.t_s)) return {};
  // Matched: at the stand-off, and the tool moves with the fixture's pre-grasp point.
  const bool matched =
      pos_err_ < spec_.match_tolerance_m && att_err_deg_ < spec_.match_tolerance_deg &&
      (cmd.V_WT.head<3>() - V_ff.head<3>()).norm() < spec_.match_speed_tolerance_m_s;
  if (matched) {
    Enter(in.t_s, CapturePhase::kMatch);
    matched_since_s_ = in.t_s;
  }
  return cmd;
}

PlannerCommand CapturePlanner::Match(const PlannerInputs& in) {
  const double t = in.t_s;
  Vec6 V_ff;
  PlannerCommand cmd = TrackStandoff(in, V_ff);
  if (pos_err_ > 2 * spec_.match_tolerance_m || att_err_deg_ > 2 * spec_.match_tolerance_deg) {
    Enter(t, CapturePhase::kApproach, "lost the match");
  } else if (t - matched_since_s_ >= spec_.match_s) {
    Enter(t, CapturePhase::kCloseIn);
    close_in_s_ = spec_.standoff_m;
  }
  return cmd;
}

PlannerCommand CapturePlanner::CloseIn(const PlannerInputs& in) {
  const FixtureEstimate& f = in.fixture;
  PlannerCommand cmd;
  Vec6 V_ff;
  GraspPose(f, close_in_s_, X_des_, V_ff);
  V_ff.head<3>() -= f.R_WF.col(0) * spec_.approach_speed_m_s;
  cmd.V_WT = Track(in.X_WT, X_des_, V_ff);
  // Advance only while the tool keeps up, so the closing speed is the one asked for.
  if (pos_err_ < spec_.match_tolerance_m) {
    close_in_s_ = std::max(0.0, close_in_s_ - spec_.approach_speed_m_s / spec_.control_rate_hz);
  }
  if (close_in_s_ <= 0.0 || in.in_contact) {
    Enter(in.t_s, CapturePhase::kGrasp,
          in.in_contact ? Fmt("first touch at %.3f m before the grasp pose", close_in_s_)
                        : std::string());
  }
  return cmd;
}

PlannerCommand CapturePlanner::Grasp(const PlannerInputs& in) {
  const double t = in.t_s;
  PlannerCommand cmd;
  Vec6 V_ff;
  GraspPose(in.fixture, close_in_s_, X_des_, V_ff);
  cmd.V_WT = Track(in.X_WT, X_des_, V_ff);
  cmd.close_gripper = true;
  const bool gripped = in.enclosed && in.pad_force_N >= 0.5 * spec_.gripper.grip_force_N;
  if (gripped) {
    if (confirm_since_s_ < 0) confirm_since_s_ = t;
    if (t - confirm_since_s_ >= spec_.gripper.capture_confirm_s) Capture(in);
  } else {
    confirm_since_s_ = -1.0;
    if (in.fully_closed) Abort(t, "missed: the fingers closed without enclosing the fixture");
  }
  return cmd;
}

void CapturePlanner::Capture(const PlannerInputs& in) {
  const FixtureEstimate& f = in.fixture;
  captured_s_ = in.t_s;
  // The held body's reference motion: what the target did when it was caught. Once held, the
  // estimate moves with the arm, and following it would feed back on itself.
  const Mat3 R_WC = f.R_WF * target_.X_CF.linear().transpose();
  const Vec3 p_C = f.p_W - R_WC * target_.X_CF.translation();
  v_ref_ = f.v_W + f.w_W.cross(p_C - f.p_W);
  w_ref_ = f.w_W;
  p_C_ref_ = p_C;
  X_hold_ = in.X_WT;
  Enter(in.t_s, CapturePhase::kHold, Fmt("captured: grip %.1f N", in.pad_force_N));
}

PlannerCommand CapturePlanner::Hold(const PlannerInputs& in) {
  if (spec_.detumble && in.t_s - phase_start_s_ >= spec_.hold_s) {
    Enter(in.t_s, CapturePhase::kDetumble,
          Fmt("from %.4f m/s, %.2f deg/s", v_ref_.norm(), RadToDeg(w_ref_.norm())));
  }
  return Compliant(in);
}

PlannerCommand CapturePlanner::Detumble(const PlannerInputs& in) {
  const double t = in.t_s;
  const FixtureEstimate& f = in.fixture;
  const double dt = 1.0 / spec_.control_rate_hz;
  v_ref_ = Toward0(v_ref_, spec_.detumble_force_N / target_.mass_kg * dt);
  w_ref_ = Toward0(w_ref_, spec_.detumble_torque_Nm / target_.max_inertia_kg_m2 * dt);
  const bool still =
      f.v_W.norm() < spec_.rest_speed_m_s && RadToDeg(f.w_W.norm()) < spec_.rest_rate_deg_s;
  if (v_ref_.isZero() && w_ref_.isZero() && still) {
    if (rest_since_s_ < 0) rest_since_s_ = t;
    if (t - rest_since_s_ >= 0.2) {
      rest_s_ = t;
      Enter(t, CapturePhase::kRest);
    }
  } else {
    rest_since_s_ = -1.0;
  }
  return Compliant(in);
}

PlannerCommand CapturePlanner::Rest(const PlannerInputs& in) {
  v_ref_.setZero();
  w_ref_.setZero();
  return Compliant(in);
}

PlannerCommand CapturePlanner::Compliant(const PlannerInputs& in) {
  PlannerCommand cmd;
  cmd.close_gripper = true;
  // The tool's reference: where it would be had it moved rigidly with the reference motion
  // since the capture (integrated here), pulled toward with hold_gain_1_s, plus the
  // compliance: an impedance, so a held target neither builds up force nor wanders off.
  const double dt = 1.0 / spec_.control_rate_hz;
  Vec6 V_ref;
  V_ref.head<3>() = v_ref_ + w_ref_.cross(X_hold_.translation() - p_C_ref_);
  V_ref.tail<3>() = w_ref_;
  Vec6 V = V_ref;
  const Vec3 e_p = X_hold_.translation() - in.X_WT.translation();
  const Vec3 e_r = RotationError(X_hold_.linear(), in.X_WT.linear());
  V.head<3>() += spec_.hold_gain_1_s * e_p + in.force_on_tool_W / spec_.compliance_Ns_m;
  V.tail<3>() += spec_.hold_gain_1_s * e_r + in.torque_on_tool_W / spec_.compliance_Nms_rad;
  pos_err_ = e_p.norm();
  att_err_deg_ = RadToDeg(e_r.norm());
  X_des_ = X_hold_;
  cmd.V_WT = Clip(V);
  // Advance the reference over the tick.
  X_hold_.translation() += V_ref.head<3>() * dt;
  p_C_ref_ += v_ref_ * dt;
  const double angle = w_ref_.norm() * dt;
  if (angle > 0.0) {
    X_hold_.linear() = (Eigen::AngleAxisd(angle, w_ref_.normalized()) * X_hold_.linear()).eval();
  }
  return cmd;
}

}  // namespace zerog
