#include "arm/capture_law.hpp"

#include "arm/capture_planner.hpp"
#include "arm/straight_line_planner.hpp"

namespace zerog {

const char* PhaseName(CapturePhase p) {
  switch (p) {
    case CapturePhase::kIdle:
      return "idle";
    case CapturePhase::kObserve:
      return "observe";
    case CapturePhase::kApproach:
      return "approach";
    case CapturePhase::kMatch:
      return "match";
    case CapturePhase::kCloseIn:
      return "close_in";
    case CapturePhase::kGrasp:
      return "grasp";
    case CapturePhase::kHold:
      return "hold";
    case CapturePhase::kDetumble:
      return "detumble";
    case CapturePhase::kRest:
      return "rest";
    case CapturePhase::kAborted:
      return "aborted";
  }
  return "?";
}

std::optional<CapturePhase> PhaseNamed(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(CapturePhase::kAborted); ++i) {
    const auto p = static_cast<CapturePhase>(i);
    if (name == PhaseName(p)) return p;
  }
  return std::nullopt;
}

namespace {
// The tool frame at the grasp, in the fixture frame: tool z (approach) along −x_F, tool x
// (along the fingers' width) along the bar axis z_F, tool y = y_F.
Mat3 R_FT() {
  Mat3 R;
  R << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  return R;
}
}  // namespace

void GraspPoseOf(const FixtureEstimate& f, double grasp_depth_m, double s, Eigen::Isometry3d& X,
                 Vec6& V) {
  const Vec3 x_F = f.R_WF.col(0);
  X = Eigen::Isometry3d::Identity();
  X.linear() = f.R_WF * R_FT();
  X.translation() = f.p_W + x_F * (grasp_depth_m + s);
  V.head<3>() = f.v_W + f.w_W.cross(X.translation() - f.p_W);
  V.tail<3>() = f.w_W;
}

CaptureLaw::~CaptureLaw() = default;

void CaptureLaw::Enter(double t, CapturePhase p, std::string note) {
  transitions_.push_back({t, phase_, p, std::move(note)});
  phase_ = p;
  phase_start_s_ = t;
}

void CaptureLaw::Abort(double t, std::string reason) {
  abort_reason_ = reason;
  Enter(t, CapturePhase::kAborted, std::move(reason));
}

void CaptureLaw::Stop(double t, std::string reason) {
  if (phase_ != CapturePhase::kAborted) Abort(t, std::move(reason));
}

std::vector<CaptureLaw::Transition> CaptureLaw::TakeTransitions() {
  std::vector<Transition> out;
  out.swap(transitions_);
  return out;
}

void CaptureLaw::ChangePhase(double t, CapturePhase p, std::string note) {
  if (p == phase_ || phase_ == CapturePhase::kAborted) return;
  if (p == CapturePhase::kAborted) return Abort(t, note.empty() ? "aborted by the law" : note);
  if (p == CapturePhase::kHold && phase_ == CapturePhase::kGrasp && !captured_s_) captured_s_ = t;
  if (p == CapturePhase::kRest && !rest_s_) rest_s_ = t;
  Enter(t, p, std::move(note));
}

void CaptureLaw::Note(double t, std::string note) {
  transitions_.push_back({t, phase_, phase_, std::move(note)});
}

void CaptureLaw::SetTracking(const Eigen::Isometry3d& X_des, double pos_err_m, double att_err_deg) {
  X_des_ = X_des;
  pos_err_ = pos_err_m;
  att_err_deg_ = att_err_deg;
}

std::unique_ptr<CaptureLaw> MakeCaptureLaw(const CaptureLawContext& c) {
  switch (c.spec.planner) {
    case PlannerKind::kStraightLine:
      return std::make_unique<StraightLinePlanner>(c);
    case PlannerKind::kShipped:
      break;
  }
  return std::make_unique<CapturePlanner>(c.spec, c.target, c.shoulder_W, c.reach_m);
}

}  // namespace zerog
