// The contacts the cage takes part in, shared by the emulated and the ideal trial so that both
// see the same geometry, the same probe or arm, and the same contact law. Bodies in the contact
// world: the cage's bounding sphere (0), the probe (1), the grasp fixture bolted to the cage
// (2), and the arm (from ArmRig::kBase on: base, links, fingers).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/arm_rig.hpp"
#include "sim/contact.hpp"
#include "sim/probe.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene.hpp"

namespace zerog {

class CageContacts {
 public:
  static constexpr int kCage = 0;
  static constexpr int kProbe = 1;
  static constexpr int kFixture = 2;
  static constexpr int kTargetGroup = 2000;  // the cage and its fixture

  explicit CageContacts(const SceneSpec& scene);
  ~CageContacts();

  // Whether the emulator is inside its envelope (the arm may abort on a violation), and which
  // limit it left; set before Compute.
  void SetEnvelope(bool ok, const std::string& what) {
    envelope_ok_ = ok;
    envelope_what_ = what;
  }
  // Advances the probe or the arm to time t and computes the wrench on the cage at (p, q)
  // moving with (v, w) (world frame): force, and torque about the cage centre.
  void Compute(double t, const Vec3& p_W, const Quat& q_WC, const Vec3& v_W, const Vec3& w_W);
  const Vec3& force_W() const { return force_W_; }
  const Vec3& torque_W() const { return torque_W_; }
  bool in_contact() const { return in_contact_; }
  const Vec3& probe_p_W() const { return probe_p_; }
  const Vec3& probe_v_W() const { return probe_v_; }
  bool has_probe() const { return probe_.has_value(); }
  // Primitives in the contact world: the cage's sphere, the probe, the fixture's, the arm's.
  int shape_count() const { return world_.shape_count(); }
  bool has_arm() const { return arm_ != nullptr; }
  const ArmRig* arm() const { return arm_.get(); }
  ArmRig* arm() { return arm_.get(); }
  // The contacts of the last Compute: point, and force on the cage (world frame).
  struct PointForce {
    Vec3 point_W;
    Vec3 force_on_cage_W;
  };
  const std::vector<PointForce>& points() const { return points_; }
  // The contact geometry (shapes of the cage, probe, fixture and arm bodies) and the fixture's
  // pose in the cage frame, for drawing.
  const ContactWorld& world() const { return world_; }
  const Eigen::Isometry3d& X_CF() const { return X_CF_; }
  // The capture ended the trial (aborted): the reason, empty while it goes on.
  const std::string& abort_reason() const;

  // Episode bookkeeping after each step of dt: contact and capture-phase events.
  void Account(double t_s, double dt_s, std::vector<Json>& events);

  struct Episode {
    double start_s{0.0}, end_s{-1.0};
    double peak_N{0.0};
    Vec3 impulse_Ns{Vec3::Zero()};
  };
  const std::vector<Episode>& episodes() const { return episodes_; }
  // contact.* of the summary (nulls where no contact happened).
  Json Summary() const;
  // capture.* of the summary (nulls without an arm).
  Json CaptureSummary() const;

  // Extra timeseries columns of the arm (none without one): col(name, value).
  template <class F>
  void Columns(F&& col) const;

 private:
  ArmSpec arm_spec_;
  ContactSpec spec_;
  double dt_s_;
  ContactWorld world_;
  FrictionAnchors anchors_;
  // Culling: bounding radii of the target (cage and fixture, about the cage centre) and of each
  // arm body (about its origin). While every arm body is clear of the target's sphere, no
  // narrowphase or broadphase work is done at all.
  double target_radius_m_{0.0};
  std::vector<std::pair<int, double>> arm_radii_m_;
  std::int64_t culled_steps_{0};
  std::optional<Probe> probe_;
  std::unique_ptr<ArmRig> arm_;
  Eigen::Isometry3d X_CF_{Eigen::Isometry3d::Identity()};
  Vec3 force_W_{Vec3::Zero()}, torque_W_{Vec3::Zero()};
  Vec3 probe_p_{Vec3::Zero()}, probe_v_{Vec3::Zero()};
  bool in_contact_{false}, was_in_contact_{false};
  std::vector<Episode> episodes_;
  std::vector<PointForce> points_;
  PlannerInputs feedback_;  // of the last step, for the planner's next tick
  double pad_force_N_[2]{0.0, 0.0};
  bool enclosed_{false};
  bool envelope_ok_{true};
  std::string envelope_what_;
  // Capture figures.
  double hold_rel_v_sum_{0.0}, hold_rel_w_sum_{0.0};
  std::int64_t hold_samples_{0};
  Vec3 last_v_W_{Vec3::Zero()}, last_w_W_{Vec3::Zero()};
  double peak_grip_N_{0.0};
};

template <class F>
void CageContacts::Columns(F&& col) const {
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
