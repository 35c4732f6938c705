// Batches of trials (docs/design.md §9): a worker pool, one independent world per trial, results
// appended to DIR/results.jsonl as each trial ends (one write and an fsync per line, so a killed
// batch loses at most the trials in flight), and DIR/results.csv and DIR/summary.json once all
// are in. A trial that fails or diverges is recorded with its reason; the batch goes on.
//
// Files: DIR/batch.json (the sweep's name, fingerprint and trial count: what --resume and merge
// check), DIR/results.jsonl (at the end sorted by trial index, so an interrupted and resumed
// batch ends byte-identical to an uninterrupted one), DIR/results.csv, DIR/summary.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/outcome.hpp"
#include "sim/run_writer.hpp"
#include "sim/scene/sweep.hpp"

namespace zerog {

// A trial's line of results.jsonl as a typed record: its index, seed and axis values, its
// status, and its summary's figures flattened to dotted keys ("emulated.capture.time_s"; the
// figures are whatever the mode's summary holds, so they stay a JSON object).
struct ResultRow {
  std::int64_t trial{0};
  std::uint64_t seed{0};
  Json params;
  std::string status;  // TrialStatus::Text()
  Json figures;
  std::string sweep;  // the sweep's fingerprint: a line of another sweep is never taken for ours
  // In the process that ran the trial, its outcome as the run returned it (not written).
  std::optional<TrialStatus> ran;

  TrialStatus outcome() const { return ran ? *ran : TrialStatus::FromText(status); }
  // The fidelity verdict (figure fidelity.faithful), where the emulation ran.
  std::optional<bool> faithful() const;
};

template <class A>
void Visit(A& a, ResultRow& r) {
  a.Field("trial", r.trial);
  a.Field("seed", r.seed);
  a.Field("params", r.params);
  a.Field("status", r.status);
  a.Field("figures", r.figures);
  a.Field("sweep", r.sweep);
}

struct BatchOptions {
  int jobs{1};  // trials run at once, each in a process of its own
  bool resume{false};
  bool retry_failed{false};  // on resume, run again the trials recorded as failed
  // Wall-clock limit of one trial's process; past it the trial is killed and recorded as
  // failed with the time (0: none).
  double trial_timeout_s{3600.0};
  int shard_index{0}, shard_count{1};  // --shard k/N: trials with index % N == k
  std::int64_t stop_after{-1};         // stop after this many new trials (tests: an interruption)
  bool progress{true};
};

// What runs one trial and gives its results.jsonl line (default: ResultLine(sweep, trial)); the
// tests give one that crashes or hangs to check the isolation.
using TrialRunner = std::function<std::string(const SweepTrial&)>;

// Runs trials each in a child process, at most `jobs` at once (sim/batch/batch.cpp).
class TrialPool {
 public:
  TrialPool(const Sweep& sweep, int jobs, double timeout_s, TrialRunner runner);
  // Calls on_row with each trial's row as it finishes (a crash or a timeout as a failed row).
  // False when interrupted (SIGINT, SIGTERM): the trials in flight are killed and not reported.
  bool Run(const std::vector<const SweepTrial*>& trials,
           const std::function<void(const ResultRow&)>& on_row);

 private:
  const Sweep& sweep_;
  int jobs_;
  double timeout_s_;
  TrialRunner runner_;
};

struct BatchReport {
  std::int64_t trials{0};   // in this batch (or shard)
  std::int64_t already{0};  // found done on --resume
  std::int64_t ran{0};      // run now
  std::int64_t failed{0};   // of those, not "ok" (aborted, envelope, diverged, failed)
  double wall_s{0.0};
  double trials_per_s{0.0};
  bool interrupted{false};  // by SIGINT or SIGTERM: the finished trials are kept
};

BatchReport RunBatch(const Sweep& sweep, const std::filesystem::path& dir,
                     const BatchOptions& options, TrialRunner runner = nullptr);

// Under mpirun (OpenMPI or a PMI launcher) with several ranks: rank 0 distributes trials one at
// a time and writes the files, the others run trials. Without MPI support built in, or with one
// rank, the same as RunBatch. MPI must be initialised by the caller.
bool LaunchedUnderMpi();
BatchReport RunBatchMpi(const Sweep& sweep, const std::filesystem::path& dir,
                        const BatchOptions& options);
bool MpiBuilt();
void StartMpi(int* argc, char*** argv);
void StopMpi();
int MpiRank();  // 0 without MPI

// Runs one trial of the sweep in this process: its result. Deterministic: no wall time.
ResultRow RunTrialRow(const Sweep& sweep, const SweepTrial& trial);
// The row of a trial that did not give one: its index, seed, parameters and "failed: why".
ResultRow FailedRow(const Sweep& sweep, const SweepTrial& trial, const std::string& why);
// A row as its results.jsonl line, without the trailing newline, and back (throws on a line
// that is not a complete row).
std::string ResultLine(const ResultRow& row);
ResultRow ParseResultLine(const std::string& line);
// One results.jsonl line of a trial: ResultLine(RunTrialRow(sweep, trial)).
std::string ResultLine(const Sweep& sweep, const SweepTrial& trial);

// Rewrites results.jsonl sorted and writes results.csv and summary.json from it.
void FinalizeBatch(const std::filesystem::path& dir);

// Combines the results of shard folders (same sweep fingerprint) into `out`; a trial present
// twice must be identical. Returns the number of trials merged.
std::int64_t MergeBatches(const std::vector<std::filesystem::path>& shards,
                          const std::filesystem::path& out);

}  // namespace zerog
