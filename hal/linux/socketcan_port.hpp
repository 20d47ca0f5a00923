// hal::CanPort (hal/can.hpp) over SocketCan: the contract's counters from the driver's more
// detailed ones, and the poll-based wait a lockstep loop needs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can.hpp"
#include "hal/linux/socketcan_can.hpp"

namespace windhover::hal::posix {

// hal::CanPort over SocketCan (which counts in more detail than the contract asks).
class SocketCanPort {
 public:
  [[nodiscard]] CanOpenResult open(const char* iface, const SocketCanOptions& options = {}) {
    return can_.open(iface, options);
  }
  // While held (hold() .. flush()), send() queues frames and flush() hands them to the kernel in
  // one system call; otherwise each send() is one. A host-side optimization for the SIL plant,
  // which sends about twenty frames per step.
  bool send(const CanFrame& frame) {
    if (!holding_) {
      return can_.send(frame);
    }
    if (pending_count_ == pending_.size()) {
      flush_pending();
    }
    pending_[pending_count_++] = frame;
    return true;
  }
  void hold() { holding_ = true; }
  void flush() {
    flush_pending();
    holding_ = false;
  }
  bool receive(CanFrame& frame) { return can_.receive(frame); }
  [[nodiscard]] CanErrorCounters error_counters() const {
    const SocketCanCounters& c = can_.counters();
    return {c.tx_ok, c.tx_would_block,    c.tx_errors + c.tx_invalid,
            c.rx_ok, c.rx_kernel_dropped, c.rx_malformed + c.rx_bus_errors + c.rx_errors};
  }
  [[nodiscard]] bool wait_readable(std::int64_t timeout_us) const { return can_.wait_readable(timeout_us); }
  [[nodiscard]] const SocketCan& socket() const { return can_; }

 private:
  void flush_pending() {
    (void)can_.send_batch(std::span<const CanFrame>(pending_.data(), pending_count_));
    pending_count_ = 0;
  }

  SocketCan can_;
  bool holding_{false};
  std::array<CanFrame, 64> pending_{};
  std::size_t pending_count_{0};
};
static_assert(CanPort<SocketCanPort>);

}  // namespace windhover::hal::posix
