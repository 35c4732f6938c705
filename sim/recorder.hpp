// The recorder of a trial's timeseries.csv and contacts.csv (docs/outputs.md). A trial declares
// its columns once, in the one function that fills a row: Row(fill) calls fill(col) and
// col(name, value) both names the column (on the first row, which becomes the header) and
// stores its value. Replay (sim/render/frame_source.cpp) and plots (sim/plots/zerog_plot.py)
// read the columns back by these names. Without a writer nothing is recorded.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sim/run_writer.hpp"

namespace zerog {

class Recorder {
 public:
  explicit Recorder(RunWriter* writer) : writer_(writer) {}

  bool active() const { return writer_ != nullptr; }

  // One row: fill(col) with col(const char* name, double value), in the same order every row.
  template <class F>
  void Row(F&& fill);
  // The contact points of this instant: point and force on the cage, world frame.
  void Contact(double t_s, const double* point_W, const double* force_W) {
    if (writer_) writer_->WriteContact(t_s, point_W, force_W);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  void Write(std::size_t n);

  RunWriter* writer_;
  std::vector<std::string> names_;
  std::vector<double> row_;
  bool header_written_{false};
};

template <class F>
void Recorder::Row(F&& fill) {
  if (!writer_) return;
  std::size_t n = 0;
  auto col = [&](const char* name, double value) {
    if (names_.size() <= n) names_.emplace_back(name);
    // A row with a column the header does not have (or without one it has) would shift every
    // later column under the wrong name: the order is part of the output contract.
    else if (names_[n] != name)
      throw std::logic_error(std::string("recorder: column ") + name + " where the header has " +
                             names_[n]);
    if (row_.size() <= n) row_.push_back(0.0);
    row_[n++] = value;
  };
  fill(col);
  Write(n);
}

}  // namespace zerog
