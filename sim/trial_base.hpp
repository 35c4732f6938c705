// What the emulated trial (sim/trial.hpp) and the ideal reference (sim/ideal.hpp) share, and
// the one interface callers use for either: the clock, the run's files and events, the cage
// log that fidelity figures compare, the contact pipeline with its actors, the divergence
// guard, the typed outcome, and the head of summary.json.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/free_body.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/divergence_guard.hpp"
#include "sim/outcome.hpp"
#include "sim/recorder.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"
#include "sim/summary_archive.hpp"
#include "sim/trial_summary.hpp"

namespace zerog {

// The cage's state at one log tick (world frame), for comparisons between trials.
struct CageSample {
  double t_s;
  Vec3 p_W;
  Quat q_WC;
  Vec3 v_W;
  Vec3 w_W;
};

class TrialBase {
 public:
  using CageSample = zerog::CageSample;

  virtual ~TrialBase();

  // Advances one tick. Returns false once the trial has ended (duration reached, or stopped).
  virtual bool Step() = 0;
  // Steps to the end and writes summary.json. Returns the summary as written.
  virtual Json Run() = 0;
  // The summary as a record (after Run).
  virtual RunSummary record() const = 0;

  RunMode mode() const { return mode_; }
  double time_s() const { return static_cast<double>(step_) * dt_s_; }
  std::int64_t steps() const { return step_; }
  // The outcome so far, and as the status text of summary.json ("ok", "diverged: …", …).
  const TrialStatus& outcome() const { return status_; }
  std::string status() const { return status_.Text(); }
  bool diverged() const { return status_.outcome == Outcome::kDiverged; }
  std::int64_t total_steps() const { return total_steps_; }
  const std::vector<CageSample>& cage_log() const { return cage_log_; }
  const CageContacts& contacts() const { return contacts_; }
  const Actors& actors() const { return contacts_.actors(); }
  // The arm of the scene (null without one), to set its capture law before the first step.
  ArmRig* arm() { return contacts_.actors().arm(); }
  // The virtual free body the cage emulates (emulated trial, after its release), else null.
  virtual const FreeBody* virtual_body() const { return nullptr; }

 protected:
  TrialBase(const SceneSpec& scene, RunMode mode,
            const std::optional<std::filesystem::path>& out_dir);

  // An event (sim/events.hpp), visited into JSON here.
  template <class E>
  void Record(const E& e) {
    if (writer_) writer_->WriteEvent(JsonWriter::Write(e));
  }
  // Where the parts send their events: to events.jsonl.
  EventSink Sink() {
    return [this](Json e) {
      if (writer_) writer_->WriteEvent(e);
    };
  }
  // Ends the trial with an outcome (the first that ends it stands).
  void End(Outcome outcome, std::string reason);
  bool ended() const { return !status_.ok() && status_.outcome != Outcome::kEnvelope; }
  // The guard found a divergence this step: the trial ends, an event names body and quantity.
  void Diverged();
  // The actors' and the contacts' events of the step; an abort of the capture ends the trial.
  void AccountContacts();
  // A cage sample for the log (the quaternion's sign kept continuous).
  void LogCage(const Vec3& p_W, const Quat& q_WC, const Vec3& v_W, const Vec3& w_W);
  // summary.json's first fields: status, mode, scene, seed, sim_time_s, wall_time_s, steps.
  SummaryHead Head() const;
  // The end event and summary.json; returns the summary as written.
  template <class S>
  Json Finish(const S& summary) {
    Json j = JsonWriter::Write(summary);
    WriteEnd(j);
    return j;
  }

  SceneSpec scene_;
  RunMode mode_;
  double dt_s_;
  std::int64_t total_steps_;
  int log_every_;
  std::int64_t step_{0};
  std::unique_ptr<RunWriter> writer_;
  Recorder recorder_;
  CageContacts contacts_;
  DivergenceGuard guard_;
  TrialStatus status_;
  std::vector<CageSample> cage_log_;
  std::chrono::steady_clock::time_point wall_start_;

 private:
  void WriteEnd(const Json& summary);
};

// Whether a trial succeeded as an experiment: it ran to its end with status ok (faithful,
// inside the envelope, no fault left unrecovered) and, with an arm, captured the target.
bool Success(const TrialStatus& status, const Actors& actors);

// The trial of `mode` (emulated or ideal; both is two trials, sim/run.hpp).
std::unique_ptr<TrialBase> MakeTrial(const SceneSpec& scene, RunMode mode,
                                     const std::optional<std::filesystem::path>& out_dir);

}  // namespace zerog
