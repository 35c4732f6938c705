#include "sim/trial.hpp"

#include <cmath>
#include <numeric>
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

}  // namespace

double Trial::ServoMove::At(double t) const {
  if (duration_s <= 0.0 || t >= t0_s + duration_s) return t >= t0_s ? to_rad : from_rad;
  if (t <= t0_s) return from_rad;
  const double s = (t - t0_s) / duration_s;
  // Minimum-jerk profile: zero velocity and acceleration at both ends.
  const double blend = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  return from_rad + (to_rad - from_rad) * blend;
}

void Trial::PositionMove::At(double t, Vec3& p, Vec3& v, Vec3& a) const {
  if (duration_s <= 0.0 || t >= t0_s + duration_s || t < t0_s) {
    p = t < t0_s ? from_W : to_W;
    v.setZero();
    a.setZero();
    return;
  }
  const double T = duration_s, s = (t - t0_s) / T;
  const double b = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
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
      servos_{Servo(scene.drone.servo, 0.0), Servo(scene.drone.servo, 0.0)},
      log_every_(StepsPerSample(scene.log.rate_hz, scene.physics.dt_s, "log.rate_hz")) {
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

  if (out_dir) {
    writer_ = std::make_unique<RunWriter>(*out_dir);
    writer_->WriteSceneEcho(SceneToYaml(scene_));
  }
  ApplyScript();
  Log(s0);
}

Trial::~Trial() = default;

double Trial::total_thrust_N() const {
  double f = 0.0;
  for (double w : omega_) f += rotors_.Thrust(w);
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
    const double w_start = segment_start_omega_;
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
        segment_ = OpenLoopSegment{t, (th[0] + th[1] + th[2] + th[3]) / 4.0, {}, {}};
        segment_start_omega_ = omega_[0];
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
  if (diverged_ || step_ >= total_steps_) return false;
  const double t = time_s();

  // 1–2. Script and references.
  ApplyScript();
  for (int j = 0; j < 2; ++j) refs_.servo_rad[j] = servo_moves_[j].At(t);
  position_move_.At(t, refs_.p_W, refs_.v_W, refs_.a_W);

  // 3. Control.
  const ControlOutput& u = controller_->Tick(step_, refs_, sensors_->measured());

  // 4. Actuators.
  const DroneState s = drone_->State();
  for (int i = 0; i < 4; ++i) {
    drone_->AddForceAtPoint_B(Vec3(0, 0, rotors_.Thrust(omega_[i])), rotors_.position_B(i));
    drone_->AddTorque_B(Vec3(0, 0, -rotors_.spin(i) * rotors_.DragTorque(omega_[i])));
  }
  servo_torque_[0] = servos_[0].Update(refs_.servo_rad[0], s.alpha_rad, s.alpha_rate_rad_s, dt_s_);
  servo_torque_[1] = servos_[1].Update(refs_.servo_rad[1], s.beta_rad, s.beta_rate_rad_s, dt_s_);
  drone_->AddServoTorques(servo_torque_[0], servo_torque_[1]);
  for (int i = 0; i < 4; ++i) omega_[i] = rotors_.StepOmega(omega_[i], u.throttle[i], dt_s_);

  // 5. Physics.
  world_->Step();
  ++step_;

  // 6. After the step.
  const DroneState s1 = drone_->State();
  CheckDivergence(s1);
  if (diverged_) {
    Log(s1);
    return false;
  }
  const Vec3 accel_W = (s1.v_W - prev_v_W_) / dt_s_;
  prev_v_W_ = s1.v_W;
  sensors_->Update(step_, s1, accel_W);
  UpdateMetrics(s1);
  if (step_ % log_every_ == 0) Log(s1);
  return step_ < total_steps_;
}

void Trial::CheckDivergence(const DroneState& s) {
  auto fail = [&](const std::string& body, const std::string& what) {
    diverged_ = true;
    status_ = "diverged: step " + std::to_string(step_) + " (t = " + std::to_string(time_s()) +
              " s), " + body + ": " + what;
    Event({{"t_s", time_s()}, {"type", "diverged"}, {"reason", status_}});
  };
  const bool finite = s.p_W.allFinite() && s.v_W.allFinite() && s.w_W.allFinite() &&
                      s.R_WB.allFinite() && std::isfinite(s.alpha_rad) &&
                      std::isfinite(s.beta_rad) && std::isfinite(s.alpha_rate_rad_s) &&
                      std::isfinite(s.beta_rate_rad_s);
  if (!finite) return fail("fuselage", "state is NaN or Inf");
  // Runaway: speeds no lab flight reaches (the vehicle's own limits are far below these).
  if (s.v_W.norm() > 100.0)
    return fail("fuselage", "speed " + std::to_string(s.v_W.norm()) + " m/s exceeds 100 m/s");
  if (s.w_W.norm() > 500.0)
    return fail("fuselage",
                "angular speed " + std::to_string(s.w_W.norm()) + " rad/s exceeds 500 rad/s");
  if (std::abs(s.alpha_rate_rad_s) > 500.0)
    return fail("inner ring", "joint rate exceeds 500 rad/s");
  if (std::abs(s.beta_rate_rad_s) > 500.0) return fail("cage", "joint rate exceeds 500 rad/s");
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

void Trial::Log(const DroneState& s) {
  const Euler e = EulerFromRotation(s.R_WB);
  const ControlOutput& u = controller_->output();
  const Quat q = ContinuousQuat(s.R_WC(), prev_q_log_);
  prev_q_log_ = q;
  const Vec3 wc = s.w_cage_W();
  const double mode = static_cast<double>(refs_.mode);
  const bool open = refs_.mode == FlightMode::kOpenLoop;
  const double nan = std::nan("");
  // Attitude references do not exist in open-loop mode: logged as NaN there.
  const double row[] = {time_s(),
                        s.p_W.x(),
                        s.p_W.y(),
                        s.p_W.z(),
                        refs_.p_W.x(),
                        refs_.p_W.y(),
                        refs_.p_W.z(),
                        s.v_W.x(),
                        s.v_W.y(),
                        s.v_W.z(),
                        RadToDeg(e.roll_rad),
                        RadToDeg(e.pitch_rad),
                        RadToDeg(e.yaw_rad),
                        open ? nan : RadToDeg(u.attitude_ref.roll_rad),
                        open ? nan : RadToDeg(u.attitude_ref.pitch_rad),
                        open ? nan : RadToDeg(u.attitude_ref.yaw_rad),
                        s.w_B.x(),
                        s.w_B.y(),
                        s.w_B.z(),
                        RadToDeg(s.alpha_rad),
                        RadToDeg(s.beta_rad),
                        RadToDeg(refs_.servo_rad[0]),
                        RadToDeg(refs_.servo_rad[1]),
                        servo_torque_[0],
                        servo_torque_[1],
                        total_thrust_N(),
                        open ? nan : u.thrust_N,
                        omega_[0],
                        omega_[1],
                        omega_[2],
                        omega_[3],
                        u.throttle[0],
                        u.throttle[1],
                        u.throttle[2],
                        u.throttle[3],
                        u.feedforward_B.x(),
                        u.feedforward_B.y(),
                        u.feedforward_B.z(),
                        s.p_W.x(),
                        s.p_W.y(),
                        s.p_W.z(),
                        q.w(),
                        q.x(),
                        q.y(),
                        q.z(),
                        s.v_W.x(),
                        s.v_W.y(),
                        s.v_W.z(),
                        wc.x(),
                        wc.y(),
                        wc.z(),
                        static_cast<double>(!open && u.mix.saturated()),
                        mode};
  static const std::vector<std::string> kColumns = {"t_s",
                                                    "x_m",
                                                    "y_m",
                                                    "z_m",
                                                    "x_ref_m",
                                                    "y_ref_m",
                                                    "z_ref_m",
                                                    "vx_m_s",
                                                    "vy_m_s",
                                                    "vz_m_s",
                                                    "roll_deg",
                                                    "pitch_deg",
                                                    "yaw_deg",
                                                    "roll_ref_deg",
                                                    "pitch_ref_deg",
                                                    "yaw_ref_deg",
                                                    "p_rad_s",
                                                    "q_rad_s",
                                                    "r_rad_s",
                                                    "servo1_deg",
                                                    "servo2_deg",
                                                    "servo1_ref_deg",
                                                    "servo2_ref_deg",
                                                    "servo1_torque_Nm",
                                                    "servo2_torque_Nm",
                                                    "thrust_N",
                                                    "thrust_ref_N",
                                                    "omega1_rad_s",
                                                    "omega2_rad_s",
                                                    "omega3_rad_s",
                                                    "omega4_rad_s",
                                                    "throttle1",
                                                    "throttle2",
                                                    "throttle3",
                                                    "throttle4",
                                                    "ff_x_Nm",
                                                    "ff_y_Nm",
                                                    "ff_z_Nm",
                                                    "cage_x_m",
                                                    "cage_y_m",
                                                    "cage_z_m",
                                                    "cage_qw",
                                                    "cage_qx",
                                                    "cage_qy",
                                                    "cage_qz",
                                                    "cage_vx_m_s",
                                                    "cage_vy_m_s",
                                                    "cage_vz_m_s",
                                                    "cage_wx_rad_s",
                                                    "cage_wy_rad_s",
                                                    "cage_wz_rad_s",
                                                    "motor_saturated",
                                                    "mode"};
  static_assert(sizeof(row) / sizeof(row[0]) == 53);
  if (!writer_) return;
  if (step_ == 0) writer_->WriteHeader(kColumns);
  writer_->WriteRow(row, sizeof(row) / sizeof(row[0]));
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

  j["cage"] = {{"pos_err_rms_m", nullptr}, {"att_err_rms_deg", nullptr}};
  j["contact"] = {{"count", nullptr},
                  {"peak_force_N", nullptr},
                  {"impulse_Ns", nullptr},
                  {"rebounds", nullptr},
                  {"first_s", nullptr}};
  j["capture"] = {{"captured", nullptr},
                  {"time_s", nullptr},
                  {"residual_lin_vel_m_s", nullptr},
                  {"residual_ang_vel_deg_s", nullptr}};
  j["saturation"] = {{"motor_s", static_cast<double>(motor_sat_steps_) * dt_s_},
                     {"motor_airborne_s", static_cast<double>(motor_sat_airborne_steps_) * dt_s_},
                     {"servo_s", static_cast<double>(servo_sat_steps_) * dt_s_}};
  j["envelope"] = {{"ok", nullptr}, {"violations", nullptr}};
  j["fidelity"] = nullptr;
  return j;
}

}  // namespace zerog
