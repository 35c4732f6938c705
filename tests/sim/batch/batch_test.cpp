// Sweeps and batches: expansion, errors that name file, line and key, results independent of
// the job count, and a resumed or sharded batch ending identical to an uninterrupted one.
#include "sim/batch/batch.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "test_util.hpp"

namespace zerog {
namespace {

namespace fs = std::filesystem;

std::string Data(const std::string& name) {
  return std::string(ZEROG_SOURCE_DIR) + "/tests/data/" + name;
}
std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path Fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("zerog_batch_" + name);
  fs::remove_all(d);
  return d;
}
// A sweep file next to the shipped scenes, so `base` resolves.
Sweep FromText(const std::string& yaml) {
  return LoadSweepFromString(yaml, std::string(ZEROG_SOURCE_DIR) + "/scenes/inline_sweep.yaml");
}

TEST(Sweep, GridIsTheProductWithRepeatsAndDistinctSeeds) {
  const Sweep s = LoadSweep(Data("sweep_small.yaml"));
  ASSERT_EQ(s.trials.size(), 8u);  // 2 speeds × 2 stiffnesses × 2 repeats
  // The last axis varies fastest; repeats are adjacent.
  EXPECT_EQ(s.trials[0].params[0].second, "0.05");
  EXPECT_EQ(s.trials[0].params[1].second, "1000");
  EXPECT_EQ(s.trials[2].params[1].second, "10000");  // log range ends exactly
  EXPECT_EQ(s.trials[4].params[0].second, "0.1");
  std::set<std::uint64_t> seeds;
  for (const auto& t : s.trials) seeds.insert(t.seed);
  EXPECT_EQ(seeds.size(), s.trials.size());
  EXPECT_EQ(s.trials[5].seed, TrialSeed(3, 5));
  EXPECT_EQ(s.SceneOf(s.trials[5]).seed, TrialSeed(3, 5));
  EXPECT_DOUBLE_EQ(s.SceneOf(s.trials[5]).probe.speed_m_s, 0.1);
  EXPECT_EQ(s.fingerprint, LoadSweep(Data("sweep_small.yaml")).fingerprint);
}

TEST(Sweep, LatinHypercubePutsOneSampleInEverySlice) {
  const Sweep s = FromText(
      "base: probe_impact.yaml\nseed: 9\nrandom:\n  count: 20\n  method: latin_hypercube\n"
      "  axes:\n    - {key: probe.speed_m_s, low: 0.02, high: 0.22}\n"
      "    - {key: probe.start_m, low: [0.5, -0.05, 0.95], high: [0.5, 0.05, 1.05]}\n");
  ASSERT_EQ(s.trials.size(), 20u);
  std::vector<int> hits(20, 0);
  for (const auto& t : s.trials) {
    const double v = std::stod(t.params[0].second);
    ++hits[std::min(19, static_cast<int>((v - 0.02) / 0.01))];
    EXPECT_EQ(t.params[1].second.front(), '[');  // a vector axis gives vectors
  }
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(Sweep, ErrorsNameFileLineAndKey) {
  auto message = [](const std::string& yaml) {
    try {
      FromText(yaml);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      message("base: probe_impact.yaml\naxes: []\n").find("inline_sweep.yaml:2: axes: unknown key"),
      std::string::npos);
  EXPECT_NE(message("base: nowhere.yaml\n")
                .find("inline_sweep.yaml:1: base: 'nowhere.yaml' no such scene file"),
            std::string::npos);
  EXPECT_NE(message("base: probe_impact.yaml\ngrid:\n  - {key: probe.speed_m_s, range: {from: 0, "
                    "to: 1, steps: 0.5}}\n")
                .find("grid.0.range.steps: '0.5' must be an integer"),
            std::string::npos);
  // A value the scene rejects names the trial and the scene key.
  const std::string bad =
      message("base: probe_impact.yaml\ngrid:\n  - {key: probe.speed_m_s, values: [0.1, -1]}\n");
  EXPECT_NE(bad.find("trial 1"), std::string::npos) << bad;
  EXPECT_NE(bad.find("probe.speed_m_s: '-1'"), std::string::npos) << bad;
  const std::string unknown =
      message("base: probe_impact.yaml\ngrid:\n  - {key: probe.sped_m_s, values: [0.1]}\n");
  EXPECT_NE(unknown.find("probe.sped_m_s: unknown key"), std::string::npos) << unknown;
  EXPECT_NE(message("base: probe_impact.yaml\nrandom: {count: 3, axes: [{key: probe.speed_m_s, "
                    "low: 1, high: 0}]}\n")
                .find("random.axes.0.low: '1' must not exceed high"),
            std::string::npos);
}

// Inputs from the fuzz target tests/fuzz/sweep_fuzz.cpp (corpus/sweep/crash_*): each used to
// escape as yaml-cpp's or std::filesystem's own exception, or was undefined behaviour.
TEST(Sweep, MalformedInputIsASceneErrorNamingTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      FromText(yaml);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = "base: probe_impact.yaml\n";
  EXPECT_NE(
      message(base + "grid:\n  - {key: probe.speed_m_s, range: {from: 0.1, to: 0.2, "
                     "steps: 2, log: tstdrue}}\n")
          .find(
              "inline_sweep.yaml:3: grid.0.range.log: 'tstdrue' is not a boolean (true or false)"),
      std::string::npos);
  EXPECT_NE(message(base + "name: [a]\n").find("inline_sweep.yaml:2: name: '[a]' is not a string"),
            std::string::npos);
  EXPECT_NE(
      message(base + "mode: {a: 1}\n").find("mode: '{a: 1}' is not one of: emulated, ideal, both"),
      std::string::npos);
  EXPECT_NE(
      message(base + "set: [[duration_s=1]]\n").find("set[0]: '[duration_s=1]' is not a string"),
      std::string::npos);
  EXPECT_NE(message(base + "grid:\n  - {key: [a], values: [1]}\n")
                .find("grid.0.key: '[a]' is not a string"),
            std::string::npos);
  EXPECT_NE(message(base + "? [a]\n: 1\n").find("(top level): '[a]' is not a key"),
            std::string::npos);
  EXPECT_NE(message("base: " + std::string(5000, 'x') + "\n").find("no such scene file"),
            std::string::npos);
  // A seed past 2^64 was a float-to-integer overflow; one past 2^53 was silently rounded.
  EXPECT_NE(message(base + "seed: 1e30\n").find("seed: '1e30' must be a non-negative integer"),
            std::string::npos);
  EXPECT_EQ(FromText(base + "seed: 18446744073709551615\n").seed, 18446744073709551615ULL);
  // Sizes are bounded before anything is expanded (a range of 1e12 steps was an int overflow).
  EXPECT_NE(message(base + "grid:\n  - {key: probe.speed_m_s, range: {from: 0.1, to: 0.2, "
                           "steps: 1e12}}\n")
                .find("grid.0.range.steps: '1e12' must be an integer from 1 to 1000000"),
            std::string::npos);
  EXPECT_NE(message(base + "repeats: 1000\ngrid:\n  - {key: probe.speed_m_s, range: {from: 0.1, "
                           "to: 0.2, steps: 2000}}\n")
                .find("2000 points times 1000 repeats is more than 1000000 trials"),
            std::string::npos);
}

BatchOptions Quiet(int jobs) {
  BatchOptions o;
  o.jobs = jobs;
  o.progress = false;
  return o;
}

TEST(Batch, SameResultsForOneAndTwoJobs) {
  const Sweep s = LoadSweep(Data("sweep_small.yaml"));
  const fs::path a = Fresh("jobs1"), b = Fresh("jobs2");
  const BatchReport ra = RunBatch(s, a, Quiet(1));
  const BatchReport rb = RunBatch(s, b, Quiet(2));
  EXPECT_EQ(ra.ran, 8);
  EXPECT_EQ(rb.ran, 8);
  EXPECT_EQ(Read(a / "results.jsonl"), Read(b / "results.jsonl"));
  EXPECT_EQ(Read(a / "results.csv"), Read(b / "results.csv"));
  EXPECT_EQ(Read(a / "summary.json"), Read(b / "summary.json"));
  // One line per trial, each a trial's own result.
  std::istringstream lines(Read(a / "results.jsonl"));
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const Json j = Json::parse(line);
    EXPECT_EQ(j["trial"], n);
    EXPECT_TRUE(test::RanToEnd(j["status"])) << j["status"];
    EXPECT_TRUE(j["figures"]["contact.peak_force_N"].is_number());
    ++n;
  }
  EXPECT_EQ(n, 8);
  const Json summary = Json::parse(Read(a / "summary.json"));
  EXPECT_EQ(summary["by_status"].value("ok", 0) + summary["by_status"].value("unfaithful", 0), 8);
  EXPECT_EQ(summary["faithful"].get<int>() + summary["unfaithful"].get<int>(), 8);
  EXPECT_EQ(summary["by_axis"]["probe.speed_m_s"]["0.05"]["count"], 4);
}

TEST(Batch, InterruptedAndResumedEqualsUninterrupted) {
  const Sweep s = LoadSweep(Data("sweep_small.yaml"));
  const fs::path full = Fresh("full"), cut = Fresh("cut");
  RunBatch(s, full, Quiet(2));
  BatchOptions first = Quiet(2);
  first.stop_after = 3;  // "killed" after three trials
  EXPECT_EQ(RunBatch(s, cut, first).ran, 3);
  EXPECT_FALSE(fs::exists(cut / "summary.json"));
  // A kill in the middle of a write leaves a torn line: resume cuts it off and redoes it.
  {
    std::ofstream torn(cut / "results.jsonl", std::ios::app);
    torn << "{\"trial\": 7, \"seed\": 12";
  }
  EXPECT_THROW(RunBatch(s, cut, Quiet(2)), std::runtime_error);  // not without --resume
  BatchOptions resume = Quiet(2);
  resume.resume = true;
  const BatchReport r = RunBatch(s, cut, resume);
  EXPECT_EQ(r.already, 3);
  EXPECT_EQ(r.ran, 5);
  EXPECT_EQ(Read(full / "results.jsonl"), Read(cut / "results.jsonl"));
  EXPECT_EQ(Read(full / "results.csv"), Read(cut / "results.csv"));
  EXPECT_EQ(Read(full / "summary.json"), Read(cut / "summary.json"));
}

TEST(Batch, ResumeRefusesADifferentSweep) {
  const Sweep s = LoadSweep(Data("sweep_small.yaml"));
  const fs::path d = Fresh("other");
  BatchOptions o = Quiet(1);
  o.stop_after = 1;
  RunBatch(s, d, o);
  const Sweep other = FromText("base: probe_impact.yaml\nset: [\"duration_s=8.5\"]\n");
  o.resume = true;
  o.stop_after = -1;
  EXPECT_THROW(RunBatch(other, d, o), std::runtime_error);
}

TEST(Batch, HandsOutTheLongestTrialsFirst) {
  // Costs: duration_s / dt_s physics steps (1 ms steps here). One job, stopped after two trials:
  // those run are the two longest, and the finished batch is still in index order.
  const Sweep s = FromText(
      "base: probe_impact.yaml\nmode: ideal\ngrid:\n"
      "  - {key: duration_s, values: [1.0, 3.0, 2.0]}\n");
  ASSERT_EQ(s.trials.size(), 3u);
  EXPECT_DOUBLE_EQ(s.trials[1].cost, 3.0 / s.SceneOf(s.trials[1]).physics.dt_s);
  const fs::path d = Fresh("longest");
  BatchOptions o = Quiet(1);
  o.stop_after = 2;
  RunBatch(s, d, o);
  std::istringstream lines(Read(d / "results.jsonl"));
  std::vector<std::int64_t> order;
  for (std::string line; std::getline(lines, line);)
    order.push_back(Json::parse(line)["trial"].get<std::int64_t>());
  EXPECT_EQ(order, (std::vector<std::int64_t>{1, 2}));
  o.stop_after = -1;
  o.resume = true;
  RunBatch(s, d, o);
  std::istringstream all(Read(d / "results.jsonl"));
  order.clear();
  for (std::string line; std::getline(all, line);)
    order.push_back(Json::parse(line)["trial"].get<std::int64_t>());
  EXPECT_EQ(order, (std::vector<std::int64_t>{0, 1, 2}));
}

TEST(Batch, ShardsMergeToTheWholeBatch) {
  const Sweep s = LoadSweep(Data("sweep_small.yaml"));
  const fs::path full = Fresh("whole"), s0 = Fresh("shard0"), s1 = Fresh("shard1"),
                 m = Fresh("merged");
  RunBatch(s, full, Quiet(1));
  BatchOptions o = Quiet(1);
  o.shard_count = 2;
  o.shard_index = 0;
  EXPECT_EQ(RunBatch(s, s0, o).trials, 4);
  o.shard_index = 1;
  RunBatch(s, s1, o);
  EXPECT_EQ(MergeBatches({s0, s1}, m), 8);
  EXPECT_EQ(Read(full / "results.jsonl"), Read(m / "results.jsonl"));
  EXPECT_EQ(Read(full / "summary.json"), Read(m / "summary.json"));
}

TEST(Batch, AFailedTrialIsRecordedAndTheBatchGoesOn) {
  // A tumble beyond the arm's limits aborts that capture; the other trial still runs.
  const Sweep s = FromText(
      "base: capture_static.yaml\nmode: ideal\nset: [\"duration_s=8.0\"]\ngrid:\n"
      "  - {key: target.angular_velocity_deg_s, values: [[0, 0, 60], [0, 0, 0]]}\n");
  const fs::path d = Fresh("failed");
  const BatchReport r = RunBatch(s, d, Quiet(2));
  EXPECT_EQ(r.ran, 2);
  EXPECT_EQ(r.failed, 1);
  std::istringstream lines(Read(d / "results.jsonl"));
  std::string first;
  std::getline(lines, first);
  EXPECT_NE(Json::parse(first)["status"].get<std::string>().find("aborted: target too fast"),
            std::string::npos);
  EXPECT_EQ(Json::parse(Read(d / "summary.json"))["by_status"]["aborted"], 1);
}

// A trial that blows up (a contact law 1e6 times too stiff for the 1 ms step, struck at 1 m/s)
// is recorded with its "diverged: …" reason and the batch runs the next trial.
TEST(Batch, RecordsADivergedTrialAndGoesOn) {
  const Sweep sweep = FromText(
      "base: probe_impact.yaml\nmode: emulated\nseed: 2\n"
      "set: [\"duration_s=7\", \"probe.start_s=6.2\", \"probe.speed_m_s=1\"]\n"
      "grid:\n  - {key: contact.stiffness_N_m, values: [1.0e9, 1.0e3]}\n");
  const fs::path dir = Fresh("diverged");
  BatchOptions options;
  options.progress = false;
  RunBatch(sweep, dir, options);
  std::ifstream lines(dir / "results.jsonl");
  std::vector<Json> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(Json::parse(line));
  ASSERT_EQ(rows.size(), 2u);
  const std::string first = rows[0]["status"];
  EXPECT_EQ(first.rfind("diverged: step ", 0), 0u) << first;
  EXPECT_NE(first.find("contact: |force_W| = "), std::string::npos) << first;
  EXPECT_TRUE(test::RanToEnd(rows[1]["status"])) << rows[1]["status"];
  const Json summary = Json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary["by_status"]["diverged"], 1);
  EXPECT_EQ(summary["by_status"].value("ok", 0) + summary["by_status"].value("unfaithful", 0), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zerog
