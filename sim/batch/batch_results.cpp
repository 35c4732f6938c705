// What a batch writes besides running its trials: a trial's result line (its summary
// flattened), and at the end the sorted results.jsonl, results.csv and summary.json with
// statistics over all trials and per value of each axis (docs/batches.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "core/number_text.hpp"
#include "sim/batch/batch.hpp"
#include "sim/batch/batch_files.hpp"
#include "sim/outcome.hpp"
#include "sim/summary_archive.hpp"

namespace zerog {

namespace fs = std::filesystem;
using namespace batch_detail;

namespace {

// Percentile by linear interpolation between order statistics.
double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double x = p * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - i) * (v[j] - v[i]);
}

Json Stats(const std::vector<double>& v) {
  if (v.empty()) return {{"count", 0}};
  double sum = 0.0;
  for (double x : v) sum += x;
  return {{"count", v.size()},
          {"mean", sum / v.size()},
          {"min", *std::min_element(v.begin(), v.end())},
          {"p5", Percentile(v, 0.05)},
          {"p50", Percentile(v, 0.5)},
          {"p95", Percentile(v, 0.95)},
          {"max", *std::max_element(v.begin(), v.end())}};
}

// Figures reported per value of each axis (any that a trial has, whatever the mode prefix).
bool MainFigure(const std::string& key) {
  static const char* kSuffixes[] = {"capture.time_s",
                                    "contact.peak_force_N",
                                    "contact.impulse_Ns",
                                    "contact.rebounds",
                                    "capture.residual_lin_vel_m_s",
                                    "capture.residual_ang_vel_deg_s",
                                    "cage.pos_err_rms_m",
                                    "fidelity.trajectory_pos_err_rms_m",
                                    "fidelity.delta_v_err_rel",
                                    "fidelity.impulse_err_rel"};
  for (const char* s : kSuffixes) {
    const std::string suffix(s);
    if (key.size() >= suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return true;
  }
  return false;
}

bool CaptureFlag(const std::string& key) {
  const std::string suffix = "capture.captured";
  return key.size() >= suffix.size() &&
         key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Json Group(const std::vector<const ResultRow*>& rows) {
  Json g;
  g["count"] = rows.size();
  std::map<std::string, int> status;
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::pair<int, int>> captured;  // key → (true, non-null)
  std::vector<std::string> order;
  int faithful = 0, unfaithful = 0;  // trials with a fidelity verdict (the emulation ran)
  int unfaithful_sensitive = 0;      // of those unfaithful, the grasp itself sensitive
  // Of those unfaithful, by the limit their lifted runs named (fidelity.limit): "none" where
  // no lift took every miss within, "not_lifted" where none ran (a miss of the trial's own
  // figures only, or fidelity.limit_lifts false).
  std::map<std::string, int> by_limit;
  for (const ResultRow* r : rows) {
    ++status[OutcomeName(r->outcome().outcome)];
    if (const std::optional<bool> verdict = r->faithful()) {
      ++(*verdict ? faithful : unfaithful);
      const auto s = r->figures.find("fidelity.sensitivity.sensitive");
      if (!*verdict && s != r->figures.end() && *s == true) ++unfaithful_sensitive;
      if (!*verdict) {
        const auto named = r->figures.find("fidelity.limit");
        const auto lifted = r->figures.find("fidelity.limits");
        ++by_limit[named != r->figures.end() && named->is_string()    ? named->get<std::string>()
                   : lifted != r->figures.end() && lifted->is_array() ? "none"
                                                                      : "not_lifted"];
      }
    }
    for (const auto& [k, v] : r->figures.items()) {
      if (CaptureFlag(k) && v.is_boolean()) {
        auto& c = captured[k];
        c.first += v.get<bool>() ? 1 : 0;
        ++c.second;
      }
      if (v.is_number()) {
        if (!values.count(k)) order.push_back(k);
        values[k].push_back(v.get<double>());
      }
    }
  }
  g["by_status"] = status;
  g["faithful"] = faithful;
  g["unfaithful"] = unfaithful;
  g["unfaithful_sensitive"] = unfaithful_sensitive;
  g["unfaithful_by_limit"] = by_limit.empty() ? Json::object() : Json(by_limit);
  Json rate = Json::object();
  for (const auto& [k, c] : captured) rate[k] = static_cast<double>(c.first) / c.second;
  g["capture_rate"] = rate;
  Json figures = Json::object();
  for (const std::string& k : order) figures[k] = Stats(values[k]);
  g["figures"] = figures;
  return g;
}

}  // namespace

std::optional<bool> ResultRow::faithful() const {
  const auto it = figures.find("fidelity.faithful");
  if (it == figures.end() || !it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

namespace {
// A trial's row before it ran: its index, seed, parameters and the sweep's fingerprint.
ResultRow RowOf(const Sweep& sweep, const SweepTrial& t) {
  ResultRow row;
  row.trial = t.index;
  row.seed = t.seed;
  row.params = t.ParamsJson();
  row.figures = Json::object();
  row.sweep = sweep.fingerprint;
  return row;
}
}  // namespace

ResultRow RunTrialRow(const Sweep& sweep, const SweepTrial& t) {
  ResultRow row = RowOf(sweep, t);
  try {
    const RunResult r = RunScene(sweep.SceneOf(t), sweep.mode, std::nullopt);
    row.ran = r.outcome;
    row.status = r.status;
    // The summary's figures as dotted keys; wall-clock times are left out (they differ run to
    // run).
    std::visit([&](const auto& x) { FlatWriter::Write(x, "wall_time_s", row.figures); }, r.record);
    row.figures.erase("status");
    row.figures.erase("seed");  // the trial's own, already on the line
  } catch (const std::exception& e) {
    return FailedRow(sweep, t, e.what());
  }
  return row;
}

ResultRow FailedRow(const Sweep& sweep, const SweepTrial& t, const std::string& why) {
  ResultRow row = RowOf(sweep, t);
  row.ran = TrialStatus{Outcome::kFailed, why};
  row.status = row.ran->Text();
  return row;
}

// Text that is not UTF-8 (a name in a scene that slipped past validation) is written with
// U+FFFD in its place rather than throwing: a line is always written.
std::string ResultLine(const ResultRow& row) {
  return JsonWriter::Write(row).dump(-1, ' ', false, Json::error_handler_t::replace);
}

ResultRow ParseResultLine(const std::string& line) {
  return JsonReader::Read<ResultRow>(Json::parse(line));
}

std::string ResultLine(const Sweep& sweep, const SweepTrial& t) {
  return ResultLine(RunTrialRow(sweep, t));
}

void FinalizeBatch(const fs::path& dir) {
  const Json info = ReadJson(dir / "batch.json");
  const auto done = ReadResults(dir / "results.jsonl", info.value("fingerprint", ""));
  std::string sorted;
  std::vector<ResultRow> rows;
  for (const auto& [k, line] : done) {
    sorted += line + "\n";
    rows.push_back(ParseResultLine(line));
  }
  WriteText(dir / "results.jsonl", sorted);

  // CSV: trial, seed, the axes, status, then every figure that is a number or a flag.
  std::vector<std::string> axes = info["axes"].get<std::vector<std::string>>();
  std::vector<std::string> cols;
  std::set<std::string> seen;
  for (const ResultRow& r : rows) {
    for (const auto& [k, v] : r.figures.items()) {
      if ((v.is_number() || v.is_boolean() || v.is_null()) && !seen.count(k)) {
        seen.insert(k);
        cols.push_back(k);
      }
    }
  }
  std::string csv = "trial,seed";
  for (const auto& a : axes) csv += "," + a;
  csv += ",status";
  for (const auto& c : cols) csv += "," + c;
  csv += "\n";
  auto cell = [](const Json& v) -> std::string {
    if (v.is_null()) return "";
    if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
    if (v.is_number_float()) return NumberText(v.get<double>());
    if (v.is_number()) return v.dump();
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"') q += '"';
      q += ch;
    }
    return q + "\"";
  };
  for (const ResultRow& r : rows) {
    // Appended piece by piece (GCC 12 misreads `"," + temporary` as an overlapping copy).
    csv += std::to_string(r.trial);
    csv += ',';
    csv += std::to_string(r.seed);
    for (const auto& a : axes) {
      csv += ',';
      if (r.params.contains(a)) csv += cell(r.params[a]);
    }
    csv += ',';
    csv += cell(Json(r.status));
    for (const auto& c : cols) {
      csv += ',';
      if (r.figures.contains(c)) csv += cell(r.figures[c]);
    }
    csv += '\n';
  }
  WriteText(dir / "results.csv", csv);

  // Summary: the whole batch, then grouped by each value of each axis.
  std::vector<const ResultRow*> all;
  for (const ResultRow& r : rows) all.push_back(&r);
  Json s = Group(all);
  Json summary;
  summary["sweep"] = info["sweep"];
  summary["fingerprint"] = info["fingerprint"];
  summary["trials"] = info["trials"];
  summary["finished"] = rows.size();
  summary["by_status"] = s["by_status"];
  summary["faithful"] = s["faithful"];
  summary["unfaithful"] = s["unfaithful"];
  summary["unfaithful_sensitive"] = s["unfaithful_sensitive"];
  summary["unfaithful_by_limit"] = s["unfaithful_by_limit"];
  summary["capture_rate"] = s["capture_rate"];
  summary["figures"] = s["figures"];
  Json by_axis = Json::object();
  for (const auto& a : axes) {
    std::map<std::string, std::vector<const ResultRow*>> groups;
    std::vector<std::string> order;
    for (const ResultRow& r : rows) {
      const std::string v = r.params.contains(a) ? r.params[a].dump() : "null";
      if (!groups.count(v)) order.push_back(v);
      groups[v].push_back(&r);
    }
    Json per = Json::object();
    for (const auto& v : order) {
      Json g = Group(groups[v]);
      Json slim;
      slim["count"] = g["count"];
      slim["by_status"] = g["by_status"];
      slim["faithful"] = g["faithful"];
      slim["unfaithful"] = g["unfaithful"];
      slim["unfaithful_sensitive"] = g["unfaithful_sensitive"];
      slim["unfaithful_by_limit"] = g["unfaithful_by_limit"];
      slim["capture_rate"] = g["capture_rate"];
      Json means = Json::object();
      for (const auto& [k, st] : g["figures"].items()) {
        if (MainFigure(k) && st.contains("mean")) means[k] = st["mean"];
      }
      slim["mean"] = means;
      per[v] = slim;
    }
    by_axis[a] = per;
  }
  summary["by_axis"] = by_axis;
  WriteText(dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace zerog
