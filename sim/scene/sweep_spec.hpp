// The schema of a sweep file (sim/scene/sweep.hpp has an example), described once with the settings
// protocol of core/settings.hpp: sim/scene/yaml_archive.hpp loads it (file:line errors naming key
// and value, unknown keys refused), sim/scene/key_reference.hpp lists its keys. The rules here are
// those of the file alone; those that depend on the base scene's path or on the trial limit of
// LoadSweepFromString are checked where the sweep is expanded (sim/scene/sweep.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "sim/run.hpp"
#include "sim/scene/spec_values.hpp"
#include "sim/scene/sweep.hpp"

namespace zerog {

// No sweep has more trials than kMaxSweepTrials: a range or a random block of more points, or
// more repeats, is refused as it is read.
inline constexpr double kMaxSweepPoints = static_cast<double>(kMaxSweepTrials);

struct SweepRangeSpec {
  std::optional<double> from, to;
  std::optional<WholeNumber> steps;  // values from `from` to `to`, both included
  bool log{false};                   // evenly spaced logarithms instead of values
};
template <class A>
void Visit(A& a, SweepRangeSpec& s) {
  a.Field("from", s.from);
  a.Require(s.from.has_value(), "from", "a range needs from, to and steps");
  a.Field("to", s.to);
  a.Require(s.to.has_value(), "to", "a range needs from, to and steps");
  a.Field("steps", s.steps, Check::Range(1, kMaxSweepPoints));
  a.Require(s.steps.has_value(), "steps", "a range needs from, to and steps");
  a.Field("log", s.log);
  a.Require(!s.log || s.from.value_or(1) > 0, "from", "must be > 0 in a log range");
  a.Require(!s.log || s.to.value_or(1) > 0, "to", "must be > 0 in a log range");
}

// A grid axis: a scene key and its values, written out or as a range.
struct SweepGridAxisSpec {
  std::optional<std::string> key;
  std::optional<std::vector<YamlText>> values;  // each passed to `--set key=value` as written
  std::optional<SweepRangeSpec> range;
};
template <class A>
void Visit(A& a, SweepGridAxisSpec& s) {
  a.Field("key", s.key);
  a.Require(s.key.has_value(), "key", "an axis needs a key");
  a.Field("values", s.values);
  a.Require(!s.values || !s.values->empty(), "values", "expected a non-empty list");
  a.Section("range", s.range);
  a.Require(!s.values || !s.range, "range", "give values or range, not both");
  a.Require(s.values || s.range, "values", "an axis needs values or a range");
}

enum class SweepMethod { kUniform, kNormal, kLatinHypercube };
inline const EnumNames<SweepMethod> kSweepMethodNames = {
    {"uniform", SweepMethod::kUniform},
    {"normal", SweepMethod::kNormal},
    {"latin_hypercube", SweepMethod::kLatinHypercube}};

// A sampled axis: low and high (uniform, latin_hypercube) or mean and std (normal), numbers or
// lists of numbers of the same length (a list gives a vector value).
struct SweepRandomAxisSpec {
  std::optional<std::string> key;
  std::optional<NumberOrList> low, high, mean, std;
};
template <class A>
void Visit(A& a, SweepRandomAxisSpec& s) {
  a.Field("key", s.key);
  a.Require(s.key.has_value(), "key", "an axis needs a key");
  a.Field("low", s.low);
  a.Field("high", s.high);
  a.Require(s.low.has_value() == s.high.has_value(), s.low ? "high" : "low", "needs low and high");
  a.Field("mean", s.mean);
  a.Field("std", s.std);
  a.Require(s.mean.has_value() == s.std.has_value(), s.mean ? "std" : "mean", "needs mean and std");
  a.Require(!(s.low && s.mean), "mean",
            "give low and high (uniform, latin_hypercube) or mean and std (normal), not both");
  a.Require(s.low || s.mean, "low",
            "an axis needs low and high (uniform, latin_hypercube) or mean and std (normal)");
  const bool uniform = s.low && s.high, normal = s.mean && s.std;
  a.Require(!uniform || s.low->values.size() == s.high->values.size(), "high",
            "the two bounds need the same length");
  a.Require(!normal || s.mean->values.size() == s.std->values.size(), "std",
            "the two bounds need the same length");
  bool ordered = true, spread = true;
  for (std::size_t c = 0; uniform && c < s.low->values.size() && c < s.high->values.size(); ++c)
    ordered &= s.low->values[c] <= s.high->values[c];
  for (std::size_t c = 0; normal && c < s.std->values.size(); ++c) spread &= s.std->values[c] >= 0;
  a.Require(ordered, "low", "must not exceed high");
  a.Require(spread, "std", "must be >= 0");
}

// `count` points, each axis sampled independently (uniform, normal) or stratified (Latin
// hypercube: one sample per 1/count slice of each axis, slices shuffled per axis).
struct SweepRandomSpec {
  std::optional<WholeNumber> count;
  SweepMethod method{SweepMethod::kUniform};
  std::vector<SweepRandomAxisSpec> axes;
};
template <class A>
void Visit(A& a, SweepRandomSpec& s) {
  a.Field("count", s.count, Check::Range(1, kMaxSweepPoints));
  a.Require(s.count.has_value(), "count", "is required (how many points)");
  a.Enum("method", s.method, kSweepMethodNames);
  a.List("axes", s.axes);
  a.Require(!s.axes.empty(), "axes", "expected a non-empty list of axes");
  const bool normal = s.method == SweepMethod::kNormal;
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const SweepRandomAxisSpec& ax = s.axes[i];
    const std::string at = "axes." + std::to_string(i) + ".";
    a.Require(normal || !ax.mean, at + "mean",
              "is not a key of a uniform or latin_hypercube axis (low and high are)");
    a.Require(!normal || !ax.low, at + "low", "is not a key of a normal axis (mean and std are)");
  }
}

struct SweepSpec {
  std::optional<std::string> name;  // default: the file's stem
  std::string base;                 // the base scene, relative to the sweep file
  RunMode mode{RunMode::kEmulated};
  WholeNumber seed{1};           // of the sweep; each trial's is derived from it (TrialSeed)
  WholeNumber repeats{1};        // trials per design point, each with its own seed
  std::vector<std::string> set;  // "key=value" overrides common to every trial
  std::optional<std::vector<SweepGridAxisSpec>> grid;  // the Cartesian product of these axes
  std::optional<SweepRandomSpec> random;               // and/or sampled points
};
template <class A>
void Visit(A& a, SweepSpec& s) {
  a.Field("name", s.name);
  a.Field("base", s.base);
  a.Require(!s.base.empty(), "base", "a base scene file is required");
  a.Enum("mode", s.mode, kRunModeNames);
  a.Field("seed", s.seed);
  a.Field("repeats", s.repeats, Check::Range(1, kMaxSweepPoints));
  a.Field("set", s.set);
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    a.Require(s.set[i].find('=') != std::string::npos, "set[" + std::to_string(i) + "]",
              "expected key=value");
  }
  a.List("grid", s.grid);
  a.Require(!s.grid || !s.grid->empty(), "grid", "expected a non-empty list of axes");
  a.Section("random", s.random);
}

}  // namespace zerog
