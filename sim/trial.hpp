// One trial: the state of a running scene and the one function that advances it.
//
// Trial::Step() is the whole simulation loop. One tick of dt_s, in this order:
//   1. script      entries with t_s <= t take effect (events.jsonl: "script")
//   2. references  servo commands along their minimum-jerk moves
//   3. control     FlightController::Tick on the latest measurements (each loop at its rate)
//   4. actuators   rotor thrust and drag torque from the current Ω at the rotor positions;
//                  servo torques from the servos' PID on their joints; Ω advanced by eq. (10)
//   5. physics     one Bullet step
//   6. after       t += dt; sensors sample the new state; divergence guard; metrics; log row
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/rotors.hpp"
#include "robot/sensors.hpp"
#include "robot/servo.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene.hpp"
#include "sim/world.hpp"

namespace zerog {

class Trial {
 public:
  // With `out_dir`, the run's files are written there; without, nothing touches the disk.
  explicit Trial(const SceneSpec& scene,
                 const std::optional<std::filesystem::path>& out_dir = std::nullopt);
  ~Trial();

  // Advances one tick. Returns false once the trial has ended (duration reached or diverged).
  bool Step();
  // Steps to the end and writes summary.json. Returns the summary.
  Json Run();

  bool diverged() const { return diverged_; }
  const std::string& status() const { return status_; }
  Json Summary() const;

  double time_s() const { return static_cast<double>(step_) * dt_s_; }
  std::int64_t steps() const { return step_; }
  DroneState state() const { return drone_->State(); }
  const ControlOutput& control() const { return controller_->output(); }
  const References& references() const { return refs_; }
  const std::array<double, 4>& omega_rad_s() const { return omega_; }
  const std::array<double, 2>& servo_torque_Nm() const { return servo_torque_; }
  double total_thrust_N() const;
  DroneBody& drone() { return *drone_; }
  const RotorSet& rotors() const { return rotors_; }
  const Measurements& measured() const { return sensors_->measured(); }

 private:
  struct ServoMove {
    double from_rad{0.0}, to_rad{0.0}, t0_s{0.0}, duration_s{0.0};
    double At(double t) const;
  };
  struct PositionMove {
    Vec3 from_W{Vec3::Zero()}, to_W{Vec3::Zero()};
    double t0_s{0.0}, duration_s{0.0};
    // Reference position, velocity and acceleration at t.
    void At(double t, Vec3& p, Vec3& v, Vec3& a) const;
  };
  struct StepTracker {  // settling of one setpoint step
    double t0_s, size, last_outside_s;
    bool open;
    Vec3 target{Vec3::Zero()};  // position steps: the final setpoint
  };
  struct OpenLoopSegment {
    double t0_s, throttle;
    std::vector<double> omega1, thrust;
  };

  void ApplyScript();
  void Event(Json e);
  void CheckDivergence(const DroneState& s);
  void UpdateMetrics(const DroneState& s);
  void CloseTrackers(std::vector<StepTracker>& trackers, std::vector<std::optional<double>>& out);
  void CloseOpenLoopSegment();
  void Log(const DroneState& s);
  void Flag(bool now, bool& was, const char* what);

  SceneSpec scene_;
  double dt_s_;
  std::int64_t total_steps_;
  std::int64_t step_{0};
  std::unique_ptr<World> world_;
  std::unique_ptr<DroneBody> drone_;
  RotorSet rotors_;
  std::array<Servo, 2> servos_;
  std::unique_ptr<Sensors> sensors_;
  std::unique_ptr<FlightController> controller_;
  std::unique_ptr<RunWriter> writer_;
  int log_every_;

  References refs_;
  std::size_t next_entry_{0};
  std::array<ServoMove, 2> servo_moves_;
  PositionMove position_move_;
  std::array<double, 4> omega_{};
  std::array<double, 2> servo_torque_{};
  Vec3 prev_v_W_{Vec3::Zero()};
  Quat prev_q_log_{Quat::Identity()};

  bool diverged_{false};
  std::string status_{"ok"};
  std::chrono::steady_clock::time_point wall_start_;

  // Metrics.
  double att_err_sum_rad_[3]{0, 0, 0};
  std::int64_t att_samples_{0};
  double move_err_sum_rad_[3]{0, 0, 0};  // while a cage move is in progress (and 0.5 s after)
  std::int64_t move_samples_{0};
  double pos_err_sq_sum_{0.0};
  std::int64_t pos_samples_{0};
  std::vector<StepTracker> roll_steps_, pitch_steps_, pos_steps_;
  std::vector<std::optional<double>> roll_settle_, pitch_settle_, pos_settle_;
  std::vector<double> pos_steady_err_;
  std::int64_t motor_sat_steps_{0}, motor_sat_airborne_steps_{0}, servo_sat_steps_{0};
  bool motor_sat_{false};
  std::array<bool, 2> servo_sat_{};
  std::optional<OpenLoopSegment> segment_;
  std::vector<double> steady_thrust_, steady_throttle_, rise_63_;
  double segment_start_omega_{0.0};
};

}  // namespace zerog
