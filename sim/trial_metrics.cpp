#include "sim/trial_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace zerog {

namespace {

std::optional<double> MeanOrNull(const std::vector<std::optional<double>>& v) {
  double sum = 0.0;
  int n = 0;
  for (const auto& x : v) {
    if (x) {
      sum += *x;
      ++n;
    }
  }
  // A step that never settled makes the mean meaningless: null, and the list shows which.
  if (n == 0 || n != static_cast<int>(v.size())) return std::nullopt;
  return sum / n;
}

}  // namespace

void TrialMetrics::CloseTrackers(double t_s, std::vector<StepTracker>& trackers,
                                 std::vector<std::optional<double>>& out) {
  for (auto& tr : trackers) {
    if (!tr.open) continue;
    tr.open = false;
    const bool settled = tr.last_outside_s < t_s - 0.5 * dt_s_;
    out.push_back(settled ? std::optional<double>(tr.last_outside_s - tr.t0_s) : std::nullopt);
  }
}

void TrialMetrics::ClosePositionSteps(double t_s, const DroneState& s) {
  for (auto& tr : pos_steps_) {
    if (tr.open) pos_steady_err_.push_back((s.p_W - tr.target).norm());
  }
  CloseTrackers(t_s, pos_steps_, pos_settle_);
}

void TrialMetrics::CloseOpenLoopSegment() {
  if (!segment_) return;
  const OpenLoopSegment& seg = *segment_;
  const std::size_t n = seg.thrust.size();
  if (n >= 10) {
    // Steady thrust: mean over the last fifth of the segment.
    const std::size_t from = n - n / 5;
    const double mean =
        std::accumulate(seg.thrust.begin() + static_cast<long>(from), seg.thrust.end(), 0.0) /
        static_cast<double>(n - from);
    steady_thrust_.push_back(mean);
    steady_throttle_.push_back(seg.throttle);
    // Rise time: first sample at 63.2 % of the way from the speed at the step to the final one.
    const double w1 = seg.omega1.back();
    const double w_start = seg.omega1_start_rad_s;
    double rise = std::nan("");
    if (std::abs(w1 - w_start) > 1e-9) {
      for (std::size_t i = 0; i < n; ++i) {
        if ((seg.omega1[i] - w_start) / (w1 - w_start) >= 0.632) {
          rise = static_cast<double>(i + 1) * dt_s_;
          break;
        }
      }
    }
    rise_63_.push_back(rise);
  }
  segment_.reset();
}

void TrialMetrics::OnModeChange(double t_s, FlightMode from, const DroneState& s) {
  if (from == FlightMode::kAttitude) {
    CloseTrackers(t_s, roll_steps_, roll_settle_);
    CloseTrackers(t_s, pitch_steps_, pitch_settle_);
  }
  if (from == FlightMode::kPosition) ClosePositionSteps(t_s, s);
  if (from == FlightMode::kOpenLoop) CloseOpenLoopSegment();
}

void TrialMetrics::OnPositionStep(double t_s, const Vec3& p_W, const Vec3& previous_W,
                                  const DroneState& s) {
  ClosePositionSteps(t_s, s);
  pos_steps_.push_back({t_s, (p_W - previous_W).norm(), t_s, true, p_W});
}

void TrialMetrics::OnAttitudeStep(int axis, double t_s, double ref_rad, double previous_rad) {
  auto& trackers = axis == 0 ? roll_steps_ : pitch_steps_;
  CloseTrackers(t_s, trackers, axis == 0 ? roll_settle_ : pitch_settle_);
  trackers.push_back({t_s, std::abs(ref_rad - previous_rad), t_s, true});
}

void TrialMetrics::OnThrottle(double t_s, const std::array<double, 4>& th, double omega1_rad_s) {
  CloseOpenLoopSegment();
  segment_ = OpenLoopSegment{t_s, (th[0] + th[1] + th[2] + th[3]) / 4.0, omega1_rad_s, {}, {}};
}

void TrialMetrics::Flag(double t_s, bool now, bool& was, const char* what, const EventSink& event) {
  if (now != was) {
    event(SaturationEvent{t_s, now, what});
    was = now;
  }
}

void TrialMetrics::Update(double t, const DroneState& s, const Euler& attitude,
                          const ControlOutput& u, const References& refs,
                          const std::array<bool, 2>& servo_saturated, bool cage_moving,
                          double omega1_rad_s, double thrust_N, const EventSink& event) {
  const bool closed_loop = refs.mode != FlightMode::kOpenLoop;

  const bool motor_sat = closed_loop && u.mix.saturated();
  motor_sat_steps_ += motor_sat;
  // Airborne: the cage sphere clear of the floor by more than 1 cm.
  const bool airborne = s.p_W.z() > cage_radius_m_ + 0.01;
  motor_sat_airborne_steps_ += motor_sat && airborne;
  Flag(t, motor_sat, motor_sat_, "motor", event);
  const bool servo_sat = servo_saturated[0] || servo_saturated[1];
  servo_sat_steps_ += servo_sat;
  Flag(t, servo_saturated[0], servo_sat_[0], "servo1", event);
  Flag(t, servo_saturated[1], servo_sat_[1], "servo2", event);

  if (segment_) {
    segment_->omega1.push_back(omega1_rad_s);
    segment_->thrust.push_back(thrust_N);
  }

  const Euler& e = attitude;
  if (closed_loop && t >= spec_.from_s) {
    const Euler& r = u.attitude_ref;
    att_err_sum_rad_[0] += std::abs(e.roll_rad - r.roll_rad);
    att_err_sum_rad_[1] += std::abs(e.pitch_rad - r.pitch_rad);
    att_err_sum_rad_[2] += std::abs(WrapAngle(e.yaw_rad - r.yaw_rad));
    ++att_samples_;
    if (cage_moving) {
      move_err_sum_rad_[0] += std::abs(e.roll_rad - r.roll_rad);
      move_err_sum_rad_[1] += std::abs(e.pitch_rad - r.pitch_rad);
      move_err_sum_rad_[2] += std::abs(WrapAngle(e.yaw_rad - r.yaw_rad));
      ++move_samples_;
    }
  }
  const double band = spec_.settle_band;
  if (refs.mode == FlightMode::kPosition) {
    const double err = (s.p_W - refs.p_W).norm();
    if (t >= spec_.from_s) {
      pos_err_sq_sum_ += err * err;
      ++pos_samples_;
    }
    for (auto& tr : pos_steps_) {
      if (tr.open && (s.p_W - tr.target).norm() > band * tr.size) tr.last_outside_s = t;
    }
  }
  if (refs.mode == FlightMode::kAttitude) {
    for (auto& tr : roll_steps_) {
      if (tr.open && std::abs(e.roll_rad - refs.roll_rad) > band * tr.size) tr.last_outside_s = t;
    }
    for (auto& tr : pitch_steps_) {
      if (tr.open && std::abs(e.pitch_rad - refs.pitch_rad) > band * tr.size) tr.last_outside_s = t;
    }
  }
}

void TrialMetrics::Close(double t_s, const DroneState& s, const References& refs) {
  if (refs.mode == FlightMode::kPosition) {
    for (auto& tr : pos_steps_) {
      if (tr.open) pos_steady_err_.push_back((s.p_W - tr.target).norm());
    }
  }
  CloseTrackers(t_s, pos_steps_, pos_settle_);
  CloseTrackers(t_s, roll_steps_, roll_settle_);
  CloseTrackers(t_s, pitch_steps_, pitch_settle_);
  CloseOpenLoopSegment();
}

TrackingSummary TrialMetrics::Tracking() const {
  TrackingSummary tr;
  auto mean_deg = [](const double* sum_rad, std::int64_t n, int i) -> std::optional<double> {
    if (n == 0) return std::nullopt;
    return RadToDeg(sum_rad[i] / static_cast<double>(n));
  };
  tr.roll_err_mean_deg = mean_deg(att_err_sum_rad_, att_samples_, 0);
  tr.pitch_err_mean_deg = mean_deg(att_err_sum_rad_, att_samples_, 1);
  tr.yaw_err_mean_deg = mean_deg(att_err_sum_rad_, att_samples_, 2);
  tr.cage_move_roll_err_mean_deg = mean_deg(move_err_sum_rad_, move_samples_, 0);
  tr.cage_move_pitch_err_mean_deg = mean_deg(move_err_sum_rad_, move_samples_, 1);
  tr.cage_move_yaw_err_mean_deg = mean_deg(move_err_sum_rad_, move_samples_, 2);
  tr.roll_settle_s = MeanOrNull(roll_settle_);
  tr.pitch_settle_s = MeanOrNull(pitch_settle_);
  tr.roll_settle_each_s = roll_settle_;
  tr.pitch_settle_each_s = pitch_settle_;
  if (pos_samples_)
    tr.pos_err_rms_m = std::sqrt(pos_err_sq_sum_ / static_cast<double>(pos_samples_));
  tr.pos_settle_s = MeanOrNull(pos_settle_);
  tr.pos_settle_each_s = pos_settle_;
  if (!pos_steady_err_.empty()) {
    tr.pos_steady_err_m = *std::max_element(pos_steady_err_.begin(), pos_steady_err_.end());
  }
  return tr;
}

ThrustSummary TrialMetrics::Thrust() const {
  ThrustSummary th;
  if (!steady_throttle_.empty()) th.throttle = steady_throttle_;
  if (!steady_thrust_.empty()) th.steady_N = steady_thrust_;
  if (!rise_63_.empty()) {
    th.rise_63_s.emplace();
    for (double r : rise_63_) {
      th.rise_63_s->push_back(std::isnan(r) ? std::nullopt : std::optional<double>(r));
    }
  }
  return th;
}

SaturationSummary TrialMetrics::Saturation() const {
  return {static_cast<double>(motor_sat_steps_) * dt_s_,
          static_cast<double>(motor_sat_airborne_steps_) * dt_s_,
          static_cast<double>(servo_sat_steps_) * dt_s_};
}

}  // namespace zerog
