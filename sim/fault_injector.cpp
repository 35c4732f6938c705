#include "sim/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace zerog {

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults,
                             const FaultRecoverySpec& recovery, double dt_s)
    : recovery_(recovery), dt_s_(dt_s) {
  for (const FaultSpec& f : faults) {
    FaultRun r;
    r.spec = f;
    r.end_s = f.duration_s ? *f.t_s + *f.duration_s : std::numeric_limits<double>::infinity();
    faults_.push_back(r);
  }
}

void FaultInjector::Apply(double t, const DroneState& s, const Vec3& phantom_v_W, Sensors& sensors,
                          ForceTorqueSensor& ft, const EventSink& event) {
  bool changed = false;
  for (FaultRun& f : faults_) {
    if (!f.started && *f.spec.t_s <= t + 0.5 * dt_s_) {
      f.started = f.active = changed = true;
      f.phantom_v0_W = phantom_v_W;
      FaultEvent e = EventOf(t, FaultEventType::kStart, f.spec);
      e.duration_s = f.spec.duration_s;
      e.thrust_fraction = f.spec.thrust_fraction;
      if (f.spec.type == FaultType::kServoStall) {
        const int j = *f.spec.servo - 1;
        const bool limp = f.spec.mode == StallMode::kLimp;
        e.mode = limp ? StallMode::kLimp : StallMode::kHold;
        if (!limp) {
          servo_hold_rad_[static_cast<std::size_t>(j)] = j == 0 ? s.alpha_rad : s.beta_rad;
          e.hold_deg = RadToDeg(*servo_hold_rad_[static_cast<std::size_t>(j)]);
        }
      }
      e.force_N = f.spec.force_N;
      e.torque_Nm = f.spec.torque_Nm;
      event(e);
    }
    if (f.active && f.end_s <= t + 0.5 * dt_s_) {
      f.active = false;
      f.ended = changed = true;
      if (f.spec.type == FaultType::kServoStall) {
        // The servo is released unless another stall of it that holds is still on.
        bool held = false;
        for (const FaultRun& g : faults_) {
          held |= &g != &f && g.active && g.spec.type == FaultType::kServoStall &&
                  g.spec.servo == f.spec.servo && g.spec.mode != StallMode::kLimp;
        }
        if (!held) servo_hold_rad_[static_cast<std::size_t>(*f.spec.servo - 1)].reset();
      }
      event(EventOf(t, FaultEventType::kEnd, f.spec));
    }
  }
  if (!changed) return;
  // The combined effect of the faults active now.
  rotor_gain_.fill(1.0);
  servo_limp_.fill(false);
  std::array<SensorFault, 5> sensor{};
  Vec3 bias_f = Vec3::Zero(), bias_t = Vec3::Zero();
  for (const FaultRun& f : faults_) {
    if (!f.active) continue;
    const FaultSpec& x = f.spec;
    switch (*x.type) {
      case FaultType::kRotorLoss:
        rotor_gain_[static_cast<std::size_t>(*x.rotor - 1)] *= *x.thrust_fraction;
        break;
      case FaultType::kRotorFailure:
        rotor_gain_[static_cast<std::size_t>(*x.rotor - 1)] = 0.0;
        break;
      case FaultType::kServoStall:
        if (x.mode == StallMode::kLimp) servo_limp_[static_cast<std::size_t>(*x.servo - 1)] = true;
        break;
      case FaultType::kSensorDropout:
        sensor[static_cast<std::size_t>(*x.sensor)] = SensorFault::kDropout;  // wins over freeze
        break;
      case FaultType::kSensorFreeze: {
        SensorFault& c = sensor[static_cast<std::size_t>(*x.sensor)];
        if (c == SensorFault::kNone) c = SensorFault::kFreeze;
        break;
      }
      case FaultType::kFtBias:
        if (x.force_N) bias_f += Vec3((*x.force_N)[0], (*x.force_N)[1], (*x.force_N)[2]);
        if (x.torque_Nm) bias_t += Vec3((*x.torque_Nm)[0], (*x.torque_Nm)[1], (*x.torque_Nm)[2]);
        break;
    }
  }
  for (std::size_t c = 0; c < 4; ++c) sensors.SetFault(static_cast<SensorChannel>(c), sensor[c]);
  ft.SetHeld(sensor[static_cast<std::size_t>(SensorChannel::kForceTorque)] != SensorFault::kNone);
  ft.SetFaultBias(bias_f, bias_t);
}

void FaultInjector::Track(double t, const DroneState& s, const References& refs,
                          const Vec3& phantom_v_W, const EventSink& event) {
  const FaultRecoverySpec& rc = recovery_;
  const bool has_ref = refs.mode == FlightMode::kPosition || refs.mode == FlightMode::kEmulate;
  const double pos_err = (s.p_W - refs.p_W).norm();
  for (FaultRun& f : faults_) {
    if (!f.started) continue;
    // Peak and final figures run from the fault to the end of the trial.
    if (has_ref) {
      f.peak_pos_err_m = std::max(f.peak_pos_err_m, pos_err);
      f.last_pos_err_m = pos_err;
    }
    double servo_err_deg = 0.0;
    if (f.spec.type == FaultType::kServoStall) {
      const int j = *f.spec.servo - 1;
      servo_err_deg = RadToDeg(std::abs((j == 0 ? s.alpha_rad : s.beta_rad) -
                                        refs.servo_rad[static_cast<std::size_t>(j)]));
      f.peak_servo_err_deg = std::max(f.peak_servo_err_deg, servo_err_deg);
      f.last_servo_err_deg = servo_err_deg;
    }
    if (f.recovered_s) continue;
    if (f.active && std::isfinite(f.end_s)) continue;  // recovery counts once it is over
    if (!has_ref) {
      f.within_since_s.reset();
      continue;
    }
    f.assessed = true;
    const double phantom = (phantom_v_W - f.phantom_v0_W).norm();
    const bool within = pos_err <= rc.pos_err_m && servo_err_deg <= rc.servo_err_deg &&
                        (f.spec.type != FaultType::kFtBias || phantom <= rc.phantom_dv_m_s);
    if (!within) {
      f.within_since_s.reset();
      continue;
    }
    if (!f.within_since_s) f.within_since_s = t;
    if (t - *f.within_since_s >= rc.hold_s - 0.5 * dt_s_) {
      f.recovered_s = *f.within_since_s;
      FaultEvent e = EventOf(t, FaultEventType::kRecovered, f.spec);
      e.within_s = f.recovered_s;
      event(e);
    }
  }
}

std::string FaultInjector::AfterLatest() const {
  const FaultRun* last = nullptr;
  for (const FaultRun& f : faults_) {
    if (f.started && (!last || *f.spec.t_s >= *last->spec.t_s)) last = &f;
  }
  if (!last) return std::string();
  std::ostringstream os;
  os << " after " << last->spec.TypeName() << " " << last->spec.Target()
     << " at t = " << *last->spec.t_s << " s";
  return os.str();
}

std::optional<std::string> FaultInjector::Unrecovered(bool has_virtual,
                                                      const Vec3& phantom_v_W) const {
  for (const FaultRun& f : faults_) {
    if (!f.started || !f.assessed || f.recovered_s) continue;
    const FaultRecoverySpec& rc = recovery_;
    std::ostringstream os;
    os << f.spec.TypeName() << " " << f.spec.Target() << " at t = " << *f.spec.t_s
       << " s not recovered (position error " << f.last_pos_err_m << " m at the end, peak "
       << f.peak_pos_err_m << " m";
    if (f.spec.type == FaultType::kServoStall) {
      os << "; joint error " << f.last_servo_err_deg << " deg";
    }
    if (f.spec.type == FaultType::kFtBias && has_virtual) {
      os << "; phantom velocity " << (phantom_v_W - f.phantom_v0_W).norm() << " m/s";
    }
    os << "; recovered means within " << rc.pos_err_m << " m";
    if (f.spec.type == FaultType::kServoStall) os << " and " << rc.servo_err_deg << " deg";
    if (f.spec.type == FaultType::kFtBias && has_virtual) {
      os << " and " << rc.phantom_dv_m_s << " m/s of phantom velocity";
    }
    os << " for " << rc.hold_s << " s)";
    return os.str();
  }
  return std::nullopt;
}

// What followed a fault, in one word: how the trial ended matters more than the fault's own
// figure.
std::string FaultInjector::Followed(const FaultRun& f, Outcome ended) {
  if (!f.started) return "not reached";
  if (ended == Outcome::kDiverged) return "diverged";
  if (ended == Outcome::kCrashed) return "crashed";
  if (f.recovered_s) return "recovered";
  if (ended == Outcome::kAborted) return "aborted";
  if (!f.assessed) return "not assessed";
  return "not recovered";
}

std::vector<FaultSummary> FaultInjector::Summary(Outcome ended, bool has_virtual,
                                                 const Vec3& phantom_v_W) const {
  std::vector<FaultSummary> list;
  for (const FaultRun& f : faults_) {
    const FaultSpec& x = f.spec;
    FaultSummary j;
    j.type = *x.type;
    j.target = x.Target();
    j.t_s = *x.t_s;
    j.duration_s = x.duration_s;
    j.thrust_fraction = x.thrust_fraction;
    if (x.type == FaultType::kServoStall) j.mode = x.mode.value_or(StallMode::kHold);
    j.force_N = x.force_N;
    j.torque_Nm = x.torque_Nm;
    j.took_effect = f.started;
    const bool assessed = f.started && f.assessed;
    if (assessed) {
      j.peak_pos_err_m = f.peak_pos_err_m;
      j.final_pos_err_m = f.last_pos_err_m;
      j.recovered = f.recovered_s.has_value();
    }
    if (x.type == FaultType::kServoStall && f.started) j.peak_servo_err_deg = f.peak_servo_err_deg;
    if (x.type == FaultType::kFtBias && f.started && has_virtual) {
      j.phantom_dv_m_s = (phantom_v_W - f.phantom_v0_W).norm();
    }
    j.recovered_s = f.recovered_s;
    j.outcome = Followed(f, ended);
    list.push_back(j);
  }
  return list;
}

}  // namespace zerog
