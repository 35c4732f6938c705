// Faults injected from the scene (the `faults:` list) and what counts as recovering from one.
//
//   faults:
//     - {type: rotor_loss, rotor: 2, t_s: 3.0, thrust_fraction: 0.5}   # keeps 50 % of its thrust
//     - {type: rotor_failure, rotor: 1, t_s: 3.0}                      # no thrust, no drag torque
//     - {type: servo_stall, servo: 1, t_s: 2.0, duration_s: 1.0}       # mode: hold (default) |
//     limp
//     - {type: sensor_dropout, sensor: mocap, t_s: 3.0, duration_s: 0.5}
//     - {type: sensor_freeze, sensor: attitude, t_s: 3.0, duration_s: 0.2}
//     - {type: ft_bias, t_s: 4.0, force_N: [0.5, 0, 0], torque_Nm: [0, 0, 0]}
//
// Every fault starts at t_s and lasts duration_s (unset: to the end of the trial). Each key
// belongs to the types named beside it below; a key given to another type, a missing required
// key, or a value outside its range is a scene error at that key. The ideal reference (sim/
// ideal.hpp) has no drone, so faults act on the emulated trial only.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "robot/sensors.hpp"

namespace zerog {

enum class FaultType {
  kRotorLoss,
  kRotorFailure,
  kServoStall,
  kSensorDropout,
  kSensorFreeze,
  kFtBias
};
inline const EnumNames<FaultType> kFaultTypeNames = {
    {"rotor_loss", FaultType::kRotorLoss},       {"rotor_failure", FaultType::kRotorFailure},
    {"servo_stall", FaultType::kServoStall},     {"sensor_dropout", FaultType::kSensorDropout},
    {"sensor_freeze", FaultType::kSensorFreeze}, {"ft_bias", FaultType::kFtBias}};

// A stalled servo either holds the angle it had when it stalled and ignores new commands
// (stripped command link, seized gear train), or goes limp (no torque: the joint swings freely).
enum class StallMode { kHold, kLimp };
inline const EnumNames<StallMode> kStallModeNames = {{"hold", StallMode::kHold},
                                                     {"limp", StallMode::kLimp}};

struct FaultSpec {
  std::optional<FaultType> type;
  std::optional<double> t_s;         // s, when it takes effect (required)
  std::optional<double> duration_s;  // s; unset: to the end of the trial
  std::optional<int> rotor;          // rotor_loss, rotor_failure: 1–4 (numbering of rotors.hpp)
  std::optional<double> thrust_fraction;  // rotor_loss: thrust (and drag torque) kept, [0, 1]
  std::optional<int> servo;               // servo_stall: 1 (inner ring) or 2 (cage)
  std::optional<StallMode> mode;          // servo_stall; unset: hold
  std::optional<SensorChannel> sensor;    // sensor_dropout, sensor_freeze
  std::optional<std::array<double, 3>> force_N;    // ft_bias: cage frame, N
  std::optional<std::array<double, 3>> torque_Nm;  // ft_bias: cage frame, N·m

  bool is_rotor() const {
    return type == FaultType::kRotorLoss || type == FaultType::kRotorFailure;
  }
  bool is_sensor() const {
    return type == FaultType::kSensorDropout || type == FaultType::kSensorFreeze;
  }
  // "rotor 2", "servo 1", or the sensor channel ("mocap", "force_torque", …).
  std::string Target() const;
  std::string TypeName() const;
};

// Recovered: after the fault has ended (at once, for a fault without duration_s), the position
// error |p − p_ref| (true cage centre against the reference in force, position or emulate
// mode) is back within pos_err_m and stays there for hold_s; for a servo stall the stalled
// joint is also back within servo_err_deg of its reference; for an F/T bias in emulate mode the
// velocity the virtual body gained from the sensor while nothing touched the cage (a phantom
// push) stays within phantom_dv_m_s. A fault that has not recovered when the trial ends makes
// the status "faulted: …".
struct FaultRecoverySpec {
  double pos_err_m{0.1};         // m: a tenth of the 1 m steps the position loop is tested on
  double servo_err_deg{2.0};     // deg: the servos' own tracking error during moves is ~1°
  double hold_s{1.0};            // s: several periods of the slowest attitude/position mode
  double phantom_dv_m_s{0.005};  // m/s: a tenth of the slowest capture approach (2 cm/s)
};

template <class A>
void Visit(A& a, FaultSpec& s) {
  a.Enum("type", s.type, kFaultTypeNames);
  a.Require(s.type.has_value(), "type",
            "is required: rotor_loss, rotor_failure, servo_stall, sensor_dropout, sensor_freeze "
            "or ft_bias");
  a.Field("t_s", s.t_s, Check::NonNegative());
  a.Require(s.t_s.has_value(), "t_s", "is required (when the fault takes effect, s)");
  a.Field("duration_s", s.duration_s, Check::Positive());
  a.Field("rotor", s.rotor, Check::Range(1, 4));
  a.Require(s.is_rotor() == s.rotor.has_value(), "rotor",
            s.is_rotor() ? "is required (1-4)" : "applies only to rotor_loss and rotor_failure");
  a.Field("thrust_fraction", s.thrust_fraction, Check::Range(0, 1));
  a.Require((s.type == FaultType::kRotorLoss) == s.thrust_fraction.has_value(), "thrust_fraction",
            s.type == FaultType::kRotorLoss ? "is required (the fraction of thrust kept, 0-1)"
                                            : "applies only to rotor_loss");
  a.Field("servo", s.servo, Check::Range(1, 2));
  a.Require(
      (s.type == FaultType::kServoStall) == s.servo.has_value(), "servo",
      s.type == FaultType::kServoStall ? "is required (1 or 2)" : "applies only to servo_stall");
  a.Enum("mode", s.mode, kStallModeNames);
  a.Require(s.type == FaultType::kServoStall || !s.mode, "mode", "applies only to servo_stall");
  a.Enum("sensor", s.sensor, kSensorChannelNames);
  a.Require(s.is_sensor() == s.sensor.has_value(), "sensor",
            s.is_sensor() ? "is required: imu, attitude, mocap, encoder or force_torque"
                          : "applies only to sensor_dropout and sensor_freeze");
  const bool ft = s.type == FaultType::kFtBias;
  // A 6-axis sensor of the class on the cage reads ±100 N / ±10 N·m; beyond that, not a bias.
  a.Field("force_N", s.force_N, Check::Range(-100, 100));
  a.Require(ft || !s.force_N, "force_N", "applies only to ft_bias");
  a.Field("torque_Nm", s.torque_Nm, Check::Range(-10, 10));
  a.Require(ft || !s.torque_Nm, "torque_Nm", "applies only to ft_bias");
  a.Require(!ft || s.force_N || s.torque_Nm, "type", "ft_bias needs force_N or torque_Nm");
}

template <class A>
void Visit(A& a, FaultRecoverySpec& s) {
  a.Field("pos_err_m", s.pos_err_m, Check::Positive());
  a.Field("servo_err_deg", s.servo_err_deg, Check::Positive());
  a.Field("hold_s", s.hold_s, Check::NonNegative());
  a.Field("phantom_dv_m_s", s.phantom_dv_m_s, Check::Positive());
}

}  // namespace zerog
