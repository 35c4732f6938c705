#include "sim/trial_base.hpp"

#include <cmath>
#include <variant>

#include "sim/ideal.hpp"
#include "sim/trial.hpp"

namespace zerog {

const char* RunModeName(RunMode mode) {
  for (const auto& [name, m] : kRunModeNames) {
    if (m == mode) return name;
  }
  return "?";
}

namespace {
std::unique_ptr<RunWriter> MakeWriter(const SceneSpec& scene,
                                      const std::optional<std::filesystem::path>& out_dir) {
  if (!out_dir) return nullptr;
  auto w = std::make_unique<RunWriter>(*out_dir);
  w->WriteSceneEcho(SceneToYaml(scene));
  return w;
}

// Which outcome wins when two end a trial in the same step: a divergence explains everything
// after it, a crash explains an abort or a fault.
int Precedence(Outcome o) {
  switch (o) {
    case Outcome::kOk:
      return 0;
    case Outcome::kDiverged:
      return 3;
    case Outcome::kCrashed:
      return 2;
    default:
      return 1;
  }
}
}  // namespace

TrialBase::TrialBase(const SceneSpec& scene, RunMode mode,
                     const std::optional<std::filesystem::path>& out_dir)
    : scene_(scene),
      mode_(mode),
      dt_s_(scene.physics.dt_s),
      total_steps_(std::llround(scene.duration_s / scene.physics.dt_s)),
      log_every_(StepsPerSample(scene.log.rate_hz, scene.physics.dt_s, "log.rate_hz")),
      writer_(MakeWriter(scene, out_dir)),
      recorder_(writer_.get()),
      contacts_(scene) {
  cage_log_.reserve(static_cast<std::size_t>(total_steps_ / log_every_) + 2);
  wall_start_ = std::chrono::steady_clock::now();
}

TrialBase::~TrialBase() = default;

void TrialBase::End(Outcome outcome, std::string reason) {
  if (Precedence(outcome) <= Precedence(status_.outcome)) return;
  status_ = {outcome, std::move(reason)};
}

void TrialBase::Diverged() {
  End(Outcome::kDiverged, guard_.reason());
  Record(DivergedEvent{time_s(), guard_.body(), guard_.quantity(), status()});
}

void TrialBase::AccountContacts() {
  std::vector<ContactRecord> events;
  contacts_.Account(time_s(), dt_s_, events);
  for (const ContactRecord& e : events) std::visit([this](const auto& x) { Record(x); }, e);
  const std::string& why = actors().abort_reason();
  if (why.empty() || !status_.ok()) return;
  // An abort once the target is held is not a failed approach: say so.
  const std::optional<double> captured = actors().captured_s();
  End(Outcome::kAborted,
      captured ? "after capture at t = " + DivergenceGuard::Num(*captured) + " s: " + why : why);
}

void TrialBase::LogCage(const Vec3& p_W, const Quat& q_WC, const Vec3& v_W, const Vec3& w_W) {
  cage_log_.push_back({time_s(), p_W, q_WC, v_W, w_W});
}

SummaryHead TrialBase::Head() const {
  SummaryHead h;
  h.status = status();
  h.mode = mode_;
  h.scene = scene_.name;
  h.seed = scene_.seed;
  h.sim_time_s = time_s();
  h.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  h.steps = step_;
  return h;
}

void TrialBase::WriteEnd(const Json& summary) {
  if (!writer_) return;
  Record(EndEvent{time_s(), status()});
  writer_->WriteSummary(summary);
}

bool Success(const TrialStatus& status, const Actors& actors) {
  return status.ok() && (!actors.has_arm() || actors.captured_s().has_value());
}

std::unique_ptr<TrialBase> MakeTrial(const SceneSpec& scene, RunMode mode,
                                     const std::optional<std::filesystem::path>& out_dir) {
  if (mode == RunMode::kIdeal) return std::make_unique<IdealTrial>(scene, out_dir);
  return std::make_unique<Trial>(scene, out_dir);
}

}  // namespace zerog
