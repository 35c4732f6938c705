#include "sim/cage_shadow.hpp"

namespace zerog {

CageShadow::CageShadow(std::size_t steps) { samples_.reserve(steps); }

void CageShadow::Push(const CageShadowSample& s) {
  if (open_ && samples_.size() < samples_.capacity()) samples_.push_back(s);
}

void CageShadow::Close(bool touched) {
  if (!open_) return;
  open_ = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    touched_ = touched && !samples_.empty();
  }
  closed_cv_.notify_all();
}

std::span<const CageShadowSample> CageShadow::Wait() const {
  std::unique_lock<std::mutex> lock(mutex_);
  closed_cv_.wait(lock, [this] { return closed_; });
  if (!touched_) return {};
  return {samples_.data(), samples_.size()};
}

}  // namespace zerog
