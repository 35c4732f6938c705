#include "sim/scene/yaml_archive.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

namespace zerog {

bool ReadTextFile(const std::string& path, std::string* text, std::string* why) {
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *why = std::filesystem::exists(path, ec) ? "not a regular file" : "cannot open the file";
    return false;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxBytes) {
    *why = ec ? "cannot open the file" : "larger than 16 MiB";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *why = "cannot open the file";
    return false;
  }
  // Read up to the limit only: a file can grow, and /proc files report size 0.
  text->clear();
  char buf[1 << 14];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text->append(buf, static_cast<std::size_t>(in.gcount()));
    if (text->size() > kMaxBytes) {
      *why = "larger than 16 MiB";
      return false;
    }
  }
  return true;
}

bool IsUtf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = s[i];
    std::size_t len = 0;
    unsigned cp = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07, min = 0x10000;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

namespace {

// The walk of CheckDuplicateKeys, with the chain of nodes above this one: an alias may name a
// node that contains it (`a: &x [1, *x]`), which yaml-cpp builds as a cycle that every walk of
// the tree would follow until the stack overflows. Aliases also repeat a subtree at each use;
// `budget` bounds the nodes visited, so that nested aliases cannot make the walk exponential.
void CheckKeys(const YAML::Node& node, const std::string& file, std::vector<YAML::Node>& above,
               std::int64_t& budget) {
  const auto where = [&] { return file + ":" + std::to_string(node.Mark().line + 1) + ": "; };
  if (!node.IsSequence() && !node.IsMap()) return;
  for (const YAML::Node& a : above) {
    if (node.is(a)) throw SceneError(where() + "a YAML alias names a node that contains it");
  }
  constexpr std::size_t kMaxDepth = 64;
  if (above.size() >= kMaxDepth) {
    throw SceneError(where() + "nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  if (--budget < 0) throw SceneError(file + ": more than a million YAML nodes (through aliases)");
  above.push_back(node);
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) CheckKeys(item, file, above, budget);
  } else {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        const int line = kv.first.Mark().line + 1;
        const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line);
        if (!fresh) {
          throw SceneError(file + ":" + std::to_string(line) + ": " + kv.first.Scalar() +
                           ": duplicate key (first on line " + std::to_string(it->second) + ")");
        }
      }
      CheckKeys(kv.second, file, above, budget);
    }
  }
  above.pop_back();
}

}  // namespace

void CheckDuplicateKeys(const YAML::Node& node, const std::string& file) {
  std::vector<YAML::Node> above;
  std::int64_t budget = 1'000'000;
  CheckKeys(node, file, above, budget);
}

std::string YamlWriter::Num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  // Keep it a float in YAML's eyes ("1" would read back as an integer, which is still accepted,
  // but "1.0" says what it is).
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string YamlReader::Show(const YAML::Node& n) {
  if (n.IsNull()) return "null";
  std::string text;
  if (n.IsScalar()) {
    text = n.Scalar();
  } else {
    YAML::Emitter e;
    e << YAML::Flow << n;
    text = e.c_str();
  }
  // Appended rather than concatenated: GCC 12 reports a false -Wrestrict on "'" + s + "'".
  std::string quoted;
  quoted.reserve(text.size() + 2);
  quoted.push_back('\'');
  quoted.append(text);
  quoted.push_back('\'');
  return quoted;
}

void YamlReader::Fail(const YAML::Node& n, const std::string& path, const std::string& why) const {
  std::string where;
  if (source_) {
    // An overridden key (or one below an overridden key) is reported against the command line.
    for (const auto& [key, origin] : source_->overrides) {
      if (path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0) {
        where = origin;
      }
    }
    if (where.empty()) {
      where = source_->file;
      if (n && n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1);
    }
  }
  throw SceneError(where + ": " + path + ": " + why);
}

void YamlReader::Finish() const {
  finished_ = true;
  const bool map = node_ && node_.IsMap();
  for (auto it = map ? node_.begin() : YAML::const_iterator(); map && it != node_.end(); ++it) {
    // A list, mapping or null as a key (`? [a]: 1`, `{a}: 1`): as<std::string>() would throw
    // yaml-cpp's own exception.
    if (!it->first.IsScalar()) {
      Fail(it->first, prefix_.empty() ? "(top level)" : prefix_, Show(it->first) + " is not a key");
    }
    const std::string key = it->first.Scalar();
    if (seen_.count(key)) continue;
    std::string known;
    for (const std::string& k : seen_) known += (known.empty() ? "" : ", ") + k;
    Fail(it->first, Path(key),
         keys_first_ ? "unknown key (expected one of: " + known + ")" : "unknown key");
  }
  if (pending_) Fail(pending_->node, pending_->path, pending_->why);
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, double& v,
                         const Check& c) const {
  double x = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, x)) {
    Fail(n, path, Show(n) + " is not a number");
  }
  // yaml-cpp accepts "true"-like spellings for nothing numeric, but does accept .nan / .inf.
  if (!std::isfinite(x)) Fail(n, path, Show(n) + " must be finite");
  if (!c.Admits(x)) Fail(n, path, Show(n) + " must be " + c.Describe());
  if (physical_ && !physical_->Admits(x)) {
    Fail(n, path,
         Show(n) + " is past what the testbed simulates: must be " + physical_->Describe() +
             (physical_unit_ == "—" ? std::string(" (the bound of every key without a unit)")
                                    : " (the bound of every key in " + physical_unit_ + ")"));
  }
  v = x;
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, bool& v,
                         const Check&) const {
  bool b = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
    Fail(n, path, Show(n) + " is not a boolean (true or false)");
  }
  v = b;
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, std::string& v,
                         const Check&) const {
  if (!n.IsScalar()) Fail(n, path, Show(n) + " is not a string");
  // Names, labels and paths end up in JSON and file names: text, never arbitrary bytes.
  if (!IsUtf8(n.Scalar())) Fail(n, path, "is not valid UTF-8 text");
  for (const char ch : n.Scalar()) {
    if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') {
      Fail(n, path,
           "holds a control character (code " +
               std::to_string(static_cast<int>(static_cast<unsigned char>(ch))) + ")");
    }
  }
  v = n.Scalar();
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, std::uint64_t& v,
                         const Check& c) const {
  const std::string& s = n.IsScalar() ? n.Scalar() : std::string();
  std::uint64_t x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (!n.IsScalar() || s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    Fail(n, path, Show(n) + " is not a non-negative integer");
  }
  if (!c.Admits(static_cast<double>(x))) Fail(n, path, Show(n) + " must be " + c.Describe());
  v = x;
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, int& v,
                         const Check& c) const {
  const std::string& s = n.IsScalar() ? n.Scalar() : std::string();
  int x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (!n.IsScalar() || s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    Fail(n, path, Show(n) + " is not an integer");
  }
  if (!c.Admits(x)) Fail(n, path, Show(n) + " must be " + c.Describe());
  v = x;
}

void YamlReader::Convert(const YAML::Node& n, const std::string&, YamlText& v, const Check&) const {
  YAML::Emitter e;
  e << YAML::Flow << n;
  v.text = e.c_str();
}

void YamlReader::Convert(const YAML::Node& n, const std::string& path, NumberOrList& v,
                         const Check& c) const {
  v.list = n.IsSequence();
  if (!v.list) {
    v.values.assign(1, 0.0);
    Convert(n, path, v.values[0], c);
    return;
  }
  v.values.assign(n.size(), 0.0);
  for (std::size_t i = 0; i < n.size(); ++i)
    Convert(n[i], path + "[" + std::to_string(i) + "]", v.values[i], c);
}

namespace {

// "an integer from 1 to 1000000", "an integer >= 1", "a non-negative integer".
std::string WholeNumberRule(const Check& c) {
  auto text = [](double x) { return std::to_string(static_cast<long long>(x)); };
  const bool lo = std::isfinite(c.lo) && c.lo > 0, hi = std::isfinite(c.hi);
  if (lo && hi) return "an integer from " + text(c.lo) + " to " + text(c.hi);
  if (lo) return "an integer >= " + text(c.lo);
  if (hi) return "an integer from 0 to " + text(c.hi);
  return "a non-negative integer";
}

}  // namespace

void YamlReader::Convert(const YAML::Node& n, const std::string& path, WholeNumber& v,
                         const Check& c) const {
  const std::string& s = n.IsScalar() ? n.Scalar() : std::string();
  std::uint64_t x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    // Not plain digits: a number whose value is an integer a double holds exactly.
    double d = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, d)) {
      Fail(n, path, Show(n) + " is not a number");
    }
    if (!std::isfinite(d)) Fail(n, path, Show(n) + " must be finite");
    if (d < 0 || d != std::floor(d) || d > 9007199254740992.0) {
      Fail(n, path, Show(n) + " must be " + WholeNumberRule(c));
    }
    x = static_cast<std::uint64_t>(d);
  }
  if (!c.Admits(static_cast<double>(x))) Fail(n, path, Show(n) + " must be " + WholeNumberRule(c));
  v.value = x;
}

YAML::Node YamlReader::Find(const std::string& dotted, bool* found) const {
  // "a.b[2].c" reads as "a.b.2.c".
  std::string key = dotted;
  for (char& ch : key) {
    if (ch == '[') ch = '.';
  }
  std::erase(key, ']');
  // The child of a mapping or a list, or an undefined node; const: looking up must not insert.
  auto child = [](const YAML::Node& here, const std::string& part) -> YAML::Node {
    if (here && here.IsMap()) return here[part];
    std::size_t i = 0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), i);
    if (here && here.IsSequence() && r.ec == std::errc() && r.ptr == part.data() + part.size() &&
        i < here.size()) {
      return here[i];
    }
    return YAML::Node(YAML::NodeType::Undefined);
  };
  YAML::Node cur = node_;
  *found = false;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    const YAML::Node next = child(cur, key.substr(start, dot - start));
    if (!next) return cur;
    cur.reset(next);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *found = true;
  return cur;
}

void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource* source) {
  const std::string origin = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SceneError(origin + ": expected KEY=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SceneError(origin + ": value is not valid YAML: " + e.msg);
  }
  CheckDuplicateKeys(value, origin);  // and no alias cycle

  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.empty()) throw SceneError(origin + ": empty component in key '" + key + "'");
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      const auto r = std::from_chars(p.data(), p.data() + p.size(), idx);
      if (r.ec != std::errc() || r.ptr != p.data() + p.size() || idx >= cur.size()) {
        throw SceneError(origin + ": '" + p + "' is not an index of the list at '" + key + "'");
      }
      if (last) {
        cur[idx] = value;
      } else {
        YAML::Node next = cur[idx];
        cur.reset(next);
      }
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull()) {
      throw SceneError(origin + ": '" + p + "' is below a value that is not a mapping");
    }
    if (last) {
      cur[p] = value;
    } else {
      if (!cur[p]) cur[p] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[p];
      cur.reset(next);
    }
  }
  if (source) source->overrides[key] = origin;
}

}  // namespace zerog
