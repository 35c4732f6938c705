#include "sim/scene/key_reference.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>

#include "core/settings.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spec_values.hpp"
#include "sim/scene/sweep_spec.hpp"
#include "sim/scene/yaml_archive.hpp"

namespace zerog {

namespace {

const char* const kNone = "—";

// What the columns say of each kind of value.
std::string TypeOf(const double&) { return "number"; }
std::string TypeOf(const int&) { return "integer"; }
std::string TypeOf(const std::uint64_t&) { return "integer"; }
std::string TypeOf(const WholeNumber&) { return "integer"; }
std::string TypeOf(const bool&) { return "bool"; }
std::string TypeOf(const std::string&) { return "string"; }
template <std::size_t N>
std::string TypeOf(const std::array<double, N>&) {
  return "array of " + std::to_string(N) + " numbers";
}
std::string TypeOf(const std::vector<double>&) { return "vector (list of numbers)"; }
std::string TypeOf(const std::vector<std::string>&) { return "list of strings"; }
std::string TypeOf(const std::vector<YamlText>&) { return "list of values"; }
std::string TypeOf(const NumberOrList&) { return "number or list of numbers"; }
template <class T>
std::string TypeOf(const std::optional<T>&) {
  return "optional " + TypeOf(T{});
}

std::string List(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}
std::string ValueOf(const double& v) { return YamlWriter::Num(v); }
std::string ValueOf(const int& v) { return std::to_string(v); }
std::string ValueOf(const std::uint64_t& v) { return std::to_string(v); }
std::string ValueOf(const WholeNumber& v) { return std::to_string(v.value); }
std::string ValueOf(const bool& v) { return v ? "true" : "false"; }
std::string ValueOf(const std::string& v) { return v.empty() ? "\"\"" : v; }
std::string Numbers(const std::vector<double>& v) {
  std::vector<std::string> items;
  for (double x : v) items.push_back(YamlWriter::Num(x));
  return List(items);
}
template <std::size_t N>
std::string ValueOf(const std::array<double, N>& v) {
  return Numbers(std::vector<double>(v.begin(), v.end()));
}
std::string ValueOf(const std::vector<double>& v) { return Numbers(v); }
std::string ValueOf(const std::vector<std::string>& v) { return List(v); }
std::string ValueOf(const std::vector<YamlText>& v) {
  std::vector<std::string> items;
  for (const YamlText& x : v) items.push_back(x.text);
  return List(items);
}
std::string ValueOf(const NumberOrList& v) {
  return v.list || v.values.size() != 1 ? Numbers(v.values) : YamlWriter::Num(v.values[0]);
}
template <class T>
std::string ValueOf(const std::optional<T>& v) {
  return v ? ValueOf(*v) : "unset";
}

// Numbers show their Check (Any: "finite"); integers only a Check that bounds them, in digits.
std::string RangeOf(const double&, const Check& c) { return c.Describe(); }
std::string Bounds(const Check& c) {
  auto text = [](double x) { return std::to_string(static_cast<long long>(x)); };
  const bool lo = std::isfinite(c.lo), hi = std::isfinite(c.hi);
  if (lo && hi) {
    return std::string("in ") + (c.lo_open ? "(" : "[") + text(c.lo) + ", " + text(c.hi) +
           (c.hi_open ? ")" : "]");
  }
  if (lo) return (c.lo_open ? "> " : ">= ") + text(c.lo);
  if (hi) return (c.hi_open ? "< " : "<= ") + text(c.hi);
  return kNone;
}
std::string RangeOf(const int&, const Check& c) { return Bounds(c); }
std::string RangeOf(const std::uint64_t&, const Check& c) { return Bounds(c); }
std::string RangeOf(const WholeNumber&, const Check& c) { return Bounds(c); }
template <std::size_t N>
std::string RangeOf(const std::array<double, N>&, const Check& c) {
  return "each " + c.Describe();
}
std::string RangeOf(const std::vector<double>&, const Check& c) { return "each " + c.Describe(); }
std::string RangeOf(const NumberOrList&, const Check& c) { return "each " + c.Describe(); }
template <class T>
std::string RangeOf(const T&, const Check&) {
  return kNone;  // booleans, strings, values
}
template <class T>
std::string RangeOf(const std::optional<T>& v, const Check& c) {
  return RangeOf(v.value_or(T{}), c);
}

template <class E>
std::string EnumType(const EnumNames<E>& names) {
  std::string s = "enum (";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + std::string(names[i].first);
  return s + ")";
}
template <class E>
std::string NameOf(const E& v, const EnumNames<E>& names) {
  for (const auto& [name, e] : names) {
    if (e == v) return name;
  }
  return kNone;
}
std::string Entries(std::size_t n) { return n == 0 ? "[]" : std::to_string(n) + " entries"; }

struct Listing {
  std::vector<KeyRow> rows;
  std::map<std::string, std::vector<std::string>> rules;  // by key
};

// "faults.0.type" → "faults[].type": a rule about a list entry, named by its index.
std::string Generic(const std::string& path) {
  std::string out;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot - start);
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(),
                                                    [](char ch) { return ch >= '0' && ch <= '9'; });
    if (index) {
      out += "[]";
    } else {
      out += (out.empty() ? "" : ".") + part;
    }
    if (dot == std::string::npos) return out;
    start = dot + 1;
  }
}

// The archive: each key as a row, sections and lists walked with a default spec (the default of
// a list entry is that of a default-constructed entry, as the reader makes them).
class KeyLister {
 public:
  KeyLister(Listing* out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  template <class T>
  void Field(const char* key, T& v, Check c = Check::Any()) {
    if constexpr (IsReal<T>::value) c = c.Bounded(PhysicalMagnitude(key));
    Add(key, TypeOf(v), ValueOf(v), RangeOf(v, c));
  }
  template <class E>
  void Enum(const char* key, E& v, const EnumNames<E>& names) {
    Add(key, EnumType(names), NameOf(v, names), kNone);
  }
  template <class E>
  void Enum(const char* key, std::optional<E>& v, const EnumNames<E>& names) {
    Add(key, "optional " + EnumType(names), v ? NameOf(*v, names) : "unset", kNone);
  }
  template <class S>
  void Section(const char* key, S& s) {
    Add(key, "section", kNone, kNone);
    KeyLister sub(out_, Path(key));
    Visit(sub, s);
  }
  template <class S>
  void Section(const char* key, std::optional<S>& s) {
    Add(key, "optional section", s ? kNone : "unset", kNone);
    S v = s.value_or(S{});
    KeyLister sub(out_, Path(key));
    Visit(sub, v);
  }
  template <class S>
  void List(const char* key, std::vector<S>& v) {
    Add(key, "list", Entries(v.size()), kNone);
    Entry<S>(key);
  }
  template <class S>
  void List(const char* key, std::optional<std::vector<S>>& v) {
    Add(key, "optional list", v ? Entries(v->size()) : "unset", kNone);
    Entry<S>(key);
  }
  void Require(bool, const std::string& key, const std::string& why) {
    if (why.empty()) return;
    std::vector<std::string>& r = out_->rules[Generic(Path(key))];
    if (std::find(r.begin(), r.end(), why) == r.end()) r.push_back(why);
  }

 private:
  std::string Path(const std::string& key) const {
    return prefix_.empty() ? key : prefix_ + "." + key;
  }
  void Add(const char* key, std::string type, std::string value, std::string range) {
    out_->rows.push_back(
        {Path(key), std::move(type), std::move(value), std::move(range), UnitOfKey(key), ""});
  }
  template <class S>
  void Entry(const char* key) {
    S item{};
    KeyLister sub(out_, Path(key) + "[]");
    Visit(sub, item);
  }

  Listing* out_;
  std::string prefix_;
};

template <class Spec>
std::vector<KeyRow> Keys(const std::vector<KeyRow>& before,
                         const std::map<std::string, std::string>& notes) {
  Listing listing;
  listing.rows = before;
  Spec spec{};
  KeyLister lister(&listing, "");
  Visit(lister, spec);
  for (KeyRow& row : listing.rows) {
    std::vector<std::string> rules;
    if (const auto n = notes.find(row.key); n != notes.end()) rules.push_back(n->second);
    if (const auto r = listing.rules.find(row.key); r != listing.rules.end()) {
      rules.insert(rules.end(), r->second.begin(), r->second.end());
    }
    for (const std::string& rule : rules) row.rules += (row.rules.empty() ? "" : "; ") + rule;
  }
  return listing.rows;
}

// Characters as a terminal shows them (UTF-8: continuation bytes take no column).
std::size_t Columns(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char ch) { return (ch & 0xC0) != 0x80; }));
}

std::string TextTable(const std::vector<KeyRow>& rows) {
  const std::array<std::string, 6> head = {"KEY", "TYPE", "DEFAULT", "ADMISSIBLE", "UNIT", "RULES"};
  auto cells = [](const KeyRow& r) {
    return std::array<std::string, 6>{r.key, r.type, r.value, r.range, r.unit, r.rules};
  };
  std::array<std::size_t, 6> width{};
  for (std::size_t c = 0; c < 6; ++c) width[c] = Columns(head[c]);
  for (const KeyRow& r : rows) {
    const auto row = cells(r);
    for (std::size_t c = 0; c < 6; ++c) width[c] = std::max(width[c], Columns(row[c]));
  }
  auto line = [&width](const std::array<std::string, 6>& row) {
    std::string s;
    for (std::size_t c = 0; c < 6; ++c) {
      s += row[c];
      if (c + 1 < 6) s += std::string(width[c] - Columns(row[c]) + 2, ' ');
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s + "\n";
  };
  std::string out = line(head);
  for (const KeyRow& r : rows) out += line(cells(r));
  return out;
}

std::string Cell(const std::string& s, bool code) {
  std::string e;
  for (char ch : s) {
    if (ch == '|') e += '\\';
    e += ch;
  }
  return code && s != kNone && s != "unset" && !s.empty() ? "`" + e + "`" : e;
}

std::string MarkdownTable(const std::vector<KeyRow>& rows) {
  std::string out =
      "| key | type | default | admissible | unit | rules |\n|---|---|---|---|---|---|\n";
  for (const KeyRow& r : rows) {
    out += "| " + Cell(r.key, true) + " | " + Cell(r.type, false) + " | " + Cell(r.value, true) +
           " | " + Cell(r.range, false) + " | " + Cell(r.unit, false) + " | " +
           Cell(r.rules, false) + " |\n";
  }
  return out;
}

}  // namespace

namespace {

struct UnitInfo {
  const char* text;
  double magnitude;  // PhysicalMagnitude of a key in this unit
};

// Complete suffixes, so that `_N_m` (N/m) and `_kg_m2` (kg·m²) each read as the project writes
// them. Magnitudes: a lab is tens of metres, a trial hours, the drone a few kilograms, its
// thrust tens of newtons; each bound is orders of magnitude past that (a contact stiffness of
// 1e12 N/m is past steel on steel, 1 MHz past any control loop), so no experiment meets them.
const std::map<std::string, UnitInfo>& Units() {
  static const std::map<std::string, UnitInfo> kUnits = {
      {"m", {"m", 1e2}},
      {"m2", {"m²", 1e4}},
      {"s", {"s", 1e6}},
      {"kg", {"kg", 1e4}},
      {"N", {"N", 1e6}},
      {"Nm", {"N·m", 1e5}},
      {"Ns", {"N·s", 1e6}},
      {"N_m", {"N/m", 1e12}},
      {"J", {"J", 1e9}},
      {"W", {"W", 1e9}},
      {"deg", {"deg", 1e5}},
      {"rad", {"rad", 1e3}},
      {"hz", {"Hz", 1e6}},
      {"m_s", {"m/s", 1e3}},
      {"m_s2", {"m/s²", 1e5}},
      {"deg_s", {"deg/s", 1e6}},
      {"deg_s2", {"deg/s²", 1e8}},
      {"rad_s", {"rad/s", 1e4}},
      {"rad_s2", {"rad/s²", 1e6}},
      {"kg_m2", {"kg·m²", 1e4}},
      {"Ns_m", {"N·s/m", 1e9}},
      {"N_s2", {"N·s²", 1e3}},
      {"m_N", {"m/N", 1e3}},
      {"Nm_s2", {"N·m·s²", 1e3}},
      {"Nm_rad", {"N·m/rad", 1e9}},
      {"Nm_rad_s", {"N·m/(rad·s)", 1e9}},
      {"Nm_s_rad", {"N·m·s/rad", 1e9}},
      {"Nms_rad", {"N·m·s/rad", 1e9}},
      {"Nm_s2_rad", {"N·m·s²/rad", 1e6}},
      {"1_s", {"1/s", 1e6}},
      {"1_s2", {"1/s²", 1e12}},
      {"1_s3", {"1/s³", 1e18}},
      {"m_s2_rt_hz", {"m/s²/√Hz", 1e3}},
      {"m_s3_rt_hz", {"m/s³/√Hz", 1e3}},
      {"rad_s_rt_hz", {"rad/s/√Hz", 1e3}},
      {"rad_s2_rt_hz", {"rad/s²/√Hz", 1e3}},
  };
  return kUnits;
}

// The longest suffix after the first word that is a unit.
const UnitInfo* UnitOf(const std::string& name) {
  for (std::size_t at = name.find('_'); at != std::string::npos; at = name.find('_', at + 1)) {
    const auto u = Units().find(name.substr(at + 1));
    if (u != Units().end()) return &u->second;
  }
  return nullptr;
}

}  // namespace

std::string UnitOfKey(const std::string& name) {
  const UnitInfo* u = UnitOf(name);
  return u ? u->text : kNone;
}

double PhysicalMagnitude(const std::string& name) {
  // Ratios, fractions, gains without a unit in their name: 1e9.
  const UnitInfo* u = UnitOf(name);
  return u ? u->magnitude : 1e9;
}

std::vector<KeyRow> SceneKeys() {
  // `extends` is read before the schema (sim/scene/scene.cpp): the one key outside it.
  const std::vector<KeyRow> before = {
      {"extends", "optional string", "unset", kNone, kNone,
       "a base scene, relative to this file: this file's keys go over its keys (mappings merge "
       "key by key, anything else replaces the base's value)"}};
  const std::map<std::string, std::string> notes = {
      {"name", "empty: the scene file's name without .yaml"},
      {"arm.urdf", "empty: the shipped space_arm7; a path is relative to the scene file"},
      {"arm.package_path",
       "folders for package://NAME/... mesh URIs (FOLDER/NAME, or FOLDER named NAME), relative to "
       "the scene file, searched before ROS_PACKAGE_PATH; docs/arms.md"},
      {"arm.base_link", "empty: the URDF's root link"},
      {"render.arm_collision_shapes",
       "true: every arm link drawn by its collision shapes (primitives, the hulls of meshes) "
       "instead of its <visual> elements; docs/arms.md"},
      {"arm.tool_link", "empty: the URDF's one leaf link"},
      {"fidelity.sensitivity_twin",
       "--mode both of a capture: the ideal twin left turning 0.1 deg/s faster at the touch "
       "(fidelity.sensitivity); false saves that trial; docs/verdicts.md"},
      {"fidelity.limit_lifts",
       "--mode both: a miss runs the scene again with every sensor exact, then also with rotors "
       "of 10 ms motor lag or servos ten times stiffer, and names the limit that takes it within "
       "(fidelity.limits, fidelity.limit); false saves those trials; docs/verdicts.md"},
      {"arm.planner",
       "the capture law: the shipped planner or the straight-line baseline "
       "(settings: arm.straight_line); docs/capture.md"},
  };
  return Keys<SceneSpec>(before, notes);
}

std::vector<KeyRow> SweepKeys() {
  const std::string max = std::to_string(kMaxSweepTrials);
  const std::map<std::string, std::string> notes = {
      {"name", "unset: the sweep file's name without .yaml"},
      {"base", "a scene file, relative to the sweep file"},
      {"seed", "each trial's seed is derived from it and the trial's index"},
      {"repeats", "grid points × random points × repeats: at most " + max + " trials"},
      {"grid[].key", "a scene key, as for --set (`probe.start_m.0` for one element)"},
      {"random.axes[].key", "a scene key, as for --set"},
  };
  return Keys<SweepSpec>({}, notes);
}

std::string KeysText() {
  return "Scene keys\n\n" + TextTable(SceneKeys()) + "\nSweep keys\n\n" + TextTable(SweepKeys());
}

std::string KeysMarkdown() {
  const std::vector<KeyRow> scene = SceneKeys(), sweep = SweepKeys();
  return "# Scene and sweep keys\n\n"
         "Generated from the schema (the specs' `Visit` functions) by "
         "`build/zerog keys --markdown > docs/scene_keys.md`; do not edit by hand: a test "
         "(`KeyReference.DocsMatchTheSchema`) fails when this file and the command's output "
         "differ.\n\n"
         "- **type**: *optional* keys may be left unset (or set to `null`); `list[]` stands for "
         "each entry of a list.\n"
         "- **default**: the value of a key the file leaves out.\n"
         "- **admissible**: the range a number must lie in (for arrays and vectors, each "
         "element).\n"
         "- **unit**: read from the name's suffix (`_m_s`: m/s, `_N_m`: N/m, `_kg_m2`: kg·m²).\n"
         "- **rules**: the rules that involve other keys, as the loader reports them at this "
         "key.\n\n"
         "## Scene keys\n\n"
         "A scene file (`zerog run`, `zerog check`, `zerog render`), and the keys of `--set "
         "KEY=VALUE` (`script.2.t_s` for an entry of a list): " +
         std::to_string(scene.size()) + " keys.\n\n" + MarkdownTable(scene) +
         "\n## Sweep keys\n\n"
         "A sweep file (`zerog batch`; sim/scene/sweep.hpp has an example): " +
         std::to_string(sweep.size()) + " keys.\n\n" + MarkdownTable(sweep);
}

}  // namespace zerog
