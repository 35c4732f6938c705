#include "sim/batch/batch.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "sim/batch/batch_files.hpp"
#include "sim/cage_contacts.hpp"
#include "sim/file_io.hpp"

namespace zerog {

namespace fs = std::filesystem;

namespace batch_detail {

ResultsScan ScanResults(const fs::path& path, const std::string& fingerprint, const Sweep* sweep) {
  ResultsScan scan;
  std::ifstream in(path, std::ios::binary);
  if (!in) return scan;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const bool torn = nl == std::string::npos;  // no newline: cut by a kill mid-write
    const std::string line = text.substr(pos, torn ? std::string::npos : nl - pos);
    pos = torn ? text.size() : nl + 1;
    auto reject = [&](const std::string& why) { scan.rejected.push_back({line_no, why, line}); };
    if (torn) {
      reject("torn: the last line has no newline (a kill mid-write)");
      continue;
    }
    ResultRow row;
    try {
      row = ParseResultLine(line);
    } catch (const std::exception&) {
      reject("not a result line");
      continue;
    }
    if (row.sweep != fingerprint) {
      reject("of another sweep (fingerprint '" + row.sweep + "', this one " + fingerprint + ")");
      continue;
    }
    if (sweep) {
      if (row.trial < 0 || row.trial >= static_cast<std::int64_t>(sweep->trials.size())) {
        reject("trial " + std::to_string(row.trial) + " is not in this sweep (" +
               std::to_string(sweep->trials.size()) + " trials)");
        continue;
      }
      const SweepTrial& t = sweep->trials[static_cast<std::size_t>(row.trial)];
      if (row.seed != t.seed || row.params != t.ParamsJson()) {
        reject("trial " + std::to_string(row.trial) +
               "'s seed or parameters are not the sweep's for that trial");
        continue;
      }
    }
    scan.done[row.trial] = line;
  }
  return scan;
}

std::map<std::int64_t, std::string> ReadResults(const fs::path& path,
                                                const std::string& fingerprint) {
  ResultsScan scan = ScanResults(path, fingerprint, nullptr);
  if (!scan.rejected.empty()) {
    const RejectedLine& r = scan.rejected.front();
    throw std::runtime_error(path.string() + ":" + std::to_string(r.line_no) + ": " + r.why);
  }
  return std::move(scan.done);
}

void SetAside(const fs::path& path, const ResultsScan& scan) {
  if (scan.rejected.empty()) return;
  const fs::path aside = path.parent_path() / "results.rejected.jsonl";
  std::string text;
  for (const RejectedLine& r : scan.rejected) {
    text += Json{{"line", r.line_no}, {"why", r.why}, {"text", r.text}}.dump(
                -1, ' ', false, Json::error_handler_t::replace) +
            "\n";
  }
  {
    std::ofstream out(aside, std::ios::binary | std::ios::app);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + aside.string());
  }
  std::string kept;
  for (const auto& [k, line] : scan.done) kept += line + "\n";
  WriteText(path, kept);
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

void WriteText(const fs::path& p, const std::string& text) { WriteFileAtomic(p, text); }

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
    if (!WriteFully(fd_, line + "\n")) {
      ThrowFileError("results.jsonl", "cannot append a trial's line");
    }
    if (::fsync(fd_) != 0) ThrowFileError("results.jsonl", "cannot make a trial's line durable");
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

}  // namespace

namespace {

// An exclusive lock on a batch folder for as long as a batch writes into it (flock on
// DIR/.lock: released by the kernel when the process ends, however it ends).
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path p = dir / ".lock";
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error("cannot open " + p.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error(dir.string() +
                               " is in use by another batch (it holds the lock on .lock): wait for "
                               "it to end, or choose another --out");
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(FolderLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  FolderLock& operator=(FolderLock&& o) noexcept {
    std::swap(fd_, o.fd_);
    return *this;
  }

 private:
  int fd_{-1};
};

struct Plan {
  std::vector<const SweepTrial*> pending;
  BatchReport rep;
  std::optional<FolderLock> lock;
};

bool OutcomeFailed(const std::string& line) {
  return ParseResultLine(line).outcome().outcome == Outcome::kFailed;
}

// Checks the output folder (new, empty, or a batch's; resume or fresh), takes its lock, sets
// aside every line of results.jsonl that is not a result of this sweep, records batch.json,
// and lists the trials to run.
Plan Prepare(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt) {
  const fs::path results = dir / "results.jsonl", info_path = dir / "batch.json";
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw std::runtime_error(dir.string() + " is not a folder");
  }
  if (fs::exists(dir) && !fs::is_empty(dir) && !fs::exists(info_path) && !fs::exists(results)) {
    throw std::runtime_error(dir.string() +
                             " holds files that are not a batch's: choose a new or empty --out");
  }
  fs::create_directories(dir);
  Plan plan;
  plan.lock.emplace(dir);
  std::map<std::int64_t, std::string> done;
  if (fs::exists(results) && fs::file_size(results) > 0) {
    if (!opt.resume) {
      throw std::runtime_error(
          dir.string() +
          " already holds results.jsonl: add --resume to go on with it, or choose another --out");
    }
    if (fs::exists(info_path) &&
        ReadJson(info_path).value("fingerprint", "") != sweep.fingerprint) {
      throw std::runtime_error(dir.string() + " holds results of a different sweep (fingerprint " +
                               ReadJson(info_path).value("fingerprint", "?") + ", this one " +
                               sweep.fingerprint + ")");
    }
    ResultsScan scan = ScanResults(results, sweep.fingerprint, &sweep);
    if (!scan.rejected.empty()) {
      std::fprintf(stderr,
                   "zerog: batch: %zu line(s) of %s are not results of this sweep; set "
                   "aside in results.rejected.jsonl:\n",
                   scan.rejected.size(), results.string().c_str());
      for (const RejectedLine& r : scan.rejected)
        std::fprintf(stderr, "  line %zu: %s\n", r.line_no, r.why.c_str());
      SetAside(results, scan);
    }
    done = std::move(scan.done);
    if (opt.retry_failed)
      std::erase_if(done, [](const auto& kv) { return OutcomeFailed(kv.second); });
  }
  WriteText(info_path, BatchInfo(sweep).dump(2) + "\n");

  for (const SweepTrial& t : sweep.trials) {
    if (t.index % opt.shard_count != opt.shard_index) continue;
    ++plan.rep.trials;
    if (done.count(t.index)) {
      ++plan.rep.already;
    } else {
      plan.pending.push_back(&t);
    }
  }
  // Longest first (by the sweep's cost estimate, ties in index order): the short trials fill in
  // at the end, so the jobs finish together instead of one running a long trial alone. Results
  // are recorded by index whatever the order they finish in.
  std::stable_sort(plan.pending.begin(), plan.pending.end(),
                   [](const SweepTrial* a, const SweepTrial* b) { return a->cost > b->cost; });
  if (opt.stop_after >= 0 && static_cast<std::int64_t>(plan.pending.size()) > opt.stop_after) {
    plan.pending.resize(opt.stop_after);
  }
  return plan;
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

BatchReport RunBatch(const Sweep& sweep, const fs::path& dir, const BatchOptions& opt,
                     TrialRunner runner) {
  InterruptScope interrupts;
  Plan plan = Prepare(sweep, dir, opt);
  BatchReport rep = plan.rep;
  WarmUpContactQueries();  // in the parent, so each child starts with FCL's tables built
  ResultsFile file(dir / "results.jsonl");
  Progress progress(static_cast<std::int64_t>(plan.pending.size()), opt.progress);
  std::int64_t finished = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  TrialPool pool(sweep, opt.jobs, opt.trial_timeout_s, std::move(runner));
  const bool complete = pool.Run(plan.pending, [&](const ResultRow& row) {
    if (!row.outcome().ok()) ++failed;
    file.Append(ResultLine(row));
    progress.Tick(++finished);
  });
  rep = Finish(rep, finished, failed, t0, dir);
  rep.interrupted = !complete;
  return rep;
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
  WarmUpContactQueries();
  if (rank != 0) {
    TrialPool pool(sweep, 1, opt.trial_timeout_s, nullptr);
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kReady, MPI_COMM_WORLD);
    for (;;) {
      long long index = 0;
      MPI_Status st;
      MPI_Recv(&index, 1, MPI_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      if (st.MPI_TAG == kStop) break;
      std::string line;
      pool.Run({&sweep.trials.at(static_cast<std::size_t>(index))},
               [&](const ResultRow& row) { line = ResultLine(row); });
      MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
    }
    return {};
  }
  BatchReport rep = plan.rep;
  ResultsFile file(dir / "results.jsonl");
  Progress progress(static_cast<std::int64_t>(plan.pending.size()), opt.progress);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next = 0;
  int stopped = 0, lost = 0;
  std::int64_t finished = 0, failed = 0;
  // A rank holding a trial must answer within the trial timeout (its own pool kills a trial
  // past it) and a grace: one that does not (stopped, wedged, cut off) is given up on, its
  // trial recorded as failed, and the batch goes on with the others.
  using Clock = std::chrono::steady_clock;
  std::map<int, std::pair<const SweepTrial*, Clock::time_point>> holding;
  const double answer_s = opt.trial_timeout_s > 0 ? opt.trial_timeout_s + 60.0 : 0.0;
  while (stopped + lost < size - 1) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      const auto now = Clock::now();
      for (auto it = holding.begin(); answer_s > 0 && it != holding.end();) {
        if (std::chrono::duration<double>(now - it->second.second).count() <= answer_s) {
          ++it;
          continue;
        }
        const ResultRow row =
            FailedRow(sweep, *it->second.first,
                      "MPI rank " + std::to_string(it->first) +
                          " gave no result within the trial timeout "
                          "and 60 s (stopped or lost); the batch went on without it");
        ++failed;
        file.Append(ResultLine(row));
        progress.Tick(++finished);
        ++lost;
        it = holding.erase(it);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    int count = 0;
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::string line(static_cast<std::size_t>(count), '\0');
    MPI_Recv(line.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kResult) {
      if (!holding.erase(st.MPI_SOURCE)) continue;  // a rank given up on answered late: ignored
      if (!ParseResultLine(line).outcome().ok()) ++failed;
      file.Append(line);
      progress.Tick(++finished);
    }
    if (next < plan.pending.size()) {
      const SweepTrial* t = plan.pending[next++];
      const long long index = t->index;
      holding[st.MPI_SOURCE] = {t, Clock::now()};
      MPI_Send(&index, 1, MPI_LONG_LONG, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
    } else {
      const long long none = -1;
      MPI_Send(&none, 1, MPI_LONG_LONG, st.MPI_SOURCE, kStop, MPI_COMM_WORLD);
      ++stopped;
    }
  }
  rep = Finish(rep, finished, failed, t0, dir);
  if (lost > 0) {
    // MPI_Finalize would wait for the lost ranks for ever: the files are complete, end the job.
    std::fprintf(stderr,
                 "zerog: batch: %d MPI rank(s) stopped answering; their trials are recorded as "
                 "failed and the batch's files are complete; ending the MPI job\n",
                 lost);
    MPI_Abort(MPI_COMM_WORLD, 4);
  }
  return rep;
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
    for (const auto& [k, line] : ReadResults(d / "results.jsonl", i.value("fingerprint", ""))) {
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
