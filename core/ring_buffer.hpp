// A first-in first-out queue on one block of storage: push at the back, pop at the front,
// index from the front. It allocates only when it must grow (to twice its capacity), so a queue
// whose length is bounded, reserved for that bound, never allocates in a loop; std::deque
// allocates and frees a block every few elements as the queue moves along.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace zerog {

template <class T>
class RingBuffer {
 public:
  void reserve(std::size_t n) {
    if (n > slots_.size()) Grow(n);
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // The i-th element from the front.
  T& operator[](std::size_t i) { return slots_[Slot(i)]; }
  const T& operator[](std::size_t i) const { return slots_[Slot(i)]; }
  T& front() { return slots_[head_]; }
  const T& front() const { return slots_[head_]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }
  void push_back(const T& x) {
    if (size_ == slots_.size()) Grow(slots_.empty() ? 8 : 2 * slots_.size());
    slots_[Slot(size_)] = x;
    ++size_;
  }
  void pop_front() {
    head_ = head_ + 1 == slots_.size() ? 0 : head_ + 1;
    --size_;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  std::size_t Slot(std::size_t i) const {
    const std::size_t k = head_ + i;
    return k < slots_.size() ? k : k - slots_.size();
  }
  void Grow(std::size_t n) {
    std::vector<T> slots(n);
    for (std::size_t i = 0; i < size_; ++i) slots[i] = std::move((*this)[i]);
    slots_.swap(slots);
    head_ = 0;
  }

  std::vector<T> slots_;
  std::size_t head_{0}, size_{0};
};

}  // namespace zerog
