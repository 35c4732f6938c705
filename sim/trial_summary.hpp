// summary.json as typed records (docs/outputs.md lists every key): the emulated trial's
// (TrialSummary), the ideal reference's (IdealSummary) and that of `--mode both` (BothSummary),
// each made of the parts' own records (tracking, contact, capture, faults, the verdict, …).
// The run's writer turns them into JSON through their Visit (sim/summary_archive.hpp); the
// comparison of --mode both reads their fields.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/settings.hpp"
#include "robot/zero_g_emulator.hpp"
#include "sim/actors.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/fault_injector.hpp"
#include "sim/faults.hpp"
#include "sim/feasibility.hpp"
#include "sim/trial_metrics.hpp"
#include "sim/verdict.hpp"

namespace zerog {

// Which body stands for the target: the drone emulating it, the ideal free body, or both side by
// side (sim/run.hpp).
enum class RunMode { kEmulated, kIdeal, kBoth };
inline const EnumNames<RunMode> kRunModeNames = {
    {"emulated", RunMode::kEmulated}, {"ideal", RunMode::kIdeal}, {"both", RunMode::kBoth}};
const char* RunModeName(RunMode mode);

// summary.json's first fields, in every mode.
struct SummaryHead {
  std::string status;  // TrialStatus::Text()
  RunMode mode{RunMode::kEmulated};
  std::string scene;
  std::uint64_t seed{0};
  double sim_time_s{0.0}, wall_time_s{0.0};
  std::int64_t steps{0};
};

template <class A>
void Visit(A& a, SummaryHead& s) {
  a.Field("status", s.status);
  a.Enum("mode", s.mode, kRunModeNames);
  a.Field("scene", s.scene);
  a.Field("seed", s.seed);
  a.Field("sim_time_s", s.sim_time_s);
  a.Field("wall_time_s", s.wall_time_s);
  a.Field("steps", s.steps);
}

// cage.*: the cage against the virtual body it emulates, RMS over the trial (null before the
// release).
struct CageTracking {
  std::optional<double> pos_err_rms_m, att_err_rms_deg;
  // While something touches the cage: the largest difference between the cage's angular
  // velocity and its virtual body's, and the steps it was sampled over. What the servos' and
  // the rotors' response leaves of the body's answer to a contact (nullopt: no contact after
  // the release).
  std::optional<double> contact_rate_lag_max_deg_s;
  // The same over the first touch (CageContacts::kTouchWindow_s from the first contact), and
  // of it the largest part about the axis neither servo turns (normal to both servo axes),
  // which only the vehicle's body, turned by its rotors, can take out.
  std::optional<double> touch_rate_lag_max_deg_s;
  std::optional<double> touch_body_rate_lag_max_deg_s;
};

template <class A>
void Visit(A& a, CageTracking& s) {
  a.Field("pos_err_rms_m", s.pos_err_rms_m);
  a.Field("att_err_rms_deg", s.att_err_rms_deg);
  a.Field("contact_rate_lag_max_deg_s", s.contact_rate_lag_max_deg_s);
  a.Field("touch_rate_lag_max_deg_s", s.touch_rate_lag_max_deg_s);
  a.Field("touch_body_rate_lag_max_deg_s", s.touch_body_rate_lag_max_deg_s);
}

// passivity.*: the passivity observer's books (written only after a release, with a contact).
struct PassivitySummary {
  bool control{false};
  double created_J{0.0}, dissipated_J{0.0}, observer_J{0.0};
};

template <class A>
void Visit(A& a, PassivitySummary& s) {
  a.Field("control", s.control);
  a.Field("created_J", s.created_J);
  a.Field("dissipated_J", s.dissipated_J);
  a.Field("observer_J", s.observer_J);
}

// envelope.violations[].
template <class A>
void Visit(A& a, EnvelopeViolation& v) {
  a.Field("what", v.what);
  a.Field("first_s", v.first_s);
  a.Field("duration_s", v.duration_s);
  a.Field("worst", v.worst);
  a.Field("limit", v.limit);
  a.Field("unit", v.unit);
}

// envelope_start and envelope_end events: a limit of the vehicle the references asked past.
template <class A>
void Visit(A& a, EnvelopeChange& c) {
  std::string type = c.start ? "envelope_start" : "envelope_end";
  a.Field("t_s", c.t_s);
  a.Field("type", type);
  a.Field("what", c.what);
  if (!c.start) return;
  a.Field("value", c.value);
  a.Field("limit", c.limit);
  a.Field("unit", c.unit);
}

// envelope.*: null before the release (nothing was emulated).
struct EnvelopeSummary {
  std::optional<bool> ok;
  std::optional<std::vector<EnvelopeViolation>> violations;
};

template <class A>
void Visit(A& a, EnvelopeSummary& s) {
  a.Field("ok", s.ok);
  a.List("violations", s.violations);
}

// guard.*: how close the runaway-energy check came to firing (sim/trial.cpp).
struct GuardSummary {
  std::optional<double> energy_excess_max_J;  // null before the first step
  double energy_input_J{0.0};
};

template <class A>
void Visit(A& a, GuardSummary& s) {
  a.Field("energy_excess_max_J", s.energy_excess_max_J);
  a.Field("energy_input_J", s.energy_input_J);
}

// The emulated trial's summary.json.
struct TrialSummary {
  SummaryHead head;
  bool success{false};
  std::vector<FeasibilityNote> feasibility;
  TrackingSummary tracking;
  ThrustSummary thrust;
  CageTracking cage;
  ContactSummary contact;
  std::optional<PassivitySummary> passivity;
  CaptureSummary capture;
  SaturationSummary saturation;
  EnvelopeSummary envelope;
  std::optional<TrialFidelity> fidelity;  // null when nothing was emulated
  std::vector<FaultSummary> faults;
  FaultRecoverySpec fault_recovery;
  GuardSummary guard;
};

template <class A>
void Visit(A& a, TrialSummary& s) {
  Visit(a, s.head);
  a.Field("success", s.success);
  a.List("feasibility", s.feasibility);
  a.Section("tracking", s.tracking);
  a.Section("thrust", s.thrust);
  a.Section("cage", s.cage);
  a.Section("contact", s.contact);
  a.Section("passivity", s.passivity);
  a.Section("capture", s.capture);
  a.Section("saturation", s.saturation);
  a.Section("envelope", s.envelope);
  a.Section("fidelity", s.fidelity);
  a.List("faults", s.faults);
  a.Section("fault_recovery", s.fault_recovery);
  a.Section("guard", s.guard);
}

// ideal.*: how well the reference's integrator keeps the invariants of torque-free motion.
struct IdealDrift {
  double angular_momentum_drift_rel{0.0}, kinetic_energy_drift_rel{0.0};
};

template <class A>
void Visit(A& a, IdealDrift& s) {
  a.Field("angular_momentum_drift_rel", s.angular_momentum_drift_rel);
  a.Field("kinetic_energy_drift_rel", s.kinetic_energy_drift_rel);
}

// The ideal reference's summary.json.
struct IdealSummary {
  SummaryHead head;
  double release_s{0.0};
  IdealDrift ideal;
  ContactSummary contact;
  CaptureSummary capture;
};

template <class A>
void Visit(A& a, IdealSummary& s) {
  Visit(a, s.head);
  a.Field("release_s", s.release_s);
  a.Section("ideal", s.ideal);
  a.Section("contact", s.contact);
  a.Section("capture", s.capture);
}

// fidelity.* of --mode both: the emulated run against the ideal one (sim/comparison.hpp; null
// where a figure has no data), the capture's figures with an arm, and the verdict of both.
// The contact's figures against the free reference, the ideal body that followed nobody: what
// it says of the contact includes the vehicle's tracking before it, which the contact twin's
// figures leave out (sim/cage_shadow.hpp). Kept so that both can be read.
struct FreeReferenceContact {
  std::optional<double> post_contact_pos_err_rms_m, post_contact_att_err_rms_deg;
  std::optional<double> peak_force_ideal_N, peak_force_err_rel;
  std::optional<double> impulse_ideal_Ns, impulse_err_Ns;
  std::optional<double> delta_v_ideal_m_s, delta_v_err_rel;
  std::optional<double> delta_w_ideal_deg_s, delta_w_err_rel;
  std::optional<double> restitution_err;
};

template <class A>
void Visit(A& a, FreeReferenceContact& f) {
  a.Field("post_contact_pos_err_rms_m", f.post_contact_pos_err_rms_m);
  a.Field("post_contact_att_err_rms_deg", f.post_contact_att_err_rms_deg);
  a.Field("peak_force_ideal_N", f.peak_force_ideal_N);
  a.Field("peak_force_err_rel", f.peak_force_err_rel);
  a.Field("impulse_ideal_Ns", f.impulse_ideal_Ns);
  a.Field("impulse_err_Ns", f.impulse_err_Ns);
  a.Field("delta_v_ideal_m_s", f.delta_v_ideal_m_s);
  a.Field("delta_v_err_rel", f.delta_v_err_rel);
  a.Field("delta_w_ideal_deg_s", f.delta_w_ideal_deg_s);
  a.Field("delta_w_err_rel", f.delta_w_err_rel);
  a.Field("restitution_err", f.restitution_err);
}

// A strike's figures of the virtual body itself, against the same ideal body: what the sensed
// wrench made of the contact. The emulated figures add the cage's tracking of the virtual body
// (the vehicle) to these; where these are within their tolerance and the cage's are not, the
// vehicle is what missed.
struct VirtualBodyContact {
  std::optional<double> delta_v_err_rel, delta_w_err_rel;
  std::optional<double> restitution, restitution_err;
};

template <class A>
void Visit(A& a, VirtualBodyContact& f) {
  a.Field("delta_v_err_rel", f.delta_v_err_rel);
  a.Field("delta_w_err_rel", f.delta_w_err_rel);
  a.Field("restitution", f.restitution);
  a.Field("restitution_err", f.restitution_err);
}

// The grasp's own sensitivity (a capture scene's --mode both): a second contact twin, left turning
// kick_deg_s faster at the first touch, about the axis the emulated cage's touch spun it up, and
// how far it ends from the contact twin after that touch. The figure below which the
// post-contact trajectory cannot tell the emulation from the experiment's own spread.
struct GraspSensitivity {
  double kick_deg_s{0.0};
  std::optional<double> post_contact_pos_err_rms_m, post_contact_att_err_rms_deg;
  // Either at half its post-contact tolerance or more (fidelity.max_tracking_*): a miss of that
  // figure says as much about the grasp as about the emulation.
  bool sensitive{false};
};

template <class A>
void Visit(A& a, GraspSensitivity& f) {
  a.Field("kick_deg_s", f.kick_deg_s);
  a.Field("post_contact_pos_err_rms_m", f.post_contact_pos_err_rms_m);
  a.Field("post_contact_att_err_rms_deg", f.post_contact_att_err_rms_deg);
  a.Field("sensitive", f.sensitive);
}

// A miss of the comparison, again with a limit of the vehicle lifted (sim/limits.hpp): the
// figure the same scene reaches then, against the same tolerance.
struct LiftedFigure {
  std::string what;             // the figure's key in fidelity.*, as the reason names it
  std::optional<double> value;  // null where the lifted run has none
  double limit{0.0};
  bool within{false};
};

template <class A>
void Visit(A& a, LiftedFigure& f) {
  a.Field("what", f.what);
  a.Field("value", f.value);
  a.Field("limit", f.limit);
  a.Field("within", f.within);
}

struct LiftedLimit {
  std::string limit;                  // "sensing", "rotors", "servos"
  std::vector<std::string> set;       // what it changed in the scene, as `--set` takes it
  std::optional<bool> faithful;       // its comparison; null where a lifted trial diverged
  std::vector<LiftedFigure> figures;  // the missed figures
};

template <class A>
void Visit(A& a, LiftedLimit& f) {
  a.Field("limit", f.limit);
  a.Field("set", f.set);
  a.Field("faithful", f.faithful);
  a.List("figures", f.figures);
}

struct ComparisonFidelity {
  std::array<double, 2> window_s{0.0, 0.0};  // before contact: from the release to the first
  int samples{0};
  std::optional<double> pre_contact_pos_err_rms_m, pre_contact_att_err_rms_deg;
  std::optional<double> pre_contact_pos_err_max_m, pre_contact_att_err_max_deg;
  std::optional<double> delta_v_emulated_m_s, delta_v_ideal_m_s, delta_v_err_rel;
  std::optional<double> delta_w_emulated_deg_s, delta_w_ideal_deg_s, delta_w_err_rel;
  std::optional<double> impulse_emulated_Ns, impulse_ideal_Ns, impulse_err_rel, impulse_err_Ns;
  std::optional<double> restitution_emulated, restitution_ideal, restitution_err;
  std::optional<double> post_contact_pos_err_rms_m, post_contact_att_err_rms_deg;
  std::optional<double> post_contact_pos_err_max_m, post_contact_att_err_max_deg;
  std::optional<double> peak_force_err_rel;
  // The change of angular velocity over the first touch (CageContacts::kTouchWindow_s from the
  // ideal body's), °/s, and the relative error of the vectors (where the ideal's exceeds 1°/s).
  std::optional<double> touch_spin_up_emulated_deg_s, touch_spin_up_ideal_deg_s;
  std::optional<double> touch_spin_up_err_rel;
  std::optional<double> energy_injected_J;
  int contacts_emulated{0}, contacts_ideal{0};
  bool arm{false};  // the capture's figures below are written
  std::optional<bool> captured_emulated, captured_ideal;
  std::optional<double> capture_time_diff_s;
  std::optional<double> trajectory_pos_err_rms_m, trajectory_att_err_rms_deg;
  std::optional<double> trajectory_pos_err_max_m, trajectory_att_err_max_deg;
  std::optional<double> peak_force_emulated_N, peak_force_ideal_N;
  // The figures from the first touch split at the emulated capture, against the contact twin:
  // the touch and the grip's closing, then the held target; and how far the cage's angular
  // velocity was off the twin's, °/s, averaged over the arm observer's window ending at the
  // capture: the motion the capture law takes for the held target's and keeps until it
  // detumbles (docs/capture.md), so what it carries into the held pose.
  std::optional<double> grasp_pos_err_rms_m, grasp_att_err_rms_deg;
  std::optional<double> held_pos_err_rms_m, held_att_err_rms_deg;
  std::optional<double> capture_rate_err_deg_s;
  std::optional<bool> outcomes_agree;
  // The contact's figures (Δv to peak force) are the contact twin's, an ideal body free from
  // the emulated cage's state at its first touch, this instant on; null where nothing touched,
  // and then there are none.
  std::optional<double> contact_twin_from_s;
  std::optional<FreeReferenceContact> free_reference;  // the same figures, free reference
  std::optional<VirtualBodyContact> virtual_body;      // a strike's, of the virtual body
  std::optional<GraspSensitivity> sensitivity;         // a capture's
  // A miss's limits lifted in turn (null where nothing missed or fidelity.limit_lifts is
  // false), and the one named: the first whose lifted run takes every miss within.
  std::optional<std::vector<LiftedLimit>> limits;
  std::optional<std::string> limit;
  std::optional<bool> faithful;  // null when nothing was emulated
  std::vector<FidelityReason> reasons;
};

template <class A>
void VisitCapture(A& a, ComparisonFidelity& f) {
  a.Field("captured_emulated", f.captured_emulated);
  a.Field("captured_ideal", f.captured_ideal);
  a.Field("capture_time_diff_s", f.capture_time_diff_s);
  a.Field("trajectory_pos_err_rms_m", f.trajectory_pos_err_rms_m);
  a.Field("trajectory_att_err_rms_deg", f.trajectory_att_err_rms_deg);
  a.Field("trajectory_pos_err_max_m", f.trajectory_pos_err_max_m);
  a.Field("trajectory_att_err_max_deg", f.trajectory_att_err_max_deg);
  a.Field("peak_force_emulated_N", f.peak_force_emulated_N);
  a.Field("peak_force_ideal_N", f.peak_force_ideal_N);
  a.Field("grasp_pos_err_rms_m", f.grasp_pos_err_rms_m);
  a.Field("grasp_att_err_rms_deg", f.grasp_att_err_rms_deg);
  a.Field("held_pos_err_rms_m", f.held_pos_err_rms_m);
  a.Field("held_att_err_rms_deg", f.held_att_err_rms_deg);
  a.Field("capture_rate_err_deg_s", f.capture_rate_err_deg_s);
}

template <class A>
void Visit(A& a, ComparisonFidelity& f) {
  a.Field("window_s", f.window_s);
  a.Field("samples", f.samples);
  a.Field("pre_contact_pos_err_rms_m", f.pre_contact_pos_err_rms_m);
  a.Field("pre_contact_att_err_rms_deg", f.pre_contact_att_err_rms_deg);
  a.Field("pre_contact_pos_err_max_m", f.pre_contact_pos_err_max_m);
  a.Field("pre_contact_att_err_max_deg", f.pre_contact_att_err_max_deg);
  a.Field("delta_v_emulated_m_s", f.delta_v_emulated_m_s);
  a.Field("delta_v_ideal_m_s", f.delta_v_ideal_m_s);
  a.Field("delta_v_err_rel", f.delta_v_err_rel);
  a.Field("delta_w_emulated_deg_s", f.delta_w_emulated_deg_s);
  a.Field("delta_w_ideal_deg_s", f.delta_w_ideal_deg_s);
  a.Field("delta_w_err_rel", f.delta_w_err_rel);
  a.Field("impulse_emulated_Ns", f.impulse_emulated_Ns);
  a.Field("impulse_ideal_Ns", f.impulse_ideal_Ns);
  a.Field("impulse_err_rel", f.impulse_err_rel);
  a.Field("impulse_err_Ns", f.impulse_err_Ns);
  a.Field("restitution_emulated", f.restitution_emulated);
  a.Field("restitution_ideal", f.restitution_ideal);
  a.Field("restitution_err", f.restitution_err);
  a.Field("post_contact_pos_err_rms_m", f.post_contact_pos_err_rms_m);
  a.Field("post_contact_att_err_rms_deg", f.post_contact_att_err_rms_deg);
  a.Field("post_contact_pos_err_max_m", f.post_contact_pos_err_max_m);
  a.Field("post_contact_att_err_max_deg", f.post_contact_att_err_max_deg);
  a.Field("peak_force_err_rel", f.peak_force_err_rel);
  a.Field("touch_spin_up_emulated_deg_s", f.touch_spin_up_emulated_deg_s);
  a.Field("touch_spin_up_ideal_deg_s", f.touch_spin_up_ideal_deg_s);
  a.Field("touch_spin_up_err_rel", f.touch_spin_up_err_rel);
  a.Field("energy_injected_J", f.energy_injected_J);
  a.Field("contacts_emulated", f.contacts_emulated);
  a.Field("contacts_ideal", f.contacts_ideal);
  if (f.arm) VisitCapture(a, f);
  a.Field("outcomes_agree", f.outcomes_agree);
  a.Field("contact_twin_from_s", f.contact_twin_from_s);
  a.Section("free_reference", f.free_reference);
  a.Section("virtual_body", f.virtual_body);
  a.Section("sensitivity", f.sensitivity);
  a.List("limits", f.limits);
  a.Field("limit", f.limit);
  a.Field("faithful", f.faithful);
  a.List("reasons", f.reasons);
}

// --mode both's summary.json: the run's head and verdict, and both runs' own summaries.
struct BothSummary {
  SummaryHead head;
  bool success{false};
  ComparisonFidelity fidelity;
  std::vector<FaultSummary> faults;  // faults act on the emulated trial only
  TrialSummary emulated;
  IdealSummary ideal;
  std::optional<IdealSummary> contact_twin;  // where the emulated cage was touched
};

template <class A>
void Visit(A& a, BothSummary& s) {
  Visit(a, s.head);
  a.Field("success", s.success);
  a.Section("fidelity", s.fidelity);
  a.List("faults", s.faults);
  a.Section("emulated", s.emulated);
  a.Section("ideal", s.ideal);
  a.Section("contact_twin", s.contact_twin);
}

// The summary of a run in any mode.
using RunSummary = std::variant<TrialSummary, IdealSummary, BothSummary>;

}  // namespace zerog
