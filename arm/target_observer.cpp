#include "arm/target_observer.hpp"

#include <cmath>

namespace zerog {

TargetObserver::TargetObserver(const ArmSensingSpec& spec, bool noisy, std::uint64_t seed)
    : spec_(spec), noisy_(noisy), rng_(seed, 0xA51) {
  // One sample per 1 / rate_hz: at most latency_s · rate_hz + 1 in flight and window_s · rate_hz
  // + 1 in the window (both at most 1e5 + 1 by the scene's checks); one more for round-off.
  const auto samples = [&](double s) {
    return static_cast<std::size_t>(std::ceil(s * spec_.rate_hz)) + 2;
  };
  pending_.reserve(samples(spec_.latency_s));
  window_.reserve(samples(spec_.window_s));
  r_.reserve(samples(spec_.window_s));
}

void TargetObserver::Sense(double t, const Vec3& p_W, const Mat3& R_WF) {
  // Sample instants on a fixed grid (k / rate); the small epsilon keeps the grid exact in
  // floating point over long runs.
  if (t + 1e-9 >= next_sample_s_) {
    Sample s{t, p_W, Quat(R_WF).normalized()};
    if (noisy_) {
      s.p_W += spec_.position_noise_m * Vec3(rng_.Normal(), rng_.Normal(), rng_.Normal());
      const Vec3 e =
          DegToRad(spec_.attitude_noise_deg) * Vec3(rng_.Normal(), rng_.Normal(), rng_.Normal());
      if (e.norm() > 0.0) s.q_WF = (Quat(Eigen::AngleAxisd(e.norm(), e.normalized())) * s.q_WF);
    }
    pending_.push_back(s);
    next_sample_s_ += 1.0 / spec_.rate_hz;
    if (next_sample_s_ < t) next_sample_s_ = t + 1.0 / spec_.rate_hz;
  }
  const double latency = noisy_ ? spec_.latency_s : 0.0;
  while (!pending_.empty() && pending_.front().t_s + latency <= t + 1e-12) {
    window_.push_back(pending_.front());
    pending_.pop_front();
    fit_due_ = true;
  }
  while (!window_.empty() && window_.front().t_s < window_.back().t_s - spec_.window_s) {
    window_.pop_front();
    fit_due_ = true;
  }
}

void TargetObserver::Refit() const {
  // Linear fits x(τ) = x̄ + ẋ (τ − τ̄) of position and of the rotation vector relative to the
  // newest sample (small over the window).
  const Sample& newest = window_.back();
  const double n = static_cast<double>(window_.size());
  Fit f;
  std::vector<Vec3>& r = r_;
  r.clear();
  for (std::size_t i = 0; i < window_.size(); ++i) {
    const Sample& s = window_[i];
    r.push_back(RotationVectorFromQuat(s.q_WF * newest.q_WF.conjugate()));
    f.tm += s.t_s;
    f.pm += s.p_W;
    f.rm += r.back();
  }
  f.tm /= n;
  f.pm /= n;
  f.rm /= n;
  double stt = 0.0;
  Vec3 stp = Vec3::Zero(), str = Vec3::Zero();
  for (std::size_t i = 0; i < window_.size(); ++i) {
    const double dt = window_[i].t_s - f.tm;
    stt += dt * dt;
    stp += dt * (window_[i].p_W - f.pm);
    str += dt * (r[i] - f.rm);
  }
  if (stt > 1e-12) {
    f.v_W = stp / stt;
    f.w_W = str / stt;
  }
  fit_ = f;
  fit_due_ = false;
}

FixtureEstimate TargetObserver::Estimate(double t) const {
  FixtureEstimate e;
  if (window_.empty()) return e;
  const Sample& newest = window_.back();
  e.age_s = t - newest.t_s;
  e.valid = e.age_s <= spec_.lost_after_s;
  if (fit_due_) Refit();
  const Fit& f = fit_;
  e.v_W = f.v_W;
  e.w_W = f.w_W;
  const double ahead = t - f.tm;
  e.p_W = f.pm + e.v_W * ahead;
  const Vec3 rot = f.rm + e.w_W * ahead;
  const Quat dq =
      rot.norm() > 0.0 ? Quat(Eigen::AngleAxisd(rot.norm(), rot.normalized())) : Quat::Identity();
  e.R_WF = (dq * newest.q_WF).normalized().toRotationMatrix();
  return e;
}

}  // namespace zerog
