#include "sim/arm_rig.hpp"

#include <cmath>
#include <fstream>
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
  query_.SetBodyPose(0, X_WT.translation(), Quat(X_WT.linear()));
  query_.SetBodyPose(1, X_WF.translation(), Quat(X_WF.linear()));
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
  AddShapes(world, kBase, m.base_shapes);
  world.SetGroup(kBase, kGroup);
  for (int i = 0; i < segments; ++i) {
    AddShapes(world, kFirstLink + i, m.link_shapes[i]);
    world.SetGroup(kFirstLink + i, kGroup);
  }
  // The palm rides on the tool frame (the last segment), the fingers are bodies of their own.
  world.AddBox(kFirstLink + segments - 1, gripper_.PalmHalfExtents(), gripper_.PalmCentre_T());
  for (int k = 0; k < 2; ++k) {
    finger_[k] = kFirstLink + segments + k;
    // Each finger's pad is two boxes at its edges along the bar: two contact points per pad,
    // as far apart as the pad is wide, so the grip resists rotation about the closing axis as a
    // pad of finite area does (one point per pad would leave a hinge there).
    const Vec3 full = gripper_.FingerHalfExtents();
    const Vec3 half(0.25 * full.x(), full.y(), full.z());
    for (double side : {-1.0, 1.0}) {
      world.AddBox(finger_[k], half, Vec3(side * (full.x() - half.x()), 0, 0));
    }
    world.SetGroup(finger_[k], kGroup);
  }
  n_bodies_ = segments + 2;
  v_W_.assign(n_bodies_ + 1, Vec3::Zero());
  w_W_.assign(n_bodies_ + 1, Vec3::Zero());

  const Eigen::Isometry3d X_WS = X_WB_ * Translation(m.shoulder_B);
  law_context_ = {scene.arm, TargetOf(scene), X_WS.translation(), m.reach_m,
                  scene.arm.gripper.palm_depth_m + 0.5 * scene.arm.gripper.finger_length_m};
  planner_ = MakeCaptureLaw(law_context_);
  UpdatePoses(0.0);
  prev_poses_ = poses_;
}

ArmRig::~ArmRig() = default;

void ArmRig::UpdatePoses(double dt) {
  kin_->LinkFrames(q_, X_BL_);
  poses_.clear();
  poses_.push_back({kBase, X_WB_});
  for (std::size_t i = 0; i < X_BL_.size(); ++i) {
    poses_.push_back({kFirstLink + static_cast<int>(i), X_WB_ * X_BL_[i]});
  }
  X_WT_ = poses_.back().X_W;
  for (int k = 0; k < 2; ++k) {
    poses_.push_back({finger_[k], X_WT_ * Translation(gripper_.FingerCentre_T(k))});
  }
  for (const BodyPose& b : poses_) {
    world_->SetBodyPose(b.body, b.X_W.translation(), Quat(b.X_W.linear()));
  }
  if (dt > 0.0 && prev_poses_.size() == poses_.size()) {
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      v_W_[i] = (poses_[i].X_W.translation() - prev_poses_[i].X_W.translation()) / dt;
      w_W_[i] = RotationError(poses_[i].X_W.linear(), prev_poses_[i].X_W.linear()) / dt;
    }
    const std::size_t tool = X_BL_.size();  // index of the last segment in poses_
    V_WT_.head<3>() = v_W_[tool];
    V_WT_.tail<3>() = w_W_[tool];
  }
}

void ArmRig::Step(double t, double dt, const Eigen::Isometry3d& X_WF, const PlannerInputs& fb) {
  observer_.Sense(t, X_WF.translation(), X_WF.linear());
  if (ticks_++ % control_every_ == 0) {
    estimate_ = observer_.Estimate(t);
    PlannerInputs in = fb;
    in.t_s = t;
    in.fixture = estimate_;
    in.X_WT = X_WT_;
    in.fully_closed = gripper_.fully_closed();
    const PlannerCommand cmd = planner_->Tick(in);
    V_cmd_ = cmd.V_WT;
    close_cmd_ = cmd.close_gripper;
    // Tool twist (world) → base frame → joint rates.
    Vec6 V_B;
    V_B.head<3>() = X_WB_.linear().transpose() * V_cmd_.head<3>();
    V_B.tail<3>() = X_WB_.linear().transpose() * V_cmd_.tail<3>();
    const double dt_ctrl = control_every_ * dt;
    const RateResult r =
        ResolvedRate(kin_->JacobianAt(q_), V_B, q_, qd_, dt_ctrl, limits_, tuning_);
    qd_ = r.qd;
    sigma_min_ = r.min_singular_value;
    rate_scale_ = r.scale;
    if (sigma_min_ < tuning_.singular_value_threshold) singular_time_s_ += dt_ctrl;
  }
  q_ += qd_ * dt;
  gripper_.Command(close_cmd_);
  gripper_.Step(dt, fb.pad_force_N);
  prev_poses_.swap(poses_);
  UpdatePoses(dt);
}

void ArmRig::SetConfiguration(const Eigen::VectorXd& q, double opening_m) {
  q_ = q;
  gripper_.set_opening_m(opening_m);
  UpdatePoses(0.0);
}

Vec3 ArmRig::PointVelocity(int body, const Vec3& p_W) const {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (poses_[i].body == body) return v_W_[i] + w_W_[i].cross(p_W - poses_[i].X_W.translation());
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
