#include "sim/scene/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/random.hpp"
#include "sim/scene/sweep_spec.hpp"
#include "sim/scene/yaml_archive.hpp"

namespace zerog {

namespace {

std::string Text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string Text(const std::vector<double>& v, bool vector) {
  if (!vector) return Text(v[0]);
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += Text(v[i]);
  }
  return s + "]";
}
std::uint64_t Fnv(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

using Point = std::vector<std::pair<std::string, std::string>>;

}  // namespace

std::uint64_t TrialSeed(std::uint64_t sweep_seed, std::int64_t index) {
  std::uint64_t z = sweep_seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (z ^ (z >> 31)) & 0x7FFFFFFFFFFFFFFFULL;  // stays a valid YAML integer
}

Json SweepTrial::ParamsJson() const {
  Json j = Json::object();
  for (const auto& [k, v] : params) {
    try {
      j[k] = Json::parse(v);
    } catch (const Json::exception&) {
      j[k] = v;
    }
  }
  return j;
}

SceneSpec Sweep::SceneOf(const SweepTrial& t) const {
  std::vector<std::string> overrides = set;
  for (const auto& [k, v] : t.params) overrides.push_back(k + "=" + v);
  overrides.push_back("seed=" + std::to_string(t.seed));
  try {
    return LoadScene(base_path, overrides);
  } catch (const SceneError& e) {
    throw SceneError(path + ": trial " + std::to_string(t.index) + ": " + e.what());
  }
}

namespace {

// The grid's points: the Cartesian product of the axes, the last axis varying fastest.
std::vector<Point> GridPoints(const SweepSpec& spec, YamlReader& at, Sweep* s,
                              std::int64_t max_trials) {
  std::vector<Point> points{Point{}};
  if (!spec.grid) return points;
  for (std::size_t i = 0; i < spec.grid->size(); ++i) {
    const SweepGridAxisSpec& ax = (*spec.grid)[i];
    const std::string where = "grid." + std::to_string(i);
    std::vector<std::string> values;
    if (ax.values) {
      for (const YamlText& v : *ax.values) values.push_back(v.text);
    } else {
      const SweepRangeSpec& r = *ax.range;
      const double from = *r.from, to = *r.to;
      const std::uint64_t steps = r.steps->value;
      at.Require(steps <= static_cast<std::uint64_t>(max_trials), where + ".range.steps",
                 "must be an integer from 1 to " + std::to_string(max_trials));
      const int n = static_cast<int>(steps);
      for (int k = 0; k < n; ++k) {
        const double u = n == 1 ? 0.0 : static_cast<double>(k) / (n - 1);
        values.push_back(Text(r.log ? from * std::pow(to / from, u) : from + (to - from) * u));
      }
    }
    s->axis_keys.push_back(*ax.key);
    at.Require(points.size() * values.size() <= static_cast<std::size_t>(max_trials),
               where + (ax.values ? ".values" : ".range.steps"),
               "the grid has more than " + std::to_string(max_trials) + " points");
    std::vector<Point> next;
    for (const Point& p : points) {
      for (const std::string& v : values) {
        Point q = p;
        q.emplace_back(*ax.key, v);
        next.push_back(q);
      }
    }
    points.swap(next);
  }
  return points;
}

// The random block's points, drawn from the sweep's seed: axis by axis, component by component.
std::vector<Point> RandomPoints(const SweepRandomSpec& r, YamlReader& at, Sweep* s,
                                std::int64_t max_trials) {
  at.Require(r.count->value <= static_cast<std::uint64_t>(max_trials), "random.count",
             "must be an integer from 1 to " + std::to_string(max_trials));
  const int count = static_cast<int>(r.count->value);
  const bool normal = r.method == SweepMethod::kNormal;
  const bool latin = r.method == SweepMethod::kLatinHypercube;
  Rng rng(s->seed, 0x5EED);
  std::vector<Point> sampled(count);
  for (const SweepRandomAxisSpec& ax : r.axes) {
    const std::vector<double>& lo = normal ? ax.mean->values : ax.low->values;
    const std::vector<double>& hi = normal ? ax.std->values : ax.high->values;
    const bool vector = normal ? ax.mean->list : ax.low->list;
    std::vector<std::vector<double>> values(count, std::vector<double>(lo.size()));
    for (std::size_t c = 0; c < lo.size(); ++c) {
      std::vector<int> slot(count);
      for (int k = 0; k < count; ++k) slot[k] = k;
      if (latin) {  // Fisher–Yates with the sweep's stream
        for (int k = count - 1; k > 0; --k) {
          const int j = static_cast<int>(rng.Uniform() * (k + 1));
          std::swap(slot[k], slot[std::min(j, k)]);
        }
      }
      for (int k = 0; k < count; ++k) {
        const double u = latin ? (slot[k] + rng.Uniform()) / count : rng.Uniform();
        values[k][c] = normal ? lo[c] + hi[c] * rng.Normal() : lo[c] + (hi[c] - lo[c]) * u;
      }
    }
    s->axis_keys.push_back(*ax.key);
    for (int k = 0; k < count; ++k) sampled[k].emplace_back(*ax.key, Text(values[k], vector));
  }
  return sampled;
}

// The sweep a loaded spec describes: its trials, their seeds and the fingerprint. `at` reports
// the rules that need the file's path or the trial limit at the key they concern.
Sweep Expand(const SweepSpec& spec, YamlReader& at, const std::string& path,
             std::int64_t max_trials) {
  Sweep s;
  s.path = path;
  s.name = spec.name ? *spec.name : std::filesystem::path(path).stem().string();
  std::filesystem::path base(spec.base);
  if (base.is_relative()) base = std::filesystem::path(path).parent_path() / base;
  s.base_path = base.lexically_normal().string();
  std::error_code ec;  // the throwing form fails on a name too long, for one
  at.Require(std::filesystem::is_regular_file(base, ec), "base",
             "no such scene file (" + s.base_path + ")");
  s.mode = spec.mode;
  s.seed = spec.seed.value;
  s.repeats = static_cast<int>(spec.repeats.value);
  s.set = spec.set;

  std::vector<Point> points = GridPoints(spec, at, &s, max_trials);
  if (spec.random) {
    const std::vector<Point> sampled = RandomPoints(*spec.random, at, &s, max_trials);
    at.Require(points.size() * sampled.size() <= static_cast<std::size_t>(max_trials),
               "random.count",
               "grid times random has more than " + std::to_string(max_trials) + " points");
    std::vector<Point> next;
    for (const Point& p : points) {
      for (const Point& q : sampled) {
        Point x = p;
        x.insert(x.end(), q.begin(), q.end());
        next.push_back(x);
      }
    }
    points.swap(next);
  }
  at.Require(
      points.size() * static_cast<std::size_t>(s.repeats) <= static_cast<std::size_t>(max_trials),
      "repeats",
      std::to_string(points.size()) + " points times " + std::to_string(s.repeats) +
          " repeats is more than " + std::to_string(max_trials) + " trials");

  std::int64_t k = 0;
  std::string all = s.base_path + "|" + std::to_string(static_cast<int>(s.mode));
  for (const auto& o : s.set) all += "|" + o;
  for (const Point& p : points) {
    for (int r = 0; r < s.repeats; ++r, ++k) {
      SweepTrial t{k, TrialSeed(s.seed, k), p};
      all += "|" + std::to_string(t.seed);
      for (const auto& [key, v] : p) all += "|" + key + "=" + v;
      s.trials.push_back(std::move(t));
    }
  }
  char fp[20];
  std::snprintf(fp, sizeof fp, "%016llx", static_cast<unsigned long long>(Fnv(all)));
  s.fingerprint = fp;
  return s;
}

}  // namespace

Sweep LoadSweepFromString(const std::string& yaml, const std::string& path,
                          std::int64_t max_trials) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(path + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw SceneError(path + ": empty sweep file");
  CheckDuplicateKeys(root, path);
  const YamlSource source{path, {}};
  YamlReader reader(root, "", &source);
  reader.KeysFirst();
  SweepSpec spec;
  Visit(reader, spec);
  reader.Finish();
  Sweep s = Expand(spec, reader, path, max_trials);

  // Every trial's scene must load: a bad axis key or value is an error now, not mid-batch. The
  // repeats of a design point differ only in the seed, which is always valid: one load each.
  for (std::size_t i = 0; i < s.trials.size(); i += static_cast<std::size_t>(s.repeats)) {
    const SceneSpec scene = s.SceneOf(s.trials[i]);
    const double cost =
        scene.duration_s / scene.physics.dt_s * (s.mode == RunMode::kBoth ? 2.0 : 1.0);
    for (int r = 0; r < s.repeats; ++r) s.trials[i + r].cost = cost;
  }
  return s;
}

bool IsSweepFile(const std::string& path) {
  std::string text, why;
  if (!ReadTextFile(path, &text, &why)) return false;  // LoadScene reports why
  try {
    const YAML::Node n = YAML::Load(text);
    return n.IsMap() && n["base"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

Sweep LoadSweep(const std::string& path) {
  std::string text, why;
  if (!ReadTextFile(path, &text, &why)) {
    throw SceneError(path + ": " +
                     (why == "cannot open the file" ? std::string("cannot open sweep file") : why));
  }
  return LoadSweepFromString(text, path);
}

}  // namespace zerog
