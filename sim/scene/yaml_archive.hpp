// YAML archives for the settings protocol of core/settings.hpp: a strict reader (unknown key,
// wrong type, value outside its Check → SceneError naming file, line, key and value) and a
// writer that echoes the effective settings, defaults included.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/settings.hpp"
#include "sim/scene/key_reference.hpp"
#include "sim/scene/scene_error.hpp"
#include "sim/scene/spec_values.hpp"

namespace zerog {

// Where the text of a document came from, for messages.
struct YamlSource {
  std::string file;                              // shown as "file:line"
  std::map<std::string, std::string> overrides;  // dotted key → "--set key=value"
};

// The whole text of a file a scene or sweep names (a scene, `extends:`, `arm.urdf`, `base:`):
// false, with `why`, for a file that cannot be opened, that is not a regular file (a FIFO,
// /dev/zero: read, they would hang) or that is larger than 16 MiB.
bool ReadTextFile(const std::string& path, std::string* text, std::string* why);

// Throws SceneError "file:line: key: duplicate key (first on line N)" for a mapping anywhere in
// the document that names a key twice (YAML forbids it; yaml-cpp would keep the first quietly).
void CheckDuplicateKeys(const YAML::Node& root, const std::string& file);

// Whether text is valid UTF-8 (no overlong forms, no surrogates, nothing past U+10FFFF).
bool IsUtf8(const std::string& text);

// Sets `dotted_key` (e.g. "drone.airframe.mass_kg" or "script.2.t_s") in `root` to the YAML value
// `value_text`, creating maps on the way. Throws SceneError for malformed input.
void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource* source);

class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string prefix, const YamlSource* source)
      : node_(node), prefix_(std::move(prefix)), source_(source) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) Fail(node_, prefix_, "expected a mapping");
  }

  template <class T>
  void Field(const char* key, T& value, Check check = Check::Any()) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (!n) return;
    if constexpr (IsReal<T>::value) {
      physical_ = check.Bounded(PhysicalMagnitude(key));
      physical_unit_ = UnitOfKey(key);
    }
    Convert(n, Path(key), value, check);
    physical_.reset();
  }

  template <class E>
  void Enum(const char* key, E& value, const EnumNames<E>& names) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (n) ConvertEnum(n, Path(key), value, names);
  }
  template <class E>
  void Enum(const char* key, std::optional<E>& value, const EnumNames<E>& names) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (!n) return;
    if (n.IsNull()) {
      value.reset();
      return;
    }
    E e{};
    ConvertEnum(n, Path(key), e, names);
    value = e;
  }

  template <class S>
  void Section(const char* key, S& s) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    YamlReader sub(n ? n : YAML::Node(), Path(key), source_);
    sub.keys_first_ = keys_first_;
    Visit(sub, s);
    sub.Finish();
  }
  // A section that may be absent (kept as it is) or null (reset).
  template <class S>
  void Section(const char* key, std::optional<S>& s) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (!n) return;
    if (n.IsNull()) {
      s.reset();
      return;
    }
    S v{};
    YamlReader sub(n, Path(key), source_);
    sub.keys_first_ = keys_first_;
    Visit(sub, v);
    sub.Finish();
    s = std::move(v);
  }

  template <class S>
  void List(const char* key, std::vector<S>& v) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (!n) return;
    if (!n.IsSequence()) Fail(n, Path(key), "expected a list");
    v.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      S item{};
      YamlReader sub(n[i], Path(key) + "." + std::to_string(i), source_);
      sub.keys_first_ = keys_first_;
      if (!n[i].IsMap()) Fail(n[i], sub.prefix_, "expected a mapping");
      Visit(sub, item);
      sub.Finish();
      v.push_back(std::move(item));
    }
  }
  // A list that may be absent (kept as it is) or null (reset): `[]` is then not the same as
  // no list at all.
  template <class S>
  void List(const char* key, std::optional<std::vector<S>>& v) {
    seen_.insert(key);
    const YAML::Node n = Child(key);
    if (!n) return;
    if (n.IsNull()) {
      v.reset();
      return;
    }
    std::vector<S> items;
    List(key, items);
    v = std::move(items);
  }

  // `key` may be a dotted path below this section ("axes.2.low", "set[1]"): the message then
  // names that node's line, or, where the key is absent, the line of the deepest node on its way.
  void Require(bool ok, const std::string& key, const std::string& why) {
    if (ok) return;
    bool found = false;
    const YAML::Node n = Find(key, &found);
    const std::string text = (found ? Show(n) + " " : std::string()) + why;
    if (!keys_first_ || finished_) Fail(n, Path(key), text);
    if (!pending_) pending_ = Pending{n, Path(key), text};
  }

  // Unknown keys are errors.
  void Finish() const;
  // Here and below, for small schemas such as a sweep file's: an unknown key is reported before
  // the rules (Require) of its section, which wait for Finish, so that a misspelt key is the
  // error rather than the rule its absence breaks; and the message lists the section's keys
  // ("unknown key (expected one of: a, b)"). A Visit must then not rely on a Require to guard
  // what follows it. After Finish, Require reports at once.
  void KeysFirst() { keys_first_ = true; }

 private:
  YAML::Node Child(const char* key) const {
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return node_[key];
  }
  YAML::Node Find(const std::string& dotted, bool* found) const;
  std::string Path(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  static std::string Show(const YAML::Node& n);
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& path,
                         const std::string& why) const;

  void Convert(const YAML::Node& n, const std::string& path, double& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, bool& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, std::string& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, std::uint64_t& v,
               const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, int& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, YamlText& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, NumberOrList& v, const Check& c) const;
  void Convert(const YAML::Node& n, const std::string& path, WholeNumber& v, const Check& c) const;
  template <std::size_t N>
  void Convert(const YAML::Node& n, const std::string& path, std::array<double, N>& v,
               const Check& c) const {
    if (!n.IsSequence() || n.size() != N) {
      Fail(n, path, Show(n) + " must be a list of " + std::to_string(N) + " numbers");
    }
    for (std::size_t i = 0; i < N; ++i)
      Convert(n[i], path + "[" + std::to_string(i) + "]", v[i], c);
  }
  void Convert(const YAML::Node& n, const std::string& path, std::vector<double>& v,
               const Check& c) const {
    if (!n.IsSequence()) Fail(n, path, Show(n) + " must be a list of numbers");
    v.assign(n.size(), 0.0);
    for (std::size_t i = 0; i < n.size(); ++i)
      Convert(n[i], path + "[" + std::to_string(i) + "]", v[i], c);
  }
  // A list of strings or of YAML values (a list of numbers is the overload above).
  template <class T>
  void Convert(const YAML::Node& n, const std::string& path, std::vector<T>& v,
               const Check& c) const {
    if (!n.IsSequence()) Fail(n, path, Show(n) + " must be a list");
    v.assign(n.size(), T{});
    for (std::size_t i = 0; i < n.size(); ++i)
      Convert(n[i], path + "[" + std::to_string(i) + "]", v[i], c);
  }
  template <class T>
  void Convert(const YAML::Node& n, const std::string& path, std::optional<T>& v,
               const Check& c) const {
    if (n.IsNull()) {
      v.reset();
      return;
    }
    T t{};
    Convert(n, path, t, c);
    v = t;
  }
  template <class E>
  void ConvertEnum(const YAML::Node& n, const std::string& path, E& v,
                   const EnumNames<E>& names) const {
    std::string choices;
    if (n.IsScalar()) {
      for (const auto& [name, e] : names) {
        if (n.Scalar() == name) {
          v = e;
          return;
        }
      }
    }
    for (const auto& [name, e] : names)
      choices += (choices.empty() ? "" : ", ") + std::string(name);
    Fail(n, path, Show(n) + " is not one of: " + choices);
  }

  YAML::Node node_;
  std::string prefix_;
  const YamlSource* source_;
  std::set<std::string> seen_;
  bool keys_first_{false};
  // The physical bound of the real-valued key being read (its check with open sides closed at
  // PhysicalMagnitude) and the key's unit, for the message.
  std::optional<Check> physical_;
  std::string physical_unit_;
  mutable bool finished_{false};  // after Finish, a broken rule is reported at once
  struct Pending {
    YAML::Node node;
    std::string path, why;
  };
  std::optional<Pending> pending_;  // the first rule broken, with keys_first_
};

class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  // Doubles as their shortest exact decimal form, so the echo reads back to the same bits.
  static std::string Num(double v);
  void Field(const char* key, const double& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << Num(v);
  }
  void Field(const char* key, const bool& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << v;
  }
  void Field(const char* key, const int& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << v;
  }
  void Field(const char* key, const std::uint64_t& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << v;
  }
  void Field(const char* key, const std::string& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << v;
  }
  template <std::size_t N>
  void Field(const char* key, const std::array<double, N>& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : v) out_ << Num(x);
    out_ << YAML::EndSeq;
  }
  void Field(const char* key, const std::vector<double>& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : v) out_ << Num(x);
    out_ << YAML::EndSeq;
  }
  void Field(const char* key, const std::vector<std::string>& v, Check = {}) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& x : v) out_ << YAML::DoubleQuoted << x;
    out_ << YAML::EndSeq;
  }
  template <class T>
  void Field(const char* key, const std::optional<T>& v, Check c = {}) {
    if (v) {
      Field(key, *v, c);
    } else {
      out_ << YAML::Key << key << YAML::Value << YAML::Null;
    }
  }
  template <class E>
  void Enum(const char* key, const E& v, const EnumNames<E>& names) {
    for (const auto& [name, e] : names) {
      if (e == v) out_ << YAML::Key << key << YAML::Value << name;
    }
  }
  template <class E>
  void Enum(const char* key, const std::optional<E>& v, const EnumNames<E>& names) {
    if (v) {
      Enum(key, *v, names);
    } else {
      out_ << YAML::Key << key << YAML::Value << YAML::Null;
    }
  }
  template <class S>
  void Section(const char* key, S& s) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    Visit(*this, s);
    out_ << YAML::EndMap;
  }
  template <class S>
  void List(const char* key, std::vector<S>& v) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (S& item : v) {
      out_ << YAML::Flow << YAML::BeginMap;
      Visit(*this, item);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  void Require(bool, const std::string&, const std::string&) {}

 private:
  YAML::Emitter& out_;
};

}  // namespace zerog
