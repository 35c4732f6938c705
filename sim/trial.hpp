// The emulated trial: the drone in the lab emulating the target. Trial::Step() is the whole
// simulation loop; one tick of dt_s, in this order (docs/design.md §7):
//   1. script      entries with t_s <= t take effect; faults start and end  (ScriptRunner,
//                  FaultInjector)
//   2. references  in emulate mode from the virtual body and the attitude allocator on the
//                  measured tilt (ZeroGEmulator); otherwise along the scripted moves
//   3. control     FlightController::Tick on the latest measurements (each loop at its rate)
//   4. actors      the probe or the arm advances (Actors); then the contact pipeline computes
//                  the wrench on the cage at the current state (CageContacts)
//   5. actuators   rotor thrust and drag, servo torques, the contact wrench; Ω advanced
//   6. physics     one Bullet step
//   7. sensing     the F/T sensor samples the contact; contact and capture events; the
//                  emulator's admittance step drives the virtual body
//   8. guard       every body, the contact wrench and the energy (DivergenceGuard); crash
//   9. after       sensors sample the new state; fault recovery; metrics (TrialMetrics); the
//                  emulator's envelope and tracking
//  10. record      a row of timeseries.csv at log.rate_hz (Recorder)
// Faults act where the real fault would: rotor thrust at step 5, servo commands and torques at
// step 5, sensors at steps 7 and 9. Without faults none of these paths changes a bit.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>

#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/flight_law.hpp"
#include "robot/ft_sensor.hpp"
#include "robot/rotors.hpp"
#include "robot/sensors.hpp"
#include "robot/servo.hpp"
#include "robot/zero_g_emulator.hpp"
#include "sim/cage_shadow.hpp"
#include "sim/fault_injector.hpp"
#include "sim/feasibility.hpp"
#include "sim/script_runner.hpp"
#include "sim/trial_base.hpp"
#include "sim/trial_metrics.hpp"
#include "sim/verdict.hpp"
#include "sim/world.hpp"

namespace zerog {

class Trial : public TrialBase {
 public:
  // With `out_dir`, the run's files are written there; without, nothing touches the disk.
  explicit Trial(const SceneSpec& scene,
                 const std::optional<std::filesystem::path>& out_dir = std::nullopt);
  ~Trial() override;

  bool Step() override;
  Json Run() override;
  // summary.json as it stands now (Run writes it at the end), and as Run wrote it.
  TrialSummary Summary() const;
  const TrialSummary& summary() const { return summary_; }
  RunSummary record() const override { return summary_; }

  bool crashed() const { return status_.outcome == Outcome::kCrashed; }
  DroneState state() const { return drone_->State(); }
  const ControlOutput& control() const {
    return flight_law_ ? flight_law_->output() : controller_->output();
  }
  // Replaces the paper's flight controller (before the first step).
  void SetFlightLaw(std::unique_ptr<FlightLaw> law) { flight_law_ = std::move(law); }
  const RotorSet& rotors() const { return rotors_; }
  double total_thrust_N() const;
  DroneBody& drone() { return *drone_; }
  const Measurements& measured() const { return sensors_->measured(); }
  const ZeroGEmulator& emulator() const { return emulator_; }
  // The fidelity verdict (after Run; faithful before).
  const FidelityVerdict& verdict() const { return verdict_; }
  const FreeBody* virtual_body() const override { return emulator_.virtual_body(); }
  const std::array<double, 4>& omega_rad_s() const { return omega_; }
  // Hands the cage's state of every step to `shadow` until the first contact (before Run;
  // --mode both's contact twin follows it). Closed at the first contact or at the end.
  void ShadowInto(CageShadow* shadow) { shadow_ = shadow; }
  // The virtual body's states at the cage log's instants from the release on (the cage log's
  // samples before it have none): what the sensed wrench made of each contact, before the
  // vehicle's tracking of it.
  const std::vector<CageSample>& virtual_log() const { return virtual_log_; }

 private:
  bool emulating() const { return refs_.mode == FlightMode::kEmulate && emulator_.released(); }
  // The stages of Step, in order.
  void ApplyScriptAndFaults(double t_s);
  void SetReferences(double t_s);
  // Each state comes with its RingFrames (built once per state, not once per use); a step
  // that starts from the state the last one ended in reuses that one's.
  RingFrames FramesOf(const DroneState& s) const;
  void StepActorsAndContact(double t_s, const DroneState& s, const RingFrames& f);
  void ApplyActuators(const DroneState& s, const ControlOutput& u);
  void SenseAndAdmit(const DroneState& s, const RingFrames& f);
  bool Guard(const DroneState& before, const RingFrames& f_before, const DroneState& after,
             const RingFrames& f_after);
  void AfterStep(const DroneState& s, const RingFrames& f);
  void Log(const DroneState& s, const RingFrames& f);

  // Divergence guard: every body, the contact wrench, then the runaway-energy bound.
  void CheckDivergence(const DroneState& before, const RingFrames& f_before,
                       const DroneState& after, const RingFrames& f_after);
  // Mechanical energy of the vehicle: kinetic plus m g z, J.
  double MechanicalEnergy_J(const DroneState& s, const RingFrames& f) const;
  // Power of the rotors, servos and contact wrench applied this step, at state x, each term's
  // sum over its sources, W (rotors, servos, contact); arm_W: the rotors' positions relative
  // to the centre in x, world frame.
  std::array<double, 3> InputPower_W(const DroneState& x, const RingFrames& f,
                                     const std::array<Vec3, 4>& arm_W) const;
  void CheckCrash(const DroneState& s, const Vec3& v_before_W);
  // The final status of a trial that ran to its end: an unrecovered fault, else an envelope
  // violation, else ok.
  void FinalStatus();
  void EnvelopeEvents();
  // Parts of the summary: contact.* with the emulator's energy, envelope.*, passivity.*.
  ContactSummary ContactFigures() const;
  EnvelopeSummary Envelope() const;
  std::optional<PassivitySummary> Passivity() const;

  std::unique_ptr<World> world_;
  std::unique_ptr<DroneBody> drone_;
  RotorSet rotors_;
  std::array<Servo, 2> servos_;
  std::unique_ptr<Sensors> sensors_;
  std::unique_ptr<FlightController> controller_;
  std::unique_ptr<FlightLaw> flight_law_;  // set: flies instead of controller_
  ForceTorqueSensor ft_;
  ZeroGEmulator emulator_;
  TrialMetrics metrics_;
  FaultInjector faults_;
  std::unique_ptr<ScriptRunner> script_;
  FidelityMonitor fidelity_;
  FidelityVerdict verdict_;  // decided at the end of Run
  TrialSummary summary_;     // written at the end of Run

  EventSink sink_;  // the parts' events, to events.jsonl
  References refs_;
  std::array<double, 4> omega_{};
  double omega_decay_;  // the rotor speeds' decay over one step, exp(−dt / T_m)
  std::array<double, 2> servo_torque_{};
  Vec3 applied_force_W_{Vec3::Zero()}, applied_torque_W_{Vec3::Zero()};
  CageShadow* shadow_{nullptr};
  Vec3 prev_v_W_{Vec3::Zero()};
  std::optional<double> contact_rate_lag_max_rad_s_;  // cage.contact_rate_lag_max_deg_s
  std::optional<double> touch_rate_lag_max_rad_s_;    // cage.touch_rate_lag_max_deg_s
  std::optional<double> touch_body_lag_max_rad_s_;    // cage.touch_body_rate_lag_max_deg_s
  Quat prev_q_log_{Quat::Identity()};
  std::vector<CageSample> virtual_log_;
  DroneState after_{};                      // the state the last step ended in ...
  std::optional<RingFrames> after_frames_;  // ... and its frames (none before the first step)

  // Divergence guard: what was applied this step (for the work), the energy bound.
  std::array<Vec3, 4> rotor_force_W_{}, rotor_torque_W_{};
  std::array<Vec3, 4> rotor_arm_W_{};  // rotor positions relative to the centre, at the start
  double energy0_J_{0.0}, energy_in_J_{0.0};
  double energy_excess_max_J_{-std::numeric_limits<double>::infinity()};
  bool airborne_{false};  // the vehicle has left the floor
};

}  // namespace zerog
