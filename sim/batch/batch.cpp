#include "sim/batch/batch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/cage_contacts.hpp"

namespace zerog {

namespace fs = std::filesystem;

namespace batch_detail {

// The finished trials in results.jsonl; a torn last line (a kill mid-write) is cut off.
std::map<std::int64_t, std::string> ReadResults(const fs::path& path, bool repair) {
  std::map<std::int64_t, std::string> done;
  std::ifstream in(path, std::ios::binary);
  if (!in) return done;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, good_end = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // no newline: torn
    const std::string line = text.substr(pos, nl - pos);
    try {
      done[ParseResultLine(line).trial] = line;
      good_end = nl + 1;
    } catch (const std::exception&) {
      break;
    }
    pos = nl + 1;
  }
  if (good_end < text.size()) {
    if (!repair)
      throw std::runtime_error(path.string() + ": damaged after byte " + std::to_string(good_end));
    fs::resize_file(path, good_end);
  }
  return done;
}

Json BatchInfo(const Sweep& s) {
  return {{"sweep", s.name},           {"sweep_file", s.path},
          {"base", s.base_path},       {"fingerprint", s.fingerprint},
          {"trials", s.trials.size()}, {"axes", s.axis_keys}};
}

Json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  return Json::parse(in);
}

void WriteText(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

}  // namespace batch_detail

using namespace batch_detail;

namespace {

// One line appended with a single write and made durable before the next trial is recorded.
class ResultsFile {
 public:
  explicit ResultsFile(const fs::path& path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open " + path.string() + " for appending");
  }
  ~ResultsFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  void Append(const std::string& line) {
    std::lock_guard<std::mutex> lock(mu_);
    const std::string text = line + "\n";
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0) throw std::runtime_error("write to results.jsonl failed");
      done += static_cast<std::size_t>(n);
    }
    ::fsync(fd_);
  }

 private:
  int fd_{-1};
  std::mutex mu_;
};

class Progress {
 public:
  Progress(std::int64_t total, bool enabled)
      : total_(total), enabled_(enabled && total > 0), tty_(::isatty(2) == 1) {
    start_ = std::chrono::steady_clock::now();
  }
  void Tick(std::int64_t done) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mu_);
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = t > 0 ? done / t : 0.0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    if (tty_) {
      const int width = 30, filled = static_cast<int>(width * done / total_);
      std::fprintf(stderr, "\r[%s%s] %lld/%lld trials  %.2f trials/s  ETA %.0f s ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   static_cast<long long>(done), static_cast<long long>(total_), rate, eta);
      if (done == total_) std::fprintf(stderr, "\n");
    } else if (done == total_ || t - last_line_s_ >= 10.0 ||
               done * 10 / total_ != (done - 1) * 10 / total_) {
      std::fprintf(stderr, "batch: %lld/%lld trials, %.2f trials/s, ETA %.0f s\n",
                   static_cast<long long>(done), static_cast<long long>(total_), rate, eta);
      last_line_s_ = t;
    }
  }

 private:
  std::int64_t total_;
  bool enabled_, tty_;
  double last_line_s_{0.0};
  std::chrono::steady_clock::time_point start_;
  std::mutex mu_;
};

// FCL builds function-local static tables on first use: one query before the threads start.
void WarmUp() {
  ContactWorld w;
  w.AddSphere(0, 0.1);
  w.AddBox(1, Vec3(0.1, 0.1, 0.1), Vec3(0.15, 0, 0));
  w.AddCylinder(2, 0.05, 0.1, Vec3(0, 0.15, 0));
  w.AddCapsule(3, 0.05, 0.1, Vec3(0, -0.15, 0));
  w.Collide();
  for (int b = 1; b < 4; ++b) w.Distance(0, b);
}

}  // namespace

namespace {
struct Plan {
  std::vector<const SweepTrial*> pending;
  BatchReport rep;
};

// Checks the output folder (resume or fresh), records batch.json, and lists the trials to run.
Plan Prepare(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt) {
  fs::create_directories(dir);
  const fs::path results = dir / "results.jsonl", info_path = dir / "batch.json";
  const Json info = BatchInfo(sweep);
  std::map<std::int64_t, std::string> done;
  if (fs::exists(results) && fs::file_size(results) > 0) {
    if (!opt.resume) {
      throw std::runtime_error(
          dir.string() +
          " already holds results.jsonl: add --resume to go on with it, or choose another --out");
    }
    if (fs::exists(info_path) && ReadJson(info_path)["fingerprint"] != sweep.fingerprint) {
      throw std::runtime_error(dir.string() + " holds results of a different sweep (fingerprint " +
                               ReadJson(info_path)["fingerprint"].get<std::string>() +
                               ", this one " + sweep.fingerprint + ")");
    }
    done = ReadResults(results, true);
  }
  WriteText(info_path, info.dump(2) + "\n");

  std::vector<const SweepTrial*> pending;
  BatchReport rep;
  for (const SweepTrial& t : sweep.trials) {
    if (t.index % opt.shard_count != opt.shard_index) continue;
    ++rep.trials;
    if (done.count(t.index)) {
      ++rep.already;
    } else {
      pending.push_back(&t);
    }
  }
  // Longest first (by the sweep's cost estimate, ties in index order): the short trials fill in
  // at the end, so the jobs finish together instead of one running a long trial alone. Results
  // are recorded by index whatever the order they finish in.
  std::stable_sort(pending.begin(), pending.end(),
                   [](const SweepTrial* a, const SweepTrial* b) { return a->cost > b->cost; });
  if (opt.stop_after >= 0 && static_cast<std::int64_t>(pending.size()) > opt.stop_after) {
    pending.resize(opt.stop_after);
  }
  return {pending, rep};
}
}  // namespace

// The report of the trials just run; with every trial in, the final files.
static BatchReport Finish(BatchReport rep, std::int64_t finished, std::int64_t failed,
                          std::chrono::steady_clock::time_point t0, const fs::path& dir) {
  rep.ran = finished;
  rep.failed = failed;
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.trials_per_s = rep.wall_s > 0 ? rep.ran / rep.wall_s : 0.0;
  if (rep.already + rep.ran == rep.trials) FinalizeBatch(dir);
  return rep;
}

BatchReport RunBatch(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt) {
  Plan plan = Prepare(sweep, dir, opt);
  const std::vector<const SweepTrial*>& pending = plan.pending;
  BatchReport rep = plan.rep;
  WarmUp();
  ResultsFile file(dir / "results.jsonl");
  Progress progress(static_cast<std::int64_t>(pending.size()), opt.progress);
  std::atomic<std::size_t> next{0};
  std::atomic<std::int64_t> finished{0}, failed{0};
  std::mutex error_mu;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      try {
        const ResultRow row = RunTrialRow(sweep, *pending[i]);
        if (!row.outcome().ok()) ++failed;
        file.Append(ResultLine(row));
      } catch (const std::exception& e) {  // the results file itself failed: stop
        std::lock_guard<std::mutex> lock(error_mu);
        error = e.what();
        next = pending.size();
        return;
      }
      progress.Tick(++finished);
    }
  };
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(pending.size())));
  std::vector<std::thread> threads;
  for (int k = 1; k < jobs; ++k) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  return Finish(rep, finished, failed, t0, dir);
}

#ifdef ZEROG_HAVE_MPI
}  // namespace zerog
#include <mpi.h>
namespace zerog {

bool LaunchedUnderMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(v)) return true;
  }
  return false;
}

// Dynamic distribution: rank 0 hands out one trial at a time to whichever rank asks, and is the
// only one to touch the output folder; results arrive in any order and are recorded as they
// come, so the files are those of a thread-pool batch.
BatchReport RunBatchMpi(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) return RunBatch(sweep, dir, opt);
  enum Tag { kReady = 1, kResult = 2, kWork = 3, kStop = 4 };
  // Rank 0 prepares; everyone learns whether that worked before any work is sent.
  Plan plan;
  std::string error;
  if (rank == 0) {
    try {
      plan = Prepare(sweep, dir, opt);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  int ok = error.empty() ? 1 : 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) {
    if (rank == 0) throw std::runtime_error(error);
    return {};
  }
  WarmUp();
  if (rank != 0) {
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
    for (;;) {
      long long index = 0;
      MPI_Status st;
      MPI_Recv(&index, 1, MPI_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      if (st.MPI_TAG == kStop) break;
      const std::string line = ResultLine(sweep, sweep.trials.at(static_cast<std::size_t>(index)));
      MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
    }
    return {};
  }
  BatchReport rep = plan.rep;
  ResultsFile file(dir / "results.jsonl");
  Progress progress(static_cast<std::int64_t>(plan.pending.size()), opt.progress);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next = 0;
  int stopped = 0;
  std::int64_t finished = 0, failed = 0;
  while (stopped < size - 1) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::string line(static_cast<std::size_t>(count), '\0');
    MPI_Recv(line.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kResult) {
      if (!ParseResultLine(line).outcome().ok()) ++failed;
      file.Append(line);
      progress.Tick(++finished);
    }
    if (next < plan.pending.size()) {
      const long long index = plan.pending[next++]->index;
      MPI_Send(&index, 1, MPI_LONG_LONG, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
    } else {
      const long long none = -1;
      MPI_Send(&none, 1, MPI_LONG_LONG, st.MPI_SOURCE, kStop, MPI_COMM_WORLD);
      ++stopped;
    }
  }
  return Finish(rep, finished, failed, t0, dir);
}
bool MpiBuilt() { return true; }
void StartMpi(int* argc, char*** argv) { MPI_Init(argc, argv); }
void StopMpi() { MPI_Finalize(); }
int MpiRank() {
  int rank = 0, init = 0;
  MPI_Initialized(&init);
  if (init) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}
#else
bool MpiBuilt() { return false; }
void StartMpi(int*, char***) {}
void StopMpi() {}
int MpiRank() { return 0; }
bool LaunchedUnderMpi() { return false; }
BatchReport RunBatchMpi(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt) {
  return RunBatch(sweep, dir, opt);
}
#endif

std::int64_t MergeBatches(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) throw std::runtime_error("merge: no shard folders given");
  Json info;
  std::map<std::int64_t, std::string> all;
  for (const fs::path& d : shards) {
    const Json i = ReadJson(d / "batch.json");
    if (info.is_null()) {
      info = i;
    } else if (i["fingerprint"] != info["fingerprint"]) {
      throw std::runtime_error("merge: " + d.string() + " holds a different sweep (fingerprint " +
                               i["fingerprint"].get<std::string>() + ", expected " +
                               info["fingerprint"].get<std::string>() + ")");
    }
    for (const auto& [k, line] : ReadResults(d / "results.jsonl", false)) {
      const auto it = all.find(k);
      if (it != all.end() && it->second != line) {
        throw std::runtime_error("merge: trial " + std::to_string(k) + " differs between shards");
      }
      all[k] = line;
    }
  }
  fs::create_directories(out);
  WriteText(out / "batch.json", info.dump(2) + "\n");
  std::string text;
  for (const auto& [k, line] : all) text += line + "\n";
  WriteText(out / "results.jsonl", text);
  FinalizeBatch(out);
  return static_cast<std::int64_t>(all.size());
}

}  // namespace zerog
