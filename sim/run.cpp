#include "sim/run.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "sim/ideal.hpp"
#include "sim/trial.hpp"

namespace zerog {

namespace {
// Cage velocity change across the contacts of a run: mean velocity over a window before the
// first contact and over one after the last, from the logged cage states.
struct ContactOutcome {
  bool valid{false};
  Vec3 dv_W{Vec3::Zero()}, dw_W{Vec3::Zero()};
  Vec3 impulse_Ns{Vec3::Zero()};
  double restitution{0.0};
  int episodes{0};
};

ContactOutcome ContactChange(const std::vector<CageSample>& log, const CageContacts& contacts,
                             const SceneSpec& scene) {
  ContactOutcome o;
  const auto& ep = contacts.episodes();
  o.episodes = static_cast<int>(ep.size());
  if (ep.empty() || ep.back().end_s < 0) return o;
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
  for (const auto& e : ep) o.impulse_Ns += e.impulse_Ns;
  if (!scene.probe.enabled) return o;
  // Restitution along the probe's line: relative normal speed after over before.
  Probe probe(scene.probe);
  Vec3 pp, vp0, vp1;
  probe.At(t0, pp, vp0);
  probe.At(t1, pp, vp1);
  const Vec3& d = probe.direction();
  const double before = (v0 - vp0).dot(d), after = (v1 - vp1).dot(d);
  o.restitution = std::abs(before) > 1e-9 ? -after / before : 0.0;
  return o;
}

Json RelErr(const Vec3& a, const Vec3& b, double floor) {
  return b.norm() > floor ? Json((a - b).norm() / b.norm()) : Json(nullptr);
}

// The comparison's part of the verdict: the emulated run against the ideal one, each figure
// against its tolerance (fidelity.* of the scene). t_contact: the first contact of either run.
std::vector<FidelityReason> CompareVerdict(const Json& f, const Json& emulated, const Json& ideal,
                                           const SceneSpec& scene, double t_contact, double t_end) {
  const FidelitySpec& tol = scene.fidelity;
  std::vector<FidelityReason> out;
  auto check = [&](const char* key, double limit, const char* unit, double t, const char* what) {
    if (!f.contains(key) || !f[key].is_number()) return;
    const double v = f[key].get<double>();
    if (v > limit)
      out.push_back(
          {key, v, limit, unit, t, std::string(what) + " " + FormatExceeds(v, limit, unit)});
  };
  check("pre_contact_pos_err_rms_m", tol.max_pre_contact_pos_err_m, "m", t_contact,
        "cage off the ideal body before contact by");
  check("pre_contact_att_err_rms_deg", tol.max_pre_contact_att_err_deg, "deg", t_contact,
        "cage attitude off the ideal body before contact by");
  check("post_contact_pos_err_rms_m", tol.max_tracking_pos_err_m, "m", t_end,
        "cage off the ideal body after contact by");
  check("post_contact_att_err_rms_deg", tol.max_tracking_att_err_deg, "deg", t_end,
        "cage attitude off the ideal body after contact by");
  check("peak_force_err_rel", tol.max_peak_force_err_rel, "", t_contact,
        "peak contact force off the ideal's by a fraction");
  check("impulse_err_Ns", tol.max_impulse_err_Ns, "N s", t_end,
        "contact impulse off the ideal's by");
  check("restitution_err", tol.max_restitution_err, "", t_end, "restitution off the ideal's by");
  check("delta_v_err_rel", tol.max_delta_v_err_rel, "", t_end,
        "velocity change off the ideal's by a fraction");
  check("delta_w_err_rel", tol.max_delta_w_err_rel, "", t_end,
        "spin-up off the ideal's by a fraction");
  if (f["outcomes_agree"].is_boolean() && !f["outcomes_agree"].get<bool>()) {
    out.push_back({"outcomes_agree", 0.0, 1.0, "", t_end,
                   "the emulated and the ideal run end differently (captured, phase or number "
                   "of contacts)"});
  }
  // A held target that the ideal run brings to rest must come to rest when emulated too.
  const Json& ce = emulated["capture"];
  const Json& ci = ideal["capture"];
  if (scene.arm.enabled && ce["final_speed_m_s"].is_number() && ci["final_speed_m_s"].is_number()) {
    const double v_lim = scene.arm.rest_speed_m_s, w_lim = scene.arm.rest_rate_deg_s;
    const double ve = ce["final_speed_m_s"].get<double>(),
                 we = ce["final_rate_deg_s"].get<double>();
    const bool ideal_rests =
        ci["final_speed_m_s"].get<double>() < v_lim && ci["final_rate_deg_s"].get<double>() < w_lim;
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

std::optional<std::filesystem::path> Sub(const std::optional<std::filesystem::path>& dir,
                                         const char* name) {
  if (!dir) return std::nullopt;
  return *dir / name;
}
}  // namespace

RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir) {
  RunResult r;
  if (mode != RunMode::kBoth) {
    const std::unique_ptr<TrialBase> trial = MakeTrial(scene, mode, out_dir);
    r.summary = trial->Run();
    r.diverged = trial->diverged();
    r.outcome = trial->outcome();
    r.status = r.outcome.Text();
    return r;
  }

  Trial trial(scene, Sub(out_dir, "emulated"));
  const Json emulated = trial.Run();
  IdealTrial ideal(scene, Sub(out_dir, "ideal"));
  const Json ideal_summary = ideal.Run();

  // Before contact: from metrics.from_s (after the release) to the first contact of either run.
  const double from = std::max(scene.metrics.from_s, ideal.release_s());
  double to = scene.duration_s + 1.0;
  for (const CageContacts* cc : {&trial.contacts(), &ideal.contacts()}) {
    if (!cc->episodes().empty()) to = std::min(to, cc->episodes().front().start_s);
  }
  const PoseComparison c = CompareCageLogs(trial.cage_log(), ideal.cage_log(), from, to);
  const ContactOutcome oe = ContactChange(trial.cage_log(), trial.contacts(), scene);
  const ContactOutcome oi = ContactChange(ideal.cage_log(), ideal.contacts(), scene);
  const bool after = oe.valid && oi.valid;
  auto num = [](bool ok, double v) { return ok ? Json(v) : Json(nullptr); };
  // The emulated trial's status names the outcome, unless the ideal reference diverged and it
  // did not: then the run as a whole has diverged.
  const bool ideal_only_diverged = ideal.diverged() && !trial.diverged();
  TrialStatus outcome = ideal_only_diverged ? ideal.outcome() : trial.outcome();
  std::string status = outcome.Text();
  Json j;
  j["status"] = status;
  j["mode"] = "both";
  j["scene"] = scene.name;
  j["seed"] = scene.seed;
  j["sim_time_s"] = trial.time_s();
  j["wall_time_s"] =
      emulated["wall_time_s"].get<double>() + ideal_summary["wall_time_s"].get<double>();
  j["steps"] = trial.steps();
  Json f;
  f["window_s"] = {from, std::min(to, trial.time_s())};
  f["samples"] = c.samples;
  f["pre_contact_pos_err_rms_m"] = num(c.samples > 0, c.pos_err_rms_m);
  f["pre_contact_att_err_rms_deg"] = num(c.samples > 0, c.att_err_rms_deg);
  f["pre_contact_pos_err_max_m"] = num(c.samples > 0, c.pos_err_max_m);
  f["pre_contact_att_err_max_deg"] = num(c.samples > 0, c.att_err_max_deg);
  f["delta_v_emulated_m_s"] = num(after, oe.dv_W.norm());
  f["delta_v_ideal_m_s"] = num(after, oi.dv_W.norm());
  f["delta_v_err_rel"] = after ? RelErr(oe.dv_W, oi.dv_W, 1e-6) : Json(nullptr);
  f["delta_w_emulated_deg_s"] = num(after, RadToDeg(oe.dw_W.norm()));
  f["delta_w_ideal_deg_s"] = num(after, RadToDeg(oi.dw_W.norm()));
  // Relative only where the ideal body spins up measurably (> 0.1°/s).
  f["delta_w_err_rel"] = after ? RelErr(oe.dw_W, oi.dw_W, DegToRad(0.1)) : Json(nullptr);
  f["impulse_emulated_Ns"] = num(after, oe.impulse_Ns.norm());
  f["impulse_ideal_Ns"] = num(after, oi.impulse_Ns.norm());
  f["impulse_err_rel"] = after ? RelErr(oe.impulse_Ns, oi.impulse_Ns, 1e-9) : Json(nullptr);
  f["impulse_err_Ns"] = num(after, (oe.impulse_Ns - oi.impulse_Ns).norm());
  f["restitution_emulated"] = num(after, oe.restitution);
  f["restitution_ideal"] = num(after, oi.restitution);
  f["restitution_err"] =
      num(after && scene.probe.enabled, std::abs(oe.restitution - oi.restitution));
  {
    // From the first contact of either run to the end: the contact, the grasp and after.
    const double end = std::min(trial.time_s(), ideal.time_s()) + 1e-9;
    const PoseComparison post = CompareCageLogs(trial.cage_log(), ideal.cage_log(), to, end);
    const bool any = to < end && post.samples > 0;
    f["post_contact_pos_err_rms_m"] = num(any, post.pos_err_rms_m);
    f["post_contact_att_err_rms_deg"] = num(any, post.att_err_rms_deg);
    f["post_contact_pos_err_max_m"] = num(any, post.pos_err_max_m);
    f["post_contact_att_err_max_deg"] = num(any, post.att_err_max_deg);
    const Json& pe = emulated["contact"]["peak_force_N"];
    const Json& pi = ideal_summary["contact"]["peak_force_N"];
    f["peak_force_err_rel"] =
        pe.is_number() && pi.is_number() && pi.get<double>() > 1e-9
            ? Json(std::abs(pe.get<double>() - pi.get<double>()) / pi.get<double>())
            : Json(nullptr);
  }
  f["energy_injected_J"] = emulated["contact"].contains("energy_injected_J")
                               ? emulated["contact"]["energy_injected_J"]
                               : Json(nullptr);
  f["contacts_emulated"] = oe.episodes;
  f["contacts_ideal"] = oi.episodes;
  if (scene.arm.enabled) {
    // Capture: both outcomes, and how far apart the two cage trajectories run from the release
    // to the end (through approach, contact, grasp and detumbling).
    const Json& ce = emulated["capture"];
    const Json& ci = ideal_summary["capture"];
    const bool both = ce["captured"].get<bool>() && ci["captured"].get<bool>();
    f["captured_emulated"] = ce["captured"];
    f["captured_ideal"] = ci["captured"];
    f["capture_time_diff_s"] =
        both ? Json(ce["time_s"].get<double>() - ci["time_s"].get<double>()) : Json(nullptr);
    const PoseComparison whole = CompareCageLogs(trial.cage_log(), ideal.cage_log(), from,
                                                 std::min(trial.time_s(), ideal.time_s()) + 1e-9);
    f["trajectory_pos_err_rms_m"] = num(whole.samples > 0, whole.pos_err_rms_m);
    f["trajectory_att_err_rms_deg"] = num(whole.samples > 0, whole.att_err_rms_deg);
    f["trajectory_pos_err_max_m"] = num(whole.samples > 0, whole.pos_err_max_m);
    f["trajectory_att_err_max_deg"] = num(whole.samples > 0, whole.att_err_max_deg);
    f["peak_force_emulated_N"] = emulated["contact"]["peak_force_N"];
    f["peak_force_ideal_N"] = ideal_summary["contact"]["peak_force_N"];
    f["outcomes_agree"] = ce["captured"] == ci["captured"] && ce["phase"] == ci["phase"];
  } else {
    f["outcomes_agree"] =
        (oe.episodes || oi.episodes) ? Json(oe.episodes == oi.episodes) : Json(nullptr);
  }
  // The verdict: the emulated trial's own reasons, and the comparison's; none where nothing
  // was emulated (a scene that never releases the virtual body).
  const bool emulated_any = trial.emulator().released();
  const std::vector<FidelityReason> compared =
      emulated_any ? CompareVerdict(f, emulated, ideal_summary, scene, std::min(to, trial.time_s()),
                                    trial.time_s())
                   : std::vector<FidelityReason>();
  FidelityVerdict verdict = trial.verdict();
  for (const FidelityReason& x : compared) verdict.reasons.push_back(x);
  verdict.faithful = verdict.reasons.empty();
  f["faithful"] = emulated_any ? Json(verdict.faithful) : Json(nullptr);
  f["reasons"] = verdict.ToJson()["reasons"];
  if ((outcome.ok() || outcome.outcome == Outcome::kUnfaithful) && !verdict.faithful) {
    outcome = {Outcome::kUnfaithful, verdict.Summary()};
  }
  status = outcome.Text();
  j["status"] = status;
  j["success"] = outcome.ok() && (!scene.arm.enabled || f["captured_emulated"] == true);
  j["fidelity"] = f;
  j["faults"] = emulated["faults"];  // faults act on the emulated trial only
  j["emulated"] = emulated;
  j["ideal"] = ideal_summary;
  if (out_dir) {
    RunWriter::WriteJson(*out_dir / "summary.json", j);
    // The comparison's events: each tolerance it found exceeded.
    std::ofstream ev(*out_dir / "events.jsonl");
    for (const FidelityReason& x : compared) {
      const Json e = {{"t_s", x.t_s},     {"type", "fidelity"}, {"what", x.what},
                      {"value", x.value}, {"limit", x.limit},   {"unit", x.unit},
                      {"reason", x.text}};
      ev << e.dump() << "\n";
    }
  }
  r.summary = j;
  r.diverged = trial.diverged() || ideal.diverged();
  r.outcome = outcome;
  r.status = status;
  return r;
}

}  // namespace zerog
