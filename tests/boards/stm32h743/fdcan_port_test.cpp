// The FDCAN driver on a register block and a message RAM in memory: what start() programs, what
// send() writes and requests, what receive() reads and acknowledges, error and bus-off handling,
// and a DroneCAN RawCommand through the Tx path and back through the Rx path.
#include <gtest/gtest.h>

#include <array>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/fdcan_port.hpp"
#include "firmware/protocol/messages/esc_raw_command.hpp"
#include "firmware/protocol/messages/message_tx.hpp"

namespace windhover::boards::stm32h743 {
namespace {

constexpr std::array<ExtendedFilter, 3> kFilters{dronecan_message_filter(20917U), dronecan_message_filter(1034U),
                                                 dronecan_service_filter(10U)};

struct FakeFdcan {
  FdcanRegisters regs{};
  std::array<std::uint32_t, kFdcanMessageRamWords> ram{};
  FdcanPort port{regs, ram.data()};

  FdcanConfig config() const {
    FdcanConfig c;
    c.timing = *Board::kCanTiming;
    c.ram = Board::kCanRam;
    c.filters = kFilters;
    return c;
  }
  void start() { ASSERT_EQ(port.start(config(), 10U), FdcanStartError::kNone); }
  // What the core would show with `count` frames waiting at get index `get`.
  void rx_waiting(std::uint32_t count, std::uint32_t get) {
    regs.RXF0S = fdcan::kRxf0sF0fl(count) | fdcan::kRxf0sF0gi(get);
  }
  void put_rx_element(std::uint32_t index, const std::array<std::uint32_t, 4>& words) {
    const std::uint32_t base = port.layout().rx_fifo0_word + index * kRxElementWords;
    for (std::uint32_t w = 0; w < 4; ++w) {
      ram[base + w] = words[w];
    }
  }
};

TEST(Stm32FdcanPort, StartProgramsTimingLayoutFiltersAndLeavesInitialization) {
  FakeFdcan f;
  f.ram.fill(0xDEADBEEFU);  // the message RAM is undefined after reset
  f.start();
  EXPECT_EQ(f.regs.NBTP, Board::kCanTiming->nbtp());
  EXPECT_EQ(f.regs.CCCR & (fdcan::kCccrInit | fdcan::kCccrFdoe | fdcan::kCccrBrse | fdcan::kCccrDar), 0U);
  // Word offsets in bits 15:2 (= byte offsets), element counts.
  EXPECT_EQ(f.regs.XIDFC, (0U << 2) | (3U << 16));
  EXPECT_EQ(fdcan::kSidfcLss.get(f.regs.SIDFC), 0U);
  EXPECT_EQ(f.regs.RXF0C, (16U << 2) | (32U << 16));
  EXPECT_EQ(f.regs.TXBC, (144U << 2) | (16U << 24));  // FIFO mode, no dedicated buffers
  EXPECT_EQ(f.regs.RXESC, 0U);
  EXPECT_EQ(f.regs.TXESC, 0U);
  // Standard and remote frames rejected, unmatched extended frames rejected.
  EXPECT_EQ(f.regs.GFC, fdcan::kGfcRrfe | fdcan::kGfcRrfs | (2U << 4) | (2U << 2));
  for (std::size_t i = 0; i < kFilters.size(); ++i) {
    const auto e = extended_filter_element(kFilters[i]);
    EXPECT_EQ(f.ram[2 * i], e[0]) << i;
    EXPECT_EQ(f.ram[2 * i + 1], e[1]) << i;
  }
  // The rest of this instance's part is cleared, what lies beyond it is not touched.
  for (std::size_t w = 2 * kFilters.size(); w < 208; ++w) {
    EXPECT_EQ(f.ram[w], 0U) << w;
  }
  EXPECT_EQ(f.ram[208], 0xDEADBEEFU);
}

TEST(Stm32FdcanPort, StartRefusesBadLayoutsAndTooManyFilters) {
  FakeFdcan f;
  FdcanConfig c = f.config();
  c.ram.tx_fifo_elements = 40;
  EXPECT_EQ(f.port.start(c, 10U), FdcanStartError::kBadLayout);
  c = f.config();
  c.ram.extended_filters = 2;
  EXPECT_EQ(f.port.start(c, 10U), FdcanStartError::kTooManyFilters);
  hal::CanFrame frame;
  EXPECT_FALSE(f.port.send(frame));  // never started
  EXPECT_EQ(f.port.error_counters().tx_errors, 1U);
}

TEST(Stm32FdcanPort, SendWritesTheElementAtThePutIndexAndRequestsIt) {
  FakeFdcan f;
  f.start();
  f.regs.TXFQS = fdcan::kTxfqsTfqpi(3U) | fdcan::kTxfqsTffl(16U);
  hal::CanFrame frame;
  frame.id = 0x07040E0AU;
  frame.dlc = 2;
  frame.data[0] = 0xAB;
  frame.data[1] = 0xCD;
  ASSERT_TRUE(f.port.send(frame));
  EXPECT_EQ(f.regs.TXBAR, 1U << 3);
  const std::uint32_t base = 144U + 3U * 4U;
  EXPECT_EQ(f.ram[base], fdcan::kElementXtd | 0x07040E0AU);
  EXPECT_EQ(f.ram[base + 1], 2U << 16);
  EXPECT_EQ(f.ram[base + 2], 0xCDABU);
  EXPECT_EQ(f.port.error_counters().tx_ok, 1U);
}

TEST(Stm32FdcanPort, SendDropsWhenTheFifoIsFullAndRefusesInvalidFrames) {
  FakeFdcan f;
  f.start();
  f.regs.TXFQS = fdcan::kTxfqsTfqf;
  hal::CanFrame frame;
  EXPECT_FALSE(f.port.send(frame));
  EXPECT_EQ(f.port.error_counters().tx_dropped, 1U);
  EXPECT_EQ(f.regs.TXBAR, 0U);
  f.regs.TXFQS = 0U;
  frame.dlc = 9;
  EXPECT_FALSE(f.port.send(frame));
  frame.dlc = 8;
  frame.id = 0x2000'0000U;  // beyond 29 bits
  EXPECT_FALSE(f.port.send(frame));
  frame.id = 0x800U;
  frame.extended = false;  // beyond 11 bits
  EXPECT_FALSE(f.port.send(frame));
  EXPECT_EQ(f.port.error_counters().tx_errors, 3U);
  f.regs.CCCR = f.regs.CCCR | fdcan::kCccrInit;  // bus off: the core went back to INIT
  frame.id = 0x123U;
  EXPECT_FALSE(f.port.send(frame));
  EXPECT_EQ(f.port.error_counters().tx_errors, 4U);
}

TEST(Stm32FdcanPort, ReceiveReadsTheElementAtTheGetIndexAndAcknowledgesIt) {
  FakeFdcan f;
  f.start();
  hal::CanFrame out;
  EXPECT_FALSE(f.port.receive(out));  // nothing waiting
  f.put_rx_element(5, {fdcan::kElementXtd | 0x08000614U, 4U << 16, 0x44332211U, 0U});
  f.rx_waiting(1, 5);
  ASSERT_TRUE(f.port.receive(out));
  EXPECT_EQ(f.regs.RXF0A, 5U);
  EXPECT_EQ(out.id, 0x08000614U);
  EXPECT_TRUE(out.extended);
  EXPECT_EQ(out.dlc, 4U);
  EXPECT_EQ(out.data[3], 0x44U);
  EXPECT_EQ(out.timestamp_us, 0U);  // unknown: the node stamps it when it drains the FIFO
  EXPECT_EQ(f.port.error_counters().rx_ok, 1U);
}

TEST(Stm32FdcanPort, RemoteAndFdElementsAreCountedAndSkipped) {
  FakeFdcan f;
  f.start();
  f.put_rx_element(0, {fdcan::kElementXtd | fdcan::kElementRtr | 0x100U, 0U, 0U, 0U});
  f.rx_waiting(1, 0);  // the fake never empties: receive() must still return
  hal::CanFrame out;
  EXPECT_FALSE(f.port.receive(out));
  EXPECT_EQ(f.port.error_counters().rx_errors, Board::kCanRam.rx_fifo0_elements + 1U);
  EXPECT_EQ(f.port.error_counters().rx_ok, 0U);
}

TEST(Stm32FdcanPort, LostMessagesAreCountedAsOverflow) {
  FakeFdcan f;
  f.start();
  f.regs.RXF0S = fdcan::kRxf0sRf0l;
  hal::CanFrame out;
  EXPECT_FALSE(f.port.receive(out));
  EXPECT_EQ(f.port.error_counters().rx_overflow, 1U);
  EXPECT_EQ(f.regs.IR, fdcan::kIrRf0l);  // flag cleared by writing 1
}

TEST(Stm32FdcanPort, ServiceLogsProtocolErrorsAndRecoversFromBusOff) {
  FakeFdcan f;
  f.start();
  f.regs.ECR = fdcan::kEcrCel(5U) | fdcan::kEcrTec(200U) | fdcan::kEcrRec(3U);
  f.port.service();
  EXPECT_EQ(f.port.error_counters().rx_errors, 5U);
  f.regs.ECR = fdcan::kEcrTec(255U);
  f.regs.PSR = fdcan::kPsrBo | fdcan::kPsrEp;
  f.regs.CCCR = f.regs.CCCR | fdcan::kCccrInit;
  f.port.service();
  EXPECT_EQ(f.regs.CCCR & fdcan::kCccrInit, 0U);  // recovery started
  const FdcanBusStatus s = f.port.bus_status();
  EXPECT_TRUE(s.bus_off);
  EXPECT_TRUE(s.error_passive);
  EXPECT_EQ(s.transmit_error_count, 255U);
  EXPECT_EQ(s.bus_off_events, 1U);
}

TEST(Stm32FdcanPort, DroneCanRawCommandGoesOutAndComesBackUnchanged) {
  FakeFdcan f;
  f.start();
  dronecan::EscRawCommand command;
  for (std::int16_t c : {std::int16_t{8191}, std::int16_t{-8192}, std::int16_t{4096}, std::int16_t{-1}}) {
    ASSERT_TRUE(command.cmd.push_back(c));
  }
  std::array<hal::CanFrame, 2> frames{};
  const dronecan::TxResult made = dronecan::make_message_frames(command, dronecan::TxHeader{7, 10, 0, 5}, frames);
  ASSERT_TRUE(made.ok());
  ASSERT_EQ(made.frame_count, 1U);
  f.regs.TXFQS = fdcan::kTxfqsTfqpi(0U);
  ASSERT_TRUE(f.port.send(frames[0]));
  // Loop the transmitted element back into the Rx FIFO, as a second node would receive it.
  std::array<std::uint32_t, 4> element{};
  for (std::uint32_t w = 0; w < 4; ++w) {
    element[w] = f.ram[144U + w];
  }
  f.put_rx_element(0, element);
  f.rx_waiting(1, 0);
  hal::CanFrame back;
  ASSERT_TRUE(f.port.receive(back));
  EXPECT_EQ(back.id, frames[0].id);
  EXPECT_EQ(back.dlc, frames[0].dlc);
  EXPECT_EQ(back.data, frames[0].data);
  // docs/dronecan.md: [8191, -8192, 4096, -1] -> FF 7C 02 00 04 3F FF, then the tail byte.
  EXPECT_EQ(back.data[0], 0xFFU);
  EXPECT_EQ(back.data[6], 0xFFU);
  EXPECT_EQ(back.data[7], 0xC5U);  // start, end, toggle 0, transfer id 5
}

}  // namespace
}  // namespace windhover::boards::stm32h743
