#include "sim/run.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <future>
#include <span>
#include <thread>

#include "sim/cage_shadow.hpp"
#include "sim/comparison.hpp"
#include "sim/contact.hpp"
#include "sim/file_io.hpp"
#include "sim/ideal.hpp"
#include "sim/limits.hpp"
#include "sim/summary_archive.hpp"
#include "sim/trial.hpp"

namespace zerog {

namespace {

std::optional<std::filesystem::path> Sub(const std::optional<std::filesystem::path>& dir,
                                         const char* name) {
  if (!dir) return std::nullopt;
  return *dir / name;
}

// The trials of --mode both: the emulated trial, the free reference, the contact twin (which
// follows the emulated cage to its first touch, sim/cage_shadow.hpp, and runs once that touch
// is known, after the free reference on the same thread) and, for a capture, the sensitivity
// twin.
struct BothTrials {
  BothTrials(const SceneSpec& spec, const std::optional<std::filesystem::path>& dir)
      : scene(spec),
        out_dir(dir),
        trial(spec, Sub(dir, "emulated")),
        ideal(spec, Sub(dir, "ideal")),
        shadow(static_cast<std::size_t>(trial.total_steps()) + 1) {
    trial.ShadowInto(&shadow);
  }

  void RunTwin() {
    const std::span<const CageShadowSample> path = shadow.Wait();
    if (path.empty()) return;
    twin.emplace(scene, Sub(out_dir, "contact_twin"));
    twin->Follow(path);
    twin->Run();
  }
  // The grasp's sensitivity (fidelity.sensitivity): a second twin, left turning a little
  // faster at the touch about the axis the emulated cage's touch spun it up. It needs the
  // emulated trial's log, and runs on the emulated trial's thread once that trial is done.
  void RunKicked() {
    const std::span<const CageShadowSample> path = shadow.Wait();
    if (!scene.fidelity.sensitivity_twin || !scene.arm.enabled || path.empty() ||
        trial.contacts().episodes().empty())
      return;
    kicked.emplace(scene);
    kicked->Follow(path, SensitivityKick_W(trial));
    kicked->Run();
  }

  void Run(bool concurrent, bool with_kicked) {
    if (!concurrent) {
      trial.Run();
      ideal.Run();
      RunTwin();
      if (with_kicked) RunKicked();
      return;
    }
    WarmUpContactQueries();  // FCL's tables, built once before two threads query
    std::exception_ptr ideal_error;
    std::thread reference([&] {
      try {
        ideal.Run();
        RunTwin();
      } catch (...) {
        ideal_error = std::current_exception();
      }
    });
    try {
      trial.Run();
      if (with_kicked) RunKicked();
    } catch (...) {
      shadow.Close(false);
      reference.join();
      throw;
    }
    reference.join();
    if (ideal_error) std::rethrow_exception(ideal_error);
  }

  // The comparison (fidelity.* but the sensitivity and the verdict) and its reasons, the
  // contact's figures against the contact twin from the emulated cage's first touch, the free
  // reference's beside them.
  void Judge() {
    // Before contact: from metrics.from_s (after the release) to the first contact of either.
    const double from = std::max(scene.metrics.from_s, ideal.release_s());
    to_s = scene.duration_s + 1.0;
    for (const CageContacts* cc : {&trial.contacts(), &ideal.contacts()}) {
      if (!cc->episodes().empty()) to_s = std::min(to_s, cc->episodes().front().start_s);
    }
    const IdealTrial& contact = contact_ref();
    touch_s = twin ? trial.contacts().episodes().front().start_s : to_s;
    f = Compare(scene, trial, ideal, contact, from, to_s, touch_s);
    if (twin) {
      f.contact_twin_from_s = touch_s;
      f.free_reference = FreeReferenceOf(Compare(scene, trial, ideal, ideal, from, to_s, to_s));
    }
    if (twin && kicked && !kicked->diverged()) {
      f.sensitivity = Sensitivity(*kicked, *twin, touch_s, scene.fidelity);
    }
    emulated_any = trial.emulator().released();
    compared = emulated_any ? CompareVerdict(f, trial.summary(), contact.summary(), scene,
                                             std::min(to_s, trial.time_s()), trial.time_s())
                            : std::vector<FidelityReason>();
  }
  const IdealTrial& contact_ref() const { return twin ? *twin : ideal; }
  bool diverged() const {
    return trial.diverged() || ideal.diverged() || (twin && twin->diverged());
  }

  const SceneSpec& scene;
  std::optional<std::filesystem::path> out_dir;
  Trial trial;
  IdealTrial ideal;
  CageShadow shadow;
  std::optional<IdealTrial> twin, kicked;
  ComparisonFidelity f;
  std::vector<FidelityReason> compared;
  bool emulated_any{false};
  double to_s{0.0}, touch_s{0.0};
};

// fidelity.limits: the comparison's misses with the vehicle's limits lifted in turn
// (sim/limits.hpp), each lifted scene run as a whole without files; every sensor exact first,
// the rotors and the servos (with exact sensing) only where that does not take every miss
// within. The reasons gain what each lift made of their figure.
void LiftLimits(const SceneSpec& scene, bool concurrent, ComparisonFidelity& f,
                std::vector<FidelityReason>& compared) {
  if (compared.empty() || !scene.fidelity.limit_lifts) return;
  auto lift = [&](LimitLift which) {
    LiftedLimit l;
    l.limit = LimitLiftName(which);
    const SceneSpec lifted = Lifted(scene, which, l.set);
    BothTrials b(lifted, std::nullopt);
    b.Run(false, false);
    if (b.diverged()) {
      l.figures = LiftedFigures(compared, nullptr, {}, nullptr);
      return l;
    }
    b.Judge();
    l.faithful = b.compared.empty();
    l.figures = LiftedFigures(compared, &b.f, b.compared, &b.trial.summary());
    return l;
  };
  std::vector<LiftedLimit>& out = f.limits.emplace();
  if (scene.sensors.enabled) out.push_back(lift(LimitLift::kSensing));
  if (!NamedLimit(out)) {
    // The two dynamics lifts are independent: the rotors' on a thread of its own where the run
    // may use two (a deferred one runs in get()).
    std::future<LiftedLimit> rotors = std::async(
        concurrent ? std::launch::async : std::launch::deferred, lift, LimitLift::kRotors);
    LiftedLimit servos = lift(LimitLift::kServos);
    out.push_back(rotors.get());
    out.push_back(std::move(servos));
  }
  f.limit = NamedLimit(out);
  for (FidelityReason& x : compared) x.text += LiftedText(out, x.what, x.unit, scene);
}
}  // namespace

RunResult RunScene(const SceneSpec& scene, RunMode mode,
                   const std::optional<std::filesystem::path>& out_dir, bool concurrent) {
  RunResult r;
  if (mode != RunMode::kBoth) {
    const std::unique_ptr<TrialBase> trial = MakeTrial(scene, mode, out_dir);
    r.summary = trial->Run();
    r.record = trial->record();
    r.diverged = trial->diverged();
    r.outcome = trial->outcome();
    r.status = r.outcome.Text();
    return r;
  }

  const auto start = std::chrono::steady_clock::now();
  BothTrials b(scene, out_dir);
  b.Run(concurrent, true);
  b.Judge();
  LiftLimits(scene, concurrent, b.f, b.compared);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  BothSummary j;
  ComparisonFidelity& f = j.fidelity;
  f = std::move(b.f);
  const Trial& trial = b.trial;
  const IdealTrial& ideal = b.ideal;
  const std::optional<IdealTrial>& twin = b.twin;
  const std::vector<FidelityReason>& compared = b.compared;
  const bool emulated_any = b.emulated_any;
  // The emulated trial's status names the outcome, unless the ideal reference diverged and it
  // did not: then the run as a whole has diverged.
  const bool twin_diverged = twin && twin->diverged();
  const bool ideal_only_diverged = (ideal.diverged() || twin_diverged) && !trial.diverged();
  TrialStatus outcome = !ideal_only_diverged ? trial.outcome()
                        : ideal.diverged()   ? ideal.outcome()
                                             : twin->outcome();
  // The verdict: the emulated trial's own reasons, and the comparison's (none where nothing
  // was emulated: a scene that never releases the virtual body).
  FidelityVerdict verdict = trial.verdict();
  for (const FidelityReason& x : compared) verdict.reasons.push_back(x);
  verdict.faithful = verdict.reasons.empty();
  if (emulated_any) f.faithful = verdict.faithful;
  f.reasons = verdict.reasons;
  if ((outcome.ok() || outcome.outcome == Outcome::kUnfaithful) && !verdict.faithful) {
    outcome = {Outcome::kUnfaithful, verdict.Summary()};
  }
  const std::string status = outcome.Text();
  j.head = {status, RunMode::kBoth, scene.name, scene.seed, trial.time_s(), wall_s, trial.steps()};
  j.success = outcome.ok() && (!scene.arm.enabled || f.captured_emulated == true);
  j.faults = trial.summary().faults;  // faults act on the emulated trial only
  j.emulated = trial.summary();
  j.ideal = ideal.summary();
  if (twin) j.contact_twin = twin->summary();
  r.summary = JsonWriter::Write(j);
  r.record = j;
  if (out_dir) {
    // The comparison's events (each tolerance it found exceeded), then the summary: written
    // last, so that a run folder with a summary.json is a complete one.
    std::string events;
    for (const FidelityReason& x : compared) {
      const FidelityEvent e{x.t_s, x.what, x.value, x.limit, x.unit, x.text};
      events += JsonWriter::Write(e).dump() + "\n";
    }
    WriteFileAtomic(*out_dir / "events.jsonl", events);
    RunWriter::WriteJson(*out_dir / "summary.json", r.summary);
  }
  r.diverged = trial.diverged() || ideal.diverged() || twin_diverged;
  r.outcome = outcome;
  r.status = status;
  return r;
}

}  // namespace zerog
