#include "sim/trial.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace zerog {

namespace {

Json OrNull(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json MeanOrNull(const std::vector<std::optional<double>>& v) {
  double sum = 0.0;
  int n = 0;
  for (const auto& x : v) {
    if (x) {
      sum += *x;
      ++n;
    }
  }
  // A step that never settled makes the mean meaningless: null, and the list shows which.
  if (n == 0 || n != static_cast<int>(v.size())) return nullptr;
  return sum / n;
}

Json List(const std::vector<std::optional<double>>& v) {
  Json a = Json::array();
  for (const auto& x : v) a.push_back(OrNull(x));
  return a;
}

// Unit quaternion of R with the sign chosen closest to `prev` (a continuous logged signal).
Quat ContinuousQuat(const Mat3& R, const Quat& prev) {
  Quat q(R);
  q.normalize();
  if (q.coeffs().dot(prev.coeffs()) < 0.0) q.coeffs() *= -1.0;
  return q;
}

// Minimum-jerk blend 10 s³ − 15 s⁴ + 6 s⁵ on s ∈ [0, 1]: zero velocity and acceleration at
// both ends.
double MinJerk(double s) { return s * s * s * (10.0 + s * (-15.0 + 6.0 * s)); }

}  // namespace

double Trial::ServoMove::At(double t) const {
  if (duration_s <= 0.0 || t >= t0_s + duration_s) return t >= t0_s ? to_rad : from_rad;
  if (t <= t0_s) return from_rad;
  const double s = (t - t0_s) / duration_s;
  return from_rad + (to_rad - from_rad) * MinJerk(s);
}

void Trial::PositionMove::At(double t, Vec3& p, Vec3& v, Vec3& a) const {
  if (duration_s <= 0.0 || t >= t0_s + duration_s || t < t0_s) {
    p = t < t0_s ? from_W : to_W;
    v.setZero();
    a.setZero();
    return;
  }
  const double T = duration_s, s = (t - t0_s) / T;
  const double b = MinJerk(s);
  const double db = 30.0 * s * s * (1.0 - s) * (1.0 - s) / T;
  const double ddb = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (T * T);
  const Vec3 d = to_W - from_W;
  p = from_W + b * d;
  v = db * d;
  a = ddb * d;
}

Trial::Trial(const SceneSpec& scene, const std::optional<std::filesystem::path>& out_dir)
    : scene_(scene),
      dt_s_(scene.physics.dt_s),
      total_steps_(std::llround(scene.duration_s / scene.physics.dt_s)),
      world_(std::make_unique<World>(scene.physics)),
      rotors_(scene.drone.rotor, scene.drone.airframe.arm_length_m),
      servos_{Servo(scene.drone.servo1, 0.0), Servo(scene.drone.servo2, 0.0)},
      log_every_(StepsPerSample(scene.log.rate_hz, scene.physics.dt_s, "log.rate_hz")),
      allocator_(scene.drone.servo1, scene.drone.servo2,
                 DegToRad(scene.emulation.lock_threshold_deg)),
      contacts_(scene),
      ft_(scene.sensors.force_torque, scene.sensors.enabled, scene.seed, scene.physics.dt_s) {
  wall_start_ = std::chrono::steady_clock::now();
  drone_ = std::make_unique<DroneBody>(scene.drone, world_->bullet());
  sensors_ =
      std::make_unique<Sensors>(scene.sensors, scene.seed, dt_s_, scene.physics.gravity_m_s2);
  controller_ = std::make_unique<FlightController>(scene.control, scene.drone, rotors_, dt_s_,
                                                   scene.physics.gravity_m_s2);
  // Motors armed at idle (δ = 0 gives Ω_m, eq. 10).
  omega_.fill(rotors_.omega_idle_rad_s());

  const DroneState s0 = drone_->State();
  refs_.p_W = s0.p_W;
  position_move_ = {s0.p_W, s0.p_W, 0.0, 0.0};
  refs_.yaw_rad = DegToRad(scene.drone.initial_yaw_deg);
  prev_v_W_ = s0.v_W;
  sensors_->Update(0, s0, Vec3::Zero());
  energy0_J_ = MechanicalEnergy_J(s0);
  for (const FaultSpec& f : scene.faults) {
    FaultRun r;
    r.spec = f;
    r.end_s = f.duration_s ? *f.t_s + *f.duration_s : std::numeric_limits<double>::infinity();
    faults_.push_back(r);
  }

  if (out_dir) {
    writer_ = std::make_unique<RunWriter>(*out_dir);
    writer_->WriteSceneEcho(SceneToYaml(scene_));
  }
  ApplyScript();
  if (!faults_.empty()) ApplyFaults();
  Log(s0);
}

Trial::~Trial() = default;

double Trial::total_thrust_N() const {
  double f = 0.0;
  for (int i = 0; i < 4; ++i) f += rotors_.Thrust(omega_[i]) * rotor_gain_[i];
  return f;
}

void Trial::Event(Json e) {
  if (writer_) writer_->WriteEvent(e);
}

void Trial::Flag(bool now, bool& was, const char* what) {
  if (now != was) {
    Event(
        {{"t_s", time_s()}, {"type", now ? "saturation_start" : "saturation_end"}, {"what", what}});
    was = now;
  }
}

void Trial::CloseTrackers(std::vector<StepTracker>& trackers,
                          std::vector<std::optional<double>>& out) {
  for (auto& tr : trackers) {
    if (!tr.open) continue;
    tr.open = false;
    const bool settled = tr.last_outside_s < time_s() - 0.5 * dt_s_;
    out.push_back(settled ? std::optional<double>(tr.last_outside_s - tr.t0_s) : std::nullopt);
  }
}

void Trial::CloseOpenLoopSegment() {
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

void Trial::ApplyScript() {
  const double t = time_s();
  const auto& script = scene_.script;
  while (next_entry_ < script.size() && script[next_entry_].t_s <= t + 0.5 * dt_s_) {
    const ScriptEntry& e = script[next_entry_++];
    const DroneState s = drone_->State();
    Json ev = {{"t_s", t}, {"type", "script"}, {"label", e.label}};

    if (e.mode && *e.mode != refs_.mode) {
      if (refs_.mode == FlightMode::kAttitude) {
        CloseTrackers(roll_steps_, roll_settle_);
        CloseTrackers(pitch_steps_, pitch_settle_);
      }
      if (refs_.mode == FlightMode::kPosition) {
        for (auto& tr : pos_steps_) {
          if (tr.open) pos_steady_err_.push_back((s.p_W - tr.target).norm());
        }
        CloseTrackers(pos_steps_, pos_settle_);
      }
      if (refs_.mode == FlightMode::kOpenLoop) CloseOpenLoopSegment();
      if (*e.mode == FlightMode::kAttitude) refs_.thrust_N.reset();
      if (*e.mode == FlightMode::kEmulate) {
        // Release: the virtual body starts from the target's initial state; the allocator
        // starts from the commands in force, so the first solution is the nearby branch.
        virtual_ = FreeBody::FromSpec(scene_.target);
        alloc_ = {};
        alloc_.yaw_rad = refs_.yaw_rad;
        alloc_.alpha_rad = refs_.servo_rad[0];
        alloc_.beta_rad = refs_.servo_rad[1];
        prev_servo_ref_ = refs_.servo_rad;
        prev_yaw_ref_ = refs_.yaw_rad;
        ev["release"] = true;
      }
      refs_.mode = *e.mode;
      for (const auto& [name, m] : kFlightModeNames) {
        if (m == refs_.mode) ev["mode"] = name;
      }
    }
    if (e.position_m) {
      const Vec3 p((*e.position_m)[0], (*e.position_m)[1], (*e.position_m)[2]);
      if (refs_.mode == FlightMode::kPosition && (p - position_move_.to_W).norm() > 1e-9) {
        for (auto& tr : pos_steps_) {
          if (tr.open) pos_steady_err_.push_back((s.p_W - tr.target).norm());
        }
        CloseTrackers(pos_steps_, pos_settle_);
        pos_steps_.push_back({t, (p - position_move_.to_W).norm(), t, true, p});
      }
      position_move_ = {refs_.p_W, p, t, e.position_move_s};
    }
    if (e.yaw_deg) refs_.yaw_rad = DegToRad(*e.yaw_deg);
    auto attitude_step = [&](const std::optional<double>& deg, double& ref,
                             std::vector<StepTracker>& trackers,
                             std::vector<std::optional<double>>& out) {
      if (!deg) return;
      const double r = DegToRad(*deg);
      if (refs_.mode == FlightMode::kAttitude && std::abs(r - ref) > 1e-9) {
        CloseTrackers(trackers, out);
        trackers.push_back({t, std::abs(r - ref), t, true});
      }
      ref = r;
    };
    attitude_step(e.roll_deg, refs_.roll_rad, roll_steps_, roll_settle_);
    attitude_step(e.pitch_deg, refs_.pitch_rad, pitch_steps_, pitch_settle_);
    if (e.thrust_N) refs_.thrust_N = *e.thrust_N;
    if (e.throttle) {
      refs_.throttle = *e.throttle;
      if (refs_.mode == FlightMode::kOpenLoop) {
        CloseOpenLoopSegment();
        const auto& th = *e.throttle;
        segment_ = OpenLoopSegment{t, (th[0] + th[1] + th[2] + th[3]) / 4.0, omega_[0], {}, {}};
      }
    }
    const std::optional<double>* servo_cmd[2] = {&e.servo1_deg, &e.servo2_deg};
    for (int j = 0; j < 2; ++j) {
      if (*servo_cmd[j]) {
        servo_moves_[j] = {servo_moves_[j].At(t), DegToRad(**servo_cmd[j]), t, e.servo_move_s};
      }
    }
    Event(std::move(ev));
  }
}

bool Trial::Step() {
  if (diverged_ || aborted_ || crashed_ || step_ >= total_steps_) return false;
  const double t = time_s();

  // 1–2. Script, faults and references.
  ApplyScript();
  if (!faults_.empty()) ApplyFaults();
  if (refs_.mode == FlightMode::kEmulate && virtual_) {
    const FreeBodyState& vb = virtual_->state();
    refs_.p_W = vb.p_W;
    refs_.v_W = vb.v_W;
    // The contact already pushes the real vehicle (it is a free-flying mass, not a stiff
    // robot): the rotors must supply only what the contact does not, m_v a_v − F = (m − m_v)/m_v F
    // per unit vehicle mass. Feeding a_v whole would count the contact twice.
    refs_.a_W = virtual_->a_W() - virtual_->state().q_WC * ft_.force_C() / drone_->total_mass_kg();
    const Euler& tilt = sensors_->measured().attitude;
    alloc_ = allocator_.Solve(vb.q_WC.toRotationMatrix(), tilt.roll_rad, tilt.pitch_rad, alloc_);
    refs_.yaw_rad = alloc_.yaw_rad;
    refs_.servo_rad = {alloc_.alpha_rad, alloc_.beta_rad};
  } else {
    for (int j = 0; j < 2; ++j) refs_.servo_rad[j] = servo_moves_[j].At(t);
    position_move_.At(t, refs_.p_W, refs_.v_W, refs_.a_W);
  }

  // 3. Control.
  const ControlOutput& u = controller_->Tick(step_, refs_, sensors_->measured());

  // 4. Actuators, and the contact wrench at the current state.
  const DroneState s = drone_->State();
  const Mat3 R_WC = s.R_WC();
  {
    const Violation* active = nullptr;
    for (const auto& x : violations_) {
      if (x.active && !active) active = &x;
    }
    contacts_.SetEnvelope(active == nullptr, active ? active->what : std::string());
  }
  contacts_.Compute(t, s.p_W, Quat(R_WC), s.v_W, s.w_cage_W());
  applied_force_W_ = contacts_.force_W();
  applied_torque_W_ = contacts_.torque_W();
  if (contacts_.in_contact()) drone_->AddCageWrench_W(applied_force_W_, applied_torque_W_);
  for (int i = 0; i < 4; ++i) {
    // A damaged or failed rotor keeps rotor_gain_ of its thrust and of its drag torque (both
    // scale with the blade's lift); its speed Ω is the motor's, as the controller commands it.
    const Vec3 f_B(0, 0, rotors_.Thrust(omega_[i]) * rotor_gain_[i]);
    const Vec3 tau_B(0, 0, -rotors_.spin(i) * rotors_.DragTorque(omega_[i]) * rotor_gain_[i]);
    drone_->AddForceAtPoint_B(f_B, rotors_.position_B(i));
    drone_->AddTorque_B(tau_B);
    rotor_force_W_[i] = s.R_WB * f_B;
    rotor_torque_W_[i] = s.R_WB * tau_B;
  }
  // A stalled servo holds the angle it stalled at, whatever the command; a limp one gives none.
  const double cmd1 = servo_hold_rad_[0] ? *servo_hold_rad_[0] : refs_.servo_rad[0];
  const double cmd2 = servo_hold_rad_[1] ? *servo_hold_rad_[1] : refs_.servo_rad[1];
  servo_torque_[0] = servos_[0].Update(cmd1, s.alpha_rad, s.alpha_rate_rad_s, dt_s_);
  servo_torque_[1] = servos_[1].Update(cmd2, s.beta_rad, s.beta_rate_rad_s, dt_s_);
  for (int j = 0; j < 2; ++j) {
    if (servo_limp_[j]) servo_torque_[j] = 0.0;
  }
  drone_->AddServoTorques(servo_torque_[0], servo_torque_[1]);
  for (int i = 0; i < 4; ++i) omega_[i] = rotors_.StepOmega(omega_[i], u.throttle[i], dt_s_);

  // 5. Physics.
  world_->Step();
  ++step_;
  energy_real_J_ += (applied_force_W_.dot(s.v_W) + applied_torque_W_.dot(s.w_cage_W())) * dt_s_;
  ft_.Update(step_, R_WC.transpose() * applied_force_W_, R_WC.transpose() * applied_torque_W_);
  {
    std::vector<Json> events;
    contacts_.Account(time_s(), dt_s_, events);
    for (auto& e : events) Event(std::move(e));
  }
  if (!contacts_.abort_reason().empty()) {
    aborted_ = true;
    status_ = "aborted: " + contacts_.abort_reason();
  }
  if (refs_.mode == FlightMode::kEmulate && virtual_) AdmittanceStep();

  // 6. After the step.
  const DroneState s1 = drone_->State();
  CheckDivergence(s, s1);
  if (!diverged_) CheckCrash(s1, s.v_W);
  if (diverged_ || crashed_) {
    Log(s1);
    return false;
  }
  const Vec3 accel_W = (s1.v_W - prev_v_W_) / dt_s_;
  prev_v_W_ = s1.v_W;
  sensors_->Update(step_, s1, accel_W);
  if (!faults_.empty()) TrackFaults(s1);
  UpdateMetrics(s1);
  if (refs_.mode == FlightMode::kEmulate && virtual_) UpdateEmulation(s1);
  if (step_ % log_every_ == 0 || aborted_) Log(s1);
  return !aborted_ && step_ < total_steps_;
}

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
std::string Num(const Vec3& v) {
  // A stream, not "(" + …: GCC 12 reports a false -Wrestrict on the concatenation.
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

}  // namespace

double Trial::MechanicalEnergy_J(const DroneState& s) const {
  return drone_->KineticEnergy_J(s) +
         drone_->total_mass_kg() * scene_.physics.gravity_m_s2 * s.p_W.z();
}

std::array<double, 3> Trial::InputPower_W(const DroneState& x) const {
  double rotors = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 v_point = x.v_W + x.w_W.cross(x.R_WB * rotors_.position_B(i));
    rotors += std::max(0.0, rotor_force_W_[i].dot(v_point)) +
              std::max(0.0, rotor_torque_W_[i].dot(x.w_W));
  }
  const double servos = std::max(0.0, servo_torque_[0] * x.alpha_rate_rad_s) +
                        std::max(0.0, servo_torque_[1] * x.beta_rate_rad_s);
  const double contact =
      std::max(0.0, applied_force_W_.dot(x.v_W) + applied_torque_W_.dot(x.w_cage_W()));
  return {rotors, servos, contact};
}

// Divergence guard (DESIGN §11), every step, on every simulated body. Each check names the
// step, the body and the quantity; the first that fails ends the trial as "diverged: …".
void Trial::CheckDivergence(const DroneState& before, const DroneState& s) {
  auto fail = [&](const std::string& body, const std::string& quantity, const std::string& value,
                  const std::string& why) {
    diverged_ = true;
    status_ = "diverged: step " + std::to_string(step_) + " (t = " + Num(time_s()) + " s), " +
              body + ": " + quantity + " = " + value + " " + why;
    Event({{"t_s", time_s()},
           {"type", "diverged"},
           {"body", body},
           {"quantity", quantity},
           {"reason", status_}});
  };
  // Finite, and below a runaway speed no lab flight reaches: the vehicle's own limits (thrust
  // to weight 3.4, servos ≤ 10 rad/s) are orders of magnitude below these.
  constexpr double kMaxSpeed_m_s = 100.0, kMaxRate_rad_s = 500.0;
  auto vec = [&](const char* body, const char* quantity, const Vec3& v, const char* unit,
                 double limit) {
    if (diverged_) return;
    if (!v.allFinite()) return fail(body, quantity, Num(v) + " " + unit, "is not finite");
    if (v.norm() > limit) {
      std::ostringstream q;
      q << "|" << quantity << "|";
      fail(body, q.str(), Num(v.norm()) + " " + unit, "exceeds " + Num(limit) + " " + unit);
    }
  };
  auto scalar = [&](const char* body, const char* quantity, double v, const char* unit,
                    double limit) {
    if (diverged_) return;
    if (!std::isfinite(v)) return fail(body, quantity, Num(v) + " " + unit, "is not finite");
    if (std::abs(v) > limit) {
      fail(body, quantity, Num(v) + " " + unit, "exceeds " + Num(limit) + " " + unit);
    }
  };
  const double inf = std::numeric_limits<double>::infinity();
  // The step's inputs first, so that a cause is named before its effect on the bodies. Contact:
  // a force no lab contact with a 0.9 kg target reaches (the stiffest shipped contact, 1e4 N/m,
  // gives 100 N at 1 cm).
  vec("contact", "force_W", applied_force_W_, "N", 1e5);
  vec("contact", "torque_W", applied_torque_W_, "N m", 1e4);
  vec("fuselage", "p_W", s.p_W, "m", inf);
  vec("fuselage", "v_W", s.v_W, "m/s", kMaxSpeed_m_s);
  vec("fuselage", "w_W", s.w_W, "rad/s", kMaxRate_rad_s);
  if (!diverged_ && !s.R_WB.allFinite()) fail("fuselage", "R_WB", "NaN/Inf", "is not finite");
  scalar("inner ring", "servo1 angle", s.alpha_rad, "rad", inf);
  scalar("inner ring", "servo1 rate", s.alpha_rate_rad_s, "rad/s", kMaxRate_rad_s);
  scalar("cage", "servo2 angle", s.beta_rad, "rad", inf);
  scalar("cage", "servo2 rate", s.beta_rate_rad_s, "rad/s", kMaxRate_rad_s);
  vec("cage", "w_W", s.w_cage_W(), "rad/s", kMaxRate_rad_s);
  static const char* kRotor[4] = {"rotor 1", "rotor 2", "rotor 3", "rotor 4"};
  for (int i = 0; i < 4; ++i) scalar(kRotor[i], "omega", omega_[i], "rad/s", inf);
  vec("force/torque sensor", "force_C", ft_.force_C(), "N", inf);
  vec("force/torque sensor", "torque_C", ft_.torque_C(), "N m", inf);
  if (virtual_) {
    const FreeBodyState& vb = virtual_->state();
    vec("virtual body", "p_W", vb.p_W, "m", inf);
    vec("virtual body", "v_W", vb.v_W, "m/s", kMaxSpeed_m_s);
    vec("virtual body", "w_C", vb.w_C, "rad/s", kMaxRate_rad_s);
    if (!diverged_ && !vb.q_WC.coeffs().allFinite())
      fail("virtual body", "q_WC", Num(Vec3(vb.q_WC.vec())), "is not finite");
  }
  if (diverged_) return;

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
  const auto p0 = InputPower_W(before), p1 = InputPower_W(s);
  for (int k = 0; k < 3; ++k) energy_in_J_ += 0.5 * (p0[k] + p1[k]) * dt_s_;
  const double E = MechanicalEnergy_J(s);
  const double bound = energy0_J_ + energy_in_J_ + 1.0 + 0.05 * energy_in_J_;
  energy_excess_max_J_ = std::max(energy_excess_max_J_, E - energy0_J_ - energy_in_J_);
  if (!std::isfinite(E)) return fail("drone", "mechanical energy", Num(E) + " J", "is not finite");
  if (E > bound) {
    fail("drone", "mechanical energy", Num(E) + " J",
         "exceeds what the rotors, servos and contact put in (bound " + Num(bound) + " J)");
  }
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
  crashed_ = true;
  // Name the latest fault before the crash (faults keep the scene's order, not time order).
  const FaultRun* last = nullptr;
  for (const FaultRun& f : faults_) {
    if (f.started && (!last || *f.spec.t_s >= *last->spec.t_s)) last = &f;
  }
  const std::string after = last ? " after " + last->spec.TypeName() + " " + last->spec.Target() +
                                       " at t = " + Num(*last->spec.t_s) + " s"
                                 : std::string();
  status_ = "crashed: the cage hit the floor at t = " + Num(time_s()) + " s (step " +
            std::to_string(step_) + "), descending at " + Num(descent) + " m/s, tilted " +
            Num(tilt_deg) + " deg" + after;
  Event({{"t_s", time_s()},
         {"type", "crashed"},
         {"descent_m_s", descent},
         {"tilt_deg", tilt_deg},
         {"reason", status_}});
}

void Trial::ApplyFaults() {
  const double t = time_s();
  bool changed = false;
  for (FaultRun& f : faults_) {
    if (!f.started && *f.spec.t_s <= t + 0.5 * dt_s_) {
      f.started = f.active = changed = true;
      f.phantom_v0_W = phantom_v_W_;
      Json e = {
          {"t_s", t}, {"type", "fault"}, {"fault", f.spec.TypeName()}, {"target", f.spec.Target()}};
      if (f.spec.duration_s) e["duration_s"] = *f.spec.duration_s;
      if (f.spec.thrust_fraction) e["thrust_fraction"] = *f.spec.thrust_fraction;
      if (f.spec.type == FaultType::kServoStall) {
        const DroneState s = drone_->State();
        const int j = *f.spec.servo - 1;
        const bool limp = f.spec.mode == StallMode::kLimp;
        e["mode"] = limp ? "limp" : "hold";
        if (!limp) {
          servo_hold_rad_[j] = j == 0 ? s.alpha_rad : s.beta_rad;
          e["hold_deg"] = RadToDeg(*servo_hold_rad_[j]);
        }
      }
      if (f.spec.force_N) e["force_N"] = *f.spec.force_N;
      if (f.spec.torque_Nm) e["torque_Nm"] = *f.spec.torque_Nm;
      Event(std::move(e));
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
        if (!held) servo_hold_rad_[*f.spec.servo - 1].reset();
      }
      Event({{"t_s", t},
             {"type", "fault_end"},
             {"fault", f.spec.TypeName()},
             {"target", f.spec.Target()}});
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
        rotor_gain_[*x.rotor - 1] *= *x.thrust_fraction;
        break;
      case FaultType::kRotorFailure:
        rotor_gain_[*x.rotor - 1] = 0.0;
        break;
      case FaultType::kServoStall:
        if (x.mode == StallMode::kLimp) servo_limp_[*x.servo - 1] = true;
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
  for (std::size_t c = 0; c < 4; ++c) sensors_->SetFault(static_cast<SensorChannel>(c), sensor[c]);
  ft_.SetHeld(sensor[static_cast<std::size_t>(SensorChannel::kForceTorque)] != SensorFault::kNone);
  ft_.SetFaultBias(bias_f, bias_t);
}

void Trial::TrackFaults(const DroneState& s) {
  const double t = time_s();
  const FaultRecoverySpec& rc = scene_.fault_recovery;
  const bool has_ref = refs_.mode == FlightMode::kPosition || refs_.mode == FlightMode::kEmulate;
  const double pos_err = (s.p_W - refs_.p_W).norm();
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
      servo_err_deg = RadToDeg(std::abs((j == 0 ? s.alpha_rad : s.beta_rad) - refs_.servo_rad[j]));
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
    const double phantom = (phantom_v_W_ - f.phantom_v0_W).norm();
    const bool within = pos_err <= rc.pos_err_m && servo_err_deg <= rc.servo_err_deg &&
                        (f.spec.type != FaultType::kFtBias || phantom <= rc.phantom_dv_m_s);
    if (!within) {
      f.within_since_s.reset();
      continue;
    }
    if (!f.within_since_s) f.within_since_s = t;
    if (t - *f.within_since_s >= rc.hold_s - 0.5 * dt_s_) {
      f.recovered_s = *f.within_since_s;
      Event({{"t_s", t},
             {"type", "fault_recovered"},
             {"fault", f.spec.TypeName()},
             {"target", f.spec.Target()},
             {"within_s", *f.recovered_s}});
    }
  }
}

Json Trial::FaultsSummary() const {
  Json list = Json::array();
  for (const FaultRun& f : faults_) {
    const FaultSpec& x = f.spec;
    Json j;
    j["type"] = x.TypeName();
    j["target"] = x.Target();
    j["t_s"] = *x.t_s;
    j["duration_s"] = x.duration_s ? Json(*x.duration_s) : Json(nullptr);
    if (x.thrust_fraction) j["thrust_fraction"] = *x.thrust_fraction;
    if (x.type == FaultType::kServoStall) j["mode"] = x.mode == StallMode::kLimp ? "limp" : "hold";
    if (x.force_N) j["force_N"] = *x.force_N;
    if (x.torque_Nm) j["torque_Nm"] = *x.torque_Nm;
    j["took_effect"] = f.started;
    j["peak_pos_err_m"] = f.started && f.assessed ? Json(f.peak_pos_err_m) : Json(nullptr);
    j["final_pos_err_m"] = f.started && f.assessed ? Json(f.last_pos_err_m) : Json(nullptr);
    j["peak_servo_err_deg"] =
        x.type == FaultType::kServoStall && f.started ? Json(f.peak_servo_err_deg) : Json(nullptr);
    j["phantom_dv_m_s"] = x.type == FaultType::kFtBias && f.started && virtual_
                              ? Json((phantom_v_W_ - f.phantom_v0_W).norm())
                              : Json(nullptr);
    j["recovered"] = f.started && f.assessed ? Json(f.recovered_s.has_value()) : Json(nullptr);
    j["recovered_s"] = f.recovered_s ? Json(*f.recovered_s) : Json(nullptr);
    // What followed, in one word: how the trial ended matters more than the fault's own figure.
    std::string outcome;
    if (!f.started) {
      outcome = "not reached";
    } else if (diverged_) {
      outcome = "diverged";
    } else if (crashed_) {
      outcome = "crashed";
    } else if (f.recovered_s) {
      outcome = "recovered";
    } else if (aborted_) {
      outcome = "aborted";
    } else if (!f.assessed) {
      outcome = "not assessed";
    } else {
      outcome = "not recovered";
    }
    j["outcome"] = outcome;
    list.push_back(j);
  }
  return list;
}

void Trial::UpdateMetrics(const DroneState& s) {
  const double t = time_s();
  const ControlOutput& u = controller_->output();
  const bool closed_loop = refs_.mode != FlightMode::kOpenLoop;

  const bool motor_sat = closed_loop && u.mix.saturated();
  motor_sat_steps_ += motor_sat;
  // Airborne: the cage sphere clear of the floor by more than 1 cm.
  const bool airborne = s.p_W.z() > scene_.drone.airframe.cage_radius_m + 0.01;
  motor_sat_airborne_steps_ += motor_sat && airborne;
  Flag(motor_sat, motor_sat_, "motor");
  const bool servo_sat = servos_[0].flags().any() || servos_[1].flags().any();
  servo_sat_steps_ += servo_sat;
  Flag(servos_[0].flags().any(), servo_sat_[0], "servo1");
  Flag(servos_[1].flags().any(), servo_sat_[1], "servo2");

  if (segment_) {
    segment_->omega1.push_back(omega_[0]);
    segment_->thrust.push_back(total_thrust_N());
  }

  const Euler e = EulerFromRotation(s.R_WB);
  if (closed_loop && t >= scene_.metrics.from_s) {
    const Euler& r = u.attitude_ref;
    att_err_sum_rad_[0] += std::abs(e.roll_rad - r.roll_rad);
    att_err_sum_rad_[1] += std::abs(e.pitch_rad - r.pitch_rad);
    att_err_sum_rad_[2] += std::abs(WrapAngle(e.yaw_rad - r.yaw_rad));
    ++att_samples_;
    bool moving = false;
    for (const ServoMove& m : servo_moves_) {
      moving |= m.to_rad != m.from_rad && t >= m.t0_s && t <= m.t0_s + m.duration_s + 0.5;
    }
    if (moving) {
      move_err_sum_rad_[0] += std::abs(e.roll_rad - r.roll_rad);
      move_err_sum_rad_[1] += std::abs(e.pitch_rad - r.pitch_rad);
      move_err_sum_rad_[2] += std::abs(WrapAngle(e.yaw_rad - r.yaw_rad));
      ++move_samples_;
    }
  }
  const double band = scene_.metrics.settle_band;
  if (refs_.mode == FlightMode::kPosition) {
    const double err = (s.p_W - refs_.p_W).norm();
    if (t >= scene_.metrics.from_s) {
      pos_err_sq_sum_ += err * err;
      ++pos_samples_;
    }
    for (auto& tr : pos_steps_) {
      if (tr.open && (s.p_W - tr.target).norm() > band * tr.size) tr.last_outside_s = t;
    }
  }
  if (refs_.mode == FlightMode::kAttitude) {
    for (auto& tr : roll_steps_) {
      if (tr.open && std::abs(e.roll_rad - refs_.roll_rad) > band * tr.size) tr.last_outside_s = t;
    }
    for (auto& tr : pitch_steps_) {
      if (tr.open && std::abs(e.pitch_rad - refs_.pitch_rad) > band * tr.size)
        tr.last_outside_s = t;
    }
  }
}

void Trial::Envelope(const char* what, bool now, double value, double limit, const char* unit) {
  Violation* v = nullptr;
  for (auto& x : violations_) {
    if (x.what == what) v = &x;
  }
  if (!now && (!v || !v->active)) return;
  if (!v) {
    violations_.push_back({what, unit, time_s(), 0.0, 0.0, limit, false});
    v = &violations_.back();
  }
  if (now) {
    if (!v->active) {
      Event({{"t_s", time_s()},
             {"type", "envelope_start"},
             {"what", what},
             {"value", value},
             {"limit", limit},
             {"unit", unit}});
    }
    v->active = true;
    v->duration_s += dt_s_;
    v->worst = std::max(v->worst, value);
  } else {
    v->active = false;
    Event({{"t_s", time_s()}, {"type", "envelope_end"}, {"what", what}});
  }
}

void Trial::AdmittanceStep() {
  const FreeBodyState& vb = virtual_->state();
  // The sensor frame is the real cage's; the virtual body's stands in for it (the two agree to
  // the tracking error, cage.att_err_rms_deg).
  const Vec3 F_W = vb.q_WC * ft_.force_C();
  const Vec3 tau_C = ft_.torque_C();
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
  const double l2 = scene_.drone.airframe.cage_radius_m * scene_.drone.airframe.cage_radius_m;
  const double v2 = vb.v_W.squaredNorm() + l2 * vb.w_C.squaredNorm();
  if (scene_.emulation.passivity_control && observer_J_ > 0.0 && v2 > 1e-12) {
    const double alpha =
        std::min(scene_.emulation.max_passivity_damping_Ns_m, observer_J_ / (v2 * dt_s_));
    F_pc = -alpha * vb.v_W;
    tau_pc = -alpha * l2 * vb.w_C;
    observer_J_ -= alpha * v2 * dt_s_;
    dissipated_J_ += alpha * v2 * dt_s_;
  }
  // What the sensor pushes the virtual body with while nothing touches the cage (a bias).
  if (!faults_.empty() && applied_force_W_.isZero(0.0) && applied_torque_W_.isZero(0.0)) {
    phantom_v_W_ += F_W * dt_s_ / virtual_->mass_kg();
  }
  virtual_->Step(dt_s_, F_W + F_pc, tau_C + tau_pc);
}

void Trial::UpdateEmulation(const DroneState& s) {
  const FreeBodyState& vb = virtual_->state();
  const double pos_err = (s.p_W - vb.p_W).norm();
  const double att_err =
      Eigen::AngleAxisd(s.R_WC().transpose() * vb.q_WC.toRotationMatrix()).angle();
  if (time_s() >= scene_.metrics.from_s) {
    cage_pos_sq_sum_ += pos_err * pos_err;
    cage_att_sq_sum_ += att_err * att_err;
    ++cage_samples_;
  }

  // What the reference asks of the vehicle, against what it has.
  const double lock_deg = scene_.emulation.lock_threshold_deg;
  Envelope("gimbal lock", alloc_.near_lock, RadToDeg(alloc_.residual_rad), lock_deg, "deg");
  Envelope("servo range", !alloc_.within_limits, RadToDeg(alloc_.residual_rad), 0.0, "deg");
  Envelope("unreachable under tilt", alloc_.unreachable, RadToDeg(alloc_.residual_rad), 0.0, "deg");
  const ServoSpec* servo[2] = {&scene_.drone.servo1, &scene_.drone.servo2};
  const char* rate_name[2] = {"servo1 rate", "servo2 rate"};
  for (int j = 0; j < 2; ++j) {
    const double rate = std::abs(refs_.servo_rad[j] - prev_servo_ref_[j]) / dt_s_;
    Envelope(rate_name[j], rate > servo[j]->no_load_speed_rad_s, rate,
             servo[j]->no_load_speed_rad_s, "rad/s");
  }
  const double yaw_rate = RadToDeg(std::abs(WrapAngle(refs_.yaw_rad - prev_yaw_ref_))) / dt_s_;
  const double max_yaw = scene_.control.attitude.max_rate_deg_s;
  Envelope("yaw rate", yaw_rate > max_yaw, yaw_rate, max_yaw, "deg/s");
  // Rotor saturation counts once it lasts: a few milliseconds of clipping on a noise peak is
  // not a reference the vehicle cannot follow.
  rotor_sat_run_s_ = controller_->output().mix.saturated() ? rotor_sat_run_s_ + dt_s_ : 0.0;
  const double sustained_s = 0.05;
  Envelope("rotor saturation", rotor_sat_run_s_ > sustained_s, rotor_sat_run_s_, sustained_s, "s");
  prev_servo_ref_ = refs_.servo_rad;
  prev_yaw_ref_ = refs_.yaw_rad;
}

void Trial::Log(const DroneState& s) {
  const Euler e = EulerFromRotation(s.R_WB);
  const ControlOutput& u = controller_->output();
  const Quat q = ContinuousQuat(s.R_WC(), prev_q_log_);
  prev_q_log_ = q;
  cage_log_.push_back({time_s(), s.p_W, q, s.v_W, s.w_cage_W()});
  if (!writer_) return;

  const Vec3 wc = s.w_cage_W();
  const bool open = refs_.mode == FlightMode::kOpenLoop;
  const double nan = std::nan("");
  Vec3 ref_p = Vec3::Constant(nan);
  Quat ref_q(nan, nan, nan, nan);
  if (virtual_) {
    ref_p = virtual_->state().p_W;
    ref_q = virtual_->state().q_WC;
    if (ref_q.coeffs().dot(q.coeffs()) < 0.0) ref_q.coeffs() *= -1.0;  // same sign as the cage
  }
  // Names and values side by side; the header is the names of the first row. References that
  // do not exist (attitude in open-loop mode, the virtual body before release) are NaN.
  std::size_t n = 0;
  auto col = [&](const char* name, double value) {
    if (log_names_.size() <= n) log_names_.emplace_back(name);
    log_row_[n++] = value;
  };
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
  const Vec3 pp = contacts_.has_probe() ? contacts_.probe_p_W() : Vec3::Constant(nan);
  col("probe_x_m", pp.x());
  col("probe_y_m", pp.y());
  col("probe_z_m", pp.z());
  col("energy_real_J", energy_real_J_);
  col("energy_virtual_J", energy_virtual_J_);
  col("passivity_observer_J", observer_J_);
  col("motor_saturated", static_cast<double>(!open && u.mix.saturated()));
  col("mode", static_cast<double>(refs_.mode));
  contacts_.Columns(col);
  if (!header_written_) {
    writer_->WriteHeader(log_names_);
    header_written_ = true;
  }
  writer_->WriteRow(log_row_.data(), n);
  for (const CageContacts::PointForce& c : contacts_.points()) {
    writer_->WriteContact(time_s(), c.point_W.data(), c.force_on_cage_W.data());
  }
}

Json Trial::Run() {
  while (Step()) {
  }
  // Close what is still open at the end.
  const DroneState s = drone_->State();
  if (refs_.mode == FlightMode::kPosition) {
    for (auto& tr : pos_steps_) {
      if (tr.open) pos_steady_err_.push_back((s.p_W - tr.target).norm());
    }
  }
  CloseTrackers(pos_steps_, pos_settle_);
  CloseTrackers(roll_steps_, roll_settle_);
  CloseTrackers(pitch_steps_, pitch_settle_);
  CloseOpenLoopSegment();
  if (!diverged_ && !aborted_ && !crashed_) {
    // A fault the vehicle did not recover from names the trial's outcome before any envelope
    // violation (which it most likely caused).
    for (const FaultRun& f : faults_) {
      if (!f.started || !f.assessed || f.recovered_s) continue;
      const FaultRecoverySpec& rc = scene_.fault_recovery;
      std::ostringstream os;
      os << "faulted: " << f.spec.TypeName() << " " << f.spec.Target() << " at t = " << *f.spec.t_s
         << " s not recovered (position error " << f.last_pos_err_m << " m at the end, peak "
         << f.peak_pos_err_m << " m";
      if (f.spec.type == FaultType::kServoStall) {
        os << "; joint error " << f.last_servo_err_deg << " deg";
      }
      if (f.spec.type == FaultType::kFtBias && virtual_) {
        os << "; phantom velocity " << (phantom_v_W_ - f.phantom_v0_W).norm() << " m/s";
      }
      os << "; recovered means within " << rc.pos_err_m << " m";
      if (f.spec.type == FaultType::kServoStall) os << " and " << rc.servo_err_deg << " deg";
      if (f.spec.type == FaultType::kFtBias && virtual_) {
        os << " and " << rc.phantom_dv_m_s << " m/s of phantom velocity";
      }
      os << " for " << rc.hold_s << " s)";
      status_ = os.str();
      break;
    }
  }
  if (!diverged_ && !aborted_ && !crashed_ && status_ == "ok" && !violations_.empty()) {
    const Violation& v = violations_.front();
    std::ostringstream os;
    os << "envelope: " << v.what << " from t = " << v.first_s << " s (worst " << v.worst << " "
       << v.unit << ", limit " << v.limit << " " << v.unit << ")";
    status_ = os.str();
  }
  Json summary = Summary();
  if (writer_) {
    Event({{"t_s", time_s()}, {"type", "end"}, {"status", status_}});
    writer_->WriteSummary(summary);
  }
  return summary;
}

Json Trial::Summary() const {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  Json j;
  j["status"] = status_;
  j["mode"] = "emulated";
  j["scene"] = scene_.name;
  j["seed"] = scene_.seed;
  j["sim_time_s"] = time_s();
  j["wall_time_s"] = wall;
  j["steps"] = step_;

  Json tr;
  auto mean_deg = [&](int i) -> Json {
    return att_samples_ ? Json(RadToDeg(att_err_sum_rad_[i] / static_cast<double>(att_samples_)))
                        : Json(nullptr);
  };
  tr["roll_err_mean_deg"] = mean_deg(0);
  tr["pitch_err_mean_deg"] = mean_deg(1);
  tr["yaw_err_mean_deg"] = mean_deg(2);
  auto move_deg = [&](int i) -> Json {
    return move_samples_ ? Json(RadToDeg(move_err_sum_rad_[i] / static_cast<double>(move_samples_)))
                         : Json(nullptr);
  };
  tr["cage_move_roll_err_mean_deg"] = move_deg(0);
  tr["cage_move_pitch_err_mean_deg"] = move_deg(1);
  tr["cage_move_yaw_err_mean_deg"] = move_deg(2);
  tr["roll_settle_s"] = MeanOrNull(roll_settle_);
  tr["pitch_settle_s"] = MeanOrNull(pitch_settle_);
  tr["roll_settle_each_s"] = List(roll_settle_);
  tr["pitch_settle_each_s"] = List(pitch_settle_);
  tr["pos_err_rms_m"] = pos_samples_
                            ? Json(std::sqrt(pos_err_sq_sum_ / static_cast<double>(pos_samples_)))
                            : Json(nullptr);
  tr["pos_settle_s"] = MeanOrNull(pos_settle_);
  tr["pos_settle_each_s"] = List(pos_settle_);
  tr["pos_steady_err_m"] =
      pos_steady_err_.empty()
          ? Json(nullptr)
          : Json(*std::max_element(pos_steady_err_.begin(), pos_steady_err_.end()));
  j["tracking"] = tr;

  Json th;
  th["throttle"] = steady_throttle_.empty() ? Json(nullptr) : Json(steady_throttle_);
  th["steady_N"] = steady_thrust_.empty() ? Json(nullptr) : Json(steady_thrust_);
  Json rise = Json::array();
  for (double r : rise_63_) rise.push_back(std::isnan(r) ? Json(nullptr) : Json(r));
  th["rise_63_s"] = rise_63_.empty() ? Json(nullptr) : rise;
  j["thrust"] = th;

  if (cage_samples_ > 0) {
    const double n = static_cast<double>(cage_samples_);
    j["cage"] = {{"pos_err_rms_m", std::sqrt(cage_pos_sq_sum_ / n)},
                 {"att_err_rms_deg", RadToDeg(std::sqrt(cage_att_sq_sum_ / n))}};
  } else {
    j["cage"] = {{"pos_err_rms_m", nullptr}, {"att_err_rms_deg", nullptr}};
  }
  j["contact"] = contacts_.Summary();
  if ((contacts_.has_probe() || contacts_.has_arm())) {
    j["contact"]["energy_real_J"] = energy_real_J_;
    j["contact"]["energy_virtual_J"] = virtual_ ? Json(energy_virtual_J_) : Json(nullptr);
    j["contact"]["energy_injected_J"] =
        virtual_ ? Json(energy_virtual_J_ - energy_real_J_ - dissipated_J_) : Json(nullptr);
  }
  j["passivity"] = virtual_ && (contacts_.has_probe() || contacts_.has_arm())
                       ? Json{{"control", scene_.emulation.passivity_control},
                              {"created_J", created_J_},
                              {"dissipated_J", dissipated_J_},
                              {"observer_J", observer_J_}}
                       : Json(nullptr);
  j["capture"] = contacts_.CaptureSummary();
  j["saturation"] = {{"motor_s", static_cast<double>(motor_sat_steps_) * dt_s_},
                     {"motor_airborne_s", static_cast<double>(motor_sat_airborne_steps_) * dt_s_},
                     {"servo_s", static_cast<double>(servo_sat_steps_) * dt_s_}};
  if (virtual_) {
    Json v = Json::array();
    for (const auto& x : violations_) {
      v.push_back({{"what", x.what},
                   {"first_s", x.first_s},
                   {"duration_s", x.duration_s},
                   {"worst", x.worst},
                   {"limit", x.limit},
                   {"unit", x.unit}});
    }
    j["envelope"] = {{"ok", violations_.empty()}, {"violations", v}};
  } else {
    j["envelope"] = {{"ok", nullptr}, {"violations", nullptr}};
  }
  j["fidelity"] = nullptr;
  j["faults"] = FaultsSummary();
  j["fault_recovery"] = {{"pos_err_m", scene_.fault_recovery.pos_err_m},
                         {"servo_err_deg", scene_.fault_recovery.servo_err_deg},
                         {"hold_s", scene_.fault_recovery.hold_s},
                         {"phantom_dv_m_s", scene_.fault_recovery.phantom_dv_m_s}};
  // How close the runaway-energy check came to firing: the largest excess of the vehicle's
  // mechanical energy over its initial value plus the work put in (≤ 0 but for round-off when
  // the accounting is right; the check fires at 1 J + 5 % of the input), and that input.
  j["guard"] = {{"energy_excess_max_J", step_ > 0 ? Json(energy_excess_max_J_) : Json(nullptr)},
                {"energy_input_J", energy_in_J_}};
  return j;
}

}  // namespace zerog
