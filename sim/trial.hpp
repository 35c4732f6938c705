// One trial: the state of a running scene and the one function that advances it.
//
// Trial::Step() is the whole simulation loop. One tick of dt_s, in this order:
//   1. script      entries with t_s <= t take effect (events.jsonl: "script")
//   2. references  servo commands along their minimum-jerk moves
//   3. control     FlightController::Tick on the latest measurements (each loop at its rate)
//   4. actuators   rotor thrust and drag torque from the current Ω at the rotor positions;
//                  servo torques from the servos' PID on their joints; Ω advanced by eq. (10)
//   5. physics     one Bullet step
//   6. after       t += dt; the virtual free body advances (emulate mode); divergence guard
//                  (every body, contact wrench, runaway energy); crash check; sensors sample
//                  the new state; fault outcomes; envelope checks and metrics; log row
// Faults (sim/faults.hpp) take effect at step 1, after the script, and act where the real
// fault would: rotor thrust at step 4, servo commands and torques at step 4, sensors at step 6.
// Without faults none of these paths changes a bit of the nominal trial.
// In emulate mode step 2 takes position, velocity and acceleration from the virtual free body
// and the yaw and servo commands from the attitude allocator, on the measured tilt.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/allocator.hpp"
#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/free_body.hpp"
#include "robot/ft_sensor.hpp"
#include "robot/rotors.hpp"
#include "robot/sensors.hpp"
#include "robot/servo.hpp"
#include "sim/cage_contacts.hpp"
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
  bool crashed() const { return crashed_; }
  const std::string& status() const { return status_; }
  Json Summary() const;

  double time_s() const { return static_cast<double>(step_) * dt_s_; }
  std::int64_t steps() const { return step_; }
  DroneState state() const { return drone_->State(); }
  const ControlOutput& control() const { return controller_->output(); }
  double total_thrust_N() const;
  DroneBody& drone() { return *drone_; }
  const Measurements& measured() const { return sensors_->measured(); }

  // Cage pose at every log tick, for comparisons between trials (fidelity).
  struct CageSample {
    double t_s;
    Vec3 p_W;
    Quat q_WC;
    Vec3 v_W;
    Vec3 w_W;
  };
  const CageContacts& contacts() const { return contacts_; }
  const std::vector<CageSample>& cage_log() const { return cage_log_; }
  // The virtual free body the cage emulates (null before its release), and the rotor speeds.
  const FreeBody* virtual_body() const { return virtual_ ? &*virtual_ : nullptr; }
  const std::array<double, 4>& omega_rad_s() const { return omega_; }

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
    double omega1_start_rad_s;  // rotor 1 speed at the throttle step
    std::vector<double> omega1, thrust;
  };

  // One injected fault while the trial runs, and what followed it.
  struct FaultRun {
    FaultSpec spec;
    double end_s;  // t_s + duration_s, or +inf
    bool active{false}, started{false}, ended{false};
    double peak_pos_err_m{0.0}, last_pos_err_m{0.0};
    double peak_servo_err_deg{0.0}, last_servo_err_deg{0.0};
    std::optional<double> within_since_s, recovered_s;
    bool assessed{false};  // a position reference was in force after the fault ended
    Vec3 phantom_v0_W{Vec3::Zero()};
  };

  void ApplyScript();
  // Starts and ends faults whose time has come, then sets every actuator and sensor they touch.
  void ApplyFaults();
  void TrackFaults(const DroneState& s);
  Json FaultsSummary() const;
  void Event(Json e);
  void CheckDivergence(const DroneState& before, const DroneState& after);
  // Mechanical energy of the vehicle: kinetic plus m g z, J.
  double MechanicalEnergy_J(const DroneState& s) const;
  // Power of the rotors, servos and contact wrench applied this step, at state x, each term's
  // sum over its sources, W (rotors, servos, contact).
  std::array<double, 3> InputPower_W(const DroneState& x) const;
  void CheckCrash(const DroneState& s, const Vec3& v_before_W);
  void UpdateMetrics(const DroneState& s);
  void CloseTrackers(std::vector<StepTracker>& trackers, std::vector<std::optional<double>>& out);
  void CloseOpenLoopSegment();
  void Log(const DroneState& s);
  void Flag(bool now, bool& was, const char* what);
  // Records that the reference left what the vehicle can follow (or came back).
  void Envelope(const char* what, bool now, double value, double limit, const char* unit);
  void UpdateEmulation(const DroneState& s);
  // The sensed wrench drives the virtual body over one step; passivity observer and controller.
  void AdmittanceStep();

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
  std::optional<FreeBody> virtual_;
  AttitudeAllocator allocator_;
  Allocation alloc_;
  std::array<double, 2> prev_servo_ref_{};
  double rotor_sat_run_s_{0.0};  // length of the current run of saturated steps
  double prev_yaw_ref_{0.0};
  struct Violation {
    std::string what, unit;
    double first_s{0.0}, duration_s{0.0}, worst{0.0}, limit{0.0};
    bool active{false};
  };
  std::vector<Violation> violations_;
  double cage_pos_sq_sum_{0.0}, cage_att_sq_sum_{0.0};
  std::int64_t cage_samples_{0};
  std::vector<CageSample> cage_log_;
  CageContacts contacts_;
  ForceTorqueSensor ft_;
  Vec3 applied_force_W_{Vec3::Zero()}, applied_torque_W_{Vec3::Zero()};
  // Energy the contact puts into the real cage and into the virtual body (sensed wrench), the
  // passivity observer (energy the admittance loop created) and what the controller removed.
  double energy_real_J_{0.0}, energy_virtual_J_{0.0};
  double observer_J_{0.0}, dissipated_J_{0.0}, created_J_{0.0};
  std::vector<std::string> log_names_;
  std::array<double, 160> log_row_{};
  bool header_written_{false};
  Vec3 prev_v_W_{Vec3::Zero()};
  Quat prev_q_log_{Quat::Identity()};

  // Faults: each one's state; their combined effect on rotors, servos and the F/T sensor.
  std::vector<FaultRun> faults_;
  std::size_t next_fault_{0};
  std::array<double, 4> rotor_gain_{1.0, 1.0, 1.0, 1.0};  // thrust and drag kept per rotor
  std::array<std::optional<double>, 2> servo_hold_rad_;   // stalled servo: angle it holds
  std::array<bool, 2> servo_limp_{};
  Vec3 phantom_v_W_{Vec3::Zero()};  // velocity the F/T reading gave the virtual body, no contact

  // Divergence guard: what was applied this step (for the work), the energy bound.
  std::array<Vec3, 4> rotor_force_W_{}, rotor_torque_W_{};
  double energy0_J_{0.0}, energy_in_J_{0.0};
  double energy_excess_max_J_{-std::numeric_limits<double>::infinity()};

  bool airborne_{false};  // the vehicle has left the floor
  bool crashed_{false};
  bool diverged_{false};
  bool aborted_{false};  // the capture planner gave up: the trial ends with its reason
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
};

}  // namespace zerog
