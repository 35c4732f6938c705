// Golden determinism hash: a fixed emulation-with-contact scene, hashed over its logged state.
// The hash changes whenever behaviour changes; when a change is meant, run this test, read the
// new value from its failure message and replace kGolden in the same commit (say why there).
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>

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

constexpr std::uint64_t kGolden = 3166447089990233665ULL;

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

}  // namespace
}  // namespace zerog
