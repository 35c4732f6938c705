#include "sim/cage_contacts.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

CageContacts::CageContacts(const SceneSpec& scene)
    : spec_(scene.contact), dt_s_(scene.physics.dt_s) {
  points_.reserve(64);  // a held grasp's contact points: no allocation in the step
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
    // The bar as kBarSegments cylinders end to end, each carrying its share of the law's
    // stiffness and damping: a pad pressed along the bar is a line contact, which the
    // narrowphase answers with one point per shape pair, at whichever end is deeper. One point
    // for the whole bar jumped from end to end as the held bar rocked, a torque of the grip force
    // times half the pad's width switching sign: a relay that rattled a held target, ideal or
    // emulated, at ±5 deg/s. Segments give the pressure's distribution along the bar. A share
    // is the segment's length over the length a pad covers (the finger's width, which lies
    // along the bar in a grasp), so a pad pressed flat on the bar has the law's stiffness, as
    // one point had: contact.stiffness_N_m keeps its meaning, per pad.
    const Vec3 z_F = X_CF_.linear().col(2);
    const double segment_m = f.length_m / kBarSegments;
    const double covered_m =
        scene.arm.enabled ? std::min(f.length_m, scene.arm.gripper.finger_width_m) : f.length_m;
    for (int i = 0; i < kBarSegments; ++i) {
      const Vec3 centre = X_CF_.translation() + z_F * (-0.5 * f.length_m + (i + 0.5) * segment_m);
      const int shape = world_.AddCylinder(kFixture, f.radius_m, segment_m, centre, q_CF);
      world_.SetOpenEnds(shape, i > 0, i + 1 < kBarSegments);
      if (static_cast<int>(share_.size()) <= shape) share_.resize(shape + 1, 1.0);
      share_[shape] = segment_m / covered_m;
    }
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
  actors_ = std::make_unique<Actors>(scene, world_);
  share_.resize(world_.shape_count(), 1.0);  // the actors' shapes: the whole law
  target_radius_m_ = std::max(world_.BoundingRadius(kCage), world_.BoundingRadius(kFixture));
  if (const ArmRig* arm = actors_->arm()) {
    for (const ArmRig::BodyPose& b : arm->body_poses()) {
      arm_radii_m_.push_back({b.body, world_.BoundingRadius(b.body)});
    }
  }
}

CageContacts::~CageContacts() = default;

void CageContacts::Compute(const Vec3& p, const Quat& q, const Vec3& v, const Vec3& w,
                           const std::function<Mobility()>& target_mobility) {
  force_W_.setZero();
  torque_W_.setZero();
  in_contact_ = false;
  gripped_ = false;
  points_.clear();
  if (!actors_->any()) return;
  const Eigen::Isometry3d X_WC = Isometry(p, q);
  const Eigen::Isometry3d X_WF = X_WC * X_CF_;
  world_.SetBodyPose(kCage, p, q);
  world_.SetBodyPose(kFixture, p, q);
  ArmRig* arm = actors_->arm();
  const bool has_probe = actors_->has_probe();
  const Vec3& probe_p = actors_->probe_p_W();
  const Vec3& probe_v = actors_->probe_v_W();

  // Forces: on the cage (about its centre) and, equal and opposite, on the arm (about the tool).
  Vec3 f_arm = Vec3::Zero(), tau_arm = Vec3::Zero();
  const Vec3 p_T = arm ? Vec3(arm->X_WT().translation()) : Vec3::Zero();
  ContactFindings found;
  double* pad = found.pad_normal_N;
  bool* pad_touches = found.pad_touches;  // a finger's shape overlaps the fixture this step
  // Far apart (only the arm, and every arm body's sphere clear of the target's): no contact.
  bool far = arm && !has_probe;
  if (far) {
    const auto& poses = arm->body_poses();
    for (std::size_t i = 0; i < poses.size() && far; ++i) {
      const double gap = (poses[i].X_W.translation() - p).norm() - arm_radii_m_[i].second;
      far = gap > target_radius_m_ + 1e-3;
    }
  }
  static const std::vector<ContactPoint> kNone;
  if (far) ++culled_steps_;
  auto is_target = [](int body) { return body == kCage || body == kFixture; };
  int prev_a = -1, prev_b = -1, rank = 0;
  std::optional<Mobility> mobility;  // the target's, at the first contact point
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
    const Vec3 v_other = c.body_b == kProbe ? probe_v : arm->PointVelocity(c.body_b, c.point_W);
    // The law of this shape pair: a bar segment's share of it.
    ContactSpec law = spec_;
    law.stiffness_N_m *= share_[c.shape_a];
    law.damping_Ns_m *= share_[c.shape_a];
    // The law reads the relative velocity its dampers see at the end of the step (b, the probe
    // or an arm body, is kinematic): given as the cage point's velocity that makes it.
    if (!mobility) mobility = target_mobility();
    const Vec3 v_damped =
        ImplicitDampingVelocity(law, c, v_other - v_cage_point, mobility->AtPoint(r), dt_s_);
    const Vec3 v_cage_point_law = v_other - v_damped;
    rank = (c.shape_a == prev_a && c.shape_b == prev_b) ? rank + 1 : 0;
    prev_a = c.shape_a;
    prev_b = c.shape_b;
    ContactForce f;
    if (spec_.friction_model == FrictionModel::kAnchored) {
      const Eigen::Isometry3d X_Wb =
          c.body_b == kProbe ? Isometry(probe_p, Quat::Identity()) : arm->PoseOf(c.body_b);
      f = anchors_.Force(law, c, rank, X_WC, X_Wb, v_cage_point_law, v_other);
    } else {
      f = ContactLaw(law, c, v_cage_point_law, v_other);
    }
    const Vec3 on_cage = -f.force_on_b_W;
    force_W_ += on_cage;
    if (f.normal_N > 0.0) points_.push_back({c.point_W, on_cage});
    torque_W_ += r.cross(on_cage);
    in_contact_ = in_contact_ || f.normal_N > 0.0;
    if (arm && c.body_b != kProbe) {
      f_arm += f.force_on_b_W;
      tau_arm += (c.point_W - p_T).cross(f.force_on_b_W);
      for (int k = 0; k < 2; ++k) {
        if (c.body_b == arm->finger_body(k) && c.body_a == kFixture) {
          pad[k] += f.normal_N;
          pad_touches[k] = true;
        }
      }
    }
  }
  anchors_.EndStep();
  found.force_on_arm_W = f_arm;
  found.torque_on_arm_W = tau_arm;
  gripped_ = pad[0] > 0.0 && pad[1] > 0.0;
  actors_->AfterContact(found, force_W_, torque_W_, in_contact_, p, v, w, X_WF, world_);
}

void CageContacts::Account(double t, double dt, std::vector<ContactRecord>& events) {
  const char* with = actors_->has_probe() ? "probe" : "arm";
  if (in_contact_ && !was_in_contact_) {
    episodes_.push_back({t - dt, -1.0, 0.0, Vec3::Zero()});
    events.push_back(ContactEvent{t - dt, ContactEventType::kStart, with, 0.0, 0.0, 0.0});
  }
  if (in_contact_) {
    Episode& e = episodes_.back();
    e.peak_N = std::max(e.peak_N, force_W_.norm());
    e.impulse_Ns += force_W_ * dt;
  }
  if (!in_contact_ && was_in_contact_) {
    Episode& e = episodes_.back();
    e.end_s = t - dt;
    events.push_back(ContactEvent{t - dt, ContactEventType::kEnd, with, e.end_s - e.start_s,
                                  e.peak_N, e.impulse_Ns.norm()});
  }
  was_in_contact_ = in_contact_;
  actors_->Account(events);
}

ContactSummary CageContacts::Summary() const {
  ContactSummary c;
  if (!actors_->any()) return c;
  double peak = 0.0;
  Vec3 impulse = Vec3::Zero();
  for (const Episode& e : episodes_) {
    peak = std::max(peak, e.peak_N);
    impulse += e.impulse_Ns;
  }
  const auto count = static_cast<std::int64_t>(episodes_.size());
  c.count = count;
  if (count == 0) return c;
  c.peak_force_N = peak;
  c.impulse_Ns = impulse.norm();
  if (actors_->has_arm()) {
    // Rebounds: contacts that ended (the target bounced off) before the capture closed on it.
    const double closed = actors_->captured_s().value_or(1e300);
    int rebounds = 0;
    for (const Episode& e : episodes_) rebounds += (e.end_s >= 0.0 && e.end_s < closed) ? 1 : 0;
    c.rebounds = rebounds;
  } else {
    // The probe never closes on the cage: every contact after the first is a rebound.
    c.rebounds = count - 1;
  }
  c.first_s = episodes_.front().start_s;
  return c;
}

}  // namespace zerog
