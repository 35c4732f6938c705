// JSON archives for the settings protocol of core/settings.hpp: what a run writes (summary.json,
// events.jsonl, a batch's result lines) is a typed record with one `Visit` naming its fields,
// turned into JSON at the writer, the way YamlWriter (sim/scene/yaml_archive.hpp) echoes a
// scene. Json keeps keys in insertion order, so a Visit names its fields in the order of the
// file. An empty std::optional is written as null; a key a record leaves out in some cases
// (documented in docs/outputs.md) is one its Visit does not name then. JsonReader reads a record
// back (results.jsonl on --resume and at the end of a batch); FlatWriter flattens one to the
// dotted figures of a result line.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/settings.hpp"
#include "sim/run_writer.hpp"

namespace zerog {

class JsonWriter {
 public:
  explicit JsonWriter(Json& out) : out_(out) {}

  // One record as a JSON object.
  template <class S>
  static Json Write(const S& s) {
    Json j = Json::object();
    JsonWriter w(j);
    // Visit takes its record by reference for the readers; the writer only reads it.
    Visit(w, const_cast<S&>(s));
    return j;
  }

  template <class T>
  void Field(const char* key, const T& v, Check = {}) {
    out_[key] = Value(v);
  }
  template <class E>
  void Enum(const char* key, const E& v, const EnumNames<E>& names) {
    out_[key] = Name(v, names);
  }
  template <class E>
  void Enum(const char* key, const std::optional<E>& v, const EnumNames<E>& names) {
    out_[key] = v ? Json(Name(*v, names)) : Json(nullptr);
  }
  template <class S>
  void Section(const char* key, const S& s) {
    out_[key] = Write(s);
  }
  template <class S>
  void Section(const char* key, const std::optional<S>& s) {
    out_[key] = s ? Write(*s) : Json(nullptr);
  }
  template <class S>
  void List(const char* key, const std::vector<S>& v) {
    out_[key] = Items(v);
  }
  template <class S>
  void List(const char* key, const std::optional<std::vector<S>>& v) {
    out_[key] = v ? Items(*v) : Json(nullptr);
  }
  void Require(bool, const std::string&, const std::string&) {}

  // A field's value, and a list of records, as they are written.
  static Json Value(double v) { return v; }
  static Json Value(bool v) { return v; }
  static Json Value(int v) { return v; }
  static Json Value(std::int64_t v) { return v; }
  static Json Value(std::uint64_t v) { return v; }
  static Json Value(const std::string& v) { return v; }
  static Json Value(const Json& v) { return v; }
  template <class T, std::size_t N>
  static Json Value(const std::array<T, N>& v) {
    Json a = Json::array();
    for (const T& x : v) a.push_back(Value(x));
    return a;
  }
  template <class T>
  static Json Value(const std::vector<T>& v) {
    Json a = Json::array();
    for (const T& x : v) a.push_back(Value(x));
    return a;
  }
  template <class T>
  static Json Value(const std::optional<T>& v) {
    return v ? Value(*v) : Json(nullptr);
  }
  template <class S>
  static Json Items(const std::vector<S>& v) {
    Json a = Json::array();
    for (const S& item : v) a.push_back(Write(item));
    return a;
  }
  template <class E>
  static const char* Name(const E& v, const EnumNames<E>& names) {
    for (const auto& [name, e] : names) {
      if (e == v) return name;
    }
    return "?";
  }

 private:
  Json& out_;
};

// A record flattened to dotted keys ("contact.peak_force_N"), as a batch's result line holds a
// summary: a section opens a prefix (a null one is one null value); a field or a list is one
// value, as JsonWriter writes it. `skip`: a key left out wherever it is (the wall-clock times,
// which differ run to run).
class FlatWriter {
 public:
  FlatWriter(Json& out, std::string prefix, const char* skip)
      : out_(out), prefix_(std::move(prefix)), skip_(skip) {}

  // Adds the figures of `s` to `out`.
  template <class S>
  static void Write(const S& s, const char* skip, Json& out) {
    FlatWriter w(out, std::string(), skip);
    Visit(w, const_cast<S&>(s));  // as in JsonWriter::Write: the writer only reads
  }

  template <class T>
  void Field(const char* key, const T& v, Check = {}) {
    if (!Skip(key)) out_[Path(key)] = JsonWriter::Value(v);
  }
  template <class E>
  void Enum(const char* key, const E& v, const EnumNames<E>& names) {
    if (!Skip(key)) out_[Path(key)] = JsonWriter::Name(v, names);
  }
  template <class E>
  void Enum(const char* key, const std::optional<E>& v, const EnumNames<E>& names) {
    if (Skip(key)) return;
    out_[Path(key)] = v ? Json(JsonWriter::Name(*v, names)) : Json(nullptr);
  }
  template <class S>
  void Section(const char* key, const S& s) {
    if (Skip(key)) return;
    FlatWriter sub(out_, Path(key), skip_);
    Visit(sub, const_cast<S&>(s));
  }
  template <class S>
  void Section(const char* key, const std::optional<S>& s) {
    if (s) return Section(key, *s);
    if (!Skip(key)) out_[Path(key)] = nullptr;
  }
  template <class S>
  void List(const char* key, const std::vector<S>& v) {
    if (!Skip(key)) out_[Path(key)] = JsonWriter::Items(v);
  }
  template <class S>
  void List(const char* key, const std::optional<std::vector<S>>& v) {
    if (!Skip(key)) out_[Path(key)] = v ? JsonWriter::Items(*v) : Json(nullptr);
  }
  void Require(bool, const std::string&, const std::string&) {}

 private:
  bool Skip(const char* key) const { return std::string(key) == skip_; }
  std::string Path(const char* key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
  }

  Json& out_;
  std::string prefix_;
  const char* skip_;
};

// Strict: a key the record names that the object lacks, or a value of the wrong type, throws
// (nlohmann::json's exceptions: what a damaged result line raises).
class JsonReader {
 public:
  explicit JsonReader(const Json& in) : in_(in) {}

  template <class S>
  static S Read(const Json& j) {
    S s{};
    JsonReader r(j);
    Visit(r, s);
    return s;
  }

  template <class T>
  void Field(const char* key, T& v, Check = {}) {
    Get(in_.at(key), v);
  }
  void Require(bool ok, const std::string& key, const std::string& why) const {
    if (!ok) throw std::runtime_error(key + " " + why);
  }

 private:
  template <class T>
  static void Get(const Json& j, T& v) {
    j.get_to(v);
  }
  static void Get(const Json& j, Json& v) { v = j; }
  template <class T>
  static void Get(const Json& j, std::optional<T>& v) {
    if (j.is_null()) {
      v.reset();
      return;
    }
    T t{};
    Get(j, t);
    v = std::move(t);
  }

  const Json& in_;
};

}  // namespace zerog
