#include "sim/recorder.hpp"

#include <stdexcept>

namespace zerog {

void Recorder::Write(std::size_t n) {
  if (n != names_.size()) {
    throw std::logic_error("recorder: a row of " + std::to_string(n) +
                           " columns under a header of " + std::to_string(names_.size()));
  }
  if (!header_written_) {
    writer_->WriteHeader(names_);
    header_written_ = true;
  }
  writer_->WriteRow(row_.data(), n);
}

}  // namespace zerog
