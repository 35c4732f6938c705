// The arm in the world: its kinematics, joints, gripper, fixture sensing and capture planner,
// and its collision bodies in the contact world. Shared by the emulated and the ideal trial
// (through CageContacts), so both face the same arm with the same noise sequence.
//
// Each physics step: the observer samples the fixture; at arm.control_rate_hz the planner
// turns the fixture estimate and the last step's contact feedback into a tool twist and a
// gripper command, and the resolved-rate solver into joint rates; the joints then advance
// exactly (a stiff position-controlled arm: the links follow the commanded joints), and every
// link's pose and velocity go to the contact world.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "arm/capture_law.hpp"
#include "arm/gripper.hpp"
#include "arm/kinematics.hpp"
#include "arm/target_observer.hpp"
#include "sim/contact.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

// Geometric capture test: the fixture bar is enclosed when both pads touch it (FCL distance
// within the touch tolerance) and its axis passes through the region between the fingers,
// from the palm to the finger tips (an FCL distance query between the axis segment and that
// region). Touching only one pad, touching with the tips, or closing beside the bar is not
// enclosure.
class EnclosureCheck {
 public:
  EnclosureCheck(const Gripper& gripper, double bar_length_m);
  // pad_distance_m: FCL distance of each pad to the bar (negative: penetration).
  bool Enclosed(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_WF,
                const double pad_distance_m[2], double tolerance_m);

 private:
  ContactWorld query_;  // body 0: region between the fingers; body 1: the bar's axis segment
};

class ArmRig {
 public:
  // Body ids in the contact world.
  static constexpr int kBase = 3;
  static constexpr int kFirstLink = 4;
  static constexpr int kGroup = 1000;  // arm bodies never collide with each other

  ArmRig(const SceneSpec& scene, ContactWorld& world);
  ~ArmRig();

  // The step at time t: sensing, planning (at the arm's rate), joint and finger motion, and the
  // new poses in the contact world. X_WF is the true fixture pose.
  void Step(double t_s, double dt_s, const Eigen::Isometry3d& X_WF, const PlannerInputs& feedback);

  // Velocity of the material point p_W of arm body `body` over the last step.
  Vec3 PointVelocity(int body, const Vec3& p_W) const;
  // World pose of arm body `body`.
  Eigen::Isometry3d PoseOf(int body) const;
  bool IsArmBody(int body) const { return body >= kBase && body < kFirstLink + n_bodies_; }
  int finger_body(int k) const { return finger_[k]; }
  int n_bodies() const { return n_bodies_ + 1; }  // with the base

  // Joint and tool state, for logging and feedback.
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  const Eigen::Isometry3d& X_WT() const { return X_WT_; }
  const Vec6& V_WT() const { return V_WT_; }  // tool twist over the last step
  const Gripper& gripper() const { return gripper_; }
  // The capture law (arm.planner of the scene, or one set with SetPlanner).
  CaptureLaw& planner() { return *planner_; }
  const CaptureLaw& planner() const { return *planner_; }
  // What the scene's law was built from, for a law made elsewhere.
  const CaptureLawContext& law_context() const { return law_context_; }
  // Replaces the capture law (before the first step: a law's state starts at idle).
  void SetPlanner(std::unique_ptr<CaptureLaw> law) { planner_ = std::move(law); }
  const FixtureEstimate& estimate() const { return estimate_; }
  const ArmKinematics& kinematics() const { return *kin_; }
  const Eigen::Isometry3d& X_WB() const { return X_WB_; }  // the arm's base in the world
  double min_singular_value() const { return rate_solver_.MinSingularValue(); }
  double rate_scale() const { return rate_scale_; }
  double singular_time_s() const { return singular_time_s_; }
  EnclosureCheck& enclosure() { return enclosure_; }

  // World poses of every body (base, links, fingers), for contact and rendering.
  struct BodyPose {
    int body;
    Eigen::Isometry3d X_W;
  };
  const std::vector<BodyPose>& body_poses() const { return poses_; }

  // Puts the arm at joint angles q with the gripper at `opening_m` (replaying a recorded run;
  // no planning, no velocities).
  void SetConfiguration(const Eigen::VectorXd& q, double opening_m);

  // Self-collision and floor (arm.self_collision). The closest pair of arm bodies that are
  // checked, at the present pose: their names and distance (m; ≤ 0 when they overlap); the
  // floor is named "floor". Empty names: nothing is checked.
  struct Clearance {
    std::string a, b;
    double distance_m{0.0};
  };
  Clearance ClosestCheckedPair() const;
  // The pairs that are checked (names), for tests and `zerog arm check`.
  std::vector<std::pair<std::string, std::string>> CheckedPairs() const;
  // Why the arm stopped on its own (a pair closer than the margin), or empty.
  const std::string& safety_stop() const { return safety_stop_; }

 private:
  void UpdatePoses(double dt_s);
  void SetUpSelfCollision(const SelfCollisionSpec& spec, const ArmModel& model);
  // The closest checked pair (index into self_pairs_, −1 for none) and its distance, without
  // building names (the step allocates nothing).
  std::pair<int, double> ClosestPair() const;
  // Whether any checked pair is closer than the margin (stops at the first): the step's check.
  bool AnyPairWithinMargin() const;
  void PlaceSelfWorld() const;
  double BoundingGap(std::size_t pair) const;  // of the pair's bounding spheres (floor: height)

  std::unique_ptr<ArmKinematics> kin_;
  Eigen::Isometry3d X_WB_;
  Eigen::VectorXd q_, qd_;
  RateLimits limits_;
  RateTuning tuning_;
  // The control tick's storage, sized once: the Jacobian, the solver, its result, the law's
  // inputs (a copy per tick would allocate its strings).
  Jacobian J_;
  RateSolver rate_solver_;
  RateResult rate_;
  PlannerInputs inputs_;
  Gripper gripper_;
  TargetObserver observer_;
  CaptureLawContext law_context_;
  std::unique_ptr<CaptureLaw> planner_;
  FixtureEstimate estimate_;
  EnclosureCheck enclosure_;
  ContactWorld* world_;
  int n_bodies_;  // links + 2 fingers
  int finger_[2];
  int control_every_;
  std::int64_t ticks_{0};
  Vec6 V_cmd_{Vec6::Zero()};
  bool close_cmd_{false};
  Eigen::Isometry3d X_WT_;
  Vec6 V_WT_{Vec6::Zero()};
  double rate_scale_{1.0}, singular_time_s_{0.0};
  std::vector<Eigen::Isometry3d> X_WL_;
  std::vector<BodyPose> poses_, prev_poses_;
  // Self-collision: the arm's shapes again in a world of their own (body ids as in the contact
  // world, the floor as kFloor), the pairs checked, each body's name and bounding radius about
  // its frame's origin (a pair whose spheres are apart by more than the margin is skipped).
  static constexpr int kFloor = 1;
  mutable ContactWorld self_world_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<std::string> body_names_;       // by body − kBase
  std::vector<double> bound_radius_m_;        // by body − kBase: a sphere holding its shapes
  std::vector<Vec3> bound_centre_L_;          // its centre, body frame
  mutable std::vector<Vec3> bound_centre_W_;  // and in the world, at the last PlaceSelfWorld
  double self_margin_m_{0.0};
  std::string safety_stop_;
  // Per body (index: body − kBase), over the last step of velocity_dt_s_: worked out when first
  // asked for (a contact point's velocity), since most bodies touch nothing in a step.
  void MakeVelocity(std::size_t i) const;
  mutable std::vector<Vec3> v_W_, w_W_;
  mutable std::vector<char> velocity_due_;
  double velocity_dt_s_{0.0};
};

}  // namespace zerog
