// The files of one run (docs/design.md §7): timeseries.csv, events.jsonl, summary.json, scene.yaml,
// and contacts.csv (every contact point at each log tick: what `zerog render` replays).
#pragma once

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace zerog {

using Json = nlohmann::ordered_json;

class RunWriter {
 public:
  // Creates `dir` (and parents). Throws std::runtime_error when it cannot.
  explicit RunWriter(const std::filesystem::path& dir);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void WriteSceneEcho(const std::string& yaml);
  void WriteHeader(const std::vector<std::string>& columns);
  void WriteRow(const double* values, std::size_t n);
  void WriteEvent(const Json& event);
  // One contact point at log tick t: point and force on the cage, world frame.
  void WriteContact(double t_s, const double point_W[3], const double force_on_cage_W[3]);
  void WriteSummary(const Json& summary);
  const std::filesystem::path& dir() const { return dir_; }
  // A JSON file on its own (creating its folder).
  static void WriteJson(const std::filesystem::path& path, const Json& j);

 private:
  std::filesystem::path dir_;
  std::FILE* csv_{nullptr};
  std::FILE* events_{nullptr};
  std::FILE* contacts_{nullptr};
  std::string line_;
};

}  // namespace zerog
