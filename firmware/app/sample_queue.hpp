// A fixed queue of one sample type, oldest first: a sensor driver's receive queue, with next()
// as the HAL sensor contracts ask (hal/sensor_input.hpp). A full queue drops the oldest sample
// and counts it. No heap: the capacity is a template parameter.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace windhover::app {

template <typename Sample, std::size_t N>
class SampleQueue {
 public:
  void push(const Sample& s) {
    if (count_ == N) {
      head_ = (head_ + 1) % N;
      --count_;
      ++dropped_;
    }
    ring_[(head_ + count_) % N] = s;
    ++count_;
  }
  bool next(Sample& out) {
    if (count_ == 0) {
      return false;
    }
    out = ring_[head_];
    head_ = (head_ + 1) % N;
    --count_;
    return true;
  }
  // The oldest sample, or null when empty.
  [[nodiscard]] const Sample* front() const { return count_ == 0 ? nullptr : &ring_[head_]; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  void clear() { head_ = count_ = 0; }

 private:
  std::array<Sample, N> ring_{};
  std::size_t head_{0};
  std::size_t count_{0};
  std::uint64_t dropped_{0};
};

}  // namespace windhover::app
