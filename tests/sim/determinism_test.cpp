// Golden determinism hash: a fixed emulation-with-contact scene, hashed over its logged state.
// The hash changes whenever behaviour changes; when a change is meant, run this test, read the
// new value from its failure message and replace kGolden in the same commit (say why there).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/batch/batch.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

std::uint64_t Fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr std::uint64_t kGolden = 10093849193889166270ULL;

TEST(Determinism, GoldenHashOfAnEmulatedImpact) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_golden";
  std::filesystem::remove_all(dir);
  RunScene(LoadScene(test::ScenePath("probe_impact.yaml")), RunMode::kEmulated, dir);
  const std::uint64_t h = Fnv1a(Read(dir / "events.jsonl"), Fnv1a(Read(dir / "timeseries.csv")));
  EXPECT_EQ(h, kGolden) << "new hash: " << h;
  // And a second run in the same process gives the same bytes.
  const auto dir2 = dir / "again";
  RunScene(LoadScene(test::ScenePath("probe_impact.yaml")), RunMode::kEmulated, dir2);
  EXPECT_EQ(Read(dir / "timeseries.csv"), Read(dir2 / "timeseries.csv"));
  std::filesystem::remove_all(dir);
}

// The same for a whole capture (approach, grasp, hold, detumble) of the tumbling target, and the
// same figures again when that trial runs inside a two-job batch.
constexpr std::uint64_t kGoldenCapture = 4347928450279793758ULL;

TEST(Determinism, GoldenHashOfAnEmulatedCaptureAndTheSameInABatch) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_golden_capture";
  std::filesystem::remove_all(dir);
  const SceneSpec scene = LoadScene(test::ScenePath("capture_tumble.yaml"));
  const RunResult alone = RunScene(scene, RunMode::kEmulated, dir);
  const std::uint64_t h = Fnv1a(Read(dir / "events.jsonl"), Fnv1a(Read(dir / "timeseries.csv")));
  EXPECT_EQ(h, kGoldenCapture) << "new hash: " << h;
  const Sweep sweep =
      LoadSweepFromString("base: capture_tumble.yaml\nmode: emulated\nseed: 5\nrepeats: 2\n",
                          std::string(ZEROG_SOURCE_DIR) + "/scenes/golden_sweep.yaml");
  BatchOptions two;
  two.jobs = 2;
  two.progress = false;
  const auto bdir = dir / "batch";
  RunBatch(sweep, bdir, two);
  // Trial 0 of the batch is the scene with its derived seed: run it alone with that seed.
  SceneSpec seeded = scene;
  seeded.seed = TrialSeed(5, 0);
  const RunResult single = RunScene(seeded, RunMode::kEmulated, std::nullopt);
  std::ifstream lines(bdir / "results.jsonl");
  std::string first;
  std::getline(lines, first);
  const Json row = Json::parse(first);
  EXPECT_EQ(row["figures"]["capture.time_s"], single.summary["capture"]["time_s"]);
  EXPECT_EQ(row["figures"]["capture.final_speed_m_s"],
            single.summary["capture"]["final_speed_m_s"]);
  EXPECT_EQ(row["figures"]["contact.impulse_Ns"], single.summary["contact"]["impulse_Ns"]);
  EXPECT_TRUE(test::RanToEnd(alone.status)) << alone.status;
  std::filesystem::remove_all(dir);
}

// `--mode both` with the ideal reference on a second thread writes what it writes on one thread:
// every file of both trials byte for byte, and the same summary but for its wall time.
TEST(Determinism, BothModesOnTwoThreadsWriteWhatOneThreadWrites) {
  const auto dir = std::filesystem::temp_directory_path() / "zerog_both_threads";
  std::filesystem::remove_all(dir);
  const SceneSpec scene = LoadScene(test::ScenePath("capture_tumble.yaml"), {"duration_s=14"});
  const RunResult one = RunScene(scene, RunMode::kBoth, dir / "one", false);
  const RunResult two = RunScene(scene, RunMode::kBoth, dir / "two", true);
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "one")) {
    if (!e.is_regular_file() || e.path().filename() == "summary.json") continue;
    const auto rel = std::filesystem::relative(e.path(), dir / "one");
    EXPECT_EQ(Read(e.path()), Read(dir / "two" / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 6);  // each trial's time series, events and summary at least
  Json a = one.summary, b = two.summary;
  for (Json* j : {&a, &b}) {
    j->erase("wall_time_s");
    (*j)["emulated"].erase("wall_time_s");
    (*j)["ideal"].erase("wall_time_s");
  }
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(one.status, two.status);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace zerog
