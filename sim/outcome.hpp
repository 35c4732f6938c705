// How a trial ended: a typed outcome and its reason. The status text of summary.json, the
// console and the batch rows ("ok", "diverged: …", …) is made from it in one place, and the
// batch counts trials by the outcome, not by parsing the text.
#pragma once

#include <string>

#include "core/settings.hpp"

namespace zerog {

enum class Outcome {
  kOk,          // ran to its end inside the envelope
  kDiverged,    // a body or the energy left what physics allows (sim/divergence_guard.hpp)
  kCrashed,     // the vehicle hit the floor after it had flown
  kAborted,     // the capture planner gave up
  kFaulted,     // an injected fault the vehicle did not recover from
  kEnvelope,    // the references asked past a limit of the vehicle
  kUnfaithful,  // ran to its end, but the emulation departed from the free body (sim/verdict.hpp)
  kFailed,      // the trial threw (batch rows only)
};
inline const EnumNames<Outcome> kOutcomeNames = {{"ok", Outcome::kOk},
                                                 {"diverged", Outcome::kDiverged},
                                                 {"crashed", Outcome::kCrashed},
                                                 {"aborted", Outcome::kAborted},
                                                 {"faulted", Outcome::kFaulted},
                                                 {"envelope", Outcome::kEnvelope},
                                                 {"unfaithful", Outcome::kUnfaithful},
                                                 {"failed", Outcome::kFailed}};

inline const char* OutcomeName(Outcome o) {
  for (const auto& [name, value] : kOutcomeNames) {
    if (value == o) return name;
  }
  return "?";
}

struct TrialStatus {
  Outcome outcome{Outcome::kOk};
  std::string reason;  // empty for kOk

  bool ok() const { return outcome == Outcome::kOk; }
  // "ok", or "<outcome>: <reason>".
  std::string Text() const {
    return outcome == Outcome::kOk ? std::string("ok")
                                   : std::string(OutcomeName(outcome)) + ": " + reason;
  }
  // The outcome of a status text written by Text() (a result line read back from disk).
  static TrialStatus FromText(const std::string& text) {
    const auto colon = text.find(':');
    const std::string head = colon == std::string::npos ? text : text.substr(0, colon);
    for (const auto& [name, value] : kOutcomeNames) {
      if (head == name) {
        std::string rest = colon == std::string::npos ? std::string() : text.substr(colon + 1);
        if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
        return {value, rest};
      }
    }
    return {Outcome::kFailed, text};
  }
};

}  // namespace zerog
