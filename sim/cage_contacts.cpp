#include "sim/cage_contacts.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

CageContacts::CageContacts(const SceneSpec& scene)
    : arm_spec_(scene.arm), spec_(scene.contact), dt_s_(scene.physics.dt_s) {
  world_.AddSphere(kCage, scene.drone.airframe.cage_radius_m);
  world_.SetGroup(kCage, kTargetGroup);
  const FixtureSpec& f = scene.drone.fixture;
  if (f.enabled) {
    const auto& a = f.attitude_deg;
    X_CF_.linear() = RotationFromEuler({DegToRad(a[0]), DegToRad(a[1]), DegToRad(a[2])});
    X_CF_.translation() = Vec3(f.position_m[0], f.position_m[1], f.position_m[2]);
    // The bar along z_F; the stem from the bar back to the cage sphere along −x_F. Both are
    // given in the cage frame and move with the cage pose.
    const Quat q_CF(X_CF_.linear());
    world_.AddCylinder(kFixture, f.radius_m, f.length_m, X_CF_.translation(), q_CF);
    const Vec3 x_F = X_CF_.linear().col(0);
    const double r_cage = scene.drone.airframe.cage_radius_m;
    const double outward = X_CF_.translation().dot(x_F);
    const double stem = std::max(0.0, outward - r_cage - f.radius_m);
    if (stem > 0.0) {
      const Vec3 mid = X_CF_.translation() - x_F * (f.radius_m + 0.5 * stem);
      const Quat q_stem = Quat::FromTwoVectors(Vec3::UnitZ(), x_F);
      world_.AddCapsule(kFixture, f.stem_radius_m, stem, mid, q_stem);
    }
    world_.SetGroup(kFixture, kTargetGroup);
  }
  if (scene.probe.enabled) {
    probe_.emplace(scene.probe);
    world_.AddSphere(kProbe, scene.probe.radius_m);
  }
  if (scene.arm.enabled) arm_ = std::make_unique<ArmRig>(scene, world_);
  target_radius_m_ = std::max(world_.BoundingRadius(kCage), world_.BoundingRadius(kFixture));
  if (arm_) {
    for (const ArmRig::BodyPose& b : arm_->body_poses()) {
      arm_radii_m_.push_back({b.body, world_.BoundingRadius(b.body)});
    }
  }
}

CageContacts::~CageContacts() = default;

const std::string& CageContacts::abort_reason() const {
  static const std::string none;
  return arm_ ? arm_->planner().abort_reason() : none;
}

void CageContacts::Compute(double t, const Vec3& p, const Quat& q, const Vec3& v, const Vec3& w) {
  force_W_.setZero();
  torque_W_.setZero();
  in_contact_ = false;
  points_.clear();
  if (!probe_ && !arm_) return;
  const Eigen::Isometry3d X_WC = Isometry(p, q);
  const Eigen::Isometry3d X_WF = X_WC * X_CF_;
  world_.SetBodyPose(kCage, p, q);
  world_.SetBodyPose(kFixture, p, q);
  if (probe_) {
    probe_->At(t, probe_p_, probe_v_);
    world_.SetBodyPose(kProbe, probe_p_, Quat::Identity());
  }
  if (arm_) {
    feedback_.envelope_ok = envelope_ok_;
    feedback_.envelope_what = envelope_what_;
    arm_->Step(t, dt_s_, X_WF, feedback_);
  }

  // Forces: on the cage (about its centre) and, equal and opposite, on the arm (about the tool).
  Vec3 f_arm = Vec3::Zero(), tau_arm = Vec3::Zero();
  const Vec3 p_T = arm_ ? Vec3(arm_->X_WT().translation()) : Vec3::Zero();
  double pad[2] = {0.0, 0.0};
  bool pad_touches[2] = {false, false};  // a finger's shape overlaps the fixture this step
  // Far apart (only the arm, and every arm body's sphere clear of the target's): no contact.
  bool far = arm_ && !probe_;
  if (far) {
    const auto& poses = arm_->body_poses();
    for (std::size_t i = 0; i < poses.size() && far; ++i) {
      const double gap = (poses[i].X_W.translation() - p).norm() - arm_radii_m_[i].second;
      far = gap > target_radius_m_ + 1e-3;
    }
  }
  static const std::vector<ContactPoint> kNone;
  if (far) ++culled_steps_;
  auto is_target = [](int body) { return body == kCage || body == kFixture; };
  int prev_a = -1, prev_b = -1, rank = 0;
  for (ContactPoint c : far ? kNone : world_.Collide()) {
    // Body a the target (cage or fixture), body b the other: the law gives the force on b.
    if (!is_target(c.body_a)) {
      if (!is_target(c.body_b)) continue;  // probe against arm: not the target's business
      std::swap(c.body_a, c.body_b);
      std::swap(c.shape_a, c.shape_b);
      c.normal_W = -c.normal_W;
    }
    const Vec3 r = c.point_W - p;
    const Vec3 v_cage_point = v + w.cross(r);
    const Vec3 v_other = c.body_b == kProbe ? probe_v_ : arm_->PointVelocity(c.body_b, c.point_W);
    rank = (c.shape_a == prev_a && c.shape_b == prev_b) ? rank + 1 : 0;
    prev_a = c.shape_a;
    prev_b = c.shape_b;
    ContactForce f;
    if (spec_.friction_model == FrictionModel::kAnchored) {
      const Eigen::Isometry3d X_Wb =
          c.body_b == kProbe ? Isometry(probe_p_, Quat::Identity()) : arm_->PoseOf(c.body_b);
      f = anchors_.Force(spec_, c, rank, X_WC, X_Wb, v_cage_point, v_other);
    } else {
      f = ContactLaw(spec_, c, v_cage_point, v_other);
    }
    const Vec3 on_cage = -f.force_on_b_W;
    force_W_ += on_cage;
    if (f.normal_N > 0.0) points_.push_back({c.point_W, on_cage});
    torque_W_ += r.cross(on_cage);
    in_contact_ = in_contact_ || f.normal_N > 0.0;
    if (arm_ && c.body_b != kProbe) {
      f_arm += f.force_on_b_W;
      tau_arm += (c.point_W - p_T).cross(f.force_on_b_W);
      for (int k = 0; k < 2; ++k) {
        if (c.body_b == arm_->finger_body(k) && c.body_a == kFixture) {
          pad[k] += f.normal_N;
          pad_touches[k] = true;
        }
      }
    }
  }
  anchors_.EndStep();
  last_v_W_ = v;
  last_w_W_ = w;
  if (!arm_) return;

  pad_force_N_[0] = pad[0];
  pad_force_N_[1] = pad[1];
  const CapturePhase phase = arm_->planner().phase();
  enclosed_ = false;
  if (phase >= CapturePhase::kGrasp && phase <= CapturePhase::kRest) {
    double d[2];
    // Overlapping shapes are at distance ≤ 0, within any tolerance: the distance query (GJK,
    // a sixth of a held step's time) only for a finger that does not touch.
    for (int k = 0; k < 2; ++k) {
      d[k] = pad_touches[k] ? 0.0 : world_.Distance(arm_->finger_body(k), kFixture);
    }
    enclosed_ =
        arm_->enclosure().Enclosed(arm_->X_WT(), X_WF, d, arm_spec_.gripper.touch_tolerance_m);
  }
  feedback_.enclosed = enclosed_;
  feedback_.pad_force_N = 0.5 * (pad[0] + pad[1]);
  feedback_.force_on_tool_W = f_arm;
  feedback_.torque_on_tool_W = tau_arm;
  feedback_.cage_force_N = force_W_.norm();
  feedback_.cage_torque_Nm = torque_W_.norm();
  feedback_.in_contact = in_contact_;
  peak_grip_N_ = std::max(peak_grip_N_, feedback_.pad_force_N);

  if (phase == CapturePhase::kHold) {
    // Relative motion of the fixture against the tool while held.
    const Vec3 v_F = v + w.cross(X_WF.translation() - p);
    const Vec6& V_T = arm_->V_WT();
    const Vec3 v_T_at_F = V_T.head<3>() + V_T.tail<3>().cross(X_WF.translation() - p_T);
    hold_rel_v_sum_ += (v_F - v_T_at_F).norm();
    hold_rel_w_sum_ += (w - V_T.tail<3>()).norm();
    ++hold_samples_;
  }
}

void CageContacts::Account(double t, double dt, std::vector<Json>& events) {
  const char* with = probe_ ? "probe" : "arm";
  if (in_contact_ && !was_in_contact_) {
    episodes_.push_back({t - dt, -1.0, 0.0, Vec3::Zero()});
    events.push_back({{"t_s", t - dt}, {"type", "contact_start"}, {"with", with}});
  }
  if (in_contact_) {
    Episode& e = episodes_.back();
    e.peak_N = std::max(e.peak_N, force_W_.norm());
    e.impulse_Ns += force_W_ * dt;
  }
  if (!in_contact_ && was_in_contact_) {
    Episode& e = episodes_.back();
    e.end_s = t - dt;
    events.push_back({{"t_s", t - dt},
                      {"type", "contact_end"},
                      {"with", with},
                      {"duration_s", e.end_s - e.start_s},
                      {"peak_force_N", e.peak_N},
                      {"impulse_Ns", e.impulse_Ns.norm()}});
  }
  was_in_contact_ = in_contact_;
  if (!arm_) return;
  for (const CapturePlanner::Transition& tr : arm_->planner().TakeTransitions()) {
    Json e{
        {"t_s", tr.t_s}, {"type", "phase"}, {"from", PhaseName(tr.from)}, {"to", PhaseName(tr.to)}};
    if (tr.from == tr.to) e["type"] = "planner";
    if (!tr.note.empty()) e["note"] = tr.note;
    if (tr.to == CapturePhase::kHold && tr.from == CapturePhase::kGrasp) e["type"] = "capture";
    if (tr.to == CapturePhase::kAborted) e["type"] = "abort";
    events.push_back(std::move(e));
  }
}

Json CageContacts::Summary() const {
  Json j;
  if (!probe_ && !arm_) {
    return {{"count", nullptr},
            {"peak_force_N", nullptr},
            {"impulse_Ns", nullptr},
            {"rebounds", nullptr},
            {"first_s", nullptr}};
  }
  double peak = 0.0;
  Vec3 impulse = Vec3::Zero();
  for (const Episode& e : episodes_) {
    peak = std::max(peak, e.peak_N);
    impulse += e.impulse_Ns;
  }
  const bool any = !episodes_.empty();
  j["count"] = episodes_.size();
  j["peak_force_N"] = any ? Json(peak) : Json(nullptr);
  j["impulse_Ns"] = any ? Json(impulse.norm()) : Json(nullptr);
  if (arm_) {
    // Rebounds: contacts that ended (the target bounced off) before the capture closed on it.
    const double closed = arm_->planner().captured_s().value_or(1e300);
    int rebounds = 0;
    for (const Episode& e : episodes_) rebounds += (e.end_s >= 0.0 && e.end_s < closed) ? 1 : 0;
    j["rebounds"] = any ? Json(rebounds) : Json(nullptr);
  } else {
    // The probe never closes on the cage: every contact after the first is a rebound.
    j["rebounds"] = any ? Json(episodes_.size() - 1) : Json(nullptr);
  }
  j["first_s"] = any ? Json(episodes_.front().start_s) : Json(nullptr);
  return j;
}

Json CageContacts::CaptureSummary() const {
  Json j;
  if (!arm_) {
    for (const char* k : {"captured", "time_s", "residual_lin_vel_m_s", "residual_ang_vel_deg_s",
                          "phase", "abort_reason"}) {
      j[k] = nullptr;
    }
    return j;
  }
  const CapturePlanner& p = arm_->planner();
  const auto captured = p.captured_s();
  j["captured"] = captured.has_value();
  // From the start of the capture (arm.start_s) to the confirmed grasp.
  j["time_s"] = captured ? Json(*captured - arm_spec_.start_s) : Json(nullptr);
  j["captured_at_s"] = captured ? Json(*captured) : Json(nullptr);
  const bool held = hold_samples_ > 0;
  j["residual_lin_vel_m_s"] = held ? Json(hold_rel_v_sum_ / hold_samples_) : Json(nullptr);
  j["residual_ang_vel_deg_s"] =
      held ? Json(RadToDeg(hold_rel_w_sum_ / hold_samples_)) : Json(nullptr);
  j["phase"] = PhaseName(p.phase());
  j["abort_reason"] = p.abort_reason().empty() ? Json(nullptr) : Json(p.abort_reason());
  j["detumbled"] = captured ? Json(p.rest_s().has_value()) : Json(nullptr);
  j["rest_at_s"] = p.rest_s() ? Json(*p.rest_s()) : Json(nullptr);
  j["final_speed_m_s"] = captured ? Json(last_v_W_.norm()) : Json(nullptr);
  j["final_rate_deg_s"] = captured ? Json(RadToDeg(last_w_W_.norm())) : Json(nullptr);
  j["peak_grip_N"] = captured ? Json(peak_grip_N_) : Json(nullptr);
  j["arm_singular_time_s"] = arm_->singular_time_s();
  return j;
}

}  // namespace zerog
