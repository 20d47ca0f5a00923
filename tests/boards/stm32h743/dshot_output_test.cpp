// DShot600: the frame and its CRC, the command mapping, the bit timing, the burst table, and what
// BasicDshotOutput programs into TIM1, a DMA controller and DMAMUX1 blocks in memory.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/dshot_output.hpp"

namespace windhover::boards::stm32h743 {
namespace {

// ---- frame --------------------------------------------------------------------------------------

TEST(Stm32Dshot, FrameOfKnownThrottlesByHand) {
  // Throttle 1046, telemetry 0: v = 1046 << 1 = 2092 = 0x82C.
  //   v >> 4 = 0x082, v >> 8 = 0x008; 0x82C ^ 0x082 = 0x8AE; ^ 0x008 = 0x8A6; & 0xF = 0x6.
  //   frame = 0x82C << 4 | 0x6 = 0x82C6 = 1000 0010 1100 0110.
  EXPECT_EQ(dshot_crc(0x82CU), 0x6U);
  EXPECT_EQ(dshot_frame(1046U, false), 0x82C6U);
  // The same with the telemetry bit: v = 0x82D; 0x82D ^ 0x082 ^ 0x008 = 0x8A7 -> 0x7.
  EXPECT_EQ(dshot_frame(1046U, true), 0x82D7U);
  // Throttle 48 (the lowest): v = 96 = 0x060; 0x060 ^ 0x006 ^ 0x000 = 0x066 -> 0x6: 0x0606.
  EXPECT_EQ(dshot_frame(48U, false), 0x0606U);
  // Throttle 2047 (the highest): v = 0xFFE; 0xFFE ^ 0x0FF = 0xF01; ^ 0x00F = 0xF0E -> 0xE: 0xFFEE.
  EXPECT_EQ(dshot_frame(2047U, false), 0xFFEEU);
  // Throttle 1048: v = 0x830; 0x830 ^ 0x083 = 0x8B3; ^ 0x008 = 0x8BB -> 0xB: 0x830B.
  EXPECT_EQ(dshot_frame(1048U, false), 0x830BU);
  // Stop: all zero, CRC 0.
  EXPECT_EQ(dshot_frame(0U, false), 0x0000U);
}

TEST(Stm32Dshot, ThrottleMapsArmedCommandsOntoFortyEightToTwoThousandFortySeven) {
  struct Case {
    std::int16_t raw;
    bool armed;
    std::uint16_t throttle;
  };
  const Case cases[] = {
      {0, true, 0U},        // armed at zero: stop
      {1, true, 48U},       // 48 + round(1999 / 8191) = 48 + 0
      {4096, true, 1048U},  // 48 + round(4096 * 1999 / 8191) = 48 + round(999.62) = 1048
      {8191, true, 2047U},  // 48 + 1999
      {9000, true, 2047U},  // clamped to full
      {-5, true, 0U},       // no reverse: stop
      {8191, false, 0U},    // disarmed: stop whatever the command
      {4096, false, 0U},
  };
  for (const Case& k : cases) {
    EXPECT_EQ(dshot_throttle(k.raw, k.armed), k.throttle) << k.raw << " " << k.armed;
  }
}

TEST(Stm32Dshot, NoRawCommandBecomesAnEscCommandValue) {
  std::uint16_t previous = 0U;
  for (int raw = 1; raw <= 8191; ++raw) {
    const std::uint16_t t = dshot_throttle(static_cast<std::int16_t>(raw), true);
    ASSERT_GE(t, kDshotMinThrottle) << raw;  // 1..47 are commands (beeps, spin direction, save)
    ASSERT_LE(t, kDshotMaxThrottle) << raw;
    ASSERT_GE(t, previous) << raw;  // monotonic
    previous = t;
  }
}

// ---- timing -------------------------------------------------------------------------------------

TEST(Stm32Dshot, Dshot600From240MHzIs400CountsPerBit) {
  const auto t = dshot_timing(Board::kDshot);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->prescaler, 0U);
  EXPECT_EQ(t->period_counts, 400U);  // 400 / 240 MHz = 1.667 us
  EXPECT_EQ(t->one_counts, 300U);     // 1.250 us, 75 %
  EXPECT_EQ(t->zero_counts, 150U);    // 0.625 us, 37.5 %
}

TEST(Stm32Dshot, RevisionYClockRoundsWithinTheRateLimit) {
  DshotConfig c = Board::kDshot;
  c.timer_clock_hz = 200'000'000U;  // N = 200 (400 MHz CPU): 333.3 counts per bit
  const auto t = dshot_timing(c);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->period_counts, 333U);  // 1.665 us: 0.1 % fast
  EXPECT_EQ(t->one_counts, 250U);     // round(249.75)
  EXPECT_EQ(t->zero_counts, 125U);    // round(124.875)
}

TEST(Stm32Dshot, SlowRatesTakeAPrescaler) {
  DshotConfig c = Board::kDshot;
  c.bit_rate_hz = 300'000U;  // DShot300: 800 counts, no prescaler yet
  EXPECT_EQ(dshot_timing(c)->period_counts, 800U);
  EXPECT_EQ(dshot_timing(c)->prescaler, 0U);
  c.bit_rate_hz = 1'000U;  // 240000 counts do not fit 16 bits: /4 -> 60000
  const auto t = dshot_timing(c);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->prescaler, 3U);
  EXPECT_EQ(t->period_counts, 60000U);
}

TEST(Stm32Dshot, ClocksThatCannotMakeTheBitAreRefused) {
  DshotConfig c = Board::kDshot;
  c.timer_clock_hz = 12'000'000U;  // exactly 20 counts: the coarsest accepted
  EXPECT_EQ(dshot_timing(c)->period_counts, 20U);
  c.timer_clock_hz = 6'000'000U;  // 10 counts: a high time could be 5 % off
  EXPECT_FALSE(dshot_timing(c).has_value());
  c.timer_clock_hz = 12'300'000U;  // 20.5 -> 21 counts: 1.707 us, 2.4 % slow
  EXPECT_FALSE(dshot_timing(c).has_value());
  c.timer_clock_hz = 12'100'000U;  // 20.17 -> 20 counts: 0.8 % fast, accepted
  EXPECT_TRUE(dshot_timing(c).has_value());
  c = Board::kDshot;
  c.timer_clock_hz = 0U;
  EXPECT_FALSE(dshot_timing(c).has_value());
  c = Board::kDshot;
  c.bit_rate_hz = 0U;
  EXPECT_FALSE(dshot_timing(c).has_value());
  c = Board::kDshot;
  c.zero_high_permille = c.one_high_permille;  // a 0 and a 1 would look the same
  EXPECT_FALSE(dshot_timing(c).has_value());
  c = Board::kDshot;
  c.one_high_permille = 1000U;  // never low
  EXPECT_FALSE(dshot_timing(c).has_value());
}

// ---- burst table --------------------------------------------------------------------------------

// Slot by slot, written as bit strings so that the check does not reuse the driver's shifts.
void expect_table(const DshotBurstTable& table, const std::array<std::string, hal::kEscCount>& bits) {
  for (std::size_t i = 0; i < kDshotSlots; ++i) {
    for (std::size_t c = 0; c < hal::kEscCount; ++c) {
      const std::uint32_t expected = i >= 16 ? 0U : bits[c][i] == '1' ? 300U : 150U;
      EXPECT_EQ(table.slot[i][c], expected) << "slot " << i << " channel " << c;
    }
  }
}

const std::array<std::string, hal::kEscCount> kKnownBits{"0000000000000000",   // stop: 0x0000
                                                         "0000011000000110",   // 48: 0x0606
                                                         "1000001100001011",   // 1048: 0x830B
                                                         "1111111111101110"};  // 2047: 0xFFEE

hal::EscCommand known_command() {
  hal::EscCommand c;
  c.armed = true;
  c.raw = {0, 1, 4096, 8191};  // throttles 0, 48, 1048, 2047
  return c;
}

TEST(Stm32Dshot, TableHoldsEachBitAsACompareValueThenTwoLowSlots) {
  DshotBurstTable table;
  table.slot[17][3] = 0xDEADU;  // every word is written
  fill_dshot_table(table, *dshot_timing(Board::kDshot), {0x0000U, 0x0606U, 0x830BU, 0xFFEEU});
  expect_table(table, kKnownBits);
  EXPECT_EQ(sizeof(DshotBurstTable), 288U);  // 72 words: 9 cache lines
  EXPECT_EQ(alignof(DshotBurstTable), 32U);
}

// ---- driver on register blocks in RAM -----------------------------------------------------------

struct CacheLog {
  DmaStreamRegisters* stream{nullptr};
  int cleans{0};
  std::uintptr_t address{0};
  std::size_t bytes{0};
  bool stream_enabled_at_clean{false};
  DshotBurstTable seen{};  // the table when it was last cleaned
};

struct RecordingCache {
  CacheLog* log;
  void clean(const volatile void* address, std::size_t bytes) const {
    ++log->cleans;
    log->address = reinterpret_cast<std::uintptr_t>(address);
    log->bytes = bytes;
    log->stream_enabled_at_clean = (log->stream->CR & dma::kCrEn) != 0U;
    std::memcpy(&log->seen, const_cast<const void*>(address), sizeof(DshotBurstTable));
  }
};

std::uint32_t low32(const volatile void* p) { return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p)); }

struct FakeDshot {
  explicit FakeDshot(DshotDma which = Board::kDshotDma) : which_dma(which) {
    log.stream = &dma_block.S[which.stream];
    table.slot.fill({0xA5A5A5A5U, 0xA5A5A5A5U, 0xA5A5A5A5U, 0xA5A5A5A5U});  // AXI SRAM after reset
  }
  DshotDma which_dma;
  AdvancedTimerRegisters tim{};
  DmaRegisters dma_block{};
  DmamuxRegisters mux{};
  DshotBurstTable table{};
  CacheLog log{};
  BasicDshotOutput<RecordingCache> out{tim, dma_block, mux, which_dma, table, RecordingCache{&log}};
  DmaStreamRegisters& stream() { return dma_block.S[which_dma.stream]; }
  // What the hardware does at the end of the 72nd transfer.
  void complete(std::uint32_t flags = dma::kFlagTc) {
    stream().CR = stream().CR & ~dma::kCrEn;
    stream().NDTR = 0U;
    volatile std::uint32_t& status = which_dma.stream < 4U ? dma_block.LISR : dma_block.HISR;
    status = flags << dma::flag_shift(which_dma.stream);
  }
};

constexpr std::uint32_t kStreamCr = 0x00025440U;  // DIR 01 (bit 6), MINC (10), PSIZE 10 (12), MSIZE 10 (14), PL 10 (17)

TEST(Stm32DshotOutput, StartConfiguresTimerStreamAndMuxWithEveryLineLow) {
  FakeDshot f;
  ASSERT_TRUE(f.out.start(Board::kDshot));
  // TIM1: 400-count bits, PWM mode 1 with preload on CH1-4, compare 0, outputs on.
  EXPECT_EQ(f.tim.PSC, 0U);
  EXPECT_EQ(f.tim.ARR, 399U);
  EXPECT_EQ(f.tim.CCMR1, 0x6868U);
  EXPECT_EQ(f.tim.CCMR2, 0x6868U);
  EXPECT_EQ(f.tim.CCER, 0x1111U);
  EXPECT_NE(f.tim.BDTR & tim::kBdtrMoe, 0U);
  EXPECT_EQ(f.tim.CR1, tim::kCr1Arpe | tim::kCr1Cen);
  EXPECT_EQ(f.tim.EGR, tim::kEgrUg);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(f.tim.CCR[i], 0U) << i;
  }
  // Burst: DBA = CCR1 (0x34 / 4 = 13), DBL = 3 (4 transfers); no update request until a frame.
  EXPECT_EQ(f.tim.DCR, (3U << 8) | 13U);
  EXPECT_EQ(f.tim.DIER & tim::kDierUde, 0U);
  // Stream 0 of DMA1: memory to peripheral, words, into TIM1_DMAR, from the table, not enabled.
  EXPECT_EQ(f.stream().CR, kStreamCr);
  EXPECT_EQ(f.stream().CR & (dma::kCrCirc | dma::kCrDbm | dma::kCrPinc), 0U);
  EXPECT_EQ(f.stream().FCR & dma::kFcrDmdis, 0U);  // direct mode
  EXPECT_EQ(f.stream().PAR, low32(&f.tim.DMAR));
  EXPECT_EQ(f.stream().M0AR, low32(&f.table));
  EXPECT_EQ(f.dma_block.LIFCR, 0x3DU);  // FEIF0, DMEIF0, TEIF0, HTIF0, TCIF0
  EXPECT_EQ(f.mux.CCR[0], 15U);         // tim1_up (RM0433 table 121)
  // The table cleared (and cleaned) before anything can read it.
  for (std::size_t i = 0; i < kDshotSlots; ++i) {
    for (std::size_t c = 0; c < 4; ++c) {
      EXPECT_EQ(f.table.slot[i][c], 0U);
    }
  }
  EXPECT_EQ(f.log.cleans, 1);
}

TEST(Stm32DshotOutput, WriteFillsTheTableCleansItThenStartsOneTransfer) {
  FakeDshot f;
  ASSERT_TRUE(f.out.start(Board::kDshot));
  f.out.write(known_command());
  expect_table(f.table, kKnownBits);
  EXPECT_EQ(f.out.last_frames(), (std::array<std::uint16_t, 4>{0x0000U, 0x0606U, 0x830BU, 0xFFEEU}));
  // Cleaned whole, with the new contents, before EN.
  EXPECT_EQ(f.log.cleans, 2);
  EXPECT_EQ(f.log.address, reinterpret_cast<std::uintptr_t>(&f.table));
  EXPECT_EQ(f.log.bytes, 288U);
  EXPECT_FALSE(f.log.stream_enabled_at_clean);
  EXPECT_EQ(std::memcmp(&f.log.seen, &f.table, sizeof(f.table)), 0);
  // 18 slots x 4 words; the stream enabled with the same configuration; update requests on.
  EXPECT_EQ(f.stream().NDTR, 72U);
  EXPECT_EQ(f.stream().CR, kStreamCr | dma::kCrEn);
  EXPECT_EQ(f.stream().PAR, low32(&f.tim.DMAR));
  EXPECT_EQ(f.stream().M0AR, low32(&f.table));
  EXPECT_NE(f.tim.DIER & tim::kDierUde, 0U);
  EXPECT_EQ(f.tim.DCR, 0x30DU);
  EXPECT_EQ(f.out.counters().frames_started, 1U);
  EXPECT_EQ(f.out.counters().frames_skipped, 0U);
}

TEST(Stm32DshotOutput, WriteWhileTheStreamRunsIsCountedAndTouchesNothing) {
  FakeDshot f;
  ASSERT_TRUE(f.out.start(Board::kDshot));
  f.out.write(known_command());
  const DshotBurstTable before = f.table;
  f.stream().NDTR = 30U;  // mid-frame
  f.dma_block.LIFCR = 0U;
  hal::EscCommand other;
  other.armed = true;
  other.raw = {8191, 8191, 8191, 8191};
  f.out.write(other);
  f.out.write(other);
  EXPECT_EQ(f.out.counters().frames_skipped, 2U);
  EXPECT_EQ(f.out.counters().frames_started, 1U);
  EXPECT_EQ(std::memcmp(&before, &f.table, sizeof(f.table)), 0);
  EXPECT_EQ(f.stream().NDTR, 30U);
  EXPECT_EQ(f.stream().CR, kStreamCr | dma::kCrEn);
  EXPECT_EQ(f.dma_block.LIFCR, 0U);
  EXPECT_EQ(f.log.cleans, 2);
  // Once the stream is complete the next write goes out, with the flags cleared first.
  f.complete();
  f.out.write(other);
  EXPECT_EQ(f.out.counters().frames_started, 2U);
  EXPECT_EQ(f.stream().NDTR, 72U);
  EXPECT_EQ(f.stream().CR, kStreamCr | dma::kCrEn);
  EXPECT_EQ(f.dma_block.LIFCR, 0x3DU);
  EXPECT_EQ(f.out.counters().dma_errors, 0U);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(f.table.slot[i][0], i == 11 || i == 15 ? 150U : 300U) << i;  // 0xFFEE
  }
}

TEST(Stm32DshotOutput, DisarmedCommandSendsStopFrames) {
  FakeDshot f;
  ASSERT_TRUE(f.out.start(Board::kDshot));
  hal::EscCommand c = known_command();
  c.armed = false;
  f.out.write(c);
  for (std::size_t i = 0; i < kDshotSlots; ++i) {
    for (std::size_t ch = 0; ch < 4; ++ch) {
      EXPECT_EQ(f.table.slot[i][ch], i < 16 ? 150U : 0U) << i << " " << ch;  // sixteen 0 bits, then low
    }
  }
}

TEST(Stm32DshotOutput, TransferErrorsAreCountedAndTheNextFrameStillGoesOut) {
  FakeDshot f;
  ASSERT_TRUE(f.out.start(Board::kDshot));
  f.out.write(known_command());
  f.complete(dma::kFlagTe);  // the hardware clears EN on a transfer error too
  f.out.write(known_command());
  EXPECT_EQ(f.out.counters().dma_errors, 1U);
  EXPECT_EQ(f.out.counters().frames_started, 2U);
  f.complete(dma::kFlagDme);
  f.out.write(known_command());
  EXPECT_EQ(f.out.counters().dma_errors, 2U);
  f.complete(dma::kFlagTc | dma::kFlagHt);
  f.out.write(known_command());
  EXPECT_EQ(f.out.counters().dma_errors, 2U);
}

TEST(Stm32DshotOutput, HighStreamsOfDma2UseTheHighFlagsAndMuxChannel) {
  FakeDshot f(DshotDma{2U, 5U});
  ASSERT_TRUE(f.out.start(Board::kDshot));
  EXPECT_EQ(f.mux.CCR[13], 15U);  // DMA2 stream 5 <- DMAMUX1 channel 8 + 5
  EXPECT_EQ(f.mux.CCR[0], 0U);
  EXPECT_EQ(f.dma_block.HIFCR, 0x3DU << 6);
  EXPECT_EQ(f.dma_block.LIFCR, 0U);
  f.out.write(known_command());
  EXPECT_EQ(f.dma_block.S[5].NDTR, 72U);
  EXPECT_EQ(f.dma_block.S[5].CR, kStreamCr | dma::kCrEn);
  EXPECT_EQ(f.dma_block.S[0].CR, 0U);
  f.complete(dma::kFlagTe);
  f.dma_block.LISR = 0xFFFFFFFFU;  // another stream's flags are not this one's
  f.out.write(known_command());
  EXPECT_EQ(f.out.counters().dma_errors, 1U);
}

TEST(Stm32DshotOutput, StartRefusesBadTimingBadStreamsAndABusyStream) {
  {
    FakeDshot f;
    DshotConfig c = Board::kDshot;
    c.timer_clock_hz = 6'000'000U;
    EXPECT_FALSE(f.out.start(c));
    f.out.write(known_command());  // never started: nothing happens
    EXPECT_EQ(f.stream().CR, 0U);
    EXPECT_EQ(f.out.counters().frames_started, 0U);
  }
  {
    FakeDshot f(DshotDma{3U, 0U});
    EXPECT_FALSE(f.out.start(Board::kDshot));
  }
  {
    FakeDshot f;
    f.stream().CR = dma::kCrEn;  // someone else's transfer
    EXPECT_FALSE(f.out.start(Board::kDshot));
    EXPECT_EQ(f.mux.CCR[0], 0U);
    EXPECT_EQ(f.tim.CR1, 0U);
    EXPECT_EQ(f.table.slot[0][0], 0xA5A5A5A5U);
  }
}

}  // namespace
}  // namespace windhover::boards::stm32h743
