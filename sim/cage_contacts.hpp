// The contact pipeline (docs/design.md §6): the contacts the cage takes part in, shared by the
// emulated and the ideal trial so that both see the same geometry, the same probe or arm, and
// the same contact law. It computes contacts only; the actors that touch the cage (probe, arm)
// are stepped before it (sim/actors.hpp). Bodies in the contact world: the cage's bounding
// sphere (0), the probe (1), the grasp fixture bolted to the cage (2), and the arm (from
// ArmRig::kBase on: base, links, fingers).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mobility.hpp"
#include "sim/actors.hpp"
#include "sim/arm_rig.hpp"
#include "sim/contact.hpp"
#include "sim/probe.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

// contact.* of summary.json: the episodes' count, peak force, impulse |sum of impulses|,
// rebounds and first start (nulls without a probe or an arm, and but for the count without a
// contact). With a probe or an arm the trial adds the contact's energy: the real cage's, and in
// the emulated trial the virtual body's and the emulator's injection (null before the release).
struct ContactSummary {
  std::optional<std::int64_t> count;
  std::optional<double> peak_force_N, impulse_Ns;
  std::optional<std::int64_t> rebounds;
  std::optional<double> first_s;
  std::optional<double> energy_real_J;  // left out when empty
  bool emulated_energy{false};          // energy_virtual_J and energy_injected_J are written
  std::optional<double> energy_virtual_J, energy_injected_J;
};

template <class A>
void Visit(A& a, ContactSummary& s) {
  a.Field("count", s.count);
  a.Field("peak_force_N", s.peak_force_N);
  a.Field("impulse_Ns", s.impulse_Ns);
  a.Field("rebounds", s.rebounds);
  a.Field("first_s", s.first_s);
  if (s.energy_real_J) a.Field("energy_real_J", s.energy_real_J);
  if (!s.emulated_energy) return;
  a.Field("energy_virtual_J", s.energy_virtual_J);
  a.Field("energy_injected_J", s.energy_injected_J);
}

class CageContacts {
 public:
  static constexpr int kCage = Actors::kCage;
  static constexpr int kProbe = Actors::kProbe;
  static constexpr int kFixture = Actors::kFixture;
  static constexpr int kTargetGroup = 2000;  // the cage and its fixture
  static constexpr int kBarSegments = 8;     // the fixture's bar, for contact (see the constructor)

  // The contact world with the cage, its fixture and the scene's actors (probe or arm).
  explicit CageContacts(const SceneSpec& scene);
  ~CageContacts();

  // The actors: stepped by the trial as a stage of their own before Compute.
  Actors& actors() { return *actors_; }
  const Actors& actors() const { return *actors_; }

  // The wrench on the cage at (p, q) moving with (v, w) (world frame), from the actors' poses
  // of this step: force, and torque about the cage centre. Moves nothing but the target's
  // shapes; then hands the actors what the capture's bookkeeping needs.
  // mobility: how the target answers a wrench about its centre over the step (zero while it is
  // held); the law's dampers are integrated implicitly with it. Asked for only when something
  // touches (the emulated cage's costs a 5×5 solve).
  void Compute(const Vec3& p_W, const Quat& q_WC, const Vec3& v_W, const Vec3& w_W,
               const std::function<Mobility()>& mobility);
  const Vec3& force_W() const { return force_W_; }
  const Vec3& torque_W() const { return torque_W_; }
  bool in_contact() const { return in_contact_; }
  // Both finger pads press on the fixture (the gripper's own pad sensing): the arm holds the
  // cage, and moves it.
  bool gripped() const { return gripped_; }
  // The fixture's pose in the world for the cage at (p, q): where the arm reaches for.
  Eigen::Isometry3d X_WF(const Vec3& p_W, const Quat& q_WC) const {
    return Isometry(p_W, q_WC) * X_CF_;
  }
  // Primitives in the contact world: the cage's sphere, the probe, the fixture's, the arm's.
  int shape_count() const { return world_.shape_count(); }
  bool has_probe() const { return actors_->has_probe(); }
  bool has_arm() const { return actors_->has_arm(); }
  const ArmRig* arm() const { return actors_->arm(); }
  ArmRig* arm() { return actors_->arm(); }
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

  // Episode bookkeeping after each step of dt: contact events (then the actors' phase events).
  void Account(double t_s, double dt_s, std::vector<ContactRecord>& events);

  struct Episode {
    double start_s{0.0}, end_s{-1.0};
    double peak_N{0.0};
    Vec3 impulse_Ns{Vec3::Zero()};
  };
  // The first touch: the strike of a probe or a closing pad, about 30 ms (capture_tumble with
  // the drift across the arm's approach), and what its figures are taken over.
  static constexpr double kTouchWindow_s = 0.05;
  const std::vector<Episode>& episodes() const { return episodes_; }
  // contact.* of the summary (nulls where no contact happened), without the energy figures.
  ContactSummary Summary() const;

 private:
  ContactSpec spec_;
  double dt_s_;
  ContactWorld world_;
  // Made after the target's shapes are in the world, so that shape indices (and with them the
  // narrowphase order) are the cage's and the fixture's first.
  std::unique_ptr<Actors> actors_;
  FrictionAnchors anchors_;
  std::vector<double> share_;  // by shape index: its share of the law (bar segments), else 1
  // Culling: bounding radii of the target (cage and fixture, about the cage centre) and of each
  // arm body (about its origin). While every arm body is clear of the target's sphere, no
  // narrowphase or broadphase work is done at all.
  double target_radius_m_{0.0};
  std::vector<std::pair<int, double>> arm_radii_m_;
  std::int64_t culled_steps_{0};
  Eigen::Isometry3d X_CF_{Eigen::Isometry3d::Identity()};
  Vec3 force_W_{Vec3::Zero()}, torque_W_{Vec3::Zero()};
  bool in_contact_{false}, was_in_contact_{false}, gripped_{false};
  std::vector<Episode> episodes_;
  std::vector<PointForce> points_;
};

}  // namespace zerog
