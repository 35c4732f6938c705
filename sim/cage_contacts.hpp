// The contacts the cage takes part in, shared by the emulated and the ideal trial so that both
// see the same geometry, the same probe and the same contact law. The cage is body 0 (its
// bounding sphere), the probe body 1.
#pragma once

#include <optional>
#include <vector>

#include "sim/contact.hpp"
#include "sim/probe.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene.hpp"

namespace zerog {

class CageContacts {
 public:
  static constexpr int kCage = 0;
  static constexpr int kProbe = 1;

  explicit CageContacts(const SceneSpec& scene);

  // The wrench on the cage at time t for a cage at (p, q) moving with (v, w) (world frame):
  // force, and torque about the cage centre.
  void Compute(double t, const Vec3& p_W, const Quat& q_WC, const Vec3& v_W, const Vec3& w_W);
  const Vec3& force_W() const { return force_W_; }
  const Vec3& torque_W() const { return torque_W_; }
  bool in_contact() const { return in_contact_; }
  const Vec3& probe_p_W() const { return probe_p_; }
  const Vec3& probe_v_W() const { return probe_v_; }
  bool has_probe() const { return probe_.has_value(); }

  // Episode bookkeeping after each step of dt: contact_start / contact_end events.
  void Account(double t_s, double dt_s, std::vector<Json>& events);

  struct Episode {
    double start_s{0.0}, end_s{-1.0};
    double peak_N{0.0};
    Vec3 impulse_Ns{Vec3::Zero()};
  };
  const std::vector<Episode>& episodes() const { return episodes_; }
  // contact.* of the summary (nulls where no contact happened).
  Json Summary() const;

 private:
  ContactSpec spec_;
  ContactWorld world_;
  std::optional<Probe> probe_;
  Vec3 force_W_{Vec3::Zero()}, torque_W_{Vec3::Zero()};
  Vec3 probe_p_{Vec3::Zero()}, probe_v_{Vec3::Zero()};
  bool in_contact_{false}, was_in_contact_{false};
  std::vector<Episode> episodes_;
};

}  // namespace zerog
