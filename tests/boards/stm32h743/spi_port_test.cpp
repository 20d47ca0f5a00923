// The SPI master port (spi_port.hpp) on a register-level model of the H7 SPI
// (spi_peripheral_model.hpp) and on a register block in RAM (SpiMmio, the image's bus); the
// ICM-42688-P driver end to end through the port and the model onto the chip model; the
// data-ready EXTI line; the cycle-counter delay; the SPI1 pin table.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "boards/stm32h743/drivers/cycle_delay.hpp"
#include "boards/stm32h743/drivers/data_ready_line.hpp"
#include "boards/stm32h743/drivers/gpio_io.hpp"
#include "boards/stm32h743/drivers/icm42688.hpp"
#include "boards/stm32h743/drivers/spi_pins.hpp"
#include "boards/stm32h743/drivers/spi_port.hpp"
#include "tests/boards/stm32h743/icm42688_model.hpp"
#include "tests/boards/stm32h743/spi_peripheral_model.hpp"

namespace windhover::boards::stm32h743 {
namespace {

using testing::CountingSlave;
using testing::Icm42688Model;
using testing::Icm42688SpiSlave;
using testing::ModelDelay;
using testing::ModelSpiPort;
using testing::SpiModelBus;
using testing::SpiPeripheralModel;

constexpr std::uint32_t kSpin = 50;
constexpr SpiConfig kImuSpi{100'000'000U, 24'000'000U};  // 100 MHz kernel clock, ICM-42688-P max 24 MHz

// ---------------------------------------------------------------- prescaler

TEST(Stm32SpiPort, PrescalerIsTheFastestNotAboveTheWantedRate) {
  struct Case {
    std::uint32_t kernel_hz;
    std::uint32_t max_sck_hz;
    std::uint8_t mbr;
    std::uint32_t sck_hz;
  };
  const Case cases[] = {
      {96'000'000U, 24'000'000U, 1, 24'000'000U},   // exactly /4
      {96'000'001U, 24'000'000U, 2, 12'000'000U},   // 1 Hz too fast for /4
      {100'000'000U, 24'000'000U, 2, 12'500'000U},  // /4 would be 25 MHz
      {200'000'000U, 24'000'000U, 3, 12'500'000U},
      {200'000'000U, 200'000'000U, 0, 100'000'000U},  // /2 is the fastest there is
      {100'000'000U, 50'000'000U, 0, 50'000'000U},
      {200'000'000U, 1'000'000U, 7, 781'250U},  // /128 = 1.5625 MHz is too fast: /256
      {256'000'000U, 1'000'000U, 7, 1'000'000U},
  };
  for (const Case& c : cases) {
    const SpiClockChoice r = spi_clock_choice(c.kernel_hz, c.max_sck_hz);
    EXPECT_EQ(r.error, SpiStartError::kNone) << c.kernel_hz << " " << c.max_sck_hz;
    EXPECT_EQ(r.mbr, c.mbr) << c.kernel_hz << " " << c.max_sck_hz;
    EXPECT_EQ(r.sck_hz, c.sck_hz) << c.kernel_hz << " " << c.max_sck_hz;
    EXPECT_LE(r.sck_hz, c.max_sck_hz);
  }
}

TEST(Stm32SpiPort, UnreachableAndZeroClocksAreRefused) {
  EXPECT_EQ(spi_clock_choice(480'000'000U, 1'000'000U).error, SpiStartError::kSckUnreachable);  // /256 = 1.875 MHz
  EXPECT_EQ(spi_clock_choice(256'000'001U, 1'000'000U).error, SpiStartError::kSckUnreachable);
  EXPECT_EQ(spi_clock_choice(0U, 1'000'000U).error, SpiStartError::kZeroClock);
  EXPECT_EQ(spi_clock_choice(100'000'000U, 0U).error, SpiStartError::kZeroClock);
  static_assert(spi_clock_choice(96'000'000U, 24'000'000U).mbr == 1U);

  SpiPeripheralModel m;
  ModelSpiPort port{SpiModelBus{&m}};
  EXPECT_EQ(port.start({480'000'000U, 1'000'000U}, kSpin), SpiStartError::kSckUnreachable);
  EXPECT_EQ(port.start({0U, 1'000'000U}, kSpin), SpiStartError::kZeroClock);
  EXPECT_EQ(port.start(kImuSpi, 0U), SpiStartError::kZeroSpinLimit);
  EXPECT_FALSE(port.started());
  EXPECT_FALSE(m.cs_configured);  // nothing touched
  std::array<std::uint8_t, 2> tx{0x80U, 0U};
  std::array<std::uint8_t, 2> rx{};
  EXPECT_FALSE(port.transfer(tx, rx));
  EXPECT_EQ(port.counters().rejected, 1U);
  EXPECT_TRUE(m.mosi.empty());
}

// ---------------------------------------------------------------- start

TEST(Stm32SpiPort, StartProgramsMode3Master8BitSoftwareNssAndLeavesItDisabled) {
  SpiPeripheralModel m;
  ModelSpiPort port{SpiModelBus{&m}};
  ASSERT_EQ(port.start(kImuSpi, kSpin), SpiStartError::kNone);
  // CFG1: MBR = 2 (/8) at bits 30:28, CRCSIZE 7 at 20:16, FTHLV 0, DSIZE 7.
  EXPECT_EQ(m.cfg1, 0x20070007U);
  // CFG2: AFCNTR (31), SSM (26), CPOL (25), CPHA (24), MASTER (22); COMM, SP, LSBFRST, SSOE 0.
  EXPECT_EQ(m.cfg2, 0x87400000U);
  EXPECT_EQ(m.cr1, 0x00001000U);  // SSI only: SPE off
  EXPECT_EQ(m.ier, 0U);
  EXPECT_EQ(m.writes_while_enabled, 0U);
  EXPECT_TRUE(m.cs_configured);
  EXPECT_FALSE(m.cs_low);
  EXPECT_EQ(port.sck_hz(), 12'500'000U);
  EXPECT_TRUE(port.started());

  // Started again with the peripheral left enabled (a reset of the MCU mid-transfer is not
  // modelled, but a port re-started after use is): SPE goes off before CFG1/CFG2 are written.
  m.write_cr1(spi::kCr1Spe | spi::kCr1Ssi);
  ASSERT_EQ(port.start({96'000'000U, 24'000'000U}, kSpin), SpiStartError::kNone);
  EXPECT_EQ(m.writes_while_enabled, 0U);
  EXPECT_EQ(m.cfg1, 0x10070007U);
  EXPECT_FALSE(m.enabled());
}

// ---------------------------------------------------------------- transfers

struct PortRig {
  SpiPeripheralModel spi;
  CountingSlave slave{0xA0U};
  ModelSpiPort port{SpiModelBus{&spi}};
  PortRig() {
    spi.slave = &slave;
    EXPECT_EQ(port.start(kImuSpi, kSpin), SpiStartError::kNone);
  }
};

TEST(Stm32SpiPort, TransferMovesExactlyItsBytesWithCsLowOnlyDuringIt) {
  PortRig r;
  for (std::size_t n : {1U, 2U, 7U, 16U, 17U, 257U}) {
    std::vector<std::uint8_t> tx(n);
    std::iota(tx.begin(), tx.end(), static_cast<std::uint8_t>(n));
    std::vector<std::uint8_t> rx(n, 0x55U);
    r.slave.received.clear();
    r.spi.mosi.clear();
    const std::size_t windows = r.spi.windows.size();
    ASSERT_TRUE(r.port.transfer(tx, rx)) << n;
    EXPECT_EQ(r.spi.mosi, tx) << n;        // on the wire: exactly tx
    EXPECT_EQ(r.slave.received, tx) << n;  // all of it inside the selection
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(rx[i], static_cast<std::uint8_t>(0xA0U + i)) << n << " " << i;
    }
    ASSERT_EQ(r.spi.windows.size(), windows + 1U) << n;  // one CS low window per transfer
    const auto& w = r.spi.windows.back();
    EXPECT_EQ(w.tsize_at_select, n);
    EXPECT_TRUE(w.spe_at_select);
    EXPECT_EQ(w.frames, n);
    EXPECT_FALSE(r.spi.cs_low);
    EXPECT_FALSE(r.spi.enabled());
    EXPECT_EQ(r.spi.flags() & (spi::kSrEot | spi::kSrTxtf), 0U);  // cleared for the next one
  }
  EXPECT_EQ(r.spi.frames_without_cs, 0U);
  EXPECT_EQ(r.spi.frames_bad_format, 0U);
  EXPECT_EQ(r.spi.writes_while_enabled, 0U);
  EXPECT_EQ(r.spi.writes_without_txp, 0U);
  EXPECT_EQ(r.spi.reads_without_rxp, 0U);
  EXPECT_EQ(r.port.counters().transfers, 6U);
  EXPECT_EQ(r.port.counters().bytes, 1U + 2U + 7U + 16U + 17U + 257U);
  EXPECT_EQ(r.port.counters().timeouts, 0U);
}

TEST(Stm32SpiPort, MaximumTransferSizeIsAccepted) {
  PortRig r;
  std::vector<std::uint8_t> tx(spi::kMaxTransferFrames, 0x3CU);
  std::vector<std::uint8_t> rx(spi::kMaxTransferFrames);
  ASSERT_TRUE(r.port.transfer(tx, rx));
  EXPECT_EQ(r.spi.windows.back().tsize_at_select, 0xFFFFU);
  EXPECT_EQ(r.spi.windows.back().frames, 0xFFFFU);
}

TEST(Stm32SpiPort, EmptyMismatchedAndOversizedSpansAreRejectedWithoutTouchingTheBus) {
  PortRig r;
  std::vector<std::uint8_t> big(spi::kMaxTransferFrames + 1U);
  std::vector<std::uint8_t> big_rx(spi::kMaxTransferFrames + 1U);
  std::array<std::uint8_t, 3> tx3{};
  std::array<std::uint8_t, 2> rx2{};
  EXPECT_FALSE(r.port.transfer(std::span<const std::uint8_t>{}, std::span<std::uint8_t>{}));
  EXPECT_FALSE(r.port.transfer(tx3, rx2));
  EXPECT_FALSE(
      r.port.transfer(std::span<const std::uint8_t>(tx3.data(), 2), std::span<std::uint8_t>(big_rx.data(), 3)));
  EXPECT_FALSE(r.port.transfer(big, big_rx));
  EXPECT_EQ(r.port.counters().rejected, 4U);
  EXPECT_EQ(r.port.counters().transfers, 0U);
  EXPECT_TRUE(r.spi.windows.empty());  // CS never went low
  EXPECT_TRUE(r.spi.mosi.empty());
  EXPECT_FALSE(r.spi.enabled());
}

enum class Stuck { kTxp, kRxp, kEot };

class Stm32SpiPortTimeout : public ::testing::TestWithParam<Stuck> {};

TEST_P(Stm32SpiPortTimeout, APeripheralThatNeverAnswersFailsWithinTheSpinLimitCsHighSpeOff) {
  PortRig r;
  r.spi.never_txp = GetParam() == Stuck::kTxp;
  r.spi.never_rxp = GetParam() == Stuck::kRxp;
  r.spi.never_eot = GetParam() == Stuck::kEot;
  std::array<std::uint8_t, 4> tx{1, 2, 3, 4};
  std::array<std::uint8_t, 4> rx{};
  EXPECT_FALSE(r.port.transfer(tx, rx));
  // Bounded: TXP gives up at once; RXP after the first byte; EOT after all four bytes.
  const std::uint32_t max_reads = GetParam() == Stuck::kTxp   ? kSpin
                                  : GetParam() == Stuck::kRxp ? 1U + kSpin
                                                              : 8U + kSpin;
  EXPECT_LE(r.spi.status_reads, max_reads);
  EXPECT_GE(r.spi.status_reads, kSpin);
  EXPECT_FALSE(r.spi.cs_low);
  EXPECT_FALSE(r.spi.enabled());
  EXPECT_FALSE(r.spi.active());
  EXPECT_EQ(r.spi.flags(), 0U);
  EXPECT_EQ(r.port.counters().timeouts, 1U);
  EXPECT_EQ(r.port.counters().transfers, 0U);
  // The port recovers once the peripheral does.
  r.spi.never_txp = r.spi.never_rxp = r.spi.never_eot = false;
  EXPECT_TRUE(r.port.transfer(tx, rx));
  EXPECT_EQ(rx[3], 0xA3U);
  EXPECT_EQ(r.port.counters().transfers, 1U);
}

INSTANTIATE_TEST_SUITE_P(EachFlag, Stm32SpiPortTimeout, ::testing::Values(Stuck::kTxp, Stuck::kRxp, Stuck::kEot));

TEST(Stm32SpiPort, OverrunFailsTheTransferAndIsClearedThroughIfcr) {
  PortRig r;
  r.spi.overrun_next_transfer = true;
  std::array<std::uint8_t, 3> tx{9, 8, 7};
  std::array<std::uint8_t, 3> rx{};
  EXPECT_FALSE(r.port.transfer(tx, rx));
  EXPECT_EQ(r.port.counters().overruns, 1U);
  EXPECT_EQ(r.spi.flags() & spi::kSrOvr, 0U);
  EXPECT_FALSE(r.spi.cs_low);
  EXPECT_TRUE(r.port.transfer(tx, rx));
  EXPECT_EQ(r.port.counters().overruns, 1U);
}

// ---------------------------------------------------------------- SpiMmio on RAM

struct MmioRig {
  SpiRegisters spi{};
  GpioRegisters cs_port{};
  SpiPort port{SpiMmio{spi, cs_port, 9}};  // CS on pin 9 (PI9)
};

TEST(Stm32SpiPort, MmioStartWritesTheRegisterBlockAndTheChipSelectPin) {
  MmioRig r;
  r.spi.CFG1 = 0x00070007U;
  r.cs_port.MODER = 0xFFFFFFFFU;
  ASSERT_EQ(r.port.start(kImuSpi, kSpin), SpiStartError::kNone);
  EXPECT_EQ(r.spi.CFG1, 0x20070007U);
  EXPECT_EQ(r.spi.CFG2, 0x87400000U);
  EXPECT_EQ(r.spi.CR1, 0x00001000U);
  EXPECT_EQ(r.spi.IFCR, 0xFF8U);
  EXPECT_EQ((r.cs_port.MODER >> 18) & 0b11U, 0b01U);        // PI9 output
  EXPECT_EQ(r.cs_port.MODER | (0b11U << 18), 0xFFFFFFFFU);  // others untouched
  EXPECT_EQ(r.cs_port.BSRR, 1U << 9);                       // driven high (deselected)
}

TEST(Stm32SpiPort, MmioTransferTimesOutOnASilentBlockAndReleasesCs) {
  MmioRig r;
  ASSERT_EQ(r.port.start(kImuSpi, kSpin), SpiStartError::kNone);
  r.spi.SR = 0U;  // never TXP
  std::array<std::uint8_t, 2> tx{0xF5U, 0U};
  std::array<std::uint8_t, 2> rx{};
  EXPECT_FALSE(r.port.transfer(tx, rx));
  EXPECT_EQ(r.spi.CR2, 2U);
  EXPECT_EQ(r.spi.CR1 & spi::kCr1Spe, 0U);
  EXPECT_EQ(r.cs_port.BSRR, 1U << 9);  // last write: CS high
  EXPECT_EQ(r.spi.IFCR, 0xFF8U);
  EXPECT_EQ(r.port.counters().timeouts, 1U);
}

TEST(Stm32SpiPort, MmioTransferUsesByteAccessesToTheDataRegisters) {
  MmioRig r;
  ASSERT_EQ(r.port.start(kImuSpi, kSpin), SpiStartError::kNone);
  r.spi.SR = spi::kSrTxp | spi::kSrRxp | spi::kSrEot;  // always ready
  r.spi.TXDR = 0xDDCCBB00U;
  r.spi.RXDR = 0x44332211U;
  std::array<std::uint8_t, 3> tx{0x10U, 0x20U, 0x30U};
  std::array<std::uint8_t, 3> rx{};
  ASSERT_TRUE(r.port.transfer(tx, rx));
  EXPECT_EQ(r.spi.TXDR, 0xDDCCBB30U);  // one byte stored, the rest of the word untouched
  EXPECT_EQ(rx, (std::array<std::uint8_t, 3>{0x11U, 0x11U, 0x11U}));
  EXPECT_EQ(r.spi.CR2, 3U);
  EXPECT_EQ(r.spi.CR1, 0x00001000U);  // SPE off again
  EXPECT_EQ(r.spi.IFCR, spi::kIfcrEotc | spi::kIfcrTxtfc);
  EXPECT_EQ(r.cs_port.BSRR, 1U << 9);
}

// ---------------------------------------------------------------- ICM-42688-P end to end

struct ImuRig {
  Icm42688Model chip;
  Icm42688SpiSlave slave{chip};
  SpiPeripheralModel spi;
  ModelSpiPort port{SpiModelBus{&spi}};
  ModelDelay delay{&chip};
  Icm42688<ModelSpiPort, ModelDelay, 8, 4> imu{port, delay};
  ImuRig() {
    spi.slave = &slave;
    EXPECT_EQ(port.start(kImuSpi, kSpin), SpiStartError::kNone);
  }
};

TEST(Stm32SpiPort, Icm42688StartsAndReadsItsFifoThroughTheRegisterLevelSpi) {
  ImuRig r;
  const Icm42688StartResult s = r.imu.start({});
  ASSERT_TRUE(s.ok()) << static_cast<int>(s.error) << " " << icm42688_register_name(s.reg);
  // The chip is configured as the driver's own tests expect it (icm42688_test.cpp).
  EXPECT_EQ(r.chip.peek(icm42688::kIntfConfig0), 0x73U);
  EXPECT_EQ(r.chip.peek(icm42688::kFifoConfig1), 0x27U);
  EXPECT_EQ(r.chip.peek(icm42688::kIntSource0), 0x04U);
  EXPECT_EQ(r.chip.peek(icm42688::kPwrMgmt0), 0x0FU);
  EXPECT_EQ(r.chip.writes_ignored_after_reset, 0U);
  EXPECT_EQ(r.chip.framing_errors, 0U);
  // Every chip transfer was one SPI transfer with CS around it, in mode 3.
  EXPECT_EQ(r.port.counters().transfers, r.chip.transfers);
  EXPECT_EQ(r.spi.windows.size(), r.chip.transfers);
  EXPECT_EQ(r.port.counters().timeouts + r.port.counters().rejected + r.port.counters().overruns, 0U);
  EXPECT_EQ(r.spi.frames_without_cs + r.spi.frames_bad_format + r.spi.writes_while_enabled, 0U);

  // Data ready with three records: INT_STATUS + FIFO_COUNT (4 bytes), then one burst of
  // 1 + 3 x 16 bytes.
  Icm42688Model::Record rec;
  rec.gyro = {164, -328, 1640};  // 10, -20, 100 deg/s
  rec.accel = {0, 0, 2048};      // 1 g on z
  for (int i = 0; i < 3; ++i) {
    r.chip.push_record(rec);
  }
  const std::size_t before = r.spi.windows.size();
  r.imu.on_data_ready(10'000U);
  ASSERT_EQ(r.spi.windows.size(), before + 2U);
  EXPECT_EQ(r.spi.windows[before].tsize_at_select, 4U);
  EXPECT_EQ(r.spi.windows[before + 1].tsize_at_select, 1U + 3U * 16U);
  EXPECT_EQ(r.spi.windows[before + 1].frames, 49U);
  EXPECT_EQ(r.chip.fifo_bytes(), 0U);
  ASSERT_EQ(r.imu.queued(), 3U);
  hal::ImuSample sample;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.imu.next(sample));
    EXPECT_TRUE(sample.valid);
    EXPECT_NEAR(sample.gyro_rad_s[0], 10.0 * 3.14159265358979 / 180.0, 1e-4);
    EXPECT_NEAR(sample.gyro_rad_s[1], -20.0 * 3.14159265358979 / 180.0, 1e-4);
    EXPECT_NEAR(sample.gyro_rad_s[2], 100.0 * 3.14159265358979 / 180.0, 1e-4);
    EXPECT_NEAR(sample.accel_m_s2[2], 9.80665, 1e-3);
    EXPECT_EQ(sample.timestamp_us, 10'000U - (2U - static_cast<unsigned>(i)) * 1000U);
  }
  EXPECT_EQ(r.imu.counters().samples, 3U);
  EXPECT_EQ(r.imu.counters().spi_errors, 0U);
  EXPECT_TRUE(r.imu.check_alive());
  EXPECT_TRUE(r.imu.healthy());
}

TEST(Stm32SpiPort, Icm42688SeesASilentPeripheralAsAnSpiErrorAndRecovers) {
  ImuRig r;
  ASSERT_TRUE(r.imu.start({}).ok());
  r.chip.push_record({});
  r.spi.never_rxp = true;
  r.imu.on_data_ready(1000U);
  EXPECT_EQ(r.imu.counters().spi_errors, 1U);
  EXPECT_EQ(r.port.counters().timeouts, 1U);
  EXPECT_FALSE(r.spi.cs_low);
  r.spi.never_rxp = false;
  // The cut-short read already happened in the chip (its FIFO is intact: INT_STATUS read only).
  r.imu.on_data_ready(2000U);
  EXPECT_EQ(r.imu.queued(), 1U);
  EXPECT_EQ(r.imu.counters().spi_errors, 1U);
}

// ---------------------------------------------------------------- data-ready line

TEST(Stm32DataReadyLine, RoutesThePortRisingEdgeAndUnmasksOnlyItsLine) {
  ExtiRegisters exti{};
  SyscfgRegisters syscfg{};
  syscfg.EXTICR[0] = 0x0000F0F3U;  // lines 0, 1, 3 routed elsewhere
  exti.FTSR1 = 0xFFFFFFFFU;
  exti.RTSR1 = 1U << 7;
  exti.CPUIMR1 = 1U << 0;
  DataReadyLine drdy{exti, syscfg, kImuSpi1Pins.data_ready};  // PF2: EXTI line 2
  ASSERT_TRUE(drdy.configure());
  EXPECT_EQ(drdy.line(), 2U);
  EXPECT_EQ(syscfg.EXTICR[0], 0x0000F5F3U);  // bits 11:8 = 5 (port F), the rest kept
  EXPECT_EQ(exti.RTSR1, (1U << 7) | (1U << 2));
  EXPECT_EQ(exti.FTSR1, ~(1U << 2));
  EXPECT_EQ(exti.CPUIMR1, (1U << 0) | (1U << 2));
  EXPECT_EQ(exti.CPUPR1, 1U << 2);  // a stale edge cleared (write 1)

  DataReadyLine high{exti, syscfg, Pin{Port::kI, 13}};
  ASSERT_TRUE(high.configure());
  EXPECT_EQ(exti::exticr_field(13).get(syscfg.EXTICR[3]), 8U);  // EXTICR4 bits 7:4 = port I
  EXPECT_FALSE((DataReadyLine{exti, syscfg, Pin{Port::kA, 16}}.configure()));
}

TEST(Stm32DataReadyLine, TakePendingClearsOnlyItsBitByWritingOne) {
  ExtiRegisters exti{};
  SyscfgRegisters syscfg{};
  DataReadyLine drdy{exti, syscfg, Pin{Port::kF, 2}};
  ASSERT_TRUE(drdy.configure());
  // Nothing pending (another line is): false, and CPUPR1 not written.
  exti.CPUPR1 = 1U << 5;
  EXPECT_FALSE(drdy.take_pending());
  EXPECT_EQ(exti.CPUPR1, 1U << 5);
  // Line 2 and line 5 pending: true, and the write is line 2's bit alone (a read-modify-write
  // would write 1 to line 5 too and clear its edge).
  exti.CPUPR1 = (1U << 2) | (1U << 5);
  EXPECT_TRUE(drdy.take_pending());
  EXPECT_EQ(exti.CPUPR1, 1U << 2);
}

// ---------------------------------------------------------------- delay

struct FakeCounter {
  std::uint32_t* now;
  std::uint32_t step;
  std::uint32_t read() const {
    *now += step;
    return *now;
  }
};

TEST(Stm32CycleDelay, WaitsAtLeastTheCyclesOfTheRequestedTimeAcrossTheWrap) {
  std::uint32_t now = 0xFFFF0000U;  // wraps during the wait
  BasicCycleDelay<FakeCounter> d{{&now, 7U}, 480'000'000U};
  const std::uint32_t start = now;
  d.delay_us(1000U);
  const std::uint32_t elapsed = now - start;
  EXPECT_GE(elapsed, 480'000U);
  EXPECT_LE(elapsed, 480'000U + 3U * 7U);

  // Longer than the 32-bit counter's period (8.9 s at 480 MHz).
  std::uint64_t total = 0;
  std::uint32_t t = 0;
  struct Summing {
    std::uint32_t* now;
    std::uint64_t* total;
    std::uint32_t read() const {
      *now += 1U << 20;
      *total += 1U << 20;
      return *now;
    }
  };
  BasicCycleDelay<Summing> long_delay{{&t, &total}, 480'000'000U};
  long_delay.delay_us(10'000'000U);
  EXPECT_GE(total, 4'800'000'000ULL);
  EXPECT_LE(total, 4'800'000'000ULL + 8ULL * (1U << 20));
  static_assert(MicrosecondDelay<CycleDelay>);
}

// ---------------------------------------------------------------- pins

TEST(Stm32SpiPins, Spi1PinsCarryAf5AndConfigureAsAlternateFunctions) {
  EXPECT_EQ(alternate_function(kImuSpi1Pins.sck, SpiSignal::kSpi1Sck), 5U);
  EXPECT_EQ(alternate_function(kImuSpi1Pins.miso, SpiSignal::kSpi1Miso), 5U);
  EXPECT_EQ(alternate_function(kImuSpi1Pins.mosi, SpiSignal::kSpi1Mosi), 5U);
  EXPECT_FALSE(pin_supports(kImuSpi1Pins.sck, SpiSignal::kSpi1Miso));
  EXPECT_FALSE(pin_supports(Pin{Port::kA, 8}, SpiSignal::kSpi1Sck));
  EXPECT_TRUE(pin_supports(Pin{Port::kD, 7}, SpiSignal::kSpi1Mosi));  // the FMUv5 MOSI
  EXPECT_TRUE(pin_supports(Pin{Port::kB, 5}, Signal::kFdcan2Rx));     // gpio_pin.hpp's table unchanged

  GpioRegisters a{};
  GpioRegisters g{};
  GpioRegisters b{};
  configure_spi1_pins(a, g, b, kImuSpi1Pins);
  EXPECT_EQ((a.MODER >> 10) & 0b11U, 0b10U);  // PA5
  EXPECT_EQ((a.AFR[0] >> 20) & 0xFU, 5U);
  EXPECT_EQ((a.PUPDR >> 10) & 0b11U, 0b01U);  // SCK pulled up (mode 3 idles high)
  EXPECT_EQ((g.AFR[1] >> 4) & 0xFU, 5U);      // PG9
  EXPECT_EQ((b.AFR[0] >> 20) & 0xFU, 5U);     // PB5
  EXPECT_EQ(b.PUPDR, 0U);

  GpioRegisters f{};
  f.MODER = 0xFFFFFFFFU;
  configure_input(f, 2, GpioPull::kDown);
  EXPECT_EQ((f.MODER >> 4) & 0b11U, 0b00U);
  EXPECT_EQ((f.PUPDR >> 4) & 0b11U, 0b10U);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
