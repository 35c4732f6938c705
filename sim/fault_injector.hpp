// Fault injection (docs/faults.md): the scene's faults start and end at their times and act
// where the real fault would: rotor thrust and drag (a gain per rotor), servo commands and
// torques (a stalled servo holds its angle or goes limp), sensor channels (dropout, freeze) and
// the F/T sensor (a bias). After each fault the injector follows the vehicle's recovery.
// Without faults none of its paths changes a bit of the nominal trial.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/ft_sensor.hpp"
#include "robot/sensors.hpp"
#include "sim/events.hpp"
#include "sim/faults.hpp"
#include "sim/outcome.hpp"

namespace zerog {

// One entry of faults[] in summary.json: the fault as the scene gave it (thrust_fraction, mode,
// force_N and torque_Nm only where they apply), whether it took effect, the vehicle's errors
// after it and its recovery (null where they were not assessed), and what followed in a word.
struct FaultSummary {
  FaultType type{FaultType::kRotorLoss};
  std::string target;
  double t_s{0.0};
  std::optional<double> duration_s;
  std::optional<double> thrust_fraction;  // left out when empty, as are the three below
  std::optional<StallMode> mode;
  std::optional<std::array<double, 3>> force_N, torque_Nm;
  bool took_effect{false};
  std::optional<double> peak_pos_err_m, final_pos_err_m, peak_servo_err_deg, phantom_dv_m_s;
  std::optional<bool> recovered;
  std::optional<double> recovered_s;
  std::string outcome;  // "recovered", "not recovered", "diverged", …
};

template <class A>
void Visit(A& a, FaultSummary& s) {
  a.Enum("type", s.type, kFaultTypeNames);
  a.Field("target", s.target);
  a.Field("t_s", s.t_s);
  a.Field("duration_s", s.duration_s);
  if (s.thrust_fraction) a.Field("thrust_fraction", *s.thrust_fraction);
  if (s.mode) a.Enum("mode", *s.mode, kStallModeNames);
  if (s.force_N) a.Field("force_N", *s.force_N);
  if (s.torque_Nm) a.Field("torque_Nm", *s.torque_Nm);
  a.Field("took_effect", s.took_effect);
  a.Field("peak_pos_err_m", s.peak_pos_err_m);
  a.Field("final_pos_err_m", s.final_pos_err_m);
  a.Field("peak_servo_err_deg", s.peak_servo_err_deg);
  a.Field("phantom_dv_m_s", s.phantom_dv_m_s);
  a.Field("recovered", s.recovered);
  a.Field("recovered_s", s.recovered_s);
  a.Field("outcome", s.outcome);
}

// fault, fault_end and fault_recovered events. A fault's start gives the fault as it acts
// (duration_s, thrust_fraction, mode, the angle a stalled servo holds, force_N, torque_Nm:
// each only where it applies); its recovery, since when the vehicle was within bounds.
enum class FaultEventType { kStart, kEnd, kRecovered };
inline const EnumNames<FaultEventType> kFaultEventTypeNames = {
    {"fault", FaultEventType::kStart},
    {"fault_end", FaultEventType::kEnd},
    {"fault_recovered", FaultEventType::kRecovered}};

struct FaultEvent {
  double t_s{0.0};
  FaultEventType type{FaultEventType::kStart};
  FaultType fault{FaultType::kRotorLoss};
  std::string target;
  // Left out when empty.
  std::optional<double> duration_s, thrust_fraction;
  std::optional<StallMode> mode;
  std::optional<double> hold_deg;
  std::optional<std::array<double, 3>> force_N, torque_Nm;
  std::optional<double> within_s;
};

template <class A>
void Visit(A& a, FaultEvent& e) {
  a.Field("t_s", e.t_s);
  a.Enum("type", e.type, kFaultEventTypeNames);
  a.Enum("fault", e.fault, kFaultTypeNames);
  a.Field("target", e.target);
  if (e.duration_s) a.Field("duration_s", *e.duration_s);
  if (e.thrust_fraction) a.Field("thrust_fraction", *e.thrust_fraction);
  if (e.mode) a.Enum("mode", *e.mode, kStallModeNames);
  if (e.hold_deg) a.Field("hold_deg", *e.hold_deg);
  if (e.force_N) a.Field("force_N", *e.force_N);
  if (e.torque_Nm) a.Field("torque_Nm", *e.torque_Nm);
  if (e.within_s) a.Field("within_s", *e.within_s);
}

class FaultInjector {
 public:
  FaultInjector(const std::vector<FaultSpec>& faults, const FaultRecoverySpec& recovery,
                double dt_s);

  bool empty() const { return faults_.empty(); }

  // Starts and ends the faults whose time has come, then sets every sensor channel and the F/T
  // sensor they touch. s: the vehicle now (a stall holds its angle); phantom_v_W: the velocity
  // the F/T bias has given the virtual body so far.
  void Apply(double t_s, const DroneState& s, const Vec3& phantom_v_W, Sensors& sensors,
             ForceTorqueSensor& ft, const EventSink& event);
  // Peak and final errors since each fault, and its recovery (within the recovery bounds for
  // fault_recovery.hold_s once it is over).
  void Track(double t_s, const DroneState& s, const References& refs, const Vec3& phantom_v_W,
             const EventSink& event);

  // Thrust and drag kept by rotor i; the angle a stalled servo holds; a limp servo.
  double rotor_gain(int i) const { return rotor_gain_[static_cast<std::size_t>(i)]; }
  const std::optional<double>& servo_hold_rad(int j) const {
    return servo_hold_rad_[static_cast<std::size_t>(j)];
  }
  bool servo_limp(int j) const { return servo_limp_[static_cast<std::size_t>(j)]; }

  // " after <fault> <target> at t = T s" for the latest fault that started (faults keep the
  // scene's order, not time order), or empty.
  std::string AfterLatest() const;
  // The first fault the vehicle did not recover from, as a status reason, or nullopt.
  // has_virtual: the virtual body exists (an F/T bias is judged by its phantom velocity).
  std::optional<std::string> Unrecovered(bool has_virtual, const Vec3& phantom_v_W) const;
  // faults[] of the summary; `ended`: how the trial ended.
  std::vector<FaultSummary> Summary(Outcome ended, bool has_virtual, const Vec3& phantom_v_W) const;

 private:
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
  static std::string Followed(const FaultRun& f, Outcome ended);
  static FaultEvent EventOf(double t_s, FaultEventType type, const FaultSpec& f) {
    FaultEvent e;
    e.t_s = t_s;
    e.type = type;
    e.fault = *f.type;
    e.target = f.Target();
    return e;
  }

  FaultRecoverySpec recovery_;
  double dt_s_;
  std::vector<FaultRun> faults_;
  std::array<double, 4> rotor_gain_{1.0, 1.0, 1.0, 1.0};
  std::array<std::optional<double>, 2> servo_hold_rad_;
  std::array<bool, 2> servo_limp_{};
};

}  // namespace zerog
