// What a frame shows, and how: the state of a trial at one instant (FrameState, filled live
// from a running trial or from a recorded run) and the drawing of it (CaptureView): the lab
// floor, the drone (fuselage, arms, ducts, spinning rotors, the two rings, the cage lattice),
// the grasp fixture, the probe, the arm's links and fingers, and the overlays of
// RenderSpec — contact points with force arrows, the virtual body as a translucent ghost and the
// target it emulates as a translucent box of the target's inertia, the
// trails of the cage and the tool, and a HUD line.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/cage_contacts.hpp"
#include "sim/render/renderer.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial_base.hpp"

namespace zerog::render {

struct FrameState {
  double t_s{0.0};
  bool has_drone{true};    // false: the ideal free body alone
  Vec3 p_W{Vec3::Zero()};  // cage centre = fuselage origin
  Mat3 R_WB{Mat3::Identity()};
  double alpha_rad{0.0}, beta_rad{0.0};
  Quat q_WC{Quat::Identity()};  // cage attitude (= R_WB Ry(α) Rx(β) with a drone)
  Vec3 v_W{Vec3::Zero()};
  std::array<double, 4> rotor_angle_rad{};
  std::optional<Eigen::Isometry3d> ghost_W;  // the virtual free body, where emulated
  std::optional<Eigen::Isometry3d> ideal_W;  // the ideal body, where known (a replay of an
                                             // emulated trial beside its ideal one)
  Eigen::VectorXd arm_q;                     // empty without an arm
  double grip_opening_m{0.0};
  std::optional<Vec3> probe_p_W;
  std::vector<CageContacts::PointForce> contacts;
  std::string phase;                 // capture phase, empty without an arm
  RunMode mode{RunMode::kEmulated};  // emulated or ideal
};

class CaptureView {
 public:
  CaptureView(const SceneSpec& scene, Renderer& renderer);
  ~CaptureView();

  // Names of the cameras this scene offers (built-ins first).
  std::vector<std::string> CameraNames() const;
  // Throws std::invalid_argument for a camera the scene does not have (listing those it has).
  void CheckCamera(const std::string& name) const;

  // Guides drawn on request (`zerog render --scale-bar --axes`): a 0.5 m bar of five 0.1 m
  // segments on the floor under the hover point, with the world axes at its start; the cage's
  // body axes on the cage.
  void SetGuides(bool scale_bar, bool axes) {
    scale_bar_ = scale_bar;
    axes_ = axes;
  }

  // Draws one frame into `rgb` (top-down RGB). Frames must come in time order: the trails are
  // built from them.
  void Render(const FrameState& frame, const std::string& camera, std::vector<std::uint8_t>& rgb);

 private:
  Camera CameraFor(const std::string& name, const FrameState& f) const;
  void DrawDrone(const FrameState& f);
  void DrawCage(const Eigen::Isometry3d& X_WC, const Rgba& lattice, bool with_fixture);
  void DrawArm(const FrameState& f);
  void DrawOverlays(const FrameState& f);
  void DrawGuides(const FrameState& f);
  Eigen::Vector3d HoverPoint() const;

  SceneSpec scene_;
  Renderer& r_;
  CageContacts geometry_;  // shapes and the arm's kinematics (SetConfiguration), never stepped
  RotorSet rotors_;
  struct Part {
    int mesh;
    int body;                        // contact-world body it rides on
    Eigen::Isometry3d X_body_shape;  // its pose on that body
    Rgba rgba;
  };
  std::vector<Part> parts_;  // fixture, probe, arm
  int fuselage_{-1}, boom_{-1}, duct_{-1}, blade_{-1}, disc_{-1}, inner_ring_{-1}, outer_ring_{-1},
      lattice_{-1}, lattice_far_{-1}, marker_{-1}, arrow_{-1}, body_{-1}, unit_box_{-1};
  Camera camera_;  // the frame's camera (Render): how large the cage is on screen
  bool scale_bar_{false}, axes_{false};
  std::deque<std::pair<double, Eigen::Vector3f>> cage_trail_, tool_trail_;
};

}  // namespace zerog::render
