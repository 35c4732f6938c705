#include "sim/comparison.hpp"

#include <algorithm>
#include <cmath>

#include "sim/contact.hpp"
#include "sim/probe.hpp"

namespace zerog {

namespace {
// Cage velocity change across the contacts of a run: mean velocity over a window before the
// first contact and over one after the last, from the logged cage states.
struct ContactOutcome {
  bool valid{false};    // the velocity changes: every contact ended, windows clear of them
  bool touched{false};  // the impulse
  Vec3 dv_W{Vec3::Zero()}, dw_W{Vec3::Zero()};
  Vec3 impulse_Ns{Vec3::Zero()};
  double restitution{0.0};
  double approach_m_s{0.0};   // relative normal speed before, along the probe's line
  Vec3 line_W{Vec3::Zero()};  // the probe's line
  int episodes{0};
};

ContactOutcome ContactChange(const std::vector<CageSample>& log, const CageContacts& contacts,
                             const SceneSpec& scene) {
  ContactOutcome o;
  const auto& ep = contacts.episodes();
  o.episodes = static_cast<int>(ep.size());
  if (ep.empty()) return o;
  // The impulse of every contact to the end of the run, a grip still closed at the end included
  // (a capture's: the momentum the grasp and the detumbling took out).
  for (const auto& e : ep) o.impulse_Ns += e.impulse_Ns;
  o.touched = true;
  if (ep.back().end_s < 0) return o;
  const double t0 = ep.front().start_s, t1 = ep.back().end_s;
  auto mean = [&](double a, double b, Vec3& v, Vec3& w) {
    v.setZero();
    w.setZero();
    int n = 0;
    for (const auto& s : log) {
      if (s.t_s >= a && s.t_s <= b) {
        v += s.v_W;
        w += s.w_W;
        ++n;
      }
    }
    if (n) {
      v /= n;
      w /= n;
    }
    return n > 0;
  };
  // Windows: 0.3–0.05 s before the first contact, 0.2–0.5 s after the last: clear of the
  // contact itself, long enough to average the emulated cage's tracking noise.
  Vec3 v0, w0, v1, w1;
  if (!mean(t0 - 0.3, t0 - 0.05, v0, w0) || !mean(t1 + 0.2, t1 + 0.5, v1, w1)) return o;
  o.valid = true;
  o.dv_W = v1 - v0;
  o.dw_W = w1 - w0;
  if (!scene.probe.enabled) return o;
  // Restitution along the probe's line: relative normal speed after over before.
  Probe probe(scene.probe);
  Vec3 pp, vp0, vp1;
  probe.At(t0, pp, vp0);
  probe.At(t1, pp, vp1);
  const Vec3& d = probe.direction();
  const double before = (v0 - vp0).dot(d), after = (v1 - vp1).dot(d);
  o.restitution = std::abs(before) > 1e-9 ? -after / before : 0.0;
  o.approach_m_s = before;
  o.line_W = d;
  return o;
}

// |a − b| / |b| where there is data (ok) and |b| is above `floor`, else null.
std::optional<double> RelErr(bool ok, const Vec3& a, const Vec3& b, double floor) {
  if (ok && b.norm() > floor) return (a - b).norm() / b.norm();
  return std::nullopt;
}

std::optional<double> If(bool ok, double v) {
  if (ok) return v;
  return std::nullopt;
}

// The spin-up, of a contact or of its first touch, is judged relatively only above this (the
// reason at delta_w_err_rel in Compare).
constexpr double kSpinUpFloor_deg_s = 1.0;
// Where the sensitivity twin ends this share of a post-contact tolerance or more off the twin,
// a miss of that figure says as much about the grasp as about the emulation.
constexpr double kSensitiveShareOfTolerance = 0.5;
bool Sensitive(double figure, double tolerance) {
  return figure >= kSensitiveShareOfTolerance * tolerance;
}

// How a logged body's angular velocity changed from the last sample at or before t0 to the first
// at or after t1, °/s, world frame; null where the log does not cover both.
std::optional<Vec3> RateChange_Wdeg_s(const std::vector<CageSample>& log, double t0, double t1) {
  const CageSample* a = nullptr;
  for (const CageSample& s : log) {
    if (s.t_s <= t0 + 1e-9) a = &s;
    if (a && s.t_s >= t1 - 1e-9) return RadToDeg(1.0) * (s.w_W - a->w_W);
  }
  return std::nullopt;
}

// The capture's part of the comparison: both outcomes, and how far apart the two cage
// trajectories run from the release to the end (through approach, contact, grasp and
// detumbling).
void CompareCapture(const Trial& trial, const IdealTrial& ideal, const IdealTrial& contact,
                    double from_s, ComparisonFidelity& f) {
  const CaptureSummary& ce = trial.summary().capture;
  const CaptureSummary& ci = ideal.summary().capture;
  f.arm = true;
  f.captured_emulated = ce.captured;
  f.captured_ideal = ci.captured;
  if (ce.captured.value_or(false) && ci.captured.value_or(false)) {
    f.capture_time_diff_s = *ce.time_s - *ci.time_s;
  }
  const PoseComparison whole = CompareCageLogs(trial.cage_log(), ideal.cage_log(), from_s,
                                               std::min(trial.time_s(), ideal.time_s()) + 1e-9);
  const bool any = whole.samples > 0;
  f.trajectory_pos_err_rms_m = If(any, whole.pos_err_rms_m);
  f.trajectory_att_err_rms_deg = If(any, whole.att_err_rms_deg);
  f.trajectory_pos_err_max_m = If(any, whole.pos_err_max_m);
  f.trajectory_att_err_max_deg = If(any, whole.att_err_max_deg);
  f.peak_force_emulated_N = trial.summary().contact.peak_force_N;
  f.peak_force_ideal_N = contact.summary().contact.peak_force_N;
  f.outcomes_agree = ce.captured == ci.captured && ce.phase == ci.phase;
}

}  // namespace

std::vector<FidelityReason> CompareVerdict(const ComparisonFidelity& f,
                                           const TrialSummary& emulated, const IdealSummary& ideal,
                                           const SceneSpec& scene, double t_contact, double t_end) {
  const FidelitySpec& tol = scene.fidelity;
  std::vector<FidelityReason> out;
  auto check = [&](const char* key, const std::optional<double>& value, double limit,
                   const char* unit, double t, const char* what) {
    if (!value) return;
    const double v = *value;
    if (v > limit)
      out.push_back(
          {key, v, limit, unit, t, std::string(what) + " " + FormatExceeds(v, limit, unit)});
  };
  check("pre_contact_pos_err_rms_m", f.pre_contact_pos_err_rms_m, tol.max_pre_contact_pos_err_m,
        "m", t_contact, "cage off the ideal body before contact by");
  check("pre_contact_att_err_rms_deg", f.pre_contact_att_err_rms_deg,
        tol.max_pre_contact_att_err_deg, "deg", t_contact,
        "cage attitude off the ideal body before contact by");
  // The path after contact where an arm holds the target; a probe's strike is judged by what it
  // changed (Δv, restitution, spin-up), whose errors the free flight after it only integrates.
  if (scene.arm.enabled) {
    check("post_contact_pos_err_rms_m", f.post_contact_pos_err_rms_m, tol.max_tracking_pos_err_m,
          "m", t_end, "cage off the ideal body after contact by");
    check("post_contact_att_err_rms_deg", f.post_contact_att_err_rms_deg,
          tol.max_tracking_att_err_deg, "deg", t_end,
          "cage attitude off the ideal body after contact by");
  }
  check("peak_force_err_rel", f.peak_force_err_rel, tol.max_peak_force_err_rel, "", t_contact,
        "peak contact force off the ideal's by a fraction");
  check("impulse_err_Ns", f.impulse_err_Ns, tol.max_impulse_err_Ns, "N s", t_end,
        "contact impulse off the ideal's by");
  check("restitution_err", f.restitution_err, tol.max_restitution_err, "", t_end,
        "restitution off the ideal's by");
  check("delta_v_err_rel", f.delta_v_err_rel, tol.max_delta_v_err_rel, "", t_end,
        "velocity change off the ideal's by a fraction");
  check("delta_w_err_rel", f.delta_w_err_rel, tol.max_delta_w_err_rel, "", t_end,
        "spin-up off the ideal's by a fraction");
  // Which limit of the vehicle it was: a contact that the cage, carried by servos of finite
  // bandwidth, answers late. The virtual body turns as the sensed torque says at once; the
  // cage's rate difference to it while in contact is what the servos left of that answer.
  const std::optional<double>& lag = emulated.cage.contact_rate_lag_max_deg_s;
  if (!out.empty() && out.back().what == "delta_w_err_rel" && lag && f.delta_w_ideal_deg_s &&
      *lag > tol.max_delta_w_err_rel * *f.delta_w_ideal_deg_s) {
    out.back().text += " — while in contact the cage turned up to " + FormatNumber(*lag, 3) +
                       " deg/s off its virtual body (against an ideal spin-up of " +
                       FormatNumber(*f.delta_w_ideal_deg_s, 3) +
                       " deg/s): the cage servos' response is too slow for this contact";
  }
  // A strike's figure that misses says how far the virtual body's own was off: within its
  // tolerance, what misses is the cage's following of the virtual body after the strike (the
  // vehicle's tracking, of a reference the sensing may have made late: a 20 ms F/T delay on
  // probe_impact at 1e3 N/m leaves the virtual body's restitution 0.008 off and the cage's
  // 0.071); past it, the sensed wrench already gave the virtual body a miss (a 10 Hz F/T filter:
  // 0.036 and 0.074).
  if (f.virtual_body) {
    const VirtualBodyContact& vb = *f.virtual_body;
    auto own = [](const std::optional<double>& v, double limit, const char* what) -> std::string {
      if (!v) return "";
      return " — the virtual body's own " + std::string(what) + " was off by " +
             FormatNumber(*v, 3) +
             (*v <= limit ? ", within the tolerance: the cage did not follow it through the "
                            "strike (the vehicle's tracking)"
                          : ": the sensed wrench already gave the virtual body a miss (sensing "
                            "and admittance)");
    };
    for (FidelityReason& x : out) {
      if (x.what == "restitution_err")
        x.text += own(vb.restitution_err, tol.max_restitution_err, "restitution");
      if (x.what == "delta_v_err_rel")
        x.text += own(vb.delta_v_err_rel, tol.max_delta_v_err_rel, "velocity change (fraction)");
      if (x.what == "delta_w_err_rel")
        x.text += own(vb.delta_w_err_rel, tol.max_delta_w_err_rel, "spin-up (fraction)");
    }
  }
  // A grasp's trajectory after contact that misses says where it parted from the ideal body:
  // through the touch and the grip's closing, or held, and the rate difference at the capture
  // that the capture law carries into the held pose (0.42 deg/s over the 1 s hold: capture_tumble
  // on pads of 1e3 N/m, seed 2, is 0.09 deg RMS off to the capture and 0.64 deg RMS held).
  for (FidelityReason& x : out) {
    const bool att = x.what == "post_contact_att_err_rms_deg";
    if (!att && x.what != "post_contact_pos_err_rms_m") continue;
    const std::optional<double>& g = att ? f.grasp_att_err_rms_deg : f.grasp_pos_err_rms_m;
    const std::optional<double>& h = att ? f.held_att_err_rms_deg : f.held_pos_err_rms_m;
    if (!g || !h) continue;
    const char* unit = att ? " deg" : " m";
    x.text += ": " + FormatNumber(*g, 3) + unit + " RMS from the first touch to the capture, " +
              FormatNumber(*h, 3) + unit + " RMS held";
    if (f.capture_rate_err_deg_s) {
      x.text += "; at the capture the cage turned " + FormatNumber(*f.capture_rate_err_deg_s, 3) +
                " deg/s off the ideal body, which the arm holds it at until it detumbles";
    }
    // How far the ideal capture moves for a difference at the touch no measurement could tell:
    // where it is half the tolerance or more, the miss says as much about the grasp as about
    // the emulation (capture_tumble on pads of 1e3 N/m, seeds 1-10: 0.02-0.49 deg; the 1.5 kg
    // target: 0.01-0.07 deg).
    const std::optional<double> s = !f.sensitivity ? std::nullopt
                                    : att          ? f.sensitivity->post_contact_att_err_rms_deg
                                                   : f.sensitivity->post_contact_pos_err_rms_m;
    if (s) {
      x.text += "; the ideal body turning " + FormatNumber(f.sensitivity->kick_deg_s, 3) +
                " deg/s faster after the touch ends " + FormatNumber(*s, 3) + unit + " RMS off it";
      if (Sensitive(*s, x.limit)) {
        x.text += ": the grasp itself is sensitive, by half this figure's tolerance or more";
      }
    }
  }
  // A grasp's contact figures that miss say what its first touch was, the strike of a closing
  // pad (CageContacts::kTouchWindow_s): how the cage spun up against the ideal body, and how far
  // its rate fell behind its virtual body's. The limit is named where the touch's spin-up
  // missed by the spin-up's tolerance and that lag was that large a share of it, the rule of the
  // probe's spin-up above: the vehicle's body where most of the lag was about the axis neither
  // servo turns (its rotors turn it, through their motor lag), else the servos. That share of
  // the lag is given either way.
  const std::optional<double>& spin = f.touch_spin_up_ideal_deg_s;
  const std::optional<double>& touch_lag = emulated.cage.touch_rate_lag_max_deg_s;
  const double tol_w = tol.max_delta_w_err_rel;
  if (scene.arm.enabled && touch_lag && spin && f.touch_spin_up_emulated_deg_s) {
    const bool limited =
        f.touch_spin_up_err_rel && *f.touch_spin_up_err_rel > tol_w && *touch_lag > tol_w * *spin;
    const double body_lag = emulated.cage.touch_body_rate_lag_max_deg_s.value_or(0.0);
    const bool body = body_lag > 0.5 * *touch_lag;
    const std::string T_m = FormatNumber(scene.drone.rotor.time_constant_s, 3);
    const std::string touch =
        " — at the first touch the cage spun up by " +
        FormatNumber(*f.touch_spin_up_emulated_deg_s, 3) + " deg/s against the ideal body's " +
        FormatNumber(*spin, 3) + " deg/s, up to " + FormatNumber(*touch_lag, 3) +
        " deg/s off its virtual body (" + FormatNumber(body_lag, 3) +
        " deg/s about the axis neither servo turns, which only the vehicle's body turns, by "
        "rotors of motor time constant " +
        T_m + " s)" +
        (!limited ? ""
         : body   ? ": the vehicle's body answers too slowly for this touch"
                  : ": the cage servos' response is too slow for this touch");
    for (FidelityReason& x : out) {
      if (x.what == "post_contact_att_err_rms_deg" || x.what == "post_contact_pos_err_rms_m" ||
          x.what == "peak_force_err_rel")
        x.text += touch;
    }
  }
  if (f.outcomes_agree.has_value() && !*f.outcomes_agree) {
    out.push_back({"outcomes_agree", 0.0, 1.0, "", t_end,
                   "the emulated and the ideal run end differently (captured, phase or number "
                   "of contacts)"});
  }
  // A held target that the ideal run brings to rest must come to rest when emulated too.
  const CaptureSummary& ce = emulated.capture;
  const CaptureSummary& ci = ideal.capture;
  if (scene.arm.enabled && ce.final_speed_m_s && ci.final_speed_m_s) {
    const double v_lim = scene.arm.rest_speed_m_s, w_lim = scene.arm.rest_rate_deg_s;
    const double ve = *ce.final_speed_m_s, we = *ce.final_rate_deg_s;
    const bool ideal_rests = *ci.final_speed_m_s < v_lim && *ci.final_rate_deg_s < w_lim;
    if (ideal_rests && ve >= v_lim) {
      out.push_back({"final_speed_m_s", ve, v_lim, "m/s", t_end,
                     "the held target ends moving at " + FormatExceeds(ve, v_lim, "m/s") +
                         " where the ideal one rests"});
    }
    if (ideal_rests && we >= w_lim) {
      out.push_back({"final_rate_deg_s", we, w_lim, "deg/s", t_end,
                     "the held target ends turning at " + FormatExceeds(we, w_lim, "deg/s") +
                         " where the ideal one rests"});
    }
  }
  return out;
}

ComparisonFidelity Compare(const SceneSpec& scene, const Trial& trial, const IdealTrial& ideal,
                           const IdealTrial& contact, double from_s, double to_s, double touch_s) {
  const PoseComparison c = CompareCageLogs(trial.cage_log(), ideal.cage_log(), from_s, to_s);
  const ContactOutcome oe = ContactChange(trial.cage_log(), trial.contacts(), scene);
  const ContactOutcome oi = ContactChange(contact.cage_log(), contact.contacts(), scene);
  const bool after = oe.valid && oi.valid;
  ComparisonFidelity f;
  f.window_s = {from_s, std::min(to_s, trial.time_s())};
  f.samples = c.samples;
  const bool pre = c.samples > 0;
  f.pre_contact_pos_err_rms_m = If(pre, c.pos_err_rms_m);
  f.pre_contact_att_err_rms_deg = If(pre, c.att_err_rms_deg);
  f.pre_contact_pos_err_max_m = If(pre, c.pos_err_max_m);
  f.pre_contact_att_err_max_deg = If(pre, c.att_err_max_deg);
  f.delta_v_emulated_m_s = If(after, oe.dv_W.norm());
  f.delta_v_ideal_m_s = If(after, oi.dv_W.norm());
  f.delta_v_err_rel = RelErr(after, oe.dv_W, oi.dv_W, 1e-6);
  f.delta_w_emulated_deg_s = If(after, RadToDeg(oe.dw_W.norm()));
  f.delta_w_ideal_deg_s = If(after, RadToDeg(oi.dw_W.norm()));
  // Relative only where the ideal body spins up by more than 1°/s: the emulated cage's rate
  // wanders off the free reference's by 0.21°/s RMS, 0.47°/s at most, before contact
  // (probe_impact at 1e3 N/m, seed 1), so a head-on strike's spin-up of a few tenths of a degree
  // per second (the cage met off centre by its tracking) is within that wander, not a contact
  // figure.
  f.delta_w_err_rel = RelErr(after, oe.dw_W, oi.dw_W, DegToRad(kSpinUpFloor_deg_s));
  const bool touched = oe.touched && oi.touched;
  f.impulse_emulated_Ns = If(touched, oe.impulse_Ns.norm());
  f.impulse_ideal_Ns = If(touched, oi.impulse_Ns.norm());
  f.impulse_err_rel = RelErr(touched, oe.impulse_Ns, oi.impulse_Ns, 1e-9);
  f.impulse_err_Ns = If(touched, (oe.impulse_Ns - oi.impulse_Ns).norm());
  f.restitution_emulated = If(after, oe.restitution);
  f.restitution_ideal = If(after, oi.restitution);
  f.restitution_err = If(after && scene.probe.enabled, std::abs(oe.restitution - oi.restitution));
  // The same of the virtual body, over the same windows (its log has the cage log's instants).
  const ContactOutcome ov = ContactChange(trial.virtual_log(), trial.contacts(), scene);
  if (after && ov.valid) {
    VirtualBodyContact& v = f.virtual_body.emplace();
    v.delta_v_err_rel = RelErr(true, ov.dv_W, oi.dv_W, 1e-6);
    v.delta_w_err_rel = RelErr(true, ov.dw_W, oi.dw_W, DegToRad(kSpinUpFloor_deg_s));
    // As if it had come in as the cage did (the contact twin's start): the virtual body was at
    // its own velocity, off the cage's by the tracking error, which would bias its ratio by
    // (1 + e) times that error over the approach speed; its velocity change is what it got.
    if (scene.probe.enabled && std::abs(oe.approach_m_s) > 1e-9) {
      v.restitution = oe.restitution - (ov.dv_W - oe.dv_W).dot(oe.line_W) / oe.approach_m_s;
      v.restitution_err = std::abs(*v.restitution - oi.restitution);
    }
  }
  if (touched) {
    // The first touch's spin-up in both, over the same window from the ideal body's touch.
    const double t1 = contact.contacts().episodes().front().start_s;
    const double t2 = t1 + CageContacts::kTouchWindow_s;
    const std::optional<Vec3> wi = RateChange_Wdeg_s(contact.cage_log(), t1, t2);
    const std::optional<Vec3> we = RateChange_Wdeg_s(trial.cage_log(), t1, t2);
    if (wi && we) {
      f.touch_spin_up_ideal_deg_s = wi->norm();
      f.touch_spin_up_emulated_deg_s = we->norm();
      if (wi->norm() > kSpinUpFloor_deg_s)
        f.touch_spin_up_err_rel = (*we - *wi).norm() / wi->norm();
    }
  }
  // From the first touch to the end: the contact, the grasp and after.
  const double end = std::min(trial.time_s(), contact.time_s()) + 1e-9;
  const PoseComparison post = CompareCageLogs(trial.cage_log(), contact.cage_log(), touch_s, end);
  const bool any = touch_s < end && post.samples > 0;
  f.post_contact_pos_err_rms_m = If(any, post.pos_err_rms_m);
  f.post_contact_att_err_rms_deg = If(any, post.att_err_rms_deg);
  f.post_contact_pos_err_max_m = If(any, post.pos_err_max_m);
  f.post_contact_att_err_max_deg = If(any, post.att_err_max_deg);
  const ContactSummary& ce = trial.summary().contact;
  const std::optional<double>& pe = ce.peak_force_N;
  const std::optional<double>& pi = contact.summary().contact.peak_force_N;
  if (pe && pi && *pi > 1e-9) f.peak_force_err_rel = std::abs(*pe - *pi) / *pi;
  if (ce.emulated_energy) f.energy_injected_J = ce.energy_injected_J;
  f.contacts_emulated = oe.episodes;
  f.contacts_ideal = static_cast<int>(ideal.contacts().episodes().size());
  if (scene.arm.enabled) {
    CompareCapture(trial, ideal, contact, from_s, f);
    const std::optional<double>& cap = trial.summary().capture.captured_at_s;
    if (any && cap && *cap > touch_s && *cap < end) {
      const PoseComparison grasp =
          CompareCageLogs(trial.cage_log(), contact.cage_log(), touch_s, *cap);
      const PoseComparison held = CompareCageLogs(trial.cage_log(), contact.cage_log(), *cap, end);
      f.grasp_pos_err_rms_m = If(grasp.samples > 0, grasp.pos_err_rms_m);
      f.grasp_att_err_rms_deg = If(grasp.samples > 0, grasp.att_err_rms_deg);
      f.held_pos_err_rms_m = If(held.samples > 0, held.pos_err_rms_m);
      f.held_att_err_rms_deg = If(held.samples > 0, held.att_err_rms_deg);
      // The samples the arm's fit at the capture had seen (arm/target_observer.cpp).
      const ArmSensingSpec& sensing = scene.arm.sensing;
      const double seen_s = *cap - (scene.sensors.enabled ? sensing.latency_s : 0.0);
      const std::optional<Vec3> dw = MeanRateDiff_Wdeg_s(trial.cage_log(), contact.cage_log(),
                                                         seen_s - sensing.window_s, seen_s);
      if (dw) f.capture_rate_err_deg_s = dw->norm();
    }
  } else if (f.contacts_emulated || f.contacts_ideal) {
    f.outcomes_agree = f.contacts_emulated == f.contacts_ideal;
  }
  return f;
}

Vec3 SensitivityKick_W(const Trial& trial) {
  const double t1 = trial.contacts().episodes().front().start_s;
  const std::optional<Vec3> spin =
      RateChange_Wdeg_s(trial.cage_log(), t1, t1 + CageContacts::kTouchWindow_s);
  const Vec3 axis = spin && spin->norm() > 1e-9 ? spin->normalized() : Vec3::UnitX();
  return DegToRad(kSensitivityKick_deg_s) * axis;
}

GraspSensitivity Sensitivity(const IdealTrial& kicked, const IdealTrial& twin, double touch_s,
                             const FidelitySpec& tol) {
  const double end = std::min(twin.time_s(), kicked.time_s()) + 1e-9;
  const PoseComparison c = CompareCageLogs(kicked.cage_log(), twin.cage_log(), touch_s, end);
  GraspSensitivity g;
  g.kick_deg_s = kSensitivityKick_deg_s;
  g.post_contact_pos_err_rms_m = If(c.samples > 0, c.pos_err_rms_m);
  g.post_contact_att_err_rms_deg = If(c.samples > 0, c.att_err_rms_deg);
  g.sensitive = c.samples > 0 && (Sensitive(c.pos_err_rms_m, tol.max_tracking_pos_err_m) ||
                                  Sensitive(c.att_err_rms_deg, tol.max_tracking_att_err_deg));
  return g;
}

FreeReferenceContact FreeReferenceOf(const ComparisonFidelity& f) {
  return {f.post_contact_pos_err_rms_m,
          f.post_contact_att_err_rms_deg,
          f.peak_force_ideal_N,
          f.peak_force_err_rel,
          f.impulse_ideal_Ns,
          f.impulse_err_Ns,
          f.delta_v_ideal_m_s,
          f.delta_v_err_rel,
          f.delta_w_ideal_deg_s,
          f.delta_w_err_rel,
          f.restitution_err};
}
}  // namespace zerog
