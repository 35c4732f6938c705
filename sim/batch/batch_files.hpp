// The files of a batch folder, shared by the batch engine (sim/batch/batch.cpp) and its results
// (sim/batch/batch_results.cpp): results.jsonl read back line by line, batch.json, atomic writes.
#pragma once

#include <signal.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/run_writer.hpp"
#include "sim/scene/sweep.hpp"

namespace zerog::batch_detail {

// A line of results.jsonl that is not a result of this batch: torn by a kill, garbage, of
// another sweep, or of a trial the sweep does not have.
struct RejectedLine {
  std::size_t line_no{0};  // from 1
  std::string why;
  std::string text;
};
struct ResultsScan {
  std::map<std::int64_t, std::string> done;  // by trial index; a trial run again: the last line
  std::vector<RejectedLine> rejected;
};
// Every line of results.jsonl checked: a complete result row carrying `fingerprint`, and when
// `sweep` is given, of a trial it has (index, seed and parameters as the sweep makes them).
ResultsScan ScanResults(const std::filesystem::path& path, const std::string& fingerprint,
                        const Sweep* sweep);
// The same, for a folder whose results must all be good (finalizing, merging): throws naming
// the first bad line.
std::map<std::int64_t, std::string> ReadResults(const std::filesystem::path& path,
                                                const std::string& fingerprint);
// Appends the rejected lines to results.rejected.jsonl beside `path` (each as a JSON object
// with its line number, reason and text) and rewrites `path` with the accepted lines only.
void SetAside(const std::filesystem::path& path, const ResultsScan& scan);
// batch.json's content for a sweep: its name, files, fingerprint, trial count and axes.
Json BatchInfo(const Sweep& s);
Json ReadJson(const std::filesystem::path& p);
// Writes through a temporary file renamed over `p`: a reader never sees half a file.
void WriteText(const std::filesystem::path& p, const std::string& text);

// SIGINT and SIGTERM while a batch runs (sim/batch/trial_pool.cpp): in its scope they stop
// TrialPool::Run from handing out trials instead of killing the process.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace zerog::batch_detail
