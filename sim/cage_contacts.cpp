#include "sim/cage_contacts.hpp"

#include <algorithm>

namespace zerog {

CageContacts::CageContacts(const SceneSpec& scene) : spec_(scene.contact) {
  world_.AddSphere(kCage, scene.drone.airframe.cage_radius_m);
  if (scene.probe.enabled) {
    probe_.emplace(scene.probe);
    world_.AddSphere(kProbe, scene.probe.radius_m);
  }
}

void CageContacts::Compute(double t, const Vec3& p, const Quat& q, const Vec3& v, const Vec3& w) {
  force_W_.setZero();
  torque_W_.setZero();
  in_contact_ = false;
  if (!probe_) return;
  probe_->At(t, probe_p_, probe_v_);
  world_.SetBodyPose(kCage, p, q);
  world_.SetBodyPose(kProbe, probe_p_, Quat::Identity());
  for (const ContactPoint& c : world_.Collide()) {
    // Body a is the cage (id 0), b the probe: the law gives the force on the probe.
    const Vec3 r = c.point_W - p;
    const Vec3 v_cage_point = v + w.cross(r);
    const ContactForce f = ContactLaw(spec_, c, v_cage_point, probe_v_);
    const Vec3 on_cage = -f.force_on_b_W;
    force_W_ += on_cage;
    torque_W_ += r.cross(on_cage);
    in_contact_ = in_contact_ || f.normal_N > 0.0;
  }
}

void CageContacts::Account(double t, double dt, std::vector<Json>& events) {
  if (in_contact_ && !was_in_contact_) {
    episodes_.push_back({t - dt, -1.0, 0.0, Vec3::Zero()});
    events.push_back({{"t_s", t - dt}, {"type", "contact_start"}, {"with", "probe"}});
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
                      {"with", "probe"},
                      {"duration_s", e.end_s - e.start_s},
                      {"peak_force_N", e.peak_N},
                      {"impulse_Ns", e.impulse_Ns.norm()}});
  }
  was_in_contact_ = in_contact_;
}

Json CageContacts::Summary() const {
  Json j;
  if (!probe_) {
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
  // Separate contacts after the first one (the probe never closes on the cage).
  j["rebounds"] = any ? Json(episodes_.size() - 1) : Json(nullptr);
  j["first_s"] = any ? Json(episodes_.front().start_s) : Json(nullptr);
  return j;
}

}  // namespace zerog
