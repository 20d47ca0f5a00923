// HAL contract: a classic CAN 2.0B port. send() and receive() never block; a frame that cannot be
// queued is dropped and counted. Implementations: hal/linux/socketcan_can (SocketCAN) and
// boards/stm32h743 (FDCAN in classic mode).
#pragma once

#include <concepts>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace windhover::hal {

struct CanErrorCounters {
  std::uint64_t tx_ok{0};
  std::uint64_t tx_dropped{0};  // queue full: the frame was not sent
  std::uint64_t tx_errors{0};   // the controller or the driver refused it
  std::uint64_t rx_ok{0};
  std::uint64_t rx_overflow{0};  // frames lost because the receive queue was full
  std::uint64_t rx_errors{0};    // malformed frames dropped, bus errors, failed reads
};

template <typename P>
concept CanPort = requires(P& port, const CanFrame& frame, CanFrame& received) {
  { port.send(frame) } -> std::same_as<bool>;
  { port.receive(received) } -> std::same_as<bool>;  // false: nothing queued
  { port.error_counters() } -> std::same_as<CanErrorCounters>;
};

}  // namespace windhover::hal
