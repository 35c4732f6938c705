// Scene settings of the arm, its gripper, its target sensing and the capture planner (the
// `arm:` section of a scene). Visit() names every field once (core/settings.hpp).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/settings.hpp"

namespace zerog {

// A parallel-jaw gripper on the tool frame: two fingers closing symmetrically along tool y,
// their length along tool z (the approach), their width along tool x.
struct GripperSpec {
  double stroke_m{0.08};           // widest opening between the finger pads
  double closing_speed_m_s{0.06};  // rate of change of the opening, unloaded
  double grip_force_N{8.0};        // the drive's force limit: closing stops at this pad force
  double finger_length_m{0.07};
  double finger_width_m{0.05};
  double finger_thickness_m{0.012};
  double palm_depth_m{0.02};         // palm plate, from the tool origin along tool z
  double capture_confirm_s{0.05};    // enclosure and grip held this long confirm the capture
  double touch_tolerance_m{1.0e-3};  // a pad within this distance of the fixture touches it
};

// The arm's sensing of the grasp fixture (a camera or motion-capture stand-in): pose samples at
// rate_hz, each available latency_s after it was taken, with Gaussian noise when
// sensors.enabled is true. The planner estimates velocity from a least-squares fit over
// window_s.
struct ArmSensingSpec {
  double rate_hz{100.0};
  double latency_s{0.02};
  double position_noise_m{1.0e-3};
  double attitude_noise_deg{0.3};
  double window_s{0.4};
  double lost_after_s{0.5};  // no new sample for this long: the target is lost
};

// Which capture law drives the arm (arm/capture_law.hpp): the shipped state machine
// (arm/capture_planner.hpp) or the straight-line baseline (arm/straight_line_planner.hpp).
enum class PlannerKind { kShipped, kStraightLine };
inline const EnumNames<PlannerKind> kPlannerNames = {{"shipped", PlannerKind::kShipped},
                                                     {"straight_line", PlannerKind::kStraightLine}};

// The straight-line baseline's own settings (arm.straight_line): after arm.observe_s the tool
// moves at speed_m_s along a straight line to the pre-grasp pose at arm.standoff_m, then at
// close_in_speed_m_s along a second straight line into the grasp pose; it waits dwell_s there,
// closes the gripper, and grasp_s later checks once whether the fixture is held (captured) or
// not (aborted: missed).
struct StraightLineSpec {
  double speed_m_s{0.15};
  double close_in_speed_m_s{0.03};
  double dwell_s{0.3};
  double grasp_s{2.0};  // the fingers close the 8 cm stroke onto a 2 cm bar in 1 s
};

// Self-collision and the floor (arm.self_collision): every pair of arm bodies that no single
// joint connects (links joined by fixed joints count as one body, the two fingers and the link
// they ride on as adjacent, as URDF users expect), and every body beyond the first movable link
// against the floor (z = 0), are kept `margin_m` apart; closer, the arm stops and the capture
// aborts with the pair named. `exclude` adds pairs never checked, each "link_a:link_b" (link
// names of the URDF, "base" for the base link, "finger0" and "finger1" for the fingers).
struct SelfCollisionSpec {
  bool enabled{true};
  double margin_m{0.005};
  bool floor{true};
  std::vector<std::string> exclude;
};

// The two names of an `exclude` entry "a:b" (split at the first colon), or nullopt when it has
// none or either side is empty.
inline std::optional<std::pair<std::string, std::string>> ExcludedPair(const std::string& entry) {
  const auto colon = entry.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == entry.size()) return std::nullopt;
  return std::make_pair(entry.substr(0, colon), entry.substr(colon + 1));
}

struct ArmSpec {
  bool enabled{false};
  PlannerKind planner{PlannerKind::kShipped};
  // URDF of the arm: empty for the shipped space_arm7 (arm/models/space_arm7.urdf), otherwise a
  // path, relative to the scene file. The chain runs from base_link to tool_link (empty: the
  // root link and the one leaf).
  std::string urdf;
  // Folders that package://NAME/... mesh URIs are looked for in (as FOLDER/NAME, or FOLDER itself
  // when it is named NAME), before those of the environment variable ROS_PACKAGE_PATH; relative
  // to the scene file. Relative mesh paths are from the URDF's folder (docs/arms.md).
  std::vector<std::string> package_path;
  std::string base_link;
  std::string tool_link;
  std::array<double, 3> base_position_m{1.25, 0.0, 0.35};  // world
  std::array<double, 3> base_rpy_deg{0.0, 0.0, 90.0};      // roll, pitch, yaw (ZYX)
  // Ready pose of the shipped arm: tool at about (0.75, 0, 0.9) m, approach axis along −x.
  std::vector<double> initial_joints_deg{-79.0, -45.0, -58.0, 135.5, -92.5, -43.5, -10.5};
  double joint_acceleration_limit_deg_s2{120.0};  // every joint (URDF has no acceleration)
  double control_rate_hz{250.0};
  // Resolved-rate control: Cartesian gains, tool speed limits, damping near singularities.
  double position_gain_1_s{3.0};
  double attitude_gain_1_s{3.0};
  double max_tool_speed_m_s{0.25};
  double max_tool_rate_deg_s{30.0};
  double singular_value_threshold{0.05};  // below it, damping rises to max_damping
  double max_damping{0.05};
  double null_space_gain_1_s{0.5};  // pull toward mid-range joints
  // Capture planner.
  double start_s{4.5};              // observation begins
  double observe_s{1.0};            // before the first move
  double standoff_m{0.10};          // pre-grasp distance along the approach
  double approach_speed_m_s{0.02};  // closing in from the stand-off (docs/design.md §7 key)
  double match_tolerance_m{0.01};
  double match_tolerance_deg{3.0};
  double match_speed_tolerance_m_s{0.01};
  double match_s{0.5};     // tolerances held this long before closing in
  double timeout_s{25.0};  // from start_s to a confirmed capture
  // Abort as stalled when the approach makes no progress toward the pre-grasp pose (1 mm or
  // 0.5 deg closer than ever) for this long: several times the approach's own duration in the
  // shipped captures (2-4 s), so a slow but steady approach never trips it.
  double stall_s{8.0};
  double max_contact_force_N{40.0};   // abort above
  double max_contact_torque_Nm{4.0};  // abort above (about the cage centre)
  double hold_s{1.0};                 // after capture, before detumbling
  bool detumble{true};
  double detumble_force_N{1.0};  // force and torque budgets of the detumbling
  double detumble_torque_Nm{0.02};
  double compliance_Ns_m{60.0};    // after capture: tool velocity = force / this
  double compliance_Nms_rad{3.0};  // and angular rate = torque about the tool / this
  double hold_gain_1_s{1.0};       // after capture: pull toward the reference pose
  double rest_speed_m_s{0.005};    // detumbled: below both
  double rest_rate_deg_s{2.0};     // above the estimate's noise (~0.7 deg/s at the default sensing)
  bool abort_on_envelope{true};    // an envelope violation of the emulator aborts
  GripperSpec gripper;
  ArmSensingSpec sensing;
  StraightLineSpec straight_line;
  SelfCollisionSpec self_collision;
};

template <class A>
void Visit(A& a, GripperSpec& s) {
  a.Field("stroke_m", s.stroke_m, Check::Positive());
  a.Field("closing_speed_m_s", s.closing_speed_m_s, Check::Positive());
  a.Field("grip_force_N", s.grip_force_N, Check::Positive());
  a.Field("finger_length_m", s.finger_length_m, Check::Positive());
  a.Field("finger_width_m", s.finger_width_m, Check::Positive());
  a.Field("finger_thickness_m", s.finger_thickness_m, Check::Positive());
  a.Field("palm_depth_m", s.palm_depth_m, Check::NonNegative());
  a.Field("capture_confirm_s", s.capture_confirm_s, Check::NonNegative());
  a.Field("touch_tolerance_m", s.touch_tolerance_m, Check::Positive());
}

template <class A>
void Visit(A& a, ArmSensingSpec& s) {
  a.Field("rate_hz", s.rate_hz, Check::Positive());
  a.Field("latency_s", s.latency_s, Check::NonNegative());
  a.Field("position_noise_m", s.position_noise_m, Check::NonNegative());
  a.Field("attitude_noise_deg", s.attitude_noise_deg, Check::NonNegative());
  a.Field("window_s", s.window_s, Check::Positive());
  a.Field("lost_after_s", s.lost_after_s, Check::Positive());
  // The observer keeps the samples in flight and in its window: a bounded number of them.
  a.Require(s.latency_s * s.rate_hz <= 1e5, "latency_s",
            "times rate_hz must be at most 100000 samples in flight");
  a.Require(s.window_s * s.rate_hz <= 1e5, "window_s",
            "times rate_hz must be at most 100000 samples in the window");
}

template <class A>
void Visit(A& a, StraightLineSpec& s) {
  a.Field("speed_m_s", s.speed_m_s, Check{0.0, 1.0, true, false});
  a.Field("close_in_speed_m_s", s.close_in_speed_m_s, Check{0.0, 1.0, true, false});
  a.Field("dwell_s", s.dwell_s, Check::NonNegative());
  a.Field("grasp_s", s.grasp_s, Check::Positive());
}

template <class A>
void Visit(A& a, SelfCollisionSpec& s) {
  a.Field("enabled", s.enabled);
  a.Field("margin_m", s.margin_m, Check::NonNegative());
  a.Field("floor", s.floor);
  a.Field("exclude", s.exclude);
}

template <class A>
void Visit(A& a, ArmSpec& s) {
  a.Field("enabled", s.enabled);
  a.Enum("planner", s.planner, kPlannerNames);
  a.Field("urdf", s.urdf);
  a.Field("package_path", s.package_path);
  a.Field("base_link", s.base_link);
  a.Field("tool_link", s.tool_link);
  a.Field("base_position_m", s.base_position_m);
  a.Field("base_rpy_deg", s.base_rpy_deg, Check::Range(-360, 360));
  a.Field("initial_joints_deg", s.initial_joints_deg, Check::Range(-720, 720));
  a.Field("joint_acceleration_limit_deg_s2", s.joint_acceleration_limit_deg_s2, Check::Positive());
  a.Field("control_rate_hz", s.control_rate_hz, Check::Positive());
  a.Field("position_gain_1_s", s.position_gain_1_s, Check::NonNegative());
  a.Field("attitude_gain_1_s", s.attitude_gain_1_s, Check::NonNegative());
  a.Field("max_tool_speed_m_s", s.max_tool_speed_m_s, Check::Positive());
  a.Field("max_tool_rate_deg_s", s.max_tool_rate_deg_s, Check::Positive());
  a.Field("singular_value_threshold", s.singular_value_threshold, Check::Positive());
  a.Field("max_damping", s.max_damping, Check::NonNegative());
  a.Field("null_space_gain_1_s", s.null_space_gain_1_s, Check::NonNegative());
  a.Field("start_s", s.start_s, Check::NonNegative());
  a.Field("observe_s", s.observe_s, Check::NonNegative());
  a.Field("standoff_m", s.standoff_m, Check::Positive());
  a.Field("approach_speed_m_s", s.approach_speed_m_s, Check{0.0, 1.0, true, false});
  a.Field("match_tolerance_m", s.match_tolerance_m, Check::Positive());
  a.Field("match_tolerance_deg", s.match_tolerance_deg, Check::Positive());
  a.Field("match_speed_tolerance_m_s", s.match_speed_tolerance_m_s, Check::Positive());
  a.Field("match_s", s.match_s, Check::NonNegative());
  a.Field("timeout_s", s.timeout_s, Check::Positive());
  a.Field("stall_s", s.stall_s, Check::Positive());
  a.Field("max_contact_force_N", s.max_contact_force_N, Check::Positive());
  a.Field("max_contact_torque_Nm", s.max_contact_torque_Nm, Check::Positive());
  a.Field("hold_s", s.hold_s, Check::NonNegative());
  a.Field("detumble", s.detumble);
  a.Field("detumble_force_N", s.detumble_force_N, Check::Positive());
  a.Field("detumble_torque_Nm", s.detumble_torque_Nm, Check::Positive());
  a.Field("compliance_Ns_m", s.compliance_Ns_m, Check::Positive());
  a.Field("compliance_Nms_rad", s.compliance_Nms_rad, Check::Positive());
  a.Field("hold_gain_1_s", s.hold_gain_1_s, Check::NonNegative());
  a.Field("rest_speed_m_s", s.rest_speed_m_s, Check::Positive());
  a.Field("rest_rate_deg_s", s.rest_rate_deg_s, Check::Positive());
  a.Field("abort_on_envelope", s.abort_on_envelope);
  a.Section("gripper", s.gripper);
  a.Section("sensing", s.sensing);
  a.Section("straight_line", s.straight_line);
  a.Section("self_collision", s.self_collision);
}

}  // namespace zerog
