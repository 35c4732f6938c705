// The zero-g emulator (docs/design.md §4): what makes a hovering drone behave, at its cage, like
// a weightless free body. Four parts, each stepped by the trial at its stage of the step:
//
//   release      the virtual free body starts from the target's initial state; the attitude
//                allocator starts from the servo and yaw commands in force
//   references   position, velocity and acceleration for the flight controller from the virtual
//                body; yaw and servo angles from the allocator (on the measured tilt), each
//                servo angle offset so that its loop adds the torque the cage lacks against
//                the target's inertia under the sensed torque (servo torque feedforward)
//   admittance   the F/T sensor's wrench drives the virtual body over one step; the passivity
//                observer books the energy it received beyond the contact's work on the real
//                cage, and the passivity controller damps the virtual body to take it out
//   envelope     what the references ask of the vehicle against what it has (gimbal lock,
//                servo range and rate, yaw rate, sustained rotor saturation)
//
// It knows nothing of Bullet, files or the scene: it sees sensed quantities and commands.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "robot/allocator.hpp"
#include "robot/controller.hpp"
#include "robot/free_body.hpp"
#include "robot/servo.hpp"

namespace zerog {

struct EmulationSpec {
  // Time-domain passivity control on the admittance loop: when the observer sees the virtual
  // body gaining energy the contact did not deliver, a damping force on the virtual body takes
  // it out again (up to max_passivity_damping_Ns_m).
  bool passivity_control{false};
  double max_passivity_damping_Ns_m{50.0};
  // Below this angle between the cage x axis and the plane normal to the vehicle's yaw axis
  // (the gimbal-lock neighbourhood of the allocator) the yaw is held and the violation logged.
  double lock_threshold_deg{5.0};
  // Before the release the script brings the cage (servos and yaw) to the target's initial
  // attitude along minimum-jerk moves of this length, ending at the release, so that a target
  // that starts tilted or yawed is released without a step in the servo and yaw commands.
  double align_s{2.0};
  // Servo torque feedforward: each servo command carries the torque its joint must add to the
  // contact's for the cage to turn as the virtual body does (the cage and ring are lighter than
  // most targets, so the contact alone would spin them too fast, and the virtual body's angular
  // acceleration needs a torque the position loop would only give from an error).
  bool servo_torque_feedforward{true};
  // Wrench-lag compensation: the virtual body answers a contact VehicleLimits::wrench_lag_s late
  // (the F/T sensor's delay and filter, and the admittance stepping after the physics), so the
  // position and velocity references are its state carried that far ahead at its acceleration.
  // Without it the position loop took the virtual body's lag in a strike for a tracking error
  // and asked for a tilt that the attitude loop delivered after the strike, slowing the cage
  // off its virtual body by 2-3 mm/s (probe_offset at 1e3 N/m: restitution 0.035 off, 0.025
  // with it; docs/fidelity_levers.md, "The strike's reference lag").
  bool wrench_lag_compensation{true};
};

// One limit of the vehicle that the references asked past, over the whole trial.
struct EnvelopeViolation {
  std::string what, unit;
  double first_s{0.0}, duration_s{0.0}, worst{0.0}, limit{0.0};
  bool active{false};
};

// A violation starting or ending at t_s (the trial writes it as an event).
struct EnvelopeChange {
  double t_s{0.0};
  bool start{false};
  std::string what, unit;
  double value{0.0}, limit{0.0};
};

// The vehicle's limits the envelope checks against.
struct VehicleLimits {
  double servo_speed_rad_s[2]{0.0, 0.0};  // no-load speed of each servo
  double yaw_rate_deg_s{0.0};             // the attitude loop's rate limit
  double cage_radius_m{0.0};              // lever arm of the passivity damping's torque
  double vehicle_mass_kg{0.0};            // what the contact pushes besides the rotors
  // How late the virtual body answers the contact on the real cage: the F/T sensor's delay, its
  // low-pass's group delay 1/(2π f_c), half of its sample period beyond the step's, and the
  // step the admittance runs after the physics (2.8 ms at the defaults).
  double wrench_lag_s{0.0};
  // What each servo turns, about its own axis: servo 1 the inner ring with the cage (about the
  // inner ring's y), servo 2 the cage (principal, cage frame) about its x.
  double inner_ring_inertia_y_kg_m2{0.0};
  Vec3 cage_inertia_kg_m2{Vec3::Zero()};
};

class ZeroGEmulator {
 public:
  ZeroGEmulator(const EmulationSpec& spec, const ServoSpec& servo1, const ServoSpec& servo2,
                const VehicleLimits& limits, double dt_s);

  // Release: the virtual body starts from `target`, the allocator from the commands in force.
  void Release(double t_s, const TargetSpec& target, const References& refs);
  double release_s() const { return release_s_; }
  bool released() const { return virtual_.has_value(); }
  // The virtual body (null before the release).
  const FreeBody* virtual_body() const { return virtual_ ? &*virtual_ : nullptr; }

  // References for this step from the virtual body and the allocator. force_C: the F/T
  // sensor's force in the cage frame; tilt: the measured roll and pitch of the vehicle.
  // torque_C: the sensor's torque, for the servo torque feedforward; `held`: a gripper holds
  // the cage (the feedforward then fades out, see AddServoTorqueFeedforward).
  void SetReferences(const Vec3& force_C, const Vec3& torque_C, const Euler& tilt, bool held,
                     References& refs);

  // The contact's work on the real cage over the step (the passivity observer's reference):
  // wrench in the world frame, the cage's velocity and angular velocity at the step's start.
  void AddRealWork(const Vec3& force_W, const Vec3& torque_W, const Vec3& v_W,
                   const Vec3& w_cage_W);
  // Admittance: the sensed wrench (cage frame) drives the virtual body over one step, with the
  // passivity observer and controller. `no_contact`: nothing touches the cage, so whatever the
  // sensor reports is a bias (booked as phantom velocity when `track_phantom`).
  void Admittance(const Vec3& force_C, const Vec3& torque_C, bool no_contact, bool track_phantom);

  // Envelope checks on the references of this step and the cage's tracking of the virtual body
  // (counted from metrics_from_s). `rotors_saturated`: the mixer clipped this step.
  void Track(double t_s, const Vec3& cage_p_W, const Mat3& R_WC, const References& refs,
             bool rotors_saturated, double metrics_from_s);
  // Violations that started or ended since the last call, in order.
  std::vector<EnvelopeChange> TakeEnvelopeChanges();

  // The first active violation (the arm may abort on it), or null.
  const EnvelopeViolation* active_violation() const;
  const std::vector<EnvelopeViolation>& violations() const { return violations_; }

  // Energy bookkeeping, J: the contact's work on the real cage and the sensed wrench's on the
  // virtual body, the passivity observer, what the controller took out and the largest
  // creation seen.
  double energy_real_J() const { return energy_real_J_; }
  double energy_virtual_J() const { return energy_virtual_J_; }
  double observer_J() const { return observer_J_; }
  double dissipated_J() const { return dissipated_J_; }
  double created_J() const { return created_J_; }
  // Velocity the F/T reading gave the virtual body while nothing touched the cage.
  const Vec3& phantom_v_W() const { return phantom_v_W_; }

  // The cage's error against the virtual body at the last Track: distance, and rotation angle.
  double pos_err_m() const { return pos_err_m_; }
  double att_err_rad() const { return att_err_rad_; }
  // Energy the emulator created so far: what the virtual body received beyond the contact's
  // work on the real cage, less what the passivity controller took out, J.
  double energy_injected_J() const { return energy_virtual_J_ - energy_real_J_ - dissipated_J_; }

  // Cage tracking of the virtual body, RMS since metrics_from_s (nullopt: no sample yet).
  std::optional<double> cage_pos_err_rms_m() const;
  std::optional<double> cage_att_err_rms_deg() const;

 private:
  void AddServoTorqueFeedforward(const Vec3& torque_C, bool held, References& refs);
  void Envelope(double t_s, const char* what, bool now, double value, double limit,
                const char* unit);

  EmulationSpec spec_;
  VehicleLimits limits_;
  double dt_s_;
  std::optional<FreeBody> virtual_;
  AttitudeAllocator allocator_;
  Allocation alloc_;
  // The allocation with the vehicle level, whose yaw is differentiated for the yaw-rate
  // feedforward: the measured tilt's noise, which the tilted solution carries, would come out
  // of the difference multiplied by the step rate.
  Allocation level_alloc_;  // its residual_rad is not kept (never read)
  Mat3 level_frame_;        // the level solve's tilt frame, TiltFrame(0, 0)
  std::array<double, 2> prev_servo_ref_{};
  // The servos' position loops (kp, kd) and the feedforward's angle offsets on their commands.
  std::array<double, 2> servo_kp_{}, servo_kd_{};
  std::array<double, 2> servo_ff_rad_{};
  double prev_yaw_ref_{0.0};
  double rotor_sat_run_s_{0.0};  // length of the current run of saturated steps
  std::vector<EnvelopeViolation> violations_;
  std::vector<EnvelopeChange> changes_;
  double energy_real_J_{0.0}, energy_virtual_J_{0.0};
  double observer_J_{0.0}, dissipated_J_{0.0}, created_J_{0.0};
  Vec3 phantom_v_W_{Vec3::Zero()};
  double release_s_{0.0};
  double pos_err_m_{0.0}, att_err_rad_{0.0};
  double cage_pos_sq_sum_{0.0}, cage_att_sq_sum_{0.0};
  std::int64_t cage_samples_{0};
};

}  // namespace zerog
