#include "sim/arm_rig.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "robot/bullet_eigen.hpp"
#include "robot/sensors.hpp"

namespace zerog {

namespace {

ArmModel LoadModel(const ArmSpec& spec) {
  if (spec.urdf.empty())
    return LoadArmUrdf(ShippedArmUrdf(), "space_arm7", spec.base_link, spec.tool_link);
  std::ifstream in(spec.urdf);
  std::stringstream text;
  text << in.rdbuf();
  return LoadArmUrdf(text.str(), spec.urdf, spec.base_link, spec.tool_link,
                     MakeResourcePaths(spec.urdf, spec.package_path));
}

Eigen::Isometry3d Translation(const Vec3& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

Eigen::Isometry3d FromArrays(const std::array<double, 3>& p, const std::array<double, 3>& rpy_deg) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      RotationFromEuler({DegToRad(rpy_deg[0]), DegToRad(rpy_deg[1]), DegToRad(rpy_deg[2])});
  X.translation() = Vec3(p[0], p[1], p[2]);
  return X;
}

void AddShapes(ContactWorld& world, int body, const std::vector<LinkShape>& shapes) {
  for (const LinkShape& s : shapes) {
    switch (s.kind) {
      case LinkShape::Kind::kBox:
        world.AddBox(body, s.size, s.p_L, s.q_L);
        break;
      case LinkShape::Kind::kCylinder:
        world.AddCylinder(body, s.size.x(), s.size.y(), s.p_L, s.q_L);
        break;
      case LinkShape::Kind::kSphere:
        world.AddSphere(body, s.size.x(), s.p_L);
        break;
      case LinkShape::Kind::kMesh:
        world.AddConvex(body, s.mesh->hull.vertices_M, s.mesh->hull.face_count, s.mesh->hull.faces,
                        s.p_L, s.q_L);
        break;
    }
  }
}

// Radius about the shape's own centre of a sphere holding it.
double BoundingRadius(const LinkShape& s) {
  switch (s.kind) {
    case LinkShape::Kind::kBox:
      return s.size.norm();
    case LinkShape::Kind::kCylinder:
      return std::hypot(s.size.x(), 0.5 * s.size.y());
    case LinkShape::Kind::kSphere:
      return s.size.x();
    case LinkShape::Kind::kMesh: {
      double r = 0.0;
      for (const Vec3& v : *s.mesh->hull.vertices_M) r = std::max(r, v.norm());
      return r;
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

EnclosureCheck::EnclosureCheck(const Gripper& g, double bar_length_m) {
  const GripperSpec& s = g.spec();
  // The region spans both fingers at full stroke: with both pads touching the bar, the bar can
  // only be between them, so what remains to test is along the fingers' length and width.
  const Vec3 half(0.5 * s.finger_width_m, 0.5 * s.stroke_m + s.finger_thickness_m,
                  0.5 * s.finger_length_m);
  query_.AddBox(0, half, g.RegionCentre_T());
  query_.AddCapsule(1, 1e-4, bar_length_m);  // the bar's axis, along z_F
}

bool EnclosureCheck::Enclosed(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_WF,
                              const double d[2], double tol) {
  if (d[0] > tol || d[1] > tol) return false;
  query_.SetBodyPose(0, X_WT);
  query_.SetBodyPose(1, X_WF);
  return query_.Distance(0, 1) <= 0.0;
}

namespace {
CaptureTarget TargetOf(const SceneSpec& scene) {
  CaptureTarget t;
  const FixtureSpec& f = scene.drone.fixture;
  t.X_CF = FromArrays(f.position_m, f.attitude_deg);
  t.mass_kg = scene.target.mass_kg;
  const auto& J = scene.target.inertia_kg_m2;
  t.max_inertia_kg_m2 = std::max({J[0], J[1], J[2]});
  t.fixture_radius_m = f.radius_m;
  return t;
}
}  // namespace

ArmRig::ArmRig(const SceneSpec& scene, ContactWorld& world)
    : kin_(std::make_unique<ArmKinematics>(LoadModel(scene.arm))),
      X_WB_(FromArrays(scene.arm.base_position_m, scene.arm.base_rpy_deg)),
      rate_solver_(kin_->dof()),
      gripper_(scene.arm.gripper),
      observer_(scene.arm.sensing, scene.sensors.enabled, scene.seed),
      enclosure_(gripper_, scene.drone.fixture.length_m),
      world_(&world),
      control_every_(
          StepsPerSample(scene.arm.control_rate_hz, scene.physics.dt_s, "arm.control_rate_hz")) {
  const ArmModel& m = kin_->model();
  const int n = m.dof();
  q_.resize(n);
  for (int i = 0; i < n; ++i) q_[i] = DegToRad(scene.arm.initial_joints_deg[i]);
  qd_ = Eigen::VectorXd::Zero(n);
  limits_.q_min = m.q_min_rad;
  limits_.q_max = m.q_max_rad;
  limits_.qd_max = m.qd_max_rad_s;
  limits_.qdd_max =
      Eigen::VectorXd::Constant(n, DegToRad(scene.arm.joint_acceleration_limit_deg_s2));
  tuning_.singular_value_threshold = scene.arm.singular_value_threshold;
  tuning_.max_damping = scene.arm.max_damping;
  tuning_.null_space_gain_1_s = scene.arm.null_space_gain_1_s;

  const int segments = static_cast<int>(m.chain.getNrOfSegments());
  for (int k = 0; k < 2; ++k) finger_[k] = kFirstLink + segments + k;
  // The arm's bodies in a contact world: the base, every link, the palm on the tool frame (the
  // last segment) and the two fingers as bodies of their own.
  const auto add_arm = [&](ContactWorld& w) {
    AddShapes(w, kBase, m.base_shapes);
    for (int i = 0; i < segments; ++i) AddShapes(w, kFirstLink + i, m.link_shapes[i]);
    w.AddBox(kFirstLink + segments - 1, gripper_.PalmHalfExtents(), gripper_.PalmCentre_T());
    // Each finger's pad is two boxes at its edges along the bar: two contact points per pad,
    // as far apart as the pad is wide, so the grip resists rotation about the closing axis as
    // a pad of finite area does (one point per pad would leave a hinge there).
    const Vec3 full = gripper_.FingerHalfExtents();
    const Vec3 half(0.25 * full.x(), full.y(), full.z());
    for (int k = 0; k < 2; ++k) {
      for (double side : {-1.0, 1.0}) {
        w.AddBox(finger_[k], half, Vec3(side * (full.x() - half.x()), 0, 0));
      }
    }
  };
  add_arm(world);
  for (int b = kBase; b < kFirstLink + segments + 2; ++b) world.SetGroup(b, kGroup);
  n_bodies_ = segments + 2;
  poses_.reserve(n_bodies_ + 1);
  prev_poses_.reserve(n_bodies_ + 1);
  v_W_.assign(n_bodies_ + 1, Vec3::Zero());
  w_W_.assign(n_bodies_ + 1, Vec3::Zero());
  velocity_due_.assign(n_bodies_ + 1, 0);

  const Eigen::Isometry3d X_WS = X_WB_ * Translation(m.shoulder_B);
  law_context_ = {scene.arm, TargetOf(scene), X_WS.translation(), m.reach_m,
                  scene.arm.gripper.palm_depth_m + 0.5 * scene.arm.gripper.finger_length_m};
  planner_ = MakeCaptureLaw(law_context_);
  if (scene.arm.self_collision.enabled) {
    add_arm(self_world_);
    SetUpSelfCollision(scene.arm.self_collision, m);
  }
  UpdatePoses(0.0);
  prev_poses_ = poses_;
}

void ArmRig::SetUpSelfCollision(const SelfCollisionSpec& spec, const ArmModel& m) {
  const int segments = static_cast<int>(m.chain.getNrOfSegments());
  const int bodies = segments + 3;  // base, links, two fingers
  // Rigid groups: links joined by fixed joints are one; a movable joint starts the next. Two
  // bodies one joint apart or less are adjacent and never checked.
  std::vector<int> group(bodies, 0);
  std::vector<bool> shaped(bodies, false);
  body_names_.assign(bodies, "base");
  // Each body's bounding sphere, about the middle of its shapes (not its frame's origin, which
  // sits on a joint axis, often at one end of the link): balls (centre, radius) in the body
  // frame, a mesh by its hull's vertices.
  std::vector<std::vector<std::pair<Vec3, double>>> balls(bodies);
  const auto add = [&](int idx, const std::vector<LinkShape>& shapes) {
    for (const LinkShape& sh : shapes) {
      shaped[idx] = true;
      if (sh.kind == LinkShape::Kind::kMesh) {
        for (const Vec3& v : *sh.mesh->hull.vertices_M)
          balls[idx].push_back({sh.p_L + sh.q_L * v, 0.0});
      } else {
        balls[idx].push_back({sh.p_L, BoundingRadius(sh)});
      }
    }
  };
  add(0, m.base_shapes);
  for (int i = 0; i < segments; ++i) {
    const KDL::Joint::JointType type = m.chain.getSegment(i).getJoint().getType();
    const bool fixed = type == KDL::Joint::Fixed || type == KDL::Joint::None;
    group[1 + i] = group[i] + (fixed ? 0 : 1);
    body_names_[1 + i] = m.link_names[i];
    add(1 + i, m.link_shapes[i]);
  }
  const int tool = segments;  // index of the last segment's body
  balls[tool].push_back({gripper_.PalmCentre_T(), gripper_.PalmHalfExtents().norm()});
  shaped[tool] = true;
  for (int k = 0; k < 2; ++k) {
    const int idx = segments + 1 + k;
    group[idx] = group[tool] + 1;
    body_names_[idx] = "finger" + std::to_string(k);
    balls[idx].push_back({Vec3::Zero(), gripper_.FingerHalfExtents().norm() * 2.0});
    shaped[idx] = true;
  }
  bound_centre_L_.assign(bodies, Vec3::Zero());
  bound_centre_W_.assign(bodies, Vec3::Zero());
  bound_radius_m_.assign(bodies, 0.0);
  for (int idx = 0; idx < bodies; ++idx) {
    if (balls[idx].empty()) continue;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& [c, r] : balls[idx]) {
      lo = lo.cwiseMin(c - Vec3::Constant(r));
      hi = hi.cwiseMax(c + Vec3::Constant(r));
    }
    bound_centre_L_[idx] = 0.5 * (lo + hi);
    for (const auto& [c, r] : balls[idx]) {
      bound_radius_m_[idx] = std::max(bound_radius_m_[idx], (c - bound_centre_L_[idx]).norm() + r);
    }
  }
  std::vector<std::pair<std::string, std::string>> exclude;  // split once, not once per pair
  for (const std::string& e : spec.exclude) {
    if (const auto names = ExcludedPair(e)) exclude.push_back(*names);  // the scene checked each
  }
  const auto excluded = [&](int a, int b) {
    for (const auto& [x, y] : exclude) {
      if ((x == body_names_[a] && y == body_names_[b]) ||
          (x == body_names_[b] && y == body_names_[a]))
        return true;
    }
    return false;
  };
  for (int a = 0; a < bodies; ++a) {
    for (int b = a + 1; b < bodies; ++b) {
      if (!shaped[a] || !shaped[b] || std::abs(group[a] - group[b]) <= 1 || excluded(a, b))
        continue;
      self_pairs_.push_back({kBase + a, kBase + b});
    }
  }
  if (spec.floor) {
    // The floor as a slab under the arm's whole reach, not a huge box: GJK on boxes a thousand
    // times larger than the links reports overlaps that are not there.
    const double half = m.reach_m + 1.0;
    self_world_.AddBox(kFloor, Vec3(half, half, 0.5),
                       Vec3(X_WB_.translation().x(), X_WB_.translation().y(), -0.5));
    // A shape takes its offset in the body only once the body is placed.
    self_world_.SetBodyPose(kFloor, Vec3::Zero(), Quat::Identity());
    for (int a = 0; a < bodies; ++a) {
      if (shaped[a] && group[a] >= 2) self_pairs_.push_back({kBase + a, kFloor});
    }
  }
  self_margin_m_ = spec.margin_m;
}

void ArmRig::PlaceSelfWorld() const {
  for (const BodyPose& b : poses_) {
    self_world_.SetBodyPose(b.body, b.X_W);
  }
  for (std::size_t i = 0; i < poses_.size() && i < bound_centre_L_.size(); ++i) {
    bound_centre_W_[i] = poses_[i].X_W * bound_centre_L_[i];
  }
}

double ArmRig::BoundingGap(std::size_t k) const {
  // bound_centre_W_: placed by PlaceSelfWorld, once for the dozens of pairs a check visits.
  const auto [a, b] = self_pairs_[k];
  const std::size_t ia = static_cast<std::size_t>(a - kBase);
  const double ra = bound_radius_m_[ia];
  if (b == kFloor) return bound_centre_W_[ia].z() - ra;
  const std::size_t ib = static_cast<std::size_t>(b - kBase);
  return (bound_centre_W_[ia] - bound_centre_W_[ib]).norm() - ra - bound_radius_m_[ib];
}

std::pair<int, double> ArmRig::ClosestPair() const {
  PlaceSelfWorld();
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < self_pairs_.size(); ++k) {
    // Bounding spheres apart by more than the margin and the best so far: the pair cannot be
    // closer.
    const double gap = BoundingGap(k);
    if (gap > self_margin_m_ && gap > best_d) continue;
    const double d = self_world_.Distance(self_pairs_[k].first, self_pairs_[k].second);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(k);
    }
  }
  return {best, best_d};
}

bool ArmRig::AnyPairWithinMargin() const {
  PlaceSelfWorld();
  for (std::size_t k = 0; k < self_pairs_.size(); ++k) {
    // Only pairs whose bounding spheres come within the margin need the exact distance; the
    // closest pair itself is only wanted to name it, once, at a stop.
    if (BoundingGap(k) > self_margin_m_) continue;
    if (self_world_.DistanceAtMost(self_pairs_[k].first, self_pairs_[k].second, self_margin_m_) <
        self_margin_m_) {
      return true;
    }
  }
  return false;
}

ArmRig::Clearance ArmRig::ClosestCheckedPair() const {
  const auto [k, d] = ClosestPair();
  Clearance c;
  c.distance_m = d;
  if (k < 0) return c;
  const auto [a, b] = self_pairs_[static_cast<std::size_t>(k)];
  c.a = body_names_[static_cast<std::size_t>(a - kBase)];
  c.b = b == kFloor ? "floor" : body_names_[static_cast<std::size_t>(b - kBase)];
  return c;
}

std::vector<std::pair<std::string, std::string>> ArmRig::CheckedPairs() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, b] : self_pairs_) {
    out.push_back({body_names_[static_cast<std::size_t>(a - kBase)],
                   b == kFloor ? "floor" : body_names_[static_cast<std::size_t>(b - kBase)]});
  }
  return out;
}

ArmRig::~ArmRig() = default;

void ArmRig::UpdatePoses(double dt) {
  kin_->LinkFrames(q_, X_WL_, X_WB_);  // in the world: composed from the base pose down
  poses_.clear();
  poses_.push_back({kBase, X_WB_});
  for (std::size_t i = 0; i < X_WL_.size(); ++i) {
    poses_.push_back({kFirstLink + static_cast<int>(i), X_WL_[i]});
  }
  X_WT_ = poses_.back().X_W;
  for (int k = 0; k < 2; ++k) {
    poses_.push_back({finger_[k], X_WT_ * Translation(gripper_.FingerCentre_T(k))});
  }
  for (const BodyPose& b : poses_) {
    world_->SetBodyPose(b.body, b.X_W);
  }
  if (dt > 0.0 && prev_poses_.size() == poses_.size()) {
    velocity_dt_s_ = dt;
    std::fill(velocity_due_.begin(), velocity_due_.end(), 1);
    const std::size_t tool = X_WL_.size();  // index of the last segment in poses_
    MakeVelocity(tool);
    V_WT_.head<3>() = v_W_[tool];
    V_WT_.tail<3>() = w_W_[tool];
  }
}

void ArmRig::MakeVelocity(std::size_t i) const {
  if (!velocity_due_[i]) return;
  velocity_due_[i] = 0;
  const double dt = velocity_dt_s_;
  v_W_[i] = (poses_[i].X_W.translation() - prev_poses_[i].X_W.translation()) / dt;
  w_W_[i] = RotationError(poses_[i].X_W.linear(), prev_poses_[i].X_W.linear()) / dt;
}

void ArmRig::Step(double t, double dt, const Eigen::Isometry3d& X_WF, const PlannerInputs& fb) {
  observer_.Sense(t, X_WF.translation(), X_WF.linear());
  if (ticks_++ % control_every_ == 0) {
    estimate_ = observer_.Estimate(t);
    PlannerInputs& in = inputs_;
    in = fb;
    in.t_s = t;
    in.fixture = estimate_;
    in.X_WT = X_WT_;
    in.fully_closed = gripper_.fully_closed();
    const PlannerCommand cmd = planner_->Tick(in);
    V_cmd_ = cmd.V_WT;
    close_cmd_ = cmd.close_gripper;
    // Tool twist (world) → joint rates, through the Jacobian in the world frame: the damped
    // least squares answer does not depend on the frame both are written in (a rotation of
    // J's rows leaves J Jᵀ's eigenvalues and Jᵀ (J Jᵀ + λ² I)⁻¹ V as they are).
    const double dt_ctrl = control_every_ * dt;
    kin_->JacobianFromFrames(X_WL_, J_, X_WB_);  // X_WL_: the link frames at q_ (UpdatePoses)
    rate_solver_.Solve(J_, V_cmd_, q_, qd_, dt_ctrl, limits_, tuning_, rate_);
    const RateResult& r = rate_;
    qd_ = r.qd;
    // The arm about to hit itself or the floor stops, whatever the law commands, and the
    // capture aborts with the pair named. Checked at the pose the rates start from.
    if (safety_stop_.empty() && !self_pairs_.empty() && AnyPairWithinMargin()) {
      const Clearance c = ClosestCheckedPair();
      safety_stop_ = (c.b == "floor" ? "floor contact imminent: " + c.a
                                     : "self-collision imminent: " + c.a + " and " + c.b) +
                     " " + FormatNumber(c.distance_m, 3) +
                     " m apart (arm.self_collision.margin_m " + FormatNumber(self_margin_m_, 3) +
                     " m)";
      planner_->Stop(t, safety_stop_);
    }
    if (!safety_stop_.empty()) qd_.setZero();
    rate_scale_ = r.scale;
    if (r.near_singular) singular_time_s_ += dt_ctrl;
  }
  q_ += qd_ * dt;
  gripper_.Command(close_cmd_);
  gripper_.Step(dt, fb.pad_force_N);
  prev_poses_.swap(poses_);
  UpdatePoses(dt);
}

void ArmRig::SetConfiguration(const Eigen::VectorXd& q, double opening_m) {
  // The last step's velocities stand through a pose set by hand: work them out before it.
  for (std::size_t i = 0; i < velocity_due_.size(); ++i) MakeVelocity(i);
  q_ = q;
  gripper_.set_opening_m(opening_m);
  UpdatePoses(0.0);
}

Vec3 ArmRig::PointVelocity(int body, const Vec3& p_W) const {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (poses_[i].body != body) continue;
    MakeVelocity(i);
    return v_W_[i] + w_W_[i].cross(p_W - poses_[i].X_W.translation());
  }
  return Vec3::Zero();
}

Eigen::Isometry3d ArmRig::PoseOf(int body) const {
  for (const BodyPose& b : poses_) {
    if (b.body == body) return b.X_W;
  }
  return Eigen::Isometry3d::Identity();
}

}  // namespace zerog
