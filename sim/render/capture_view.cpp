#include "sim/render/capture_view.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace zerog::render {

namespace {

const Rgba kFuselage(0.22, 0.23, 0.25, 1.0);
const Rgba kDuct(0.30, 0.38, 0.50, 1.0);
const Rgba kBlade(0.10, 0.10, 0.10, 1.0);
const Rgba kDisc(0.85, 0.85, 0.85, 0.25);
const Rgba kCarbon(0.08, 0.08, 0.09, 1.0);
const Rgba kResin(0.95, 0.62, 0.20, 1.0);
const Rgba kGhost(0.20, 0.65, 1.00, 0.30);
const Rgba kBody(0.20, 0.65, 1.00, 0.22);
const Rgba kIdealGhost(0.25, 0.85, 0.35, 0.35);
const Rgba kBarDark(0.05, 0.05, 0.05, 1.0);
const Rgba kBarLight(0.97, 0.97, 0.97, 1.0);
const Rgba kAxis[3] = {{0.85, 0.15, 0.15, 1.0}, {0.15, 0.70, 0.20, 1.0}, {0.15, 0.35, 0.90, 1.0}};
const Rgba kFixture(0.75, 0.76, 0.78, 1.0);
const Rgba kProbe(0.80, 0.15, 0.12, 1.0);
const Rgba kLink(0.90, 0.90, 0.88, 1.0);
const Rgba kBase(0.45, 0.47, 0.50, 1.0);
const Rgba kFinger(0.20, 0.22, 0.30, 1.0);
const Rgba kContact(0.90, 0.10, 0.10, 1.0);
const Rgba kArrow(1.00, 0.80, 0.05, 1.0);
const Rgba kCageTrail(0.10, 0.35, 0.85, 0.9);
const Rgba kToolTrail(0.65, 0.10, 0.10, 0.9);

Mesh ShapeMesh(const ContactWorld::ShapeInfo& s) {
  using K = ContactWorld::ShapeInfo::Kind;
  switch (s.kind) {
    case K::kBox:
      return Box(s.size);
    case K::kCylinder:
      return Cylinder(s.size.x(), s.size.y());
    case K::kCapsule:
      return Capsule(s.size.x(), s.size.y());
    case K::kConvex:
      return Polytope(*s.vertices, *s.faces);
    case K::kSphere:
      break;
  }
  return Sphere(s.size.x());
}

// A link's visual element (arm/arm_model.hpp): a mesh as read, or a primitive.
Mesh VisualMesh(const LinkShape& s) {
  switch (s.kind) {
    case LinkShape::Kind::kBox:
      return Box(s.size);
    case LinkShape::Kind::kCylinder:
      return Cylinder(s.size.x(), s.size.y());
    case LinkShape::Kind::kMesh:
      return Triangles(s.mesh->mesh.vertices_M, s.mesh->mesh.triangles);
    case LinkShape::Kind::kSphere:
      break;
  }
  return Sphere(s.size.x());
}

Eigen::Vector3d V(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// Half extents of the uniform box with the target's mass and principal moments (cage axes):
// I_x = m (b² + c²) / 12 and its like give a² = 6 (I_y + I_z − I_x) / m.
Vec3 InertiaBoxHalfExtents(const TargetSpec& t) {
  const auto& I = t.inertia_kg_m2;
  auto half = [&](double a, double b, double c) {
    return 0.5 * std::sqrt(std::max(0.0, 6.0 * (b + c - a) / t.mass_kg));
  };
  return {half(I[0], I[1], I[2]), half(I[1], I[2], I[0]), half(I[2], I[0], I[1])};
}

Eigen::Isometry3d Pose(const Vec3& p, const Mat3& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

}  // namespace

CaptureView::CaptureView(const SceneSpec& scene, Renderer& renderer)
    : scene_(scene),
      r_(renderer),
      geometry_(scene),
      rotors_(scene.drone.rotor, scene.drone.airframe.arm_length_m) {
  const AirframeSpec& a = scene.drone.airframe;
  // Fuselage: a flat body the size of the space inside the inner ring's rotors.
  const double l = a.arm_length_m;
  fuselage_ = r_.AddMesh(Box({0.35 * l, 0.35 * l, 0.12 * l}));
  boom_ = r_.AddMesh(Box({0.5, 0.008, 0.006}));  // scaled along x to each rotor
  duct_ = r_.AddMesh(Tube(a.duct_radius_m + 0.003, a.duct_radius_m, a.duct_height_m, 24));
  blade_ = r_.AddMesh(Box({0.92 * a.duct_radius_m, 0.006, 0.0015}));
  disc_ = r_.AddMesh(Cylinder(0.92 * a.duct_radius_m, 0.001, 20));
  inner_ring_ = r_.AddMesh(Torus(a.inner_ring_radius_m, 0.005, 64, 6));
  outer_ring_ = r_.AddMesh(Torus(a.outer_ring_radius_m, 0.005, 64, 6));
  lattice_ = r_.AddMesh(Lattice(a.cage_radius_m, 0.0025, 6, 4));
  // The lattice for a cage seen small (DrawCage): 32 and 28 segments, 3 sides.
  lattice_far_ = r_.AddMesh(Lattice(a.cage_radius_m, 0.0025, 6, 4, 32, 28, 3));
  marker_ = r_.AddMesh(Sphere(1.0, 12, 8));
  arrow_ = r_.AddMesh(Arrow(0.06, 0.16, 0.3));
  body_ = r_.AddMesh(Box(InertiaBoxHalfExtents(scene.target)));
  unit_box_ = r_.AddMesh(Box(Vec3::Constant(0.5)));

  const ArmRig* arm = geometry_.arm();
  // Arm links with <visual> elements are drawn by them, the others by their collision shapes;
  // render.arm_collision_shapes draws every link by its collision shapes (hulls as the contact
  // world holds them). Per arm body from ArmRig::kBase: how many of its first shapes (the URDF's
  // collision shapes, added before the palm) are not drawn.
  std::vector<std::size_t> skip;
  if (arm && !scene.render.arm_collision_shapes) {
    const ArmModel& m = arm->kinematics().model();
    skip.push_back(m.base_visuals.empty() ? 0 : m.base_shapes.size());
    for (std::size_t i = 0; i < m.link_visuals.size(); ++i) {
      skip.push_back(m.link_visuals[i].empty() ? 0 : m.link_shapes[i].size());
    }
    auto add = [&](const std::vector<LinkShape>& visuals, int body) {
      for (const LinkShape& v : visuals) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = v.q_L.toRotationMatrix();
        X.translation() = v.p_L;
        parts_.push_back(
            {r_.AddMesh(VisualMesh(v)), body, X, body == ArmRig::kBase ? kBase : kLink});
      }
    };
    add(m.base_visuals, ArmRig::kBase);
    for (std::size_t i = 0; i < m.link_visuals.size(); ++i) {
      add(m.link_visuals[i], ArmRig::kFirstLink + static_cast<int>(i));
    }
  }
  for (const ContactWorld::ShapeInfo& s : geometry_.world().Shapes()) {
    const int k = s.body - ArmRig::kBase;
    if (arm && k >= 0 && k < static_cast<int>(skip.size()) && skip[k] > 0) {
      --skip[k];
      continue;  // drawn by its visual elements, above
    }
    if (s.body == CageContacts::kCage) continue;  // drawn as the lattice
    Rgba c = kLink;
    if (s.body == CageContacts::kFixture) c = kFixture;
    if (s.body == CageContacts::kProbe) c = kProbe;
    if (arm && s.body == ArmRig::kBase) c = kBase;
    if (arm && (s.body == arm->finger_body(0) || s.body == arm->finger_body(1))) {
      continue;  // the pads are contact boxes at the finger's edges: drawn whole below
    }
    parts_.push_back({r_.AddMesh(ShapeMesh(s)), s.body, s.X_body_shape, c});
  }
  if (arm) {
    const int finger = r_.AddMesh(Box(arm->gripper().FingerHalfExtents()));
    for (int k = 0; k < 2; ++k) {
      parts_.push_back({finger, arm->finger_body(k), Eigen::Isometry3d::Identity(), kFinger});
    }
  }
}

CaptureView::~CaptureView() = default;

std::vector<std::string> CaptureView::CameraNames() const {
  std::vector<std::string> names = {"overview", "follow"};
  if (geometry_.has_arm()) names.push_back("gripper");
  for (const CameraSpec& c : scene_.render.cameras) names.push_back(c.name);
  return names;
}

void CaptureView::CheckCamera(const std::string& name) const {
  std::string all;
  for (const std::string& n : CameraNames()) {
    if (n == name) return;
    all += (all.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("no camera '" + name + "' in this scene (it has: " + all + ")");
}

Camera CaptureView::CameraFor(const std::string& name, const FrameState& f) const {
  Camera c;
  for (const CameraSpec& s : scene_.render.cameras) {
    if (s.name == name) {
      c.eye_W = V(s.position_m);
      c.target_W = V(s.look_at_m);
      c.fov_y_deg = s.fov_deg;
      return c;
    }
  }
  const double r = scene_.drone.airframe.cage_radius_m;
  if (name == "follow") {
    c.target_W = f.p_W;
    c.eye_W = f.p_W + Eigen::Vector3d(0.6, -1.05, 0.4) * (r / 0.18);
    c.fov_y_deg = 40.0;
    return c;
  }
  if (name == "gripper" && geometry_.has_arm()) {
    // Beside the fingers, out along their width x_T and a little behind the pads, looking at the
    // grasp point: the pads close left and right across the picture (y_T), the approach z_T up.
    const ArmRig& arm = *geometry_.arm();
    const Eigen::Isometry3d& X = arm.X_WT();
    const double depth = arm.gripper().grasp_depth_m();
    c.eye_W = X * Eigen::Vector3d(0.28, 0.0, depth - 0.10);
    c.target_W = X * Eigen::Vector3d(0.0, 0.0, depth + 0.02);
    c.up_W = X.linear() * Eigen::Vector3d::UnitZ();
    c.fov_y_deg = 50.0;
    return c;
  }
  // Overview: frames where the cage hovers and, with an arm, the arm's base, from the side,
  // slightly above.
  const Eigen::Vector3d centre = HoverPoint();
  c.fov_y_deg = 40.0;
  const double tan_y = std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0);
  if (geometry_.has_arm()) {
    // The drone and the arm: looked at across the line from the hover point to the arm's base
    // (so the two are left and right in the picture), from slightly above, as close as fits
    // both with a margin of a few cage radii for the arm's elbow and the drone's drift.
    const Eigen::Vector3d base = V(scene_.arm.base_position_m);
    const Eigen::Vector3d d = base - centre;
    Eigen::Vector3d side(-d.y(), d.x(), 0.0);
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitY();
    side.normalize();
    if (side.y() > 0.0) side = -side;  // from the -y side, as without an arm
    const double tan_x = tan_y * r_.width() / std::max(1, r_.height());
    const double half_w = 0.5 * d.head<2>().norm() + 2.5 * r;
    const double half_h = 0.5 * std::abs(d.z()) + 2.5 * r;
    c.target_W = centre + 0.5 * d;
    c.eye_W = c.target_W + std::max(half_w / tan_x, half_h / tan_y) *
                               (side + 0.3 * Eigen::Vector3d::UnitZ()).normalized();
    return c;
  }
  const double dist = 0.55 * 4.0 * r / tan_y;
  c.target_W = centre;
  c.eye_W = centre + dist * Eigen::Vector3d(0.45, -0.85, 0.30).normalized();
  return c;
}

// Where the cage hovers: its initial position, else the script's first position setpoint.
Eigen::Vector3d CaptureView::HoverPoint() const {
  if (scene_.drone.initial_position_m) return V(*scene_.drone.initial_position_m);
  for (const ScriptEntry& e : scene_.script) {
    if (e.position_m) return V(*e.position_m);
  }
  return {0.0, 0.0, scene_.drone.airframe.cage_radius_m};
}

void CaptureView::DrawGuides(const FrameState& f) {
  const double r = scene_.drone.airframe.cage_radius_m;
  const Eigen::Vector3d h = HoverPoint();
  const Eigen::Vector3d start(h.x() - 0.25, h.y(), 0.004);  // on the floor under the hover point
  auto arrow = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double len, int k) {
    const Mat3 R = Quat::FromTwoVectors(Vec3::UnitZ(), dir).toRotationMatrix();
    r_.Draw(arrow_, Pose(p, R), kAxis[k], {0.02 + 0.05 * len, 0.02 + 0.05 * len, len}, false);
  };
  if (scale_bar_) {
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d c = start + Eigen::Vector3d(0.1 * i + 0.05, 0.0, 0.0);
      r_.Draw(unit_box_, Pose(c, Mat3::Identity()), i % 2 ? kBarLight : kBarDark,
              {0.1, 0.02, 0.008}, false);
    }
  }
  if (axes_) {
    for (int k = 0; k < 3; ++k) arrow(start, Vec3::Unit(k), 0.2, k);
    const Mat3 R_WC = f.q_WC.toRotationMatrix();
    for (int k = 0; k < 3; ++k) arrow(f.p_W, R_WC.col(k), 1.4 * r, k);
  }
}

void CaptureView::DrawDrone(const FrameState& f) {
  const AirframeSpec& a = scene_.drone.airframe;
  const Eigen::Isometry3d X_WB = Pose(f.p_W, f.R_WB);
  r_.Draw(fuselage_, X_WB, kFuselage);
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = rotors_.position_B(i);
    const double yaw = std::atan2(p.y(), p.x());
    Eigen::Isometry3d X_boom = Eigen::Isometry3d::Identity();
    X_boom.linear() = RotZ(yaw);
    X_boom.translation() = 0.5 * Vec3(p.x(), p.y(), 0.0);
    r_.Draw(boom_, X_WB * X_boom, kFuselage, {p.head<2>().norm(), 1.0, 1.0});
    r_.Draw(duct_, X_WB * Pose(p, Mat3::Identity()), kDuct);
    const Eigen::Isometry3d X_blade =
        X_WB * Pose(p + Vec3(0, 0, 0.25 * a.duct_height_m), RotZ(f.rotor_angle_rad[i]));
    r_.Draw(blade_, X_blade, kBlade);
    r_.Draw(disc_, X_blade, kDisc);  // the blur of the spinning blades
  }
  const Mat3 R_WI = f.R_WB * RotY(f.alpha_rad);
  r_.Draw(inner_ring_, Pose(f.p_W, R_WI), kCarbon);
  r_.Draw(outer_ring_, Pose(f.p_W, R_WI * RotX(f.beta_rad)), kCarbon);
}

void CaptureView::DrawArm(const FrameState&) {
  const ArmRig* arm = geometry_.arm();
  for (const ArmRig::BodyPose& b : arm->body_poses()) {
    for (const Part& p : parts_) {
      if (p.body == b.body) r_.Draw(p.mesh, b.X_W * p.X_body_shape, p.rgba);
    }
  }
}

// The lattice is the picture's densest mesh (drawn for the cage and for each ghost, and as a
// shadow), so a cage seen small gets a coarser one. Below kFarRadiusPx of cage radius on screen
// the 5 mm wire (1/36 of the 0.18 m radius) is under 1.8 px wide, too thin to show whether it
// has 3 or 4 sides, and the chords of 32 and 28 segments stay within 0.31 and 0.38 px of their
// circles (a corner shows from about a pixel). The overview of capture_tumble at 640×480 sees
// the cage about 52 px in radius; the follow and gripper cameras see it larger.
void CaptureView::DrawCage(const Eigen::Isometry3d& X_WC, const Rgba& lattice, bool with_fixture) {
  constexpr double kFarRadiusPx = 64.0;
  const double r = scene_.drone.airframe.cage_radius_m;
  const double distance_m = (X_WC.translation() - camera_.eye_W).norm();
  const double tan_y = std::tan(0.5 * camera_.fov_y_deg * std::numbers::pi / 180.0);
  const double radius_px = 0.5 * r_.height() * r / std::max(distance_m * tan_y, 1e-9);
  r_.Draw(radius_px < kFarRadiusPx ? lattice_far_ : lattice_, X_WC, lattice);
  if (!with_fixture) return;
  for (const Part& p : parts_) {
    if (p.body == CageContacts::kFixture) r_.Draw(p.mesh, X_WC * p.X_body_shape, p.rgba);
  }
}

void CaptureView::DrawOverlays(const FrameState& f) {
  const RenderSpec& s = scene_.render;
  if (s.contacts) {
    for (const CageContacts::PointForce& c : f.contacts) {
      const double mark = 0.006;
      r_.Draw(marker_, Pose(c.point_W, Mat3::Identity()), kContact, Vec3::Constant(mark), false);
      const double n = c.force_on_cage_W.norm();
      if (n <= 1e-6) continue;
      const Vec3 dir = c.force_on_cage_W / n;
      const Mat3 R = Quat::FromTwoVectors(Vec3::UnitZ(), dir).toRotationMatrix();
      const double len = std::max(0.01, n * s.force_scale_m_N);
      const double width = std::min(0.03, 0.2 * len + 0.01);
      r_.Draw(arrow_, Pose(c.point_W, R), kArrow, {width, width, len}, false);
    }
  }
  if (s.trails) {
    auto line = [&](const std::deque<std::pair<double, Eigen::Vector3f>>& trail, const Rgba& c) {
      std::vector<Eigen::Vector3f> pts;
      for (const auto& [t, p] : trail) pts.push_back(p);
      r_.Line(pts, c);
    };
    line(cage_trail_, kCageTrail);
    line(tool_trail_, kToolTrail);
  }
  if (s.hud) {
    char text[256];
    double force = 0.0;
    Vec3 total = Vec3::Zero();
    for (const auto& c : f.contacts) total += c.force_on_cage_W;
    force = total.norm();
    std::snprintf(text, sizeof text, "t %6.2f s  %s%s|F| %5.2f N  |v| %5.1f mm/s", f.t_s,
                  f.phase.c_str(), f.phase.empty() ? "" : "  ", force, 1000.0 * f.v_W.norm());
    const int pad = r_.font().line_height() / 3;
    r_.Panel(0, 0, r_.width(), r_.font().line_height() + 2 * pad, {0.0f, 0.0f, 0.0f, 0.55f});
    r_.Text(pad, pad + r_.font().ascender(), text, {1.0f, 1.0f, 1.0f, 1.0f});
    const std::string name =
        (scene_.name.empty() ? "scene" : scene_.name) + " (" + RunModeName(f.mode) + ")";
    const int w = r_.font().TextWidth(name);
    // The scene's name where the figures leave room for it.
    if (r_.font().TextWidth(text) + w + 4 * pad <= r_.width()) {
      r_.Text(r_.width() - w - pad, pad + r_.font().ascender(), name, {0.8f, 0.85f, 1.0f, 1.0f});
    }
  }
}

void CaptureView::Render(const FrameState& f, const std::string& camera,
                         std::vector<std::uint8_t>& rgb) {
  ArmRig* arm = geometry_.arm();
  if (arm && f.arm_q.size() == arm->q().size()) arm->SetConfiguration(f.arm_q, f.grip_opening_m);
  // Trails: the last trail_s seconds of frames.
  const double keep = scene_.render.trail_s;
  cage_trail_.emplace_back(f.t_s, f.p_W.cast<float>());
  if (arm) tool_trail_.emplace_back(f.t_s, arm->X_WT().translation().cast<float>());
  for (auto* trail : {&cage_trail_, &tool_trail_}) {
    while (!trail->empty() && trail->front().first < f.t_s - keep) trail->pop_front();
  }

  camera_ = CameraFor(camera, f);
  r_.Begin(camera_);
  const Eigen::Isometry3d X_WC = Isometry(f.p_W, f.q_WC);
  if (f.has_drone) DrawDrone(f);
  DrawCage(X_WC, kResin, true);
  // The body being emulated: the box with the target's inertia, translucent, where the virtual
  // free body is (emulated) or on the cage, which is the free body (ideal); the virtual body's
  // cage as a ghost beside it.
  if (scene_.render.ghost) {
    if (f.ghost_W) DrawCage(*f.ghost_W, kGhost, false);
    if (f.ghost_W) r_.Draw(body_, *f.ghost_W, kBody, Vec3::Ones(), false);
    if (!f.has_drone) r_.Draw(body_, X_WC, kBody, Vec3::Ones(), false);
    if (f.ideal_W) DrawCage(*f.ideal_W, kIdealGhost, false);
  }
  if (f.probe_p_W) {
    for (const Part& p : parts_) {
      if (p.body == CageContacts::kProbe)
        r_.Draw(p.mesh, Pose(*f.probe_p_W, Mat3::Identity()) * p.X_body_shape, p.rgba);
    }
  }
  if (arm) DrawArm(f);
  if (scale_bar_ || axes_) DrawGuides(f);
  DrawOverlays(f);
  r_.Finish(rgb);
}

}  // namespace zerog::render
