// The files of a batch folder, shared by the batch engine (sim/batch/batch.cpp) and its results
// (sim/batch/batch_results.cpp): results.jsonl read back line by line, batch.json, atomic writes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "sim/run_writer.hpp"
#include "sim/scene/sweep.hpp"

namespace zerog::batch_detail {

// The complete lines of results.jsonl by trial index; a damaged tail (a line cut by a kill) is
// cut off when `repair`, an error otherwise.
std::map<std::int64_t, std::string> ReadResults(const std::filesystem::path& path, bool repair);
// batch.json's content for a sweep: its name, files, fingerprint, trial count and axes.
Json BatchInfo(const Sweep& s);
Json ReadJson(const std::filesystem::path& p);
// Writes through a temporary file renamed over `p`: a reader never sees half a file.
void WriteText(const std::filesystem::path& p, const std::string& text);

}  // namespace zerog::batch_detail
