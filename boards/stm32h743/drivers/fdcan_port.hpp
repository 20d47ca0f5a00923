// FDCAN in classic CAN 2.0B mode as a HAL CanPort (hal/can.hpp): one instance, its part of the
// message RAM laid out by layout_message_ram(), extended-identifier filters into Rx FIFO 0, a Tx
// FIFO. Polled, no interrupt: receive() drains Rx FIFO 0 (the flight loop services it every
// period; at 1 Mbit/s at most ~8 frames arrive per millisecond against a FIFO of up to 64).
// Frames carry timestamp_us = 0 ("unknown", hal/can_frame.hpp): the node stamps them with the
// time it drains the FIFO, at most one loop period after their arrival.
// The register block and the message RAM are references, so the host tests run this driver on
// a block in RAM (tests/boards/stm32h743/fdcan_port_test.cpp).
#pragma once

#include <cstdint>
#include <span>

#include "boards/stm32h743/drivers/fdcan_config.hpp"
#include "boards/stm32h743/registers/fdcan.hpp"
#include "hal/can.hpp"
#include "hal/can_frame.hpp"

namespace windhover::boards::stm32h743 {

struct FdcanConfig {
  NominalBitTiming timing{};
  MessageRamRequest ram{};
  std::span<const ExtendedFilter> filters{};  // must fit ram.extended_filters
  bool accept_unfiltered_extended{false};     // no filter matches: FIFO 0 (true) or reject (false)
  bool disable_automatic_retransmission{false};
};

enum class FdcanStartError : std::uint8_t {
  kNone = 0,
  kBadLayout,       // the requested sections do not fit the message RAM
  kTooManyFilters,  // more filters than ram.extended_filters
  kInitTimeout,     // CCCR.INIT never read back as requested
};

struct FdcanBusStatus {
  std::uint32_t transmit_error_count{0};  // ECR.TEC
  std::uint32_t receive_error_count{0};   // ECR.REC
  bool error_passive{false};              // PSR.EP
  bool warning{false};                    // PSR.EW
  bool bus_off{false};                    // PSR.BO
  std::uint32_t bus_off_events{0};        // times recovery was started
};

class FdcanPort {
 public:
  FdcanPort(FdcanRegisters& registers, volatile std::uint32_t* message_ram) : regs_(registers), ram_(message_ram) {}

  // RM0433 56.4.1 "Operating modes" / software initialization: INIT, CCE, configure, leave INIT.
  [[nodiscard]] FdcanStartError start(const FdcanConfig& config, std::uint32_t spin_limit);

  // hal::CanPort
  bool send(const hal::CanFrame& frame);
  bool receive(hal::CanFrame& out);
  [[nodiscard]] hal::CanErrorCounters error_counters() const { return counters_; }

  // Error logging and bus-off recovery; call once per loop period.
  void service();
  // Reads ECR, which clears its error logging counter: the count goes to rx_errors first.
  [[nodiscard]] FdcanBusStatus bus_status();
  [[nodiscard]] const MessageRamLayout& layout() const { return layout_; }

 private:
  [[nodiscard]] bool wait_init(bool set, std::uint32_t spin_limit) const;
  std::uint32_t read_ecr();

  FdcanRegisters& regs_;
  volatile std::uint32_t* ram_;
  MessageRamLayout layout_{};
  FdcanConfig config_{};
  hal::CanErrorCounters counters_{};
  std::uint32_t bus_off_events_{0};
  bool started_{false};
};

static_assert(hal::CanPort<FdcanPort>);

}  // namespace windhover::boards::stm32h743
