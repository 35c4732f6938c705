// The settings-struct protocol shared by every spec in zerog.
//
// Each spec struct has one free function `template <class A> void Visit(A& a, Spec& s)` that
// names its fields once:
//   a.Field("mass_kg", s.mass_kg, Check::Positive());   // scalar, array, vector, optional
//   a.Enum("mode", s.mode, kModeNames);                  // enum spelled as a string
//   a.Section("rotor", s.rotor);                         // nested spec
//   a.List("script", s.script);                          // sequence of specs
//   a.Require(cond, "inertia_kg_m2", "why");             // cross-field rule, reported at key
// The same description drives YAML loading (strict: unknown keys, wrong types and values
// outside a Check are errors naming file, line, key and value), `--set` overrides, and the
// echo of the effective scene into each run's output (sim/scene/yaml_archive.hpp).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace zerog {

// Admissible interval for a number (applied to each element of arrays and vectors).
struct Check {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};

  static Check Any() { return {}; }
  static Check Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Check NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Check Range(double lo, double hi) { return {lo, hi}; }

  // This check with each unbounded side closed at ±magnitude: the physical ceiling of a key
  // (sim/scene/key_reference.hpp, PhysicalMagnitude) over a check that only says "> 0".
  Check Bounded(double magnitude) const {
    Check c = *this;
    if (!std::isfinite(c.lo)) c.lo = -magnitude, c.lo_open = false;
    if (!std::isfinite(c.hi)) c.hi = magnitude, c.hi_open = false;
    return c;
  }

  bool Admits(double v) const {
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  std::string Describe() const;
};

// "value unit (limit limit unit)" with the fewest significant digits (at least 3) at which value
// and limit print differently: never "4.00 N m (limit 4.00 N m)" for a value past its limit.
std::string FormatExceeds(double value, double limit, const char* unit);
// A number for a message, to `significant` digits (printf's %g).
std::string FormatNumber(double value, int significant = 6);

// A name a file may be given inside an output folder: letters, digits, '_', '-', '.', not
// empty, not '.' or '..', at most 100 characters (no '/', so never a path out of the folder).
inline bool IsFileName(const std::string& s) {
  if (s.empty() || s.size() > 100 || s == "." || s == "..") return false;
  for (const char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

template <class E>
using EnumNames = std::vector<std::pair<const char*, E>>;

}  // namespace zerog
