// `zerog arm check SCENE`: what a user needs to know before a capture with their own arm.
//
// The chain from the base link to the tool link with each joint's axis, limits and rate; the
// tool-frame convention the planner and the gripper use; the initial pose within limits or not
// (every offending joint with its value and limits); the tool's pose there; and, along the
// target's free path from the moment the arm starts observing to its timeout, the grasp pose at
// the stand-off: within reach, reached by inverse kinematics within limits, and the arm's
// manipulability there. Last, a suggested initial pose: the inverse kinematics of the stand-off
// grasp pose when observation starts, seeded from the scene's pose, printed as the scene line to
// paste.
#pragma once

#include <string>
#include <vector>

#include "sim/scene/scene.hpp"

namespace zerog {

struct ArmPathSample {
  double t_s{0.0};
  double distance_m{0.0};          // shoulder to the stand-off grasp pose
  bool in_reach{false};            // distance within the arm's reach
  bool ik_ok{false};               // inverse kinematics converged within the joint limits
  double manipulability{0.0};      // √det(J Jᵀ) at the IK solution (0 where it failed)
  double min_singular_value{0.0};  // of J there
};

struct ArmCheck {
  std::string text;                   // the report, for a terminal
  std::vector<std::string> problems;  // one line each; empty: the arm is ready for the scene
  std::vector<ArmPathSample> path;
  std::vector<double> suggested_joints_deg;  // empty: no IK solution at the start of observation
  bool ok() const { return problems.empty(); }
};

// Throws std::runtime_error when the scene has no arm (arm.enabled false).
ArmCheck CheckArm(const SceneSpec& scene);

}  // namespace zerog
