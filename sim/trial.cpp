#include "sim/trial.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace zerog {

namespace {

// Unit quaternion of R with the sign chosen closest to `prev` (a continuous logged signal).
Quat ContinuousQuat(const Mat3& R, const Quat& prev) {
  Quat q(R);
  q.normalize();
  if (q.coeffs().dot(prev.coeffs()) < 0.0) q.coeffs() *= -1.0;
  return q;
}

VehicleLimits LimitsOf(const SceneSpec& scene, const DroneBody& drone,
                       const ForceTorqueSensor& ft) {
  VehicleLimits l;
  l.servo_speed_rad_s[0] = scene.drone.servo1.no_load_speed_rad_s;
  l.servo_speed_rad_s[1] = scene.drone.servo2.no_load_speed_rad_s;
  l.yaw_rate_deg_s = scene.control.attitude.max_rate_deg_s;
  l.cage_radius_m = scene.drone.airframe.cage_radius_m;
  l.vehicle_mass_kg = drone.total_mass_kg();
  // The admittance runs the step after the physics: one step more than the sensor's own lag.
  l.wrench_lag_s = scene.physics.dt_s + ft.lag_s();
  const MassSplit& split = drone.mass_split();
  l.inner_ring_inertia_y_kg_m2 = split.inner_inertia_kg_m2.y();
  l.cage_inertia_kg_m2 = split.cage_inertia_kg_m2;
  return l;
}

}  // namespace

Trial::Trial(const SceneSpec& scene, const std::optional<std::filesystem::path>& out_dir)
    : TrialBase(scene, RunMode::kEmulated, out_dir),
      world_(std::make_unique<World>(scene.physics)),
      drone_(std::make_unique<DroneBody>(scene.drone, world_->bullet())),
      rotors_(scene.drone.rotor, scene.drone.airframe.arm_length_m),
      servos_{Servo(scene.drone.servo1, 0.0), Servo(scene.drone.servo2, 0.0)},
      sensors_(std::make_unique<Sensors>(scene.sensors, scene.seed, scene.physics.dt_s,
                                         scene.physics.gravity_m_s2)),
      controller_(std::make_unique<FlightController>(
          scene.control, scene.drone, rotors_, scene.physics.dt_s, scene.physics.gravity_m_s2)),
      ft_(scene.sensors.force_torque, scene.sensors.enabled, scene.seed, scene.physics.dt_s),
      emulator_(scene.emulation, scene.drone.servo1, scene.drone.servo2,
                LimitsOf(scene, *drone_, ft_), scene.physics.dt_s),
      metrics_(scene.metrics, scene.drone.airframe.cage_radius_m, scene.physics.dt_s),
      faults_(scene.faults, scene.fault_recovery, scene.physics.dt_s),
      fidelity_(scene.fidelity),
      omega_decay_(rotors_.OmegaDecay(dt_s_)) {
  sink_ = Sink();
  virtual_log_.reserve(cage_log().capacity());  // no allocation in the steps
  // Motors armed at idle (δ = 0 gives Ω_m, eq. 10).
  omega_.fill(rotors_.omega_idle_rad_s());
  const DroneState s0 = drone_->State();
  refs_.p_W = s0.p_W;
  script_ = std::make_unique<ScriptRunner>(scene_.script, scene_.target, scene_.drone,
                                           scene_.emulation, dt_s_, s0.p_W);
  refs_.yaw_rad = DegToRad(scene.drone.initial_yaw_deg);
  prev_v_W_ = s0.v_W;
  sensors_->Update(0, s0, Vec3::Zero());
  const RingFrames f0(s0);
  after_ = s0;
  after_frames_ = f0;
  energy0_J_ = MechanicalEnergy_J(s0, f0);
  ApplyScriptAndFaults(0.0);
  Log(s0, f0);
}

Trial::~Trial() = default;

double Trial::total_thrust_N() const {
  double f = 0.0;
  for (int i = 0; i < 4; ++i) f += rotors_.Thrust(omega_[i]) * faults_.rotor_gain(i);
  return f;
}

bool Trial::Step() {
  if (!status_.ok() || step_ >= total_steps_) return false;
  const double t = time_s();
  ApplyScriptAndFaults(t);  // 1
  SetReferences(t);         // 2
  const ControlOutput& u = flight_law_
                               ? flight_law_->Tick(step_, refs_, sensors_->measured())
                               : controller_->Tick(step_, refs_, sensors_->measured());  // 3
  const DroneState s = drone_->State();
  const RingFrames f = FramesOf(s);
  StepActorsAndContact(t, s, f);  // 4
  ApplyActuators(s, u);           // 5
  world_->Step();                 // 6
  ++step_;
  SenseAndAdmit(s, f);  // 7
  const DroneState s1 = drone_->State();
  const RingFrames f1(s1);
  after_ = s1;
  after_frames_ = f1;
  if (!Guard(s, f, s1, f1)) {  // 8
    Log(s1, f1);
    return false;
  }
  AfterStep(s1, f1);  // 9
  const bool aborted = status_.outcome == Outcome::kAborted;
  if (step_ % log_every_ == 0 || aborted) Log(s1, f1);  // 10
  return !aborted && step_ < total_steps_;
}

RingFrames Trial::FramesOf(const DroneState& s) const {
  // Bit for bit the state the last step ended in (nothing moved the multibody since): its
  // frames are the ones that step built. A bitwise comparison, not ==, so that a NaN or a
  // signed zero is the same state only as itself.
  static_assert(sizeof(DroneState) == 25 * sizeof(double), "DroneState: doubles only");
  if (after_frames_ && std::memcmp(&s, &after_, sizeof(DroneState)) == 0) return *after_frames_;
  return RingFrames(s);
}

void Trial::ApplyScriptAndFaults(double t) {
  const EventSink& sink = sink_;
  if (script_->Due(t)) {
    script_->Apply(t, drone_->State(), omega_[0], refs_, metrics_, emulator_, sink);
  }
  if (!faults_.empty()) {
    faults_.Apply(t, drone_->State(), emulator_.phantom_v_W(), *sensors_, ft_, sink);
  }
}

void Trial::SetReferences(double t) {
  if (emulating()) {
    // Held once the pads' strike is over: the first touch of a closing grasp is an impact like
    // any other, which the cage must answer with the target's inertia (the servo torque
    // feedforward); only the grasp that follows is left to the arm.
    const bool held = contacts_.gripped() && !contacts_.episodes().empty() &&
                      t - contacts_.episodes().back().start_s >= CageContacts::kTouchWindow_s;
    emulator_.SetReferences(ft_.force_C(), ft_.torque_C(), sensors_->measured().attitude, held,
                            refs_);
  } else {
    script_->Moves(t, refs_);
  }
}

void Trial::StepActorsAndContact(double t, const DroneState& s, const RingFrames& f) {
  const Quat q_WC(f.R_WC);
  Actors& actors = contacts_.actors();
  const EnvelopeViolation* active = emulator_.active_violation();
  actors.SetEnvelope(active == nullptr,
                     active ? std::string_view(active->what) : std::string_view());
  if (shadow_ != nullptr) shadow_->Push({s.p_W, q_WC, s.v_W, f.w_cage_W});
  actors.Step(t, dt_s_, contacts_.X_WF(s.p_W, q_WC));
  contacts_.Compute(s.p_W, q_WC, s.v_W, f.w_cage_W, [this, &s] { return drone_->CageMobility(s); });
  if (shadow_ != nullptr && contacts_.in_contact()) shadow_->Close(true);
  applied_force_W_ = contacts_.force_W();
  applied_torque_W_ = contacts_.torque_W();
}

void Trial::ApplyActuators(const DroneState& s, const ControlOutput& u) {
  if (contacts_.in_contact()) drone_->AddCageWrench_W(applied_force_W_, applied_torque_W_);
  for (int i = 0; i < 4; ++i) {
    // A damaged or failed rotor keeps its gain of its thrust and of its drag torque (both
    // scale with the blade's lift); its speed Ω is the motor's, as the controller commands it.
    const double gain = faults_.rotor_gain(i);
    const Vec3 f_B(0, 0, rotors_.Thrust(omega_[i]) * gain);
    const Vec3 tau_B(0, 0, -rotors_.spin(i) * rotors_.DragTorque(omega_[i]) * gain);
    // What DroneBody::AddForceAtPoint_B and AddTorque_B apply, from the state's R_WB (the
    // multibody's attitude, unchanged since the state was read) instead of one rebuilt per
    // call; the arms are kept for the step's input power.
    rotor_force_W_[i] = s.R_WB * f_B;
    rotor_torque_W_[i] = s.R_WB * tau_B;
    rotor_arm_W_[i] = s.R_WB * rotors_.position_B(i);
    drone_->AddBaseForce_W(rotor_force_W_[i]);
    drone_->AddBaseTorque_W(rotor_arm_W_[i].cross(rotor_force_W_[i]));
    drone_->AddBaseTorque_W(rotor_torque_W_[i]);
  }
  // A stalled servo holds the angle it stalled at, whatever the command; a limp one gives none.
  const double cmd1 = faults_.servo_hold_rad(0) ? *faults_.servo_hold_rad(0) : refs_.servo_rad[0];
  const double cmd2 = faults_.servo_hold_rad(1) ? *faults_.servo_hold_rad(1) : refs_.servo_rad[1];
  servo_torque_[0] = servos_[0].Update(cmd1, s.alpha_rad, s.alpha_rate_rad_s, dt_s_);
  servo_torque_[1] = servos_[1].Update(cmd2, s.beta_rad, s.beta_rate_rad_s, dt_s_);
  for (int j = 0; j < 2; ++j) {
    if (faults_.servo_limp(j)) servo_torque_[j] = 0.0;
  }
  drone_->AddServoTorques(servo_torque_[0], servo_torque_[1]);
  for (int i = 0; i < 4; ++i) {
    omega_[i] = rotors_.StepOmegaWithDecay(omega_[i], u.throttle[i], omega_decay_);
  }
}

void Trial::SenseAndAdmit(const DroneState& s, const RingFrames& f) {
  const Mat3& R_WC = f.R_WC;
  emulator_.AddRealWork(applied_force_W_, applied_torque_W_, s.v_W, f.w_cage_W);
  ft_.SetInContact(contacts_.in_contact());
  ft_.Update(step_, R_WC.transpose() * applied_force_W_, R_WC.transpose() * applied_torque_W_);
  AccountContacts();
  if (emulating()) {
    const bool no_contact = applied_force_W_.isZero(0.0) && applied_torque_W_.isZero(0.0);
    emulator_.Admittance(ft_.force_C(), ft_.torque_C(), no_contact, !faults_.empty());
  }
}

bool Trial::Guard(const DroneState& before, const RingFrames& f_before, const DroneState& after,
                  const RingFrames& f_after) {
  CheckDivergence(before, f_before, after, f_after);
  if (!diverged()) CheckCrash(after, before.v_W);
  return !diverged() && !crashed();
}

void Trial::AfterStep(const DroneState& s1, const RingFrames& f1) {
  const EventSink& sink = sink_;
  const Vec3 accel_W = (s1.v_W - prev_v_W_) / dt_s_;
  prev_v_W_ = s1.v_W;
  const Euler attitude = EulerFromRotation(s1.R_WB);  // for the sensors and the metrics
  sensors_->SetHeld(contacts_.gripped());
  sensors_->Update(step_, s1, attitude, accel_W);
  if (!faults_.empty()) faults_.Track(time_s(), s1, refs_, emulator_.phantom_v_W(), sink);
  metrics_.Update(time_s(), s1, attitude, control(), refs_,
                  {servos_[0].flags().any(), servos_[1].flags().any()},
                  script_->CageMoving(time_s()), omega_[0],
                  metrics_.sampling_thrust() ? total_thrust_N() : 0.0, sink);
  if (emulating()) {
    emulator_.Track(time_s(), s1.p_W, f1.R_WC, refs_, control().mix.saturated(),
                    scene_.metrics.from_s);
    if (contacts_.in_contact()) {
      const FreeBodyState& vb = emulator_.virtual_body()->state();
      const Vec3 lag_W = f1.w_cage_W - vb.q_WC * vb.w_C;
      const double lag = lag_W.norm();
      contact_rate_lag_max_rad_s_ = std::max(contact_rate_lag_max_rad_s_.value_or(0.0), lag);
      const double since_touch_s = time_s() - contacts_.episodes().front().start_s;
      if (since_touch_s <= CageContacts::kTouchWindow_s + 1e-9) {
        touch_rate_lag_max_rad_s_ = std::max(touch_rate_lag_max_rad_s_.value_or(0.0), lag);
        // Servo 1 turns about the body's y, servo 2 about the inner ring's x: what is left
        // about their common normal is the body's own rotation.
        const Vec3 n_W = s1.R_WB.col(1).cross(f1.R_WI.col(0)).normalized();
        touch_body_lag_max_rad_s_ =
            std::max(touch_body_lag_max_rad_s_.value_or(0.0), std::abs(lag_W.dot(n_W)));
      }
    }
    EnvelopeEvents();
    const double from_s =
        std::max(emulator_.release_s() + scene_.fidelity.settle_s, scene_.metrics.from_s);
    fidelity_.Sample(time_s(), dt_s_, from_s, emulator_.pos_err_m(), emulator_.att_err_rad(),
                     !contacts_.episodes().empty(), emulator_.energy_injected_J(),
                     control().mix.saturated(), sink);
  }
}

void Trial::EnvelopeEvents() {
  for (const EnvelopeChange& c : emulator_.TakeEnvelopeChanges()) Record(c);
}

double Trial::MechanicalEnergy_J(const DroneState& s, const RingFrames& f) const {
  return drone_->KineticEnergy_J(s, f) +
         drone_->total_mass_kg() * scene_.physics.gravity_m_s2 * s.p_W.z();
}

std::array<double, 3> Trial::InputPower_W(const DroneState& x, const RingFrames& f,
                                          const std::array<Vec3, 4>& arm_W) const {
  double rotors = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 v_point = x.v_W + x.w_W.cross(arm_W[i]);
    rotors += std::max(0.0, rotor_force_W_[i].dot(v_point)) +
              std::max(0.0, rotor_torque_W_[i].dot(x.w_W));
  }
  const double servos = std::max(0.0, servo_torque_[0] * x.alpha_rate_rad_s) +
                        std::max(0.0, servo_torque_[1] * x.beta_rate_rad_s);
  const double contact =
      std::max(0.0, applied_force_W_.dot(x.v_W) + applied_torque_W_.dot(f.w_cage_W));
  return {rotors, servos, contact};
}

void Trial::CheckDivergence(const DroneState& before, const RingFrames& f_before,
                            const DroneState& s, const RingFrames& f) {
  using G = DivergenceGuard;
  G& g = guard_;
  g.Begin(step_, time_s());
  // The step's inputs first, so that a cause is named before its effect on the bodies.
  g.Vector("contact", "force_W", applied_force_W_, "N", G::kMaxContactForce_N);
  g.Vector("contact", "torque_W", applied_torque_W_, "N m", G::kMaxContactTorque_Nm);
  g.Vector("fuselage", "p_W", s.p_W, "m", G::kUnbounded);
  g.Vector("fuselage", "v_W", s.v_W, "m/s", G::kMaxSpeed_m_s);
  g.Vector("fuselage", "w_W", s.w_W, "rad/s", G::kMaxRate_rad_s);
  g.Finite("fuselage", "R_WB", s.R_WB.allFinite(), "NaN/Inf");
  g.Scalar("inner ring", "servo1 angle", s.alpha_rad, "rad", G::kUnbounded);
  g.Scalar("inner ring", "servo1 rate", s.alpha_rate_rad_s, "rad/s", G::kMaxRate_rad_s);
  g.Scalar("cage", "servo2 angle", s.beta_rad, "rad", G::kUnbounded);
  g.Scalar("cage", "servo2 rate", s.beta_rate_rad_s, "rad/s", G::kMaxRate_rad_s);
  g.Vector("cage", "w_W", f.w_cage_W, "rad/s", G::kMaxRate_rad_s);
  static const char* kRotor[4] = {"rotor 1", "rotor 2", "rotor 3", "rotor 4"};
  for (int i = 0; i < 4; ++i) g.Scalar(kRotor[i], "omega", omega_[i], "rad/s", G::kUnbounded);
  g.Vector("force/torque sensor", "force_C", ft_.force_C(), "N", G::kUnbounded);
  g.Vector("force/torque sensor", "torque_C", ft_.torque_C(), "N m", G::kUnbounded);
  if (const FreeBody* vb = emulator_.virtual_body()) {
    const FreeBodyState& x = vb->state();
    g.Vector("virtual body", "p_W", x.p_W, "m", G::kUnbounded);
    g.Vector("virtual body", "v_W", x.v_W, "m/s", G::kMaxSpeed_m_s);
    g.Vector("virtual body", "w_C", x.w_C, "rad/s", G::kMaxRate_rad_s);
    // The value is formatted only for the message: formatting it every step cost 12 % of a step.
    const bool q_finite = x.q_WC.coeffs().allFinite();
    g.Finite("virtual body", "q_WC", q_finite,
             q_finite ? std::string() : G::Num(Vec3(x.q_WC.vec())));
  }
  if (g.failed()) return Diverged();

  // Runaway energy. The vehicle's mechanical energy E = T + m g z can grow only by the work of
  // what acts on it: rotor thrust and drag torque, servo torques (internal, but they work on the
  // joint rates), and the contact wrench; the floor, friction and Bullet's body damping only
  // take energy out. energy_in_J_ sums the positive part of each source's power (trapezoid over
  // the step, with the forces applied during it), so E − E0 ≤ energy_in_J_ is a bound that
  // ignores every loss. Slack: the trapezoid's error (O(dt³) per step: below 1e-6 J per step
  // at the vehicle's forces and accelerations), Bullet's floor contact pushing a resting
  // vehicle out of a millimetre of penetration (m g · 1 mm ≈ 0.01 J), the explicit work of the
  // contact law: 1 J plus 5 % of the input. A blow-up grows exponentially and passes it within
  // a few steps. summary.json's guard.energy_excess_max_J, the largest E − E0 − energy_in_J_ of
  // the trial, shows how far from the slack a trial stayed (shipped scenes: 0.002 J, during
  // the take-off from the floor).
  std::array<Vec3, 4> arm_W;
  for (int i = 0; i < 4; ++i) arm_W[i] = s.R_WB * rotors_.position_B(i);
  const auto p0 = InputPower_W(before, f_before, rotor_arm_W_), p1 = InputPower_W(s, f, arm_W);
  for (int k = 0; k < 3; ++k) energy_in_J_ += 0.5 * (p0[k] + p1[k]) * dt_s_;
  const double E = MechanicalEnergy_J(s, f);
  const double bound = energy0_J_ + energy_in_J_ + 1.0 + 0.05 * energy_in_J_;
  energy_excess_max_J_ = std::max(energy_excess_max_J_, E - energy0_J_ - energy_in_J_);
  if (!std::isfinite(E)) {
    g.Fail("drone", "mechanical energy", G::Num(E) + " J", "is not finite");
  } else if (E > bound) {
    g.Fail("drone", "mechanical energy", G::Num(E) + " J",
           "exceeds what the rotors, servos and contact put in (bound " + G::Num(bound) + " J)");
  }
  if (g.failed()) Diverged();
}

// Crashed: after it has flown, the vehicle meets the floor (the cage sphere, which encloses
// every other part, within 2 cm of it) descending faster than 0.5 m/s or tilted past 60°: a
// touch-down no controller or pilot would make on purpose. The 2 cm band is wider than what
// the vehicle travels in a step at the speeds of a fall (5 m/s: 5 mm).
void Trial::CheckCrash(const DroneState& s, const Vec3& v_before_W) {
  if (scene_.drone.fixed_base) return;
  const double r = scene_.drone.airframe.cage_radius_m;
  if (s.p_W.z() > r + 0.05) airborne_ = true;
  if (!airborne_ || s.p_W.z() > r + 0.02) return;
  const double descent = std::max(-v_before_W.z(), -s.v_W.z());
  const double tilt_deg = RadToDeg(std::acos(std::clamp(s.R_WB(2, 2), -1.0, 1.0)));
  if (descent <= 0.5 && tilt_deg <= 60.0) return;
  using G = DivergenceGuard;
  End(Outcome::kCrashed, "the cage hit the floor at t = " + G::Num(time_s()) + " s (step " +
                             std::to_string(step_) + "), descending at " + G::Num(descent) +
                             " m/s, tilted " + G::Num(tilt_deg) + " deg" + faults_.AfterLatest());
  Record(CrashedEvent{time_s(), descent, tilt_deg, status()});
}

void Trial::Log(const DroneState& s, const RingFrames& f) {
  const Quat q = ContinuousQuat(f.R_WC, prev_q_log_);
  prev_q_log_ = q;
  LogCage(s.p_W, q, s.v_W, f.w_cage_W);
  if (const FreeBody* vb = emulator_.virtual_body()) {
    const FreeBodyState& x = vb->state();
    virtual_log_.push_back({time_s(), x.p_W, x.q_WC, x.v_W, x.q_WC * x.w_C});
  }
  if (!recorder_.active()) return;

  const Euler e = EulerFromRotation(s.R_WB);
  const ControlOutput& u = control();
  const Vec3& wc = f.w_cage_W;
  const bool open = refs_.mode == FlightMode::kOpenLoop;
  const double nan = std::nan("");
  Vec3 ref_p = Vec3::Constant(nan);
  Quat ref_q(nan, nan, nan, nan);
  if (const FreeBody* vb = emulator_.virtual_body()) {
    ref_p = vb->state().p_W;
    ref_q = vb->state().q_WC;
    if (ref_q.coeffs().dot(q.coeffs()) < 0.0) ref_q.coeffs() *= -1.0;  // same sign as the cage
  }
  const Vec3 pp = actors().has_probe() ? actors().probe_p_W() : Vec3::Constant(nan);
  // References that do not exist (attitude in open-loop mode, the virtual body before release)
  // are NaN. docs/outputs.md lists every column.
  recorder_.Row([&](auto& col) {
    col("t_s", time_s());
    col("x_m", s.p_W.x());
    col("y_m", s.p_W.y());
    col("z_m", s.p_W.z());
    col("x_ref_m", refs_.p_W.x());
    col("y_ref_m", refs_.p_W.y());
    col("z_ref_m", refs_.p_W.z());
    col("vx_m_s", s.v_W.x());
    col("vy_m_s", s.v_W.y());
    col("vz_m_s", s.v_W.z());
    col("roll_deg", RadToDeg(e.roll_rad));
    col("pitch_deg", RadToDeg(e.pitch_rad));
    col("yaw_deg", RadToDeg(e.yaw_rad));
    col("roll_ref_deg", open ? nan : RadToDeg(u.attitude_ref.roll_rad));
    col("pitch_ref_deg", open ? nan : RadToDeg(u.attitude_ref.pitch_rad));
    col("yaw_ref_deg", open ? nan : RadToDeg(u.attitude_ref.yaw_rad));
    col("p_rad_s", s.w_B.x());
    col("q_rad_s", s.w_B.y());
    col("r_rad_s", s.w_B.z());
    col("servo1_deg", RadToDeg(s.alpha_rad));
    col("servo2_deg", RadToDeg(s.beta_rad));
    col("servo1_ref_deg", RadToDeg(refs_.servo_rad[0]));
    col("servo2_ref_deg", RadToDeg(refs_.servo_rad[1]));
    col("servo1_torque_Nm", servo_torque_[0]);
    col("servo2_torque_Nm", servo_torque_[1]);
    col("thrust_N", total_thrust_N());
    col("thrust_ref_N", open ? nan : u.thrust_N);
    col("omega1_rad_s", omega_[0]);
    col("omega2_rad_s", omega_[1]);
    col("omega3_rad_s", omega_[2]);
    col("omega4_rad_s", omega_[3]);
    col("throttle1", u.throttle[0]);
    col("throttle2", u.throttle[1]);
    col("throttle3", u.throttle[2]);
    col("throttle4", u.throttle[3]);
    col("ff_x_Nm", u.feedforward_B.x());
    col("ff_y_Nm", u.feedforward_B.y());
    col("ff_z_Nm", u.feedforward_B.z());
    col("cage_x_m", s.p_W.x());
    col("cage_y_m", s.p_W.y());
    col("cage_z_m", s.p_W.z());
    col("cage_qw", q.w());
    col("cage_qx", q.x());
    col("cage_qy", q.y());
    col("cage_qz", q.z());
    col("cage_vx_m_s", s.v_W.x());
    col("cage_vy_m_s", s.v_W.y());
    col("cage_vz_m_s", s.v_W.z());
    col("cage_wx_rad_s", wc.x());
    col("cage_wy_rad_s", wc.y());
    col("cage_wz_rad_s", wc.z());
    col("cage_ref_x_m", ref_p.x());
    col("cage_ref_y_m", ref_p.y());
    col("cage_ref_z_m", ref_p.z());
    col("cage_ref_qw", ref_q.w());
    col("cage_ref_qx", ref_q.x());
    col("cage_ref_qy", ref_q.y());
    col("cage_ref_qz", ref_q.z());
    col("fc_x_N", applied_force_W_.x());
    col("fc_y_N", applied_force_W_.y());
    col("fc_z_N", applied_force_W_.z());
    col("tc_x_Nm", applied_torque_W_.x());
    col("tc_y_Nm", applied_torque_W_.y());
    col("tc_z_Nm", applied_torque_W_.z());
    col("ft_fx_N", ft_.force_C().x());
    col("ft_fy_N", ft_.force_C().y());
    col("ft_fz_N", ft_.force_C().z());
    col("ft_tx_Nm", ft_.torque_C().x());
    col("ft_ty_Nm", ft_.torque_C().y());
    col("ft_tz_Nm", ft_.torque_C().z());
    col("probe_x_m", pp.x());
    col("probe_y_m", pp.y());
    col("probe_z_m", pp.z());
    col("energy_real_J", emulator_.energy_real_J());
    col("energy_virtual_J", emulator_.energy_virtual_J());
    col("passivity_observer_J", emulator_.observer_J());
    col("motor_saturated", static_cast<double>(!open && u.mix.saturated()));
    col("mode", static_cast<double>(refs_.mode));
    actors().Columns(col);
  });
  for (const CageContacts::PointForce& c : contacts_.points()) {
    recorder_.Contact(time_s(), c.point_W.data(), c.force_on_cage_W.data());
  }
}

void Trial::FinalStatus() {
  if (emulator_.released()) {
    // The verdict: the emulator's own figures, and every envelope violation (the vehicle could
    // not follow the body there).
    std::vector<FidelityReason> extra;
    for (const EnvelopeViolation& v : emulator_.violations()) {
      extra.push_back(
          {"envelope: " + v.what, v.worst, v.limit, v.unit, v.first_s,
           "envelope: " + v.what + " " + FormatExceeds(v.worst, v.limit, v.unit.c_str())});
    }
    verdict_ = fidelity_.Verdict(extra);
  }
  if (!status_.ok()) return;
  // A fault the vehicle did not recover from names the trial's outcome before any envelope
  // violation (which it most likely caused), and an envelope violation before the verdict.
  if (auto why = faults_.Unrecovered(emulator_.released(), emulator_.phantom_v_W())) {
    return End(Outcome::kFaulted, *why);
  }
  if (!emulator_.violations().empty()) {
    const EnvelopeViolation& v = emulator_.violations().front();
    std::ostringstream os;
    os << v.what << " from t = " << v.first_s << " s (worst " << v.worst << " " << v.unit
       << ", limit " << v.limit << " " << v.unit << ")";
    return End(Outcome::kEnvelope, os.str());
  }
  if (!verdict_.faithful) End(Outcome::kUnfaithful, verdict_.Summary());
}

Json Trial::Run() {
  while (Step()) {
  }
  if (shadow_ != nullptr) shadow_->Close(false);
  // Close what is still open at the end.
  metrics_.Close(time_s(), drone_->State(), refs_);
  FinalStatus();
  summary_ = Summary();
  return Finish(summary_);
}

ContactSummary Trial::ContactFigures() const {
  ContactSummary c = contacts_.Summary();
  if (!actors().any()) return c;
  const ZeroGEmulator& em = emulator_;
  c.energy_real_J = em.energy_real_J();
  c.emulated_energy = true;
  if (em.released()) {
    c.energy_virtual_J = em.energy_virtual_J();
    c.energy_injected_J = em.energy_virtual_J() - em.energy_real_J() - em.dissipated_J();
  }
  return c;
}

EnvelopeSummary Trial::Envelope() const {
  if (!emulator_.released()) return {};
  return {emulator_.violations().empty(), emulator_.violations()};
}

std::optional<PassivitySummary> Trial::Passivity() const {
  if (!emulator_.released() || !actors().any()) return std::nullopt;
  const ZeroGEmulator& em = emulator_;
  return PassivitySummary{scene_.emulation.passivity_control, em.created_J(), em.dissipated_J(),
                          em.observer_J()};
}

TrialSummary Trial::Summary() const {
  TrialSummary s;
  s.head = Head();
  s.success = Success(status_, actors());
  s.feasibility = CheckFeasibility(scene_);
  s.tracking = metrics_.Tracking();
  s.thrust = metrics_.Thrust();
  s.cage = {emulator_.cage_pos_err_rms_m(), emulator_.cage_att_err_rms_deg(),
            contact_rate_lag_max_rad_s_
                ? std::optional<double>(RadToDeg(*contact_rate_lag_max_rad_s_))
                : std::nullopt,
            touch_rate_lag_max_rad_s_ ? std::optional<double>(RadToDeg(*touch_rate_lag_max_rad_s_))
                                      : std::nullopt,
            touch_body_lag_max_rad_s_ ? std::optional<double>(RadToDeg(*touch_body_lag_max_rad_s_))
                                      : std::nullopt};
  s.contact = ContactFigures();
  s.passivity = Passivity();
  s.capture = actors().Capture();
  s.saturation = metrics_.Saturation();
  s.envelope = Envelope();
  if (emulator_.released()) s.fidelity = TrialFidelity{verdict_, fidelity_.Figures()};
  s.faults = faults_.Summary(status_.outcome, emulator_.released(), emulator_.phantom_v_W());
  s.fault_recovery = scene_.fault_recovery;
  // How close the runaway-energy check came to firing: the largest excess of the vehicle's
  // mechanical energy over its initial value plus the work put in (≤ 0 but for round-off when
  // the accounting is right; the check fires at 1 J + 5 % of the input), and that input.
  if (step_ > 0) s.guard.energy_excess_max_J = energy_excess_max_J_;
  s.guard.energy_input_J = energy_in_J_;
  return s;
}

}  // namespace zerog
