#include "sim/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "robot/random.hpp"
#include "sim/yaml_archive.hpp"

namespace zerog {

namespace {

struct Ctx {
  std::string file;
  // `show_value`: quote the node's text (not for a key, which the message already names).
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& key, const std::string& why,
                         bool show_value = true) const {
    std::string where = file;
    if (n && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
    std::string text;
    if (show_value && n && n.IsScalar()) {
      text += " '";
      text += n.Scalar();
      text += "'";
    }
    throw SceneError(where + ": " + key + ":" + text + " " + why);
  }
  void Keys(const YAML::Node& n, const std::string& where, std::set<std::string> allowed) const {
    if (!n.IsMap()) Fail(n, where, "expected a mapping");
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        Fail(kv.first, where.empty() ? "(key)" : where, "keys must be names");
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, where.empty() ? k : where + "." + k,
             "unknown key (expected one of: " + list + ")", false);
      }
    }
  }
  // yaml-cpp's as<std::string>() and as<bool>() throw their own exceptions for a list or a
  // mapping; these report it as the key's error.
  std::string String(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) Fail(n, key, "expected a string");
    return n.Scalar();
  }
  bool Bool(const YAML::Node& n, const std::string& key) const {
    bool b = false;
    if (!n || !n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
      Fail(n, key, "expected true or false");
    }
    return b;
  }
  double Number(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) Fail(n, key, "expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) Fail(n, key, "must be finite");
      return v;
    } catch (const YAML::Exception&) {
      Fail(n, key, "expected a number");
    }
  }
  std::vector<double> Numbers(const YAML::Node& n, const std::string& key) const {
    std::vector<double> v;
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) v.push_back(Number(n[i], key));
    } else {
      v.push_back(Number(n, key));
    }
    return v;
  }
};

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
// A YAML node as flow text (scalars as written, sequences as [a, b]).
std::string Flow(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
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

Sweep LoadSweepFromString(const std::string& yaml, const std::string& path,
                          std::int64_t max_trials) {
  Ctx ctx{path};
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(path + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  if (!root || root.IsNull()) throw SceneError(path + ": empty sweep file");
  ctx.Keys(root, "", {"name", "base", "mode", "seed", "repeats", "set", "grid", "random"});
  Sweep s;
  s.path = path;
  s.name =
      root["name"] ? ctx.String(root["name"], "name") : std::filesystem::path(path).stem().string();
  if (!root["base"] || !root["base"].IsScalar())
    ctx.Fail(root["base"], "base", "a base scene file is required");
  std::filesystem::path base(root["base"].Scalar());
  if (base.is_relative()) base = std::filesystem::path(path).parent_path() / base;
  s.base_path = base.lexically_normal().string();
  std::error_code ec;  // the throwing form fails on a name too long, for one
  if (!std::filesystem::is_regular_file(base, ec))
    ctx.Fail(root["base"], "base", "no such scene file (" + s.base_path + ")");
  if (root["mode"]) {
    const std::string m = ctx.String(root["mode"], "mode");
    bool found = false;
    for (const auto& [name, mode] : kRunModeNames) {
      if (m == name) {
        s.mode = mode;
        found = true;
      }
    }
    if (!found) ctx.Fail(root["mode"], "mode", "expected emulated, ideal or both");
  }
  if (root["seed"]) {
    // Digits exactly (a double would round seeds above 2^53); else a number with an integer
    // value that a double holds exactly.
    const YAML::Node n = root["seed"];
    const std::string& t = n.IsScalar() ? n.Scalar() : std::string();
    const auto r = std::from_chars(t.data(), t.data() + t.size(), s.seed);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
      const double v = ctx.Number(n, "seed");
      if (v < 0 || v != std::floor(v) || v > 9007199254740992.0)
        ctx.Fail(n, "seed", "must be a non-negative integer");
      s.seed = static_cast<std::uint64_t>(v);
    }
  }
  if (root["repeats"]) {
    const double v = ctx.Number(root["repeats"], "repeats");
    if (v < 1 || v != std::floor(v) || v > 1e6)
      ctx.Fail(root["repeats"], "repeats", "must be an integer >= 1");
    s.repeats = static_cast<int>(v);
  }
  if (root["set"]) {
    if (!root["set"].IsSequence()) ctx.Fail(root["set"], "set", "expected a list of \"key=value\"");
    for (const auto& n : root["set"]) {
      const std::string a = ctx.String(n, "set");
      if (a.find('=') == std::string::npos) ctx.Fail(n, "set", "expected key=value");
      s.set.push_back(a);
    }
  }

  // Grid: the Cartesian product, the last axis varying fastest.
  std::vector<Point> points{Point{}};
  if (root["grid"]) {
    const YAML::Node g = root["grid"];
    if (!g.IsSequence() || g.size() == 0) ctx.Fail(g, "grid", "expected a non-empty list of axes");
    for (std::size_t i = 0; i < g.size(); ++i) {
      const YAML::Node ax = g[i];
      const std::string where = "grid." + std::to_string(i);
      ctx.Keys(ax, where, {"key", "values", "range"});
      if (!ax["key"]) ctx.Fail(ax, where, "an axis needs a key");
      const std::string key = ctx.String(ax["key"], where + ".key");
      std::vector<std::string> values;
      if (ax["values"] && ax["range"]) ctx.Fail(ax, where, "give values or range, not both");
      if (ax["values"]) {
        if (!ax["values"].IsSequence() || ax["values"].size() == 0) {
          ctx.Fail(ax["values"], where + ".values", "expected a non-empty list");
        }
        for (const auto& v : ax["values"]) values.push_back(Flow(v));
      } else if (ax["range"]) {
        const YAML::Node r = ax["range"];
        ctx.Keys(r, where + ".range", {"from", "to", "steps", "log"});
        const double from = ctx.Number(r["from"], where + ".range.from");
        const double to = ctx.Number(r["to"], where + ".range.to");
        const double steps = ctx.Number(r["steps"], where + ".range.steps");
        const bool log = r["log"] && ctx.Bool(r["log"], where + ".range.log");
        if (steps < 1 || steps != std::floor(steps) || steps > max_trials)
          ctx.Fail(r["steps"], where + ".range.steps",
                   "must be an integer from 1 to " + std::to_string(max_trials));
        if (log && (from <= 0 || to <= 0))
          ctx.Fail(r, where + ".range", "a log range needs positive ends");
        const int n = static_cast<int>(steps);
        for (int k = 0; k < n; ++k) {
          const double u = n == 1 ? 0.0 : static_cast<double>(k) / (n - 1);
          values.push_back(Text(log ? from * std::pow(to / from, u) : from + (to - from) * u));
        }
      } else {
        ctx.Fail(ax, where, "an axis needs values or a range");
      }
      s.axis_keys.push_back(key);
      if (points.size() * values.size() > static_cast<std::size_t>(max_trials))
        ctx.Fail(ax, where, "the grid has more than " + std::to_string(max_trials) + " points");
      std::vector<Point> next;
      for (const Point& p : points) {
        for (const std::string& v : values) {
          Point q = p;
          q.emplace_back(key, v);
          next.push_back(q);
        }
      }
      points.swap(next);
    }
  }

  // Random: count points, each axis sampled independently (uniform, normal) or stratified
  // (Latin hypercube: one sample per 1/count slice of each axis, slices shuffled per axis).
  if (root["random"]) {
    const YAML::Node r = root["random"];
    ctx.Keys(r, "random", {"count", "method", "axes"});
    const double count_d = ctx.Number(r["count"], "random.count");
    if (count_d < 1 || count_d != std::floor(count_d) || count_d > max_trials)
      ctx.Fail(r["count"], "random.count",
               "must be an integer from 1 to " + std::to_string(max_trials));
    const int count = static_cast<int>(count_d);
    const std::string method = r["method"] ? ctx.String(r["method"], "random.method") : "uniform";
    if (method != "uniform" && method != "normal" && method != "latin_hypercube") {
      ctx.Fail(r["method"], "random.method", "expected uniform, normal or latin_hypercube");
    }
    if (!r["axes"] || !r["axes"].IsSequence() || r["axes"].size() == 0)
      ctx.Fail(r, "random.axes", "expected a non-empty list of axes");
    Rng rng(s.seed, 0x5EED);
    std::vector<Point> sampled(count);
    for (std::size_t i = 0; i < r["axes"].size(); ++i) {
      const YAML::Node ax = r["axes"][i];
      const std::string where = "random.axes." + std::to_string(i);
      const bool normal = method == "normal";
      ctx.Keys(ax, where,
               normal ? std::set<std::string>{"key", "mean", "std"}
                      : std::set<std::string>{"key", "low", "high"});
      if (!ax["key"]) ctx.Fail(ax, where, "an axis needs a key");
      const std::string key = ctx.String(ax["key"], where + ".key");
      const YAML::Node a = ax[normal ? "mean" : "low"], b = ax[normal ? "std" : "high"];
      if (!a || !b) ctx.Fail(ax, where, normal ? "needs mean and std" : "needs low and high");
      const std::vector<double> lo = ctx.Numbers(a, where), hi = ctx.Numbers(b, where);
      if (lo.size() != hi.size()) ctx.Fail(ax, where, "the two bounds need the same length");
      for (std::size_t c = 0; c < lo.size(); ++c) {
        if (!normal && !(lo[c] <= hi[c])) ctx.Fail(ax, where, "low must not exceed high");
        if (normal && !(hi[c] >= 0)) ctx.Fail(ax, where, "std must be >= 0");
      }
      const bool vector = a.IsSequence();
      std::vector<std::vector<double>> values(count, std::vector<double>(lo.size()));
      for (std::size_t c = 0; c < lo.size(); ++c) {
        std::vector<int> slot(count);
        for (int k = 0; k < count; ++k) slot[k] = k;
        if (method == "latin_hypercube") {  // Fisher–Yates with the sweep's stream
          for (int k = count - 1; k > 0; --k) {
            const int j = static_cast<int>(rng.Uniform() * (k + 1));
            std::swap(slot[k], slot[std::min(j, k)]);
          }
        }
        for (int k = 0; k < count; ++k) {
          const double u =
              method == "latin_hypercube" ? (slot[k] + rng.Uniform()) / count : rng.Uniform();
          values[k][c] = normal ? lo[c] + hi[c] * rng.Normal() : lo[c] + (hi[c] - lo[c]) * u;
        }
      }
      s.axis_keys.push_back(key);
      for (int k = 0; k < count; ++k) sampled[k].emplace_back(key, Text(values[k], vector));
    }
    if (root["grid"]) {
      if (points.size() * sampled.size() > static_cast<std::size_t>(max_trials)) {
        ctx.Fail(r, "random",
                 "grid times random has more than " + std::to_string(max_trials) + " points");
      }
      std::vector<Point> next;
      for (const Point& p : points) {
        for (const Point& q : sampled) {
          Point x = p;
          x.insert(x.end(), q.begin(), q.end());
          next.push_back(x);
        }
      }
      points.swap(next);
    } else {
      points = sampled;
    }
  }

  if (points.size() * static_cast<std::size_t>(s.repeats) > static_cast<std::size_t>(max_trials)) {
    ctx.Fail(root["repeats"] ? root["repeats"] : root, "repeats",
             std::to_string(points.size()) + " points times " + std::to_string(s.repeats) +
                 " repeats is more than " + std::to_string(max_trials) + " trials");
  }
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
