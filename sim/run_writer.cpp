#include "sim/run_writer.hpp"

#include <fstream>
#include <stdexcept>

namespace zerog {

namespace {
std::FILE* Open(const std::filesystem::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "w");
  if (!f) throw std::runtime_error(p.string() + ": cannot open for writing");
  return f;
}
void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error(p.string() + ": cannot write");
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
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fputs(columns[i].c_str(), csv_);
    std::fputc(i + 1 < columns.size() ? ',' : '\n', csv_);
  }
}

void RunWriter::WriteRow(const double* values, std::size_t n) {
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < n; ++i) {
    const int len = std::snprintf(buf, sizeof(buf), "%.10g", values[i]);
    line_.append(buf, static_cast<std::size_t>(len));
    line_.push_back(i + 1 < n ? ',' : '\n');
  }
  std::fwrite(line_.data(), 1, line_.size(), csv_);
}

void RunWriter::WriteContact(double t, const double p[3], const double f[3]) {
  std::fprintf(contacts_, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, p[0], p[1], p[2], f[0],
               f[1], f[2]);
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
  std::fflush(csv_);
  std::fflush(contacts_);
  WriteText(dir_ / "summary.json", summary.dump(2) + "\n");
}

}  // namespace zerog
