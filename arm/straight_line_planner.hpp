// The straight-line baseline capture law (arm.planner: straight_line), the kind of planner
// capture papers compare against, and an example of a law beside the shipped one:
//
//   idle ──start_s──▶ observe ──observe_s──▶ approach (straight line to the pre-grasp pose at
//   arm.standoff_m) ──▶ close_in (straight line into the grasp pose) ──dwell_s──▶ grasp
//   (gripper closes) ──grasp_s──▶ hold if the fixture is enclosed and gripped, else aborted
//
// Each line's far end is the pose on the current fixture estimate (a slowly drifting target is
// followed), travelled at arm.straight_line.speed_m_s (the first) and close_in_speed_m_s (the
// second); the tool tracks the point along the line
// with the arm's pose gains. No matching, no detumbling: once held the arm is compliant
// (tool velocity = wrench on the tool / arm.compliance_*) about the pose where it caught. It
// aborts on arm.timeout_s and on the contact force and torque limits, as the shipped law does.
#pragma once

#include "arm/capture_law.hpp"

namespace zerog {

class StraightLinePlanner : public CaptureLaw {
 public:
  explicit StraightLinePlanner(const CaptureLawContext& context);

  PlannerCommand Tick(const PlannerInputs& in) override;

 private:
  // Tracks the point a fraction of the way along the line from X_from_ to X_to; true once the
  // fraction reaches 1.
  bool AlongLine(const PlannerInputs& in, const Eigen::Isometry3d& X_to, const Vec6& V_to,
                 double speed_m_s, PlannerCommand& cmd);
  void StartLine(const PlannerInputs& in, const Eigen::Isometry3d& X_to);

  CaptureLawContext c_;
  Eigen::Isometry3d X_from_{Eigen::Isometry3d::Identity()};
  double line_start_s_{0.0}, line_length_m_{0.0};
  Eigen::Isometry3d X_hold_{Eigen::Isometry3d::Identity()};
  double at_grasp_s_{-1.0};
};

}  // namespace zerog
