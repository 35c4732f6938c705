#include "robot/zero_g_emulator.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

ZeroGEmulator::ZeroGEmulator(const EmulationSpec& spec, const ServoSpec& servo1,
                             const ServoSpec& servo2, const VehicleLimits& limits, double dt_s)
    : spec_(spec),
      limits_(limits),
      dt_s_(dt_s),
      allocator_(servo1, servo2, DegToRad(spec.lock_threshold_deg)),
      level_frame_(AttitudeAllocator::TiltFrame(0.0, 0.0)),
      servo_kp_{servo1.kp_Nm_rad, servo2.kp_Nm_rad},
      servo_kd_{servo1.kd_Nm_s_rad, servo2.kd_Nm_s_rad} {}

void ZeroGEmulator::Release(double t_s, const TargetSpec& target, const References& refs) {
  release_s_ = t_s;
  // The allocator starts from the commands in force, so its first solution is the nearby branch.
  virtual_ = FreeBody::FromSpec(target);
  alloc_ = {};
  alloc_.yaw_rad = refs.yaw_rad;
  alloc_.alpha_rad = refs.servo_rad[0];
  alloc_.beta_rad = refs.servo_rad[1];
  level_alloc_ = alloc_;
  prev_servo_ref_ = refs.servo_rad;
  prev_yaw_ref_ = refs.yaw_rad;
  servo_ff_rad_ = {0.0, 0.0};
}

void ZeroGEmulator::SetReferences(const Vec3& force_C, const Vec3& torque_C, const Euler& tilt,
                                  bool held, References& refs) {
  const FreeBodyState& vb = virtual_->state();
  refs.p_W = vb.p_W;
  refs.v_W = vb.v_W;
  // The contact already pushes the real vehicle (it is a free-flying mass, not a stiff
  // robot): the rotors must supply only what the contact does not, m_v a_v − F = (m − m_v)/m_v F
  // per unit vehicle mass. Feeding a_v whole would count the contact twice.
  refs.a_W = virtual_->a_W() - virtual_->state().q_WC * force_C / limits_.vehicle_mass_kg;
  if (spec_.wrench_lag_compensation) {
    const double tau = limits_.wrench_lag_s;
    const Vec3 a_W = virtual_->a_W();
    refs.p_W += tau * (vb.v_W + 0.5 * tau * a_W);
    refs.v_W += tau * a_W;
  }
  const Mat3 R_WC = vb.q_WC.toRotationMatrix();
  alloc_ = allocator_.Solve(R_WC, tilt.roll_rad, tilt.pitch_rad, alloc_);
  refs.yaw_rad = alloc_.yaw_rad;
  // The reference's rate over the last step (half a step late, 0.5 ms), from the level
  // solution, bounded by the vehicle's yaw rate so that a branch change of the allocator is not
  // fed forward as a spike.
  const double level_yaw_before = level_alloc_.yaw_rad;
  // Only its yaw is read (and its angles, as the next solve's start): no residual.
  level_alloc_ = allocator_.Solve(R_WC, level_frame_, level_alloc_, false);
  const double max_yaw_rate = DegToRad(limits_.yaw_rate_deg_s);
  refs.yaw_rate_rad_s = std::clamp(WrapAngle(level_alloc_.yaw_rad - level_yaw_before) / dt_s_,
                                   -max_yaw_rate, max_yaw_rate);
  refs.servo_rad = {alloc_.alpha_rad, alloc_.beta_rad};
  if (spec_.servo_torque_feedforward) AddServoTorqueFeedforward(torque_C, held, refs);
}

void ZeroGEmulator::AddServoTorqueFeedforward(const Vec3& torque_C, bool held, References& refs) {
  // The virtual body's angular acceleration under the sensed torque (Euler's equations, cage
  // frame), and the torque each servo must add to the contact's for the joint it drives to turn
  // with it: J_j a_j·α − a_j·τ, a_j the joint's axis in the cage frame (R_WC = R_WB Ry(α) Rx(β):
  // servo 2 turns the cage about x_C, servo 1 the inner ring and cage about y_I, which is
  // (0, cos β, −sin β) in the cage frame), J_j what that joint turns about it.
  const FreeBodyState& vb = virtual_->state();
  const Vec3& J = virtual_->inertia_kg_m2();
  const Vec3 alpha_C = (torque_C - vb.w_C.cross(J.cwiseProduct(vb.w_C))).cwiseQuotient(J);
  const Vec3& Jc = limits_.cage_inertia_kg_m2;
  const double cb = std::cos(alloc_.beta_rad), sb = std::sin(alloc_.beta_rad);
  const Vec3 a1(0.0, cb, -sb);
  const double J1 = limits_.inner_ring_inertia_y_kg_m2 + a1.dot(Jc.cwiseProduct(a1));
  double torque_Nm[2] = {J1 * a1.dot(alpha_C) - a1.dot(torque_C),
                         Jc.x() * alpha_C.x() - torque_C.x()};
  // Held by a gripper, the cage goes where the arm takes it. Holding it back against the arm
  // would close a loop through the grasp whose gain is 1 − J_j/J (0.65 on the default target):
  // the grip's torques came out about 3× larger and the cage up to 15 mm off its virtual body
  // (capture_tumble drifting across the approach). Nothing is asked then, and the offset fades
  // out through the loop without a torque. (The trial says `held` from the end of the pads'
  // strike on: without the feedforward through that strike the cage, lighter than the target,
  // turned away from the closing pads 2.5-3 times as fast as its virtual body, and capture_panda's
  // peak force came out 0.34 short of the ideal's; with it, 0.28.)
  if (held) torque_Nm[0] = torque_Nm[1] = 0.0;
  // A position servo gives torque only through its loop, kp e + kd ė (the setpoint's rate over
  // the step): the offset o on the command that makes kp o + kd (o − o_prev)/dt the torque
  // asked, exactly, is o = (T + kd/dt o_prev) / (kp + kd/dt).
  for (int j = 0; j < 2; ++j) {
    const double kd_dt = servo_kd_[j] / dt_s_;
    servo_ff_rad_[j] = (torque_Nm[j] + kd_dt * servo_ff_rad_[j]) / (servo_kp_[j] + kd_dt);
    refs.servo_rad[j] += servo_ff_rad_[j];
  }
}

void ZeroGEmulator::AddRealWork(const Vec3& force_W, const Vec3& torque_W, const Vec3& v_W,
                                const Vec3& w_cage_W) {
  energy_real_J_ += (force_W.dot(v_W) + torque_W.dot(w_cage_W)) * dt_s_;
}

void ZeroGEmulator::Admittance(const Vec3& force_C, const Vec3& torque_C, bool no_contact,
                               bool track_phantom) {
  const FreeBodyState& vb = virtual_->state();
  // The sensor frame is the real cage's; the virtual body's stands in for it (the two agree to
  // the tracking error, cage.att_err_rms_deg).
  const Vec3 F_W = vb.q_WC * force_C;
  const Vec3 tau_C = torque_C;
  const double into_virtual = (F_W.dot(vb.v_W) + tau_C.dot(vb.w_C)) * dt_s_;
  energy_virtual_J_ += into_virtual;
  // Passivity observer: energy the virtual body received beyond the work the contact did on the
  // real cage (energy_real_J_, from the contact model: the testbed knows the true wrench, a lab
  // rig would estimate it at the sensor port). Delay and filtering of the sensed force make it
  // positive over an impact: the emulator then creates energy.
  observer_J_ = energy_virtual_J_ - energy_real_J_ - dissipated_J_;
  created_J_ = std::max(created_J_, energy_virtual_J_ - energy_real_J_);
  // Passivity controller: a damping wrench on the virtual body, F = −α v and τ = −α ℓ² ω (ℓ the
  // cage radius, so one α in N·s/m damps both), just large enough to take out what the
  // observer says was created, α ≤ max_passivity_damping_Ns_m.
  Vec3 F_pc = Vec3::Zero(), tau_pc = Vec3::Zero();
  const double l2 = limits_.cage_radius_m * limits_.cage_radius_m;
  const double v2 = vb.v_W.squaredNorm() + l2 * vb.w_C.squaredNorm();
  if (spec_.passivity_control && observer_J_ > 0.0 && v2 > 1e-12) {
    const double alpha = std::min(spec_.max_passivity_damping_Ns_m, observer_J_ / (v2 * dt_s_));
    F_pc = -alpha * vb.v_W;
    tau_pc = -alpha * l2 * vb.w_C;
    observer_J_ -= alpha * v2 * dt_s_;
    dissipated_J_ += alpha * v2 * dt_s_;
  }
  // What the sensor pushes the virtual body with while nothing touches the cage (a bias).
  if (track_phantom && no_contact) phantom_v_W_ += F_W * dt_s_ / virtual_->mass_kg();
  virtual_->Step(dt_s_, F_W + F_pc, tau_C + tau_pc);
}

void ZeroGEmulator::Track(double t_s, const Vec3& cage_p_W, const Mat3& R_WC,
                          const References& refs, bool rotors_saturated, double metrics_from_s) {
  const FreeBodyState& vb = virtual_->state();
  const double pos_err = (cage_p_W - vb.p_W).norm();
  const double att_err = Eigen::AngleAxisd(R_WC.transpose() * vb.q_WC.toRotationMatrix()).angle();
  pos_err_m_ = pos_err;
  att_err_rad_ = att_err;
  if (t_s >= metrics_from_s) {
    cage_pos_sq_sum_ += pos_err * pos_err;
    cage_att_sq_sum_ += att_err * att_err;
    ++cage_samples_;
  }

  // What the reference asks of the vehicle, against what it has.
  const double lock_deg = spec_.lock_threshold_deg;
  const double residual_deg = RadToDeg(alloc_.residual_rad);
  Envelope(t_s, "gimbal lock", alloc_.near_lock, residual_deg, lock_deg, "deg");
  Envelope(t_s, "servo range", !alloc_.within_limits, residual_deg, 0.0, "deg");
  Envelope(t_s, "unreachable under tilt", alloc_.unreachable, residual_deg, 0.0, "deg");
  const char* rate_name[2] = {"servo1 rate", "servo2 rate"};
  for (int j = 0; j < 2; ++j) {
    const double rate = std::abs(refs.servo_rad[j] - prev_servo_ref_[j]) / dt_s_;
    const double limit = limits_.servo_speed_rad_s[j];
    Envelope(t_s, rate_name[j], rate > limit, rate, limit, "rad/s");
  }
  const double yaw_rate = RadToDeg(std::abs(WrapAngle(refs.yaw_rad - prev_yaw_ref_))) / dt_s_;
  const double max_yaw = limits_.yaw_rate_deg_s;
  Envelope(t_s, "yaw rate", yaw_rate > max_yaw, yaw_rate, max_yaw, "deg/s");
  // Rotor saturation counts once it lasts: a few milliseconds of clipping on a noise peak is
  // not a reference the vehicle cannot follow.
  rotor_sat_run_s_ = rotors_saturated ? rotor_sat_run_s_ + dt_s_ : 0.0;
  const double sustained_s = 0.05;
  Envelope(t_s, "rotor saturation", rotor_sat_run_s_ > sustained_s, rotor_sat_run_s_, sustained_s,
           "s");
  prev_servo_ref_ = refs.servo_rad;
  prev_yaw_ref_ = refs.yaw_rad;
}

void ZeroGEmulator::Envelope(double t_s, const char* what, bool now, double value, double limit,
                             const char* unit) {
  EnvelopeViolation* v = nullptr;
  for (auto& x : violations_) {
    if (x.what == what) v = &x;
  }
  if (!now && (!v || !v->active)) return;
  if (!v) {
    violations_.push_back({what, unit, t_s, 0.0, 0.0, limit, false});
    v = &violations_.back();
  }
  if (now) {
    if (!v->active) changes_.push_back({t_s, true, what, unit, value, limit});
    v->active = true;
    v->duration_s += dt_s_;
    v->worst = std::max(v->worst, value);
  } else {
    v->active = false;
    changes_.push_back({t_s, false, what, unit, value, limit});
  }
}

std::vector<EnvelopeChange> ZeroGEmulator::TakeEnvelopeChanges() {
  std::vector<EnvelopeChange> out;
  out.swap(changes_);
  return out;
}

const EnvelopeViolation* ZeroGEmulator::active_violation() const {
  for (const auto& x : violations_) {
    if (x.active) return &x;
  }
  return nullptr;
}

std::optional<double> ZeroGEmulator::cage_pos_err_rms_m() const {
  if (cage_samples_ == 0) return std::nullopt;
  return std::sqrt(cage_pos_sq_sum_ / static_cast<double>(cage_samples_));
}

std::optional<double> ZeroGEmulator::cage_att_err_rms_deg() const {
  if (cage_samples_ == 0) return std::nullopt;
  return RadToDeg(std::sqrt(cage_att_sq_sum_ / static_cast<double>(cage_samples_)));
}

}  // namespace zerog
