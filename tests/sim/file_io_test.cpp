// Output files: a run goes into a folder that is new, empty or zerog's, never over a user's
// files; a marked folder is emptied first (no stale emulated/ or ideal/ from an earlier run);
// and a write that fails (a full disk) is an error naming the file, never a torn output that
// looks complete.
#include "sim/file_io.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "core/number_text.hpp"
#include "sim/run.hpp"
#include "sim/run_writer.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("zerog_file_io_" + name);
  fs::remove_all(d);
  return d;
}

TEST(OutputFolder, NewEmptyOrOursNeverAUsers) {
  const fs::path d = Fresh("folder");
  PrepareOutputFolder(d, false);  // new
  EXPECT_TRUE(fs::exists(d / ".zerog"));
  fs::create_directories(d / "ideal");
  std::ofstream(d / "ideal" / "summary.json") << "{}";  // left by an earlier --mode both run
  PrepareOutputFolder(d, false);                        // ours: emptied
  EXPECT_FALSE(fs::exists(d / "ideal"));
  EXPECT_TRUE(fs::exists(d / ".zerog"));

  const fs::path user = Fresh("user");
  fs::create_directories(user);
  std::ofstream(user / "notes.txt") << "mine";
  try {
    PrepareOutputFolder(user, false);
    ADD_FAILURE() << "wrote into a folder of the user's";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds files that are not a zerog output"),
              std::string::npos);
  }
  PrepareOutputFolder(user, true);  // --force: written into, nothing of the user's removed
  EXPECT_TRUE(fs::exists(user / "notes.txt"));
}

// A full disk, made with a file-size limit (RLIMIT_FSIZE: no mount or privilege needed): the
// write that fails is reported with its file, and no summary.json claims a complete run.
TEST(OutputFolder, AFullDiskIsAnErrorAndLeavesNoSummary) {
  const fs::path d = Fresh("full");
  const SceneSpec scene = LoadScene(test::ScenePath("hover.yaml"), {"duration_s=3"});
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);                // then a write past the limit fails with EFBIG
    const rlimit limit{64 * 1024, 64 * 1024};  // a 3 s hover writes about 230 kB
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      RunScene(scene, RunMode::kEmulated, d);
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      ::_exit(what.find("timeseries.csv: cannot write") != std::string::npos ? 0 : 2);
    }
    ::_exit(1);  // no error: the run claimed success
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: no error; 2: an error not naming the file";
  EXPECT_FALSE(fs::exists(d / "summary.json"));
}

TEST(OutputFolder, AtomicWritesLeaveTheOldFileOrTheNew) {
  const fs::path d = Fresh("atomic");
  fs::create_directories(d);
  WriteFileAtomic(d / "a.json", "old\n");
  WriteFileAtomic(d / "a.json", "new\n");
  std::ifstream in(d / "a.json");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "new");
  EXPECT_FALSE(fs::exists(d / "a.json.tmp"));
  EXPECT_THROW(WriteFileAtomic(d / "no_such_folder" / "b.json", "x"), std::runtime_error);
}

// The numbers of timeseries.csv and contacts.csv (and of the JSON files) read back as the doubles
// written, bit for bit (strtod, as the plots' numpy and the replay read them), in the shortest
// form that does: no longer than %.17g, and as short as %.10g wherever that already round-trips.
// Random bit patterns cover every exponent, subnormals included; the specials read back as
// themselves.
TEST(OutputNumbers, TimeseriesAndContactsRoundTripExactlyInTheShortestForm) {
  const fs::path d = Fresh("numbers");
  std::mt19937_64 bits(17);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {
      0.0,  -0.0, 0.1,   1.0 / 3.0,   1e-300, 5e-324, 1.7976931348623157e308,
      -2.5, 1e22, 0.001, 123456789.0, inf,    -inf,   std::nan("")};
  while (values.size() < 7000) {
    const double v = std::bit_cast<double>(bits());
    if (std::isfinite(v)) values.push_back(v);
  }
  constexpr std::size_t kColumns = 7;  // contacts.csv's seven
  {
    RunWriter w(d);
    std::vector<std::string> names;
    for (std::size_t c = 0; c < kColumns; ++c) names.push_back("c" + std::to_string(c));
    w.WriteHeader(names);
    for (std::size_t i = 0; i + kColumns <= values.size(); i += kColumns) {
      w.WriteRow(&values[i], kColumns);
      w.WriteContact(values[i], &values[i + 1], &values[i + 4]);
    }
    w.WriteSummary(Json::object());
  }
  for (const char* file : {"timeseries.csv", "contacts.csv"}) {
    std::ifstream in(d / file);
    std::string line;
    std::getline(in, line);  // header
    std::size_t i = 0;
    while (std::getline(in, line)) {
      std::stringstream cells(line);
      std::string cell;
      while (std::getline(cells, cell, ',')) {
        ASSERT_LT(i, values.size());
        const double want = values[i++];
        const double got = std::strtod(cell.c_str(), nullptr);
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got)) << file << ": " << cell;
          continue;
        }
        EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want))
            << file << ": " << cell << " for " << want;
        char g17[40], g10[40];
        std::snprintf(g17, sizeof g17, "%.17g", want);
        std::snprintf(g10, sizeof g10, "%.10g", want);
        EXPECT_LE(cell.size(), std::strlen(g17)) << cell;
        if (std::strtod(g10, nullptr) == want) {
          EXPECT_LE(cell.size(), std::strlen(g10)) << cell;
        }
      }
    }
    EXPECT_EQ(i, values.size() / kColumns * kColumns) << file;
  }
  EXPECT_EQ(NumberText(0.1), "0.1");
  EXPECT_EQ(NumberText(-2.5e-7), "-2.5e-07");
  // summary.json and events.jsonl: nlohmann's dump already writes a double's shortest
  // round-trip text; the finite values read back bit for bit (NaN and infinities are null).
  Json finite = Json::array();
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  const Json back = Json::parse(finite.dump(2));
  ASSERT_EQ(back.size(), finite.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back[k].get<double>()),
              std::bit_cast<std::uint64_t>(finite[k].get<double>()))
        << finite[k].dump();
  }
  EXPECT_EQ(Json(0.1).dump(), "0.1");
  fs::remove_all(d);
}

}  // namespace
}  // namespace zerog
