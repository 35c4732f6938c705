// The fidelity verdict (docs/verdicts.md): whether an emulated trial emulated a free body
// faithfully, decided from what the testbed knows in every emulated trial (the passivity
// observer's energy, the cage's tracking of the virtual body before and through contact,
// rotor saturation, the envelope), and in `--mode both` also from the comparison with the
// ideal run (sim/comparison.hpp). Every tolerance is a scene key (`fidelity.*`) with a documented
// default; a trial that exceeds one reads `unfaithful` in its status, with every reason in
// summary.json (`fidelity.faithful`, `fidelity.reasons`) and an event when it is first exceeded.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "sim/events.hpp"

namespace zerog {

// Tolerances. Defaults: what a capture study needs of the emulation to read contact forces and
// the capture's outcome off it (docs/verdicts.md gives the reasoning of each).
struct FidelitySpec {
  // Energy the emulator created (passivity observer: what the virtual body received beyond the
  // contact's work on the real cage, less what the passivity controller took out). 2 mJ is the
  // kinetic energy of the shipped 0.9 kg target drifting at 2 cm/s plus a 5 °/s tumble, 0.2 mJ,
  // ten times over: more than that, and the emulator, not the contact, decides the motion.
  double max_energy_injected_J{0.002};
  // Cage against the virtual body it emulates, RMS, from settle_s after the release (or from
  // metrics.from_s, if later) to the first contact, and from the first contact to the end. 5 mm and
  // 0.5° are a tenth of the 5 cm grasp fixture's length and the attitude a 2 °/s detumble covers in
  // a quarter second.
  double max_tracking_pos_err_m{0.005};
  double max_tracking_att_err_deg{0.5};
  double settle_s{0.5};
  // Rotors saturated while emulating, in all: a saturated vehicle cannot follow the body.
  double max_saturation_s{0.1};
  // --mode both, against the ideal run: the cage before the first contact and from it to the end
  // (RMS), the peak contact force (relative), the contact impulse, a probe's restitution and
  // velocity change, the spin-up (relative; only where the ideal spins up by > 0.1 °/s).
  double max_pre_contact_pos_err_m{0.005};
  double max_pre_contact_att_err_deg{0.5};
  double max_peak_force_err_rel{0.3};
  double max_impulse_err_Ns{0.05};
  double max_restitution_err{0.03};
  double max_delta_v_err_rel{0.03};
  double max_delta_w_err_rel{0.3};
  // --mode both of a capture: the sensitivity twin (fidelity.sensitivity of summary.json), one
  // ideal trial more, on the main thread while the reference thread runs the other two (0.18 ->
  // 0.22 s of capture_tumble's wall clock; a batch's trial runs all four in turn).
  bool sensitivity_twin{true};
  // --mode both: a miss of the comparison runs the scene again with a limit of the vehicle
  // lifted, to name which one sets it (fidelity.limits, sim/limits.hpp): one comparison more
  // (every sensor exact), three where that does not take the miss within; nothing where
  // nothing missed.
  bool limit_lifts{true};
};

template <class A>
void Visit(A& a, FidelitySpec& s) {
  a.Field("max_energy_injected_J", s.max_energy_injected_J, Check::Positive());
  a.Field("max_tracking_pos_err_m", s.max_tracking_pos_err_m, Check::Positive());
  a.Field("max_tracking_att_err_deg", s.max_tracking_att_err_deg, Check::Positive());
  a.Field("settle_s", s.settle_s, Check::NonNegative());
  a.Field("max_saturation_s", s.max_saturation_s, Check::NonNegative());
  a.Field("max_pre_contact_pos_err_m", s.max_pre_contact_pos_err_m, Check::Positive());
  a.Field("max_pre_contact_att_err_deg", s.max_pre_contact_att_err_deg, Check::Positive());
  a.Field("max_peak_force_err_rel", s.max_peak_force_err_rel, Check::Positive());
  a.Field("max_impulse_err_Ns", s.max_impulse_err_Ns, Check::Positive());
  a.Field("max_restitution_err", s.max_restitution_err, Check::Positive());
  a.Field("max_delta_v_err_rel", s.max_delta_v_err_rel, Check::Positive());
  a.Field("max_delta_w_err_rel", s.max_delta_w_err_rel, Check::Positive());
  a.Field("sensitivity_twin", s.sensitivity_twin);
  a.Field("limit_lifts", s.limit_lifts);
}

// One tolerance exceeded: which figure, its value against the limit, and since when.
struct FidelityReason {
  std::string what;  // e.g. "energy_injected_J"
  double value{0.0}, limit{0.0};
  std::string unit;
  double t_s{0.0};   // when it was first exceeded (or the end of its window)
  std::string text;  // "the emulator injected 19.3 mJ (limit 2 mJ)"
};

template <class A>
void Visit(A& a, FidelityReason& r) {
  a.Field("what", r.what);
  a.Field("value", r.value);
  a.Field("limit", r.limit);
  a.Field("unit", r.unit);
  a.Field("t_s", r.t_s);
  a.Field("reason", r.text);
}

// A tolerance first exceeded (type "fidelity" in events.jsonl): while the trial runs, the
// monitor's; at the end of --mode both, the comparison's, with its sentence.
struct FidelityEvent {
  double t_s{0.0};
  std::string what;
  double value{0.0}, limit{0.0};
  std::string unit;
  std::string reason;  // left out when empty
};

template <class A>
void Visit(A& a, FidelityEvent& e) {
  std::string type = "fidelity";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("what", e.what);
  a.Field("value", e.value);
  a.Field("limit", e.limit);
  a.Field("unit", e.unit);
  if (!e.reason.empty()) a.Field("reason", e.reason);
}

struct FidelityVerdict {
  bool faithful{true};
  std::vector<FidelityReason> reasons;
  // "unfaithful" status reason: the first reason, and how many more.
  std::string Summary() const;
};

template <class A>
void Visit(A& a, FidelityVerdict& v) {
  a.Field("faithful", v.faithful);
  a.List("reasons", v.reasons);
}

// The emulated trial's own fidelity figures (null: a window without samples).
struct FidelityFigures {
  double energy_injected_J{0.0};
  std::optional<double> pre_contact_tracking_pos_err_rms_m, pre_contact_tracking_att_err_rms_deg;
  std::optional<double> contact_tracking_pos_err_rms_m, contact_tracking_att_err_rms_deg;
  double saturation_s{0.0};
};

template <class A>
void Visit(A& a, FidelityFigures& f) {
  a.Field("energy_injected_J", f.energy_injected_J);
  a.Field("pre_contact_tracking_pos_err_rms_m", f.pre_contact_tracking_pos_err_rms_m);
  a.Field("pre_contact_tracking_att_err_rms_deg", f.pre_contact_tracking_att_err_rms_deg);
  a.Field("contact_tracking_pos_err_rms_m", f.contact_tracking_pos_err_rms_m);
  a.Field("contact_tracking_att_err_rms_deg", f.contact_tracking_att_err_rms_deg);
  a.Field("saturation_s", f.saturation_s);
}

// fidelity.* of an emulated trial's summary.json: the verdict, then the figures.
struct TrialFidelity {
  FidelityVerdict verdict;
  FidelityFigures figures;
};

template <class A>
void Visit(A& a, TrialFidelity& f) {
  Visit(a, f.verdict);
  Visit(a, f.figures);
}

// Follows an emulated trial step by step and decides its verdict at the end.
class FidelityMonitor {
 public:
  explicit FidelityMonitor(const FidelitySpec& spec) : spec_(spec) {}

  // One step after the release at t (window_from_s: where the pre-contact window opens): the
  // cage's error against the virtual body, whether a
  // contact has begun (ever), the emulator's energy injection so far, the rotors saturated.
  void Sample(double t_s, double dt_s, double window_from_s, double pos_err_m, double att_err_rad,
              bool after_first_contact, double energy_injected_J, bool rotors_saturated,
              const EventSink& event);
  // The verdict at the end: the emulator's own figures, and `extra` reasons (the envelope).
  FidelityVerdict Verdict(const std::vector<FidelityReason>& extra) const;
  // Figures for summary.json (fidelity.*, emulated trial).
  FidelityFigures Figures() const;

 private:
  struct Window {
    double pos_sq{0.0}, att_sq{0.0};
    std::int64_t n{0};
    double first_s{-1.0};
    std::optional<double> pos_exceeded_s, att_exceeded_s;
    std::optional<double> pos_rms() const;
    std::optional<double> att_rms_deg() const;
  };
  void Check(double t_s, bool now, std::optional<double>& first, const char* what, double value,
             double limit, const char* unit, const EventSink& event);
  void TrackWindow(Window& w, const char* name, double t_s, double dt_s, double pos_err_m,
                   double att_err_rad, const EventSink& event);

  FidelitySpec spec_;
  Window pre_, contact_;
  double energy_injected_J_{0.0}, saturation_s_{0.0};
  std::optional<double> energy_exceeded_s_, saturation_exceeded_s_;
  double last_t_s_{0.0};
};

}  // namespace zerog
