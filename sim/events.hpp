// Where the parts of a trial send their events (one JSON object each, written in order to
// events.jsonl; docs/outputs.md lists every type): typed records, each with a Visit that
// names its fields, visited into JSON at the sink (sim/summary_archive.hpp).
#pragma once

#include <concepts>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/settings.hpp"
#include "sim/run_writer.hpp"
#include "sim/summary_archive.hpp"

namespace zerog {

class EventSink {
 public:
  EventSink() = default;
  // `write` receives each event as JSON, in order. Implicit, so that a lambda is a sink.
  template <class F>
  requires(!std::same_as<std::decay_t<F>, EventSink> && std::is_invocable_v<F&, Json>)
      EventSink(F write)
      : write_(std::move(write)) {}

  template <class E>
  void operator()(const E& event) const {
    if (write_) write_(JsonWriter::Write(event));
  }

 private:
  std::function<void(Json)> write_;
};

// The trial ends early: the divergence guard found a body's quantity past what physics allows.
struct DivergedEvent {
  double t_s{0.0};
  std::string body, quantity, reason;
};

template <class A>
void Visit(A& a, DivergedEvent& e) {
  std::string type = "diverged";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("body", e.body);
  a.Field("quantity", e.quantity);
  a.Field("reason", e.reason);
}

// The vehicle hit the floor after it had flown.
struct CrashedEvent {
  double t_s{0.0};
  double descent_m_s{0.0}, tilt_deg{0.0};
  std::string reason;
};

template <class A>
void Visit(A& a, CrashedEvent& e) {
  std::string type = "crashed";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("descent_m_s", e.descent_m_s);
  a.Field("tilt_deg", e.tilt_deg);
  a.Field("reason", e.reason);
}

// The ideal reference releases its free body.
struct ReleaseEvent {
  double t_s{0.0};
};

template <class A>
void Visit(A& a, ReleaseEvent& e) {
  std::string type = "release";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
}

// The last event of every run: its status.
struct EndEvent {
  double t_s{0.0};
  std::string status;
};

template <class A>
void Visit(A& a, EndEvent& e) {
  std::string type = "end";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("status", e.status);
}

// A contact episode of the cage with the probe or the arm begins or ends (CageContacts).
enum class ContactEventType { kStart, kEnd };
inline const EnumNames<ContactEventType> kContactEventTypeNames = {
    {"contact_start", ContactEventType::kStart}, {"contact_end", ContactEventType::kEnd}};

struct ContactEvent {
  double t_s{0.0};
  ContactEventType type{ContactEventType::kStart};
  std::string with;  // "probe" or "arm"
  // The episode's figures: contact_end only.
  double duration_s{0.0}, peak_force_N{0.0}, impulse_Ns{0.0};
};

template <class A>
void Visit(A& a, ContactEvent& e) {
  a.Field("t_s", e.t_s);
  a.Enum("type", e.type, kContactEventTypeNames);
  a.Field("with", e.with);
  if (e.type != ContactEventType::kEnd) return;
  a.Field("duration_s", e.duration_s);
  a.Field("peak_force_N", e.peak_force_N);
  a.Field("impulse_Ns", e.impulse_Ns);
}

// The capture planner changes phase (phase; capture: grasp to hold; abort), or notes something
// within a phase (planner).
enum class PhaseEventType { kPhase, kPlanner, kCapture, kAbort };
inline const EnumNames<PhaseEventType> kPhaseEventTypeNames = {
    {"phase", PhaseEventType::kPhase},
    {"planner", PhaseEventType::kPlanner},
    {"capture", PhaseEventType::kCapture},
    {"abort", PhaseEventType::kAbort}};

struct PhaseEvent {
  double t_s{0.0};
  PhaseEventType type{PhaseEventType::kPhase};
  std::string from, to;  // phase names
  std::string note;      // left out when empty
};

template <class A>
void Visit(A& a, PhaseEvent& e) {
  a.Field("t_s", e.t_s);
  a.Enum("type", e.type, kPhaseEventTypeNames);
  a.Field("from", e.from);
  a.Field("to", e.to);
  if (!e.note.empty()) a.Field("note", e.note);
}

// The contact pipeline's events of a step, in order.
using ContactRecord = std::variant<ContactEvent, PhaseEvent>;

}  // namespace zerog
