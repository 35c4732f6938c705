#include "sim/script_runner.hpp"

#include <cmath>

namespace zerog {

double MinJerk(double s) { return s * s * s * (10.0 + s * (-15.0 + 6.0 * s)); }

double ServoMove::At(double t) const {
  if (duration_s <= 0.0 || t >= t0_s + duration_s) return t >= t0_s ? to_rad : from_rad;
  if (t <= t0_s) return from_rad;
  const double s = (t - t0_s) / duration_s;
  return from_rad + (to_rad - from_rad) * MinJerk(s);
}

void PositionMove::At(double t, Vec3& p, Vec3& v, Vec3& a) const {
  if (t < t0_s || duration_s <= 0.0) {
    p = t < t0_s ? from_W : to_W;
    v = t < t0_s ? Vec3::Zero() : v_to_W;
    a.setZero();
    return;
  }
  const double T = duration_s;
  if (t >= t0_s + T) {
    p = to_W + v_to_W * (t - t0_s - T);
    v = v_to_W;
    a.setZero();
    return;
  }
  // p(s) = Σ c_k s^k, s = (t − t0)/T, from the boundary states (end acceleration zero).
  const Vec3 D = to_W - from_W - v_from_W * T - 0.5 * a_from_W * T * T;
  const Vec3 V = (v_to_W - v_from_W - a_from_W * T) * T;
  const Vec3 A = -a_from_W * T * T;
  const Vec3 c2 = 0.5 * a_from_W * T * T;
  const Vec3 c3 = 10.0 * D - 4.0 * V + 0.5 * A;
  const Vec3 c4 = -15.0 * D + 7.0 * V - A;
  const Vec3 c5 = 6.0 * D - 3.0 * V + 0.5 * A;
  const Vec3 c1 = v_from_W * T;
  const double s = (t - t0_s) / T;
  p = from_W + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  v = (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / T;
  a = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (T * T);
}

ScriptRunner::ScriptRunner(const std::vector<ScriptEntry>& script, const TargetSpec& target,
                           const DroneSpec& drone, const EmulationSpec& emulation, double dt_s,
                           const Vec3& p0_W)
    : script_(script),
      target_(target),
      dt_s_(dt_s),
      position_move_{p0_W, p0_W, 0.0, 0.0},
      allocator_(drone.servo1, drone.servo2, DegToRad(emulation.lock_threshold_deg)),
      align_s_(emulation.align_s) {
  for (const ScriptEntry& e : script) {
    if (e.mode == FlightMode::kEmulate) {
      release_s_ = e.t_s;
      break;
    }
  }
}

bool ScriptRunner::Due(double t) const {
  if (AlignDue(t)) return true;
  return next_ < script_.size() && script_[next_].t_s <= t + 0.5 * dt_s_;
}

bool ScriptRunner::Align(double t, double release_s, const References& refs) {
  aligned_ = true;
  // The servo and yaw commands that give the cage the target's attitude with the vehicle level
  // (it hovers level before the release), from the commands in force (the nearby branch).
  const auto& a = target_.attitude_deg;
  const Mat3 R_WC = RotationFromEuler({DegToRad(a[0]), DegToRad(a[1]), DegToRad(a[2])});
  Allocation from;
  from.yaw_rad = refs.yaw_rad;
  from.alpha_rad = servo_moves_[0].At(t);
  from.beta_rad = servo_moves_[1].At(t);
  const Allocation to = allocator_.Solve(R_WC, 0.0, 0.0, from);
  const double duration = std::max(0.0, release_s - t);
  // Only what must move moves: a target released at the attitude in force changes nothing
  // (differences below a microradian are the allocator's round-off, not a move).
  constexpr double kTiny_rad = 1e-6;
  bool moves = false;
  for (std::size_t j = 0; j < 2; ++j) {
    const double a0 = j == 0 ? from.alpha_rad : from.beta_rad;
    const double a1 = j == 0 ? to.alpha_rad : to.beta_rad;
    if (std::abs(a1 - a0) > kTiny_rad) {
      servo_moves_[j] = {a0, a1, t, duration};
      moves = true;
    }
  }
  // The vehicle arrives at the target's initial position with its initial velocity at the
  // release, from the position reference in force (a run-up for a drifting target): the
  // virtual body then starts where and as the cage is, instead of a step the position loop
  // takes seconds to absorb.
  Vec3 p, v, acc;
  position_move_.At(t, p, v, acc);
  const FreeBodyState x0 = FreeBody::FromSpec(target_).state();
  constexpr double kTiny_m = 1e-9;
  if ((x0.p_W - p).norm() > kTiny_m || (x0.v_W - v).norm() > kTiny_m || acc.norm() > kTiny_m) {
    position_move_ = {p, x0.p_W, t, duration, v, acc, x0.v_W};
    moves = true;
  }
  const double dyaw = WrapAngle(to.yaw_rad - from.yaw_rad);
  if (std::abs(dyaw) > kTiny_rad) {
    yaw_move_ = ServoMove{from.yaw_rad, from.yaw_rad + dyaw, t, duration};
    moves = true;
  }
  return moves;
}

void ScriptRunner::Apply(double t, const DroneState& s, double omega1_rad_s, References& refs,
                         TrialMetrics& metrics, ZeroGEmulator& emulator, const EventSink& event) {
  if (AlignDue(t)) {
    if (Align(t, *release_s_, refs)) {
      event(AlignEvent{t, target_.attitude_deg, *release_s_});
    }
  }
  while (next_ < script_.size() && script_[next_].t_s <= t + 0.5 * dt_s_) {
    const ScriptEntry& e = script_[next_++];
    ScriptEvent ev{t, e.label, false, std::nullopt};

    if (e.mode && *e.mode != refs.mode) {
      metrics.OnModeChange(t, refs.mode, s);
      if (*e.mode == FlightMode::kAttitude) refs.thrust_N.reset();
      if (*e.mode == FlightMode::kEmulate) {
        yaw_move_.reset();  // the allocator takes the yaw from here
        emulator.Release(t, target_, refs);
        ev.release = true;
      }
      refs.mode = *e.mode;
      ev.mode = refs.mode;
    }
    if (e.position_m) {
      const Vec3 p((*e.position_m)[0], (*e.position_m)[1], (*e.position_m)[2]);
      if (refs.mode == FlightMode::kPosition && (p - position_move_.to_W).norm() > 1e-9) {
        metrics.OnPositionStep(t, p, position_move_.to_W, s);
      }
      position_move_ = {refs.p_W, p, t, e.position_move_s};
    }
    if (e.yaw_deg) {
      refs.yaw_rad = DegToRad(*e.yaw_deg);
      yaw_move_.reset();  // a scripted yaw wins over the alignment
    }
    auto attitude_step = [&](int axis, const std::optional<double>& deg, double& ref) {
      if (!deg) return;
      const double r = DegToRad(*deg);
      if (refs.mode == FlightMode::kAttitude && std::abs(r - ref) > 1e-9) {
        metrics.OnAttitudeStep(axis, t, r, ref);
      }
      ref = r;
    };
    attitude_step(0, e.roll_deg, refs.roll_rad);
    attitude_step(1, e.pitch_deg, refs.pitch_rad);
    if (e.thrust_N) refs.thrust_N = *e.thrust_N;
    if (e.throttle) {
      refs.throttle = *e.throttle;
      if (refs.mode == FlightMode::kOpenLoop) metrics.OnThrottle(t, *e.throttle, omega1_rad_s);
    }
    const std::optional<double>* servo_cmd[2] = {&e.servo1_deg, &e.servo2_deg};
    for (std::size_t j = 0; j < 2; ++j) {
      if (*servo_cmd[j]) {
        servo_moves_[j] = {servo_moves_[j].At(t), DegToRad(**servo_cmd[j]), t, e.servo_move_s};
      }
    }
    event(ev);
  }
}

void ScriptRunner::Moves(double t, References& refs) const {
  for (std::size_t j = 0; j < 2; ++j) refs.servo_rad[j] = servo_moves_[j].At(t);
  if (yaw_move_) refs.yaw_rad = yaw_move_->At(t);
  position_move_.At(t, refs.p_W, refs.v_W, refs.a_W);
}

bool ScriptRunner::CageMoving(double t) const {
  bool moving = false;
  for (const ServoMove& m : servo_moves_) {
    moving |= m.to_rad != m.from_rad && t >= m.t0_s && t <= m.t0_s + m.duration_s + 0.5;
  }
  return moving;
}

}  // namespace zerog
