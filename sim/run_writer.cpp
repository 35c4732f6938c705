#include "sim/run_writer.hpp"

#include <fstream>
#include <stdexcept>

#include "core/number_text.hpp"
#include "sim/file_io.hpp"

namespace zerog {

namespace {
std::FILE* Open(const std::filesystem::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  if (!f) throw std::runtime_error(p.string() + ": cannot open for writing");
  return f;
}
void WriteText(const std::filesystem::path& p, const std::string& text) {
  WriteFileAtomic(p, text);
}

// Every byte written to a stream reached the file: flushed, and no error on the way (a full
// disk sets the stream's error flag on the write that failed; it stays set).
void CheckFlushed(std::FILE* f, const std::filesystem::path& p) {
  if (std::fflush(f) != 0 || std::ferror(f)) ThrowFileError(p, "cannot write (disk full?)");
}
}  // namespace

RunWriter::RunWriter(const std::filesystem::path& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create output folder: " + ec.message());
  csv_ = Open(dir / "timeseries.csv");
  events_ = Open(dir / "events.jsonl");
  contacts_ = Open(dir / "contacts.csv");
  std::fputs("t_s,x_m,y_m,z_m,fx_N,fy_N,fz_N\n", contacts_);
}

RunWriter::~RunWriter() {
  if (csv_) std::fclose(csv_);
  if (events_) std::fclose(events_);
  if (contacts_) std::fclose(contacts_);
}

void RunWriter::WriteSceneEcho(const std::string& yaml) { WriteText(dir_ / "scene.yaml", yaml); }

void RunWriter::WriteHeader(const std::vector<std::string>& columns) {
  // A row's longest text: no allocation while the run writes its rows.
  line_.reserve(columns.size() * (kNumberTextMax + 1));
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fputs(columns[i].c_str(), csv_);
    std::fputc(i + 1 < columns.size() ? ',' : '\n', csv_);
  }
}

void RunWriter::WriteRow(const double* values, std::size_t n) {
  // Each value in the shortest text that reads back as the same double (core/number_text.hpp).
  line_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    AppendNumberText(line_, values[i]);
    line_.push_back(i + 1 < n ? ',' : '\n');
  }
  // Checked as it goes (a full disk stops the run at once, not at its end).
  if (std::fwrite(line_.data(), 1, line_.size(), csv_) != line_.size()) {
    ThrowFileError(dir_ / "timeseries.csv", "cannot write (disk full?)");
  }
}

void RunWriter::WriteContact(double t, const double p[3], const double f[3]) {
  const double v[7] = {t, p[0], p[1], p[2], f[0], f[1], f[2]};
  char line[7 * (kNumberTextMax + 1)];
  char* end = line;
  for (int i = 0; i < 7; ++i) {
    end = NumberText(end, v[i]);
    *end++ = i + 1 < 7 ? ',' : '\n';
  }
  std::fwrite(line, 1, static_cast<std::size_t>(end - line), contacts_);
}

void RunWriter::WriteEvent(const Json& event) {
  const std::string s = event.dump() + "\n";
  std::fwrite(s.data(), 1, s.size(), events_);
  std::fflush(events_);
}

void RunWriter::WriteJson(const std::filesystem::path& path, const Json& j) {
  std::filesystem::create_directories(path.parent_path());
  WriteText(path, j.dump(2) + "\n");
}

void RunWriter::WriteSummary(const Json& summary) {
  CheckFlushed(csv_, dir_ / "timeseries.csv");
  CheckFlushed(contacts_, dir_ / "contacts.csv");
  CheckFlushed(events_, dir_ / "events.jsonl");
  WriteText(dir_ / "summary.json", summary.dump(2) + "\n");
}

}  // namespace zerog
