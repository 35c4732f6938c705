// Where the parts of a trial send their events (one JSON object each, written in order to
// events.jsonl; docs/outputs.md lists every type).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "core/settings.hpp"
#include "sim/run_writer.hpp"

namespace zerog {

using EventSink = std::function<void(Json)>;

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
