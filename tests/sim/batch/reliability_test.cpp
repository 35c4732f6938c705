// What a batch promises whatever its trials do (docs/reliability.md): a trial that crashes or
// hangs is a failed row and the batch goes on; resume does not rerun it unless asked; two
// batches never share a folder; lines of another sweep, torn or garbage lines are set aside,
// never a silent truncation; an interrupted batch keeps what is finished.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "sim/batch/batch.hpp"

namespace zerog {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path Fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("zerog_reliability_" + name);
  fs::remove_all(d);
  return d;
}
std::vector<std::string> Lines(const fs::path& p) {
  std::istringstream in(Read(p));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Four short hover trials (0.2 to 0.5 s): cheap enough to run several batches of.
Sweep Cheap() {
  return LoadSweepFromString(
      "base: hover.yaml\nmode: emulated\ngrid:\n  - {key: duration_s, values: [0.2, 0.3, 0.4, "
      "0.5]}\n",
      std::string(ZEROG_SOURCE_DIR) + "/scenes/inline_sweep.yaml");
}

BatchOptions Quiet(int jobs) {
  BatchOptions o;
  o.jobs = jobs;
  o.progress = false;
  return o;
}

// Trial 1 aborts (as FCL's assertions do), trial 2 never returns; the others run as usual.
TrialRunner Poisoned(const Sweep& s) {
  return [&s](const SweepTrial& t) -> std::string {
    if (t.index == 1) std::abort();
    if (t.index == 2) std::this_thread::sleep_for(std::chrono::hours(1));
    return ResultLine(s, t);
  };
}

TEST(BatchReliability, APoisonTrialIsRecordedAndTheBatchCompletesAndResumes) {
  const Sweep s = Cheap();
  const fs::path clean = Fresh("clean"), d = Fresh("poison");
  RunBatch(s, clean, Quiet(2));
  BatchOptions o = Quiet(2);
  o.trial_timeout_s = 3.0;  // trial 2 hangs: killed after 3 s (a real trial here takes < 1 s)
  const BatchReport r = RunBatch(s, d, o, Poisoned(s));
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(r.failed, 2);
  ASSERT_TRUE(fs::exists(d / "summary.json"));  // the batch finished
  const std::vector<std::string> lines = Lines(d / "results.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  const ResultRow crashed = ParseResultLine(lines[1]), hung = ParseResultLine(lines[2]);
  EXPECT_EQ(crashed.status.rfind("failed: the trial's process died on signal 6 (SIGABRT", 0), 0u)
      << crashed.status;
  EXPECT_EQ(hung.status.rfind("failed: timed out: killed after 3 s", 0), 0u) << hung.status;
  EXPECT_EQ(lines[0], Lines(clean / "results.jsonl")[0]);  // the others are untouched
  EXPECT_EQ(lines[3], Lines(clean / "results.jsonl")[3]);

  // Resume: the failed trials are results, not rerun (the poison would fire again) ...
  BatchOptions again = Quiet(2);
  again.resume = true;
  EXPECT_EQ(RunBatch(s, d, again, Poisoned(s)).ran, 0);
  // ... unless asked; then, with the poison gone, the batch is the clean one.
  again.retry_failed = true;
  EXPECT_EQ(RunBatch(s, d, again).ran, 2);
  EXPECT_EQ(Read(d / "results.jsonl"), Read(clean / "results.jsonl"));
  EXPECT_EQ(Read(d / "summary.json"), Read(clean / "summary.json"));
}

TEST(BatchReliability, TwoBatchesNeverShareAFolder) {
  const Sweep s = Cheap();
  const fs::path d = Fresh("race");
  const pid_t first = ::fork();
  ASSERT_GE(first, 0);
  if (first == 0) {  // the first batch, slowed down so that the second starts while it runs
    const TrialRunner slow = [&s](const SweepTrial& t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      return ResultLine(s, t);
    };
    try {
      RunBatch(s, d, Quiet(1), slow);
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  for (int i = 0; i < 200 && !fs::exists(d / "batch.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(d / "batch.json"));
  BatchOptions o = Quiet(1);
  o.resume = true;  // even a resume must wait for the folder
  try {
    RunBatch(s, d, o);
    ADD_FAILURE() << "the second batch ran into a folder in use";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another batch"), std::string::npos) << e.what();
  }
  int status = 0;
  ::waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Lines(d / "results.jsonl").size(), 4u);  // the first batch's, complete and alone
  // Once the first has ended the folder is free again.
  EXPECT_EQ(RunBatch(s, d, o).ran, 0);
}

TEST(BatchReliability, ForeignTornAndGarbageLinesAreSetAsideNotTruncated) {
  const Sweep s = Cheap();
  const fs::path whole = Fresh("whole"), d = Fresh("damaged");
  RunBatch(s, whole, Quiet(1));
  BatchOptions cut = Quiet(1);
  cut.stop_after = 3;
  RunBatch(s, d, cut);
  std::vector<std::string> lines = Lines(d / "results.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  ResultRow foreign = ParseResultLine(lines[0]), beyond = ParseResultLine(lines[0]);
  foreign.sweep = "0123456789abcdef";  // a line of another sweep with the same index
  foreign.status = "ok";
  beyond.trial = 99;  // a trial this sweep does not have
  {
    std::ofstream out(d / "results.jsonl", std::ios::trunc);
    out << lines[0] << "\n"
        << "this is not a result\n"  // garbage in the middle: the lines after it are kept
        << lines[1] << "\n"
        << ResultLine(foreign) << "\n"
        << lines[2] << "\n"
        << ResultLine(beyond) << "\n"
        << "{\"trial\": 3, \"seed\": 1";  // torn by a kill mid-write
  }
  BatchOptions resume = Quiet(1);
  resume.resume = true;
  const BatchReport r = RunBatch(s, d, resume);
  EXPECT_EQ(r.already, 3);  // every finished trial kept
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(Read(d / "results.jsonl"), Read(whole / "results.jsonl"));
  const std::vector<std::string> aside = Lines(d / "results.rejected.jsonl");
  ASSERT_EQ(aside.size(), 4u);
  const std::vector<std::pair<int, std::string>> expected = {{2, "not a result line"},
                                                             {4, "of another sweep"},
                                                             {6, "trial 99 is not in this sweep"},
                                                             {7, "torn"}};
  for (std::size_t i = 0; i < aside.size(); ++i) {
    const Json j = Json::parse(aside[i]);
    EXPECT_EQ(j["line"], expected[i].first);
    EXPECT_EQ(j["why"].get<std::string>().rfind(expected[i].second, 0), 0u) << j["why"];
  }
  // Without batch.json the lines' own fingerprints still tell ours from a foreign file's.
  const fs::path other = Fresh("adopt");
  fs::create_directories(other);
  {
    std::ofstream out(other / "results.jsonl");
    out << ResultLine(foreign) << "\n";
  }
  EXPECT_EQ(RunBatch(s, other, resume).ran, 4);
  EXPECT_EQ(Lines(other / "results.rejected.jsonl").size(), 1u);
}

TEST(BatchReliability, AnInterruptedBatchKeepsWhatIsFinished) {
  const Sweep s = Cheap();
  const fs::path d = Fresh("interrupted");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const TrialRunner slow = [&s](const SweepTrial& t) {
      if (t.index < 3) std::this_thread::sleep_for(std::chrono::seconds(30));
      return ResultLine(s, t);
    };
    const BatchReport r = RunBatch(s, d, Quiet(1), slow);  // trial 3 (the longest) runs first
    ::_exit(r.interrupted ? 7 : 0);
  }
  for (int i = 0; i < 500 && Lines(d / "results.jsonl").empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(child, SIGINT);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  EXPECT_EQ(Lines(d / "results.jsonl").size(), 1u);  // the finished one, not the one killed
  EXPECT_FALSE(fs::exists(d / "summary.json"));
  BatchOptions resume = Quiet(2);
  resume.resume = true;
  EXPECT_EQ(RunBatch(s, d, resume).ran, 3);
}

// A batch killed with SIGKILL takes its trial processes with it: no orphan goes on holding the
// folder's lock (a resume would be refused as "in use") or the cores.
TEST(BatchReliability, AKilledBatchLeavesNoOrphanTrials) {
  const Sweep s = Cheap();
  const fs::path d = Fresh("killed");
  const pid_t batch = ::fork();
  ASSERT_GE(batch, 0);
  if (batch == 0) {
    const TrialRunner slow = [&s](const SweepTrial& t) {
      std::this_thread::sleep_for(std::chrono::seconds(60));
      return ResultLine(s, t);
    };
    RunBatch(s, d, Quiet(2), slow);
    ::_exit(0);
  }
  for (int i = 0; i < 200 && !fs::exists(d / "batch.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // its two trials started
  ::kill(batch, SIGKILL);
  ::waitpid(batch, nullptr, 0);
  BatchOptions resume = Quiet(2);
  resume.resume = true;
  // The kernel kills the orphans at once; retries for up to 10 s cover the time they take to
  // exit (an AddressSanitizer process unmaps its shadow memory before its files are closed,
  // which can take a second on a loaded machine); without the fix they hold it for 60 s.
  BatchReport r;
  bool ran = false;
  std::string why;
  for (int i = 0; i < 200 && !ran; ++i) {
    try {
      r = RunBatch(s, d, resume);
      ran = true;
    } catch (const std::runtime_error& e) {
      why = e.what();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ASSERT_TRUE(ran) << "no resume after the batch was killed: " << why;
  EXPECT_EQ(r.ran, 4);
}

}  // namespace
}  // namespace zerog
