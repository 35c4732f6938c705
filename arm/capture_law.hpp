// The capture planner's plug-in point: what every capture law sees and returns, and the
// bookkeeping the trial reads from it (phase, transitions, capture and rest times, abort
// reason). The shipped law (arm/capture_planner.hpp) and the straight-line baseline
// (arm/straight_line_planner.hpp) are two implementations, chosen by the scene key
// `arm.planner`; the Python module adds laws written in Python (python/, docs/python.md).
//
// A law sees what the rig would see, not simulator truth: the fixture estimate of the target
// observer (sampled at arm.sensing.rate_hz, delayed by its latency, noisy when
// sensors.enabled), the arm's own tool pose (a stiff position-controlled arm knows it), the
// gripper's state and pad force, and the wrist's contact wrench. It returns a tool twist and a
// gripper command, at arm.control_rate_hz.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm_spec.hpp"
#include "arm/kinematics.hpp"
#include "arm/target_observer.hpp"

namespace zerog {

enum class CapturePhase {
  kIdle,
  kObserve,
  kApproach,
  kMatch,
  kCloseIn,
  kGrasp,
  kHold,
  kDetumble,
  kRest,
  kAborted
};
const char* PhaseName(CapturePhase p);
// The phase named `name` (as PhaseName spells it); nullopt for none.
std::optional<CapturePhase> PhaseNamed(const std::string& name);

// What the planner knows of the target: where the fixture sits on it, and its nominal mass
// properties (a capture mission estimates them beforehand).
struct CaptureTarget {
  Eigen::Isometry3d X_CF{Eigen::Isometry3d::Identity()};  // fixture frame in the cage frame
  double mass_kg{1.0};
  double max_inertia_kg_m2{1e-2};
  double fixture_radius_m{0.01};
};

// A law's observations at one tick.
struct PlannerInputs {
  double t_s{0.0};
  FixtureEstimate fixture;
  Eigen::Isometry3d X_WT{Eigen::Isometry3d::Identity()};  // the tool, exact (kinematic arm)
  bool enclosed{false};
  double pad_force_N{0.0};  // mean normal force of the two pads on the fixture
  bool fully_closed{false};
  Vec3 force_on_tool_W{Vec3::Zero()};  // contact wrench of the target on the arm, at the tool
  Vec3 torque_on_tool_W{Vec3::Zero()};
  double cage_force_N{0.0};  // magnitude of the contact force on the target
  double cage_torque_Nm{0.0};
  bool in_contact{false};
  bool envelope_ok{true};
  std::string envelope_what;
};

// A law's command.
struct PlannerCommand {
  Vec6 V_WT{Vec6::Zero()};  // tool twist, world frame, [v; ω] of the tool origin
  bool close_gripper{false};
};

// What a law is built from: its scene section, the target's nominal properties, where the arm's
// shoulder stands and how far it reaches, and the gripper's grasp depth (tool origin to the
// fixture's axis at the grasp: palm depth plus half the finger length).
struct CaptureLawContext {
  ArmSpec spec;
  CaptureTarget target;
  Vec3 shoulder_W{Vec3::Zero()};
  double reach_m{1.0};
  double grasp_depth_m{0.0};
};

// The tool pose at distance s (m) from the grasp pose along the fixture's outward axis x_F,
// for the fixture estimate f: tool z (approach) along −x_F, tool x along the bar axis z_F; and
// the pose's twist if the fixture keeps its estimated twist.
void GraspPoseOf(const FixtureEstimate& f, double grasp_depth_m, double s_m, Eigen::Isometry3d& X,
                 Vec6& V);

class CaptureLaw {
 public:
  virtual ~CaptureLaw();

  // One tick at arm.control_rate_hz: the command from the observations.
  virtual PlannerCommand Tick(const PlannerInputs& in) = 0;

  CapturePhase phase() const { return phase_; }
  struct Transition {
    double t_s;
    CapturePhase from, to;
    std::string note;
  };
  // The transitions since the last call.
  std::vector<Transition> TakeTransitions();
  const std::string& abort_reason() const { return abort_reason_; }
  // When the law confirmed the grasp (entered hold from grasp), and saw the target at rest.
  std::optional<double> captured_s() const { return captured_s_; }
  std::optional<double> rest_s() const { return rest_s_; }
  // The pose the tool tracks now (valid once observing).
  const Eigen::Isometry3d& X_W_desired() const { return X_des_; }
  // Tool pose error against the tracked pose at the last tick.
  double position_err_m() const { return pos_err_; }
  double attitude_err_deg() const { return att_err_deg_; }

  // A law's phase change, with the bookkeeping every law shares: entering hold from grasp is
  // the capture (captured_s), rest is the rest time, aborted keeps the note as the reason. A
  // law outside C++ (the Python module) reports its phases through this.
  void ChangePhase(double t_s, CapturePhase p, std::string note = {});
  // A note within the phase (a planner event).
  void Note(double t_s, std::string note);
  // A stop the law did not choose (the arm about to hit itself or the floor): aborts with
  // `reason` unless already aborted. The rig holds the joints still from then on.
  void Stop(double t_s, std::string reason);
  // The tracked pose and the tool's error against it, for the log.
  void SetTracking(const Eigen::Isometry3d& X_des, double pos_err_m, double att_err_deg);

 protected:
  void Enter(double t, CapturePhase p, std::string note = {});
  void Abort(double t, std::string reason);

  CapturePhase phase_{CapturePhase::kIdle};
  double phase_start_s_{0.0};
  std::vector<Transition> transitions_;
  std::string abort_reason_;
  std::optional<double> captured_s_, rest_s_;
  Eigen::Isometry3d X_des_{Eigen::Isometry3d::Identity()};
  double pos_err_{0.0}, att_err_deg_{0.0};
};

// The law the scene names (arm.planner).
std::unique_ptr<CaptureLaw> MakeCaptureLaw(const CaptureLawContext& context);

}  // namespace zerog
