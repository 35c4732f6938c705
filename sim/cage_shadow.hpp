// The emulated cage's path up to its first contact, handed from the emulated trial to the
// contact twin of --mode both (docs/verdicts.md#the-contact-twin): an ideal free body that
// moves as the emulated cage did until the first touch and is free from that step on. The arm
// sees the same cage up to the touch in both, so it arrives in the same state; from there, what
// the contact, the grasp and the detumbling do to the two bodies is the emulation's answer to
// the contact, with the vehicle's tracking before contact (judged on its own) taken out.
//
// One writer (the emulated trial) and one reader (the twin, on another thread): the writer
// pushes a sample a step and closes the path at the first contact or at its end; the reader
// waits for the close and reads the samples, which no longer change.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <span>
#include <vector>

#include "core/rotation.hpp"

namespace zerog {

struct CageShadowSample {
  Vec3 p_W;
  Quat q_WC;
  Vec3 v_W;
  Vec3 w_W;
};

class CageShadow {
 public:
  // Room for `steps` samples, made here: pushing never allocates.
  explicit CageShadow(std::size_t steps);

  // The cage's state at the start of a step, before the step's contact query. Ignored once
  // the path is closed or full.
  void Push(const CageShadowSample& s);
  // The first contact began in the step of the last sample pushed (`touched`), or the trial
  // ended without one. Wakes the reader; later calls do nothing.
  void Close(bool touched);

  // Blocks until the path is closed. The samples from step 0 to the first touch's step; empty
  // when the emulated cage was never touched.
  std::span<const CageShadowSample> Wait() const;

 private:
  std::vector<CageShadowSample> samples_;
  bool open_{true};  // written and read by the writer only
  mutable std::mutex mutex_;
  mutable std::condition_variable closed_cv_;
  bool closed_{false}, touched_{false};  // under mutex_
};

}  // namespace zerog
