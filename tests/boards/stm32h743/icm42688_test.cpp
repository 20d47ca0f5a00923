// The ICM-42688-P driver against the register-level model (icm42688_model.hpp): the start-up
// sequence, its order and timing and read-back; refusals (WHO_AM_I, a register that does not hold
// its value); FIFO parsing to SI units with the board rotation; timestamps; bad packets; FIFO and
// ring overflow; chip resets and the periodic check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "boards/stm32h743/drivers/icm42688.hpp"
#include "tests/boards/stm32h743/icm42688_model.hpp"

namespace windhover::boards::stm32h743 {
namespace {

using testing::Icm42688Model;
using testing::ModelDelay;
namespace reg = icm42688;

constexpr double kPiD = 3.14159265358979323846;
constexpr double kRadPerLsb = kPiD / 180.0 / 16.4;
constexpr double kMs2PerLsb = 9.80665 / 2048.0;

struct Rig {
  Icm42688Model chip;
  ModelDelay delay{&chip};
  Icm42688<Icm42688Model, ModelDelay, 8, 4> imu{chip, delay};

  Icm42688StartResult start(const Icm42688Config& c = {}) { return imu.start(c); }
  void start_ok(const Icm42688Config& c = {}) {
    const auto r = start(c);
    ASSERT_TRUE(r.ok()) << static_cast<int>(r.error) << " " << icm42688_register_name(r.reg);
  }
  // Index of the first write to `r` (bank 0) at or after `from`.
  [[nodiscard]] std::size_t find_write(std::uint8_t r, std::size_t from = 0) const {
    for (std::size_t i = from; i < chip.writes.size(); ++i) {
      if (chip.writes[i].reg == r && chip.writes[i].bank == 0U) {
        return i;
      }
    }
    return chip.writes.size();
  }
};

Icm42688Model::Record record(std::array<std::int16_t, 3> gyro, std::array<std::int16_t, 3> accel) {
  Icm42688Model::Record r;
  r.gyro = gyro;
  r.accel = accel;
  return r;
}

static_assert(hal::ImuInput<Icm42688<Icm42688Model, ModelDelay>>);

TEST(Stm32Icm42688, StartWritesTheConfigurationInOrderWithTheDatasheetWaits) {
  Rig rig;
  rig.start_ok();
  const auto& w = rig.chip.writes;
  ASSERT_GE(w.size(), 16U);
  // Bank 0, then the soft reset.
  EXPECT_EQ(w[0].reg, reg::kRegBankSel);
  EXPECT_EQ(w[0].value, 0U);
  EXPECT_EQ(w[1].reg, reg::kDeviceConfig);
  EXPECT_EQ(w[1].value, reg::kSoftReset);
  // Nothing written within 1 ms of the reset, nothing within 200 us of leaving the off mode.
  EXPECT_GE(w[2].time_us, w[1].time_us + 1000U);
  EXPECT_EQ(rig.chip.writes_ignored_after_reset, 0U);
  EXPECT_EQ(rig.chip.writes_ignored_after_mode_change, 0U);
  // The configuration in the driver's order, then PWR_MGMT0, then the FIFO flush.
  const auto plan = icm42688_config_writes(Icm42688Config{});
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(w[2 + i].reg, plan[i].reg) << i;
    EXPECT_EQ(w[2 + i].value, plan[i].value) << icm42688_register_name(plan[i].reg);
  }
  const std::size_t pwr = 2 + plan.size();
  EXPECT_EQ(w[pwr].reg, reg::kPwrMgmt0);
  EXPECT_EQ(w[pwr].value, 0x0FU);  // gyro and accel low-noise, temperature on
  ASSERT_EQ(w.size(), pwr + 2U);
  EXPECT_EQ(w[pwr + 1].reg, reg::kSignalPathReset);
  EXPECT_EQ(w[pwr + 1].value, reg::kFifoFlush);
  EXPECT_GE(w[pwr + 1].time_us, w[pwr].time_us + 45'000U);  // gyro start-up
  EXPECT_LE(w[pwr + 1].time_us, w[pwr].time_us + 45'000U + 100U);
  // The register file as configured.
  const auto& c = rig.chip;
  EXPECT_EQ(c.peek(reg::kIntfConfig0), 0x73U);       // records, big endian, I2C off
  EXPECT_EQ(c.peek(reg::kGyroConfig0), 0x06U);       // +-2000 dps, 1 kHz
  EXPECT_EQ(c.peek(reg::kAccelConfig0), 0x06U);      // +-16 g, 1 kHz
  EXPECT_EQ(c.peek(reg::kGyroAccelConfig0), 0x11U);  // UI filter max(400 Hz, ODR)/4 for both
  EXPECT_EQ(c.peek(reg::kFifoConfig1), 0x27U);       // WM_GT_TH, temp, gyro, accel: packet 3
  EXPECT_EQ(c.peek(reg::kFifoConfig2), 1U);
  EXPECT_EQ(c.peek(reg::kFifoConfig3), 0U);
  EXPECT_EQ(c.peek(reg::kFifoConfig), 0x40U);  // stream
  EXPECT_EQ(c.peek(reg::kIntConfig), 0x03U);   // INT1 push-pull, active high, pulsed
  EXPECT_EQ(c.peek(reg::kIntConfig0), 0x08U);
  EXPECT_EQ(c.peek(reg::kIntConfig1), 0x60U);  // 8 us pulse, async reset cleared
  EXPECT_EQ(c.peek(reg::kIntSource0), 0x04U);  // FIFO threshold on INT1 only
  EXPECT_EQ(c.peek(reg::kPwrMgmt0), 0x0FU);
  EXPECT_EQ(rig.chip.fifo_flushes, 1U);
  EXPECT_EQ(rig.delay.total_us, 1000U + 45'000U);
  EXPECT_TRUE(rig.imu.healthy());
  EXPECT_EQ(rig.imu.counters().starts, 1U);
}

TEST(Stm32Icm42688, EveryConfigurationRegisterIsReadBack) {
  // One register at a time refuses to hold a bit the driver sets: start() names it.
  const auto plan = icm42688_config_writes(Icm42688Config{});
  for (const auto& w : plan) {
    const std::uint8_t bit = static_cast<std::uint8_t>(w.value & (~w.value + 1U));  // lowest set bit
    if (bit == 0U) {
      continue;  // nothing set in this one (FIFO_CONFIG3 at watermark 1)
    }
    Rig rig;
    rig.chip.stuck_low[w.reg] = bit;
    const auto r = rig.start();
    EXPECT_EQ(r.error, Icm42688StartError::kReadBack) << icm42688_register_name(w.reg);
    EXPECT_EQ(r.reg, w.reg);
    EXPECT_EQ(r.expected, w.value);
    EXPECT_EQ(r.read, w.value & ~bit);
    EXPECT_FALSE(rig.imu.started());
  }
  Rig rig;
  rig.chip.stuck_low[reg::kPwrMgmt0] = 0x04U;  // gyro stays out of low-noise mode
  const auto r = rig.start();
  EXPECT_EQ(r.error, Icm42688StartError::kReadBack);
  EXPECT_STREQ(icm42688_register_name(r.reg), "PWR_MGMT0");
  EXPECT_EQ(r.read, 0x0BU);
}

TEST(Stm32Icm42688, WrongWhoAmIIsRefusedWithTheValueReadAndNothingIsWrittenAfter) {
  Rig rig;
  rig.chip.who_am_i = 0x44U;  // an ICM-42686-P
  const auto r = rig.start();
  EXPECT_EQ(r.error, Icm42688StartError::kWhoAmI);
  EXPECT_EQ(r.reg, reg::kWhoAmI);
  EXPECT_EQ(r.expected, 0x47U);
  EXPECT_EQ(r.read, 0x44U);
  ASSERT_EQ(rig.chip.writes.size(), 1U);  // REG_BANK_SEL only: no reset of a chip that is not ours
  EXPECT_FALSE(rig.imu.started());
  rig.imu.on_data_ready(1000U);  // ignored while not started
  hal::ImuSample s;
  EXPECT_FALSE(rig.imu.next(s));
}

TEST(Stm32Icm42688, BadConfigurationAndSpiFailuresAreRefused) {
  Rig rig;
  Icm42688Config c;
  c.rotation = {{{1, 0, 0}, {1, 0, 0}, {0, 0, 1}}};
  EXPECT_EQ(rig.start(c).error, Icm42688StartError::kBadConfig);
  c = {};
  c.records_per_interrupt = 0;
  EXPECT_EQ(rig.start(c).error, Icm42688StartError::kBadConfig);
  c.records_per_interrupt = 5;  // beyond the rig's burst of 4
  EXPECT_EQ(rig.start(c).error, Icm42688StartError::kBadConfig);
  EXPECT_TRUE(rig.chip.writes.empty());
  rig.chip.fail_transfers = 1;
  const auto r = rig.start();
  EXPECT_EQ(r.error, Icm42688StartError::kSpi);
  EXPECT_EQ(r.reg, reg::kRegBankSel);
  EXPECT_EQ(rig.imu.counters().spi_errors, 1U);
}

TEST(Stm32Icm42688, OdrAndFilterChoicesReachTheRegisters) {
  const std::array<std::pair<Icm42688Odr, std::uint8_t>, 4> odrs{
      {{Icm42688Odr::k1kHz, 6U}, {Icm42688Odr::k2kHz, 5U}, {Icm42688Odr::k4kHz, 4U}, {Icm42688Odr::k8kHz, 3U}}};
  for (const auto& [odr, code] : odrs) {
    Rig rig;
    Icm42688Config c;
    c.odr = odr;
    c.gyro_filter = Icm42688UiFilter::kLowLatency;
    c.accel_filter = Icm42688UiFilter::kOdrDiv2;
    c.records_per_interrupt = 3;
    rig.start_ok(c);
    EXPECT_EQ(rig.chip.peek(reg::kGyroConfig0), code);
    EXPECT_EQ(rig.chip.peek(reg::kAccelConfig0), code);
    EXPECT_EQ(rig.chip.peek(reg::kGyroAccelConfig0), 0x0EU);
    EXPECT_EQ(rig.chip.peek(reg::kFifoConfig2), 3U);
    EXPECT_EQ(rig.imu.period_us(), 1'000'000U / (1000U << (6U - code)));
  }
}

TEST(Stm32Icm42688, SoftResetRestoresTheResetValues) {
  Rig rig;
  rig.start_ok();
  EXPECT_EQ(rig.chip.peek(reg::kPwrMgmt0), 0x0FU);
  const std::array<std::uint8_t, 2> tx{reg::kDeviceConfig, reg::kSoftReset};
  std::array<std::uint8_t, 2> rx{};
  ASSERT_TRUE(rig.chip.transfer(tx, rx));
  EXPECT_EQ(rig.chip.peek(reg::kPwrMgmt0), 0x00U);
  EXPECT_EQ(rig.chip.peek(reg::kIntfConfig0), 0x30U);
  EXPECT_EQ(rig.chip.peek(reg::kGyroConfig0), 0x06U);
  EXPECT_EQ(rig.chip.peek(reg::kIntConfig1), 0x10U);
  EXPECT_EQ(rig.chip.peek(reg::kIntSource0), 0x10U);
  EXPECT_EQ(rig.chip.peek(reg::kIntStatus), reg::kIntStatusResetDone);
}

TEST(Stm32Icm42688, FifoRecordsBecomeSamplesInSiUnitsExactlyFromTheLsbScale) {
  Rig rig;
  rig.start_ok();
  // 164 LSB = 10 deg/s; 2048 LSB = 1 g.
  rig.chip.push_record(record({164, -328, 16400}, {0, -2048, 2048}));
  rig.imu.on_data_ready(50'000U);
  hal::ImuSample s;
  ASSERT_TRUE(rig.imu.next(s));
  hal::ImuSample none;
  EXPECT_FALSE(rig.imu.next(none));
  EXPECT_TRUE(s.valid);
  EXPECT_FLOAT_EQ(s.gyro_rad_s[0], static_cast<float>(164 * kRadPerLsb));
  EXPECT_FLOAT_EQ(s.gyro_rad_s[1], static_cast<float>(-328 * kRadPerLsb));
  EXPECT_FLOAT_EQ(s.gyro_rad_s[2], static_cast<float>(16400 * kRadPerLsb));
  EXPECT_NEAR(s.gyro_rad_s[0], 10.0 * kPiD / 180.0, 1e-6);
  EXPECT_NEAR(s.gyro_rad_s[2], 1000.0 * kPiD / 180.0, 1e-4);
  EXPECT_EQ(s.accel_m_s2[0], 0.0F);
  EXPECT_FLOAT_EQ(s.accel_m_s2[1], -9.80665F);
  EXPECT_FLOAT_EQ(s.accel_m_s2[2], 9.80665F);
  EXPECT_EQ(s.timestamp_us, 50'000U);
  EXPECT_FLOAT_EQ(s.dt_s, 0.001F);
  // Full scale both ways.
  rig.chip.push_record(record({32767, -32767, 0}, {32767, -32767, 1}));
  rig.imu.on_data_ready(51'000U);
  ASSERT_TRUE(rig.imu.next(s));
  EXPECT_FLOAT_EQ(s.gyro_rad_s[0], static_cast<float>(32767 * kRadPerLsb));
  EXPECT_FLOAT_EQ(s.gyro_rad_s[1], static_cast<float>(-32767 * kRadPerLsb));
  EXPECT_FLOAT_EQ(s.accel_m_s2[0], static_cast<float>(32767 * kMs2PerLsb));
  EXPECT_FLOAT_EQ(s.accel_m_s2[2], static_cast<float>(kMs2PerLsb));
}

TEST(Stm32Icm42688, TheBoardRotationMapsChipAxesToTheBodyFrame) {
  const Icm42688Model::Record r = record({100, 200, 300}, {-400, 500, 2048});
  struct Case {
    AxisRotation rotation;
    std::array<int, 3> gyro;
    std::array<int, 3> accel;
  };
  const std::array<Case, 4> cases{{
      {kRotationIdentity, {100, 200, 300}, {-400, 500, 2048}},
      {kRotationYaw90, {-200, 100, 300}, {-500, -400, 2048}},  // body x = -chip y, body y = chip x
      {kRotationYaw180, {-100, -200, 300}, {400, -500, 2048}},
      {kRotationRoll180, {100, -200, -300}, {-400, -500, -2048}},
  }};
  for (const auto& k : cases) {
    Rig rig;
    Icm42688Config c;
    c.rotation = k.rotation;
    rig.start_ok(c);
    rig.chip.push_record(r);
    rig.imu.on_data_ready(60'000U);
    hal::ImuSample s;
    ASSERT_TRUE(rig.imu.next(s));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_FLOAT_EQ(s.gyro_rad_s[i], static_cast<float>(k.gyro[i] * kRadPerLsb)) << i;
      EXPECT_FLOAT_EQ(s.accel_m_s2[i], static_cast<float>(k.accel[i] * kMs2PerLsb)) << i;
    }
  }
}

TEST(Stm32Icm42688, ABurstOfNRecordsGivesNSamplesInOrderOneOdrPeriodApart) {
  for (const auto odr : {Icm42688Odr::k1kHz, Icm42688Odr::k8kHz}) {
    Rig rig;
    Icm42688Config c;
    c.odr = odr;
    rig.start_ok(c);
    for (std::int16_t i = 0; i < 4; ++i) {
      rig.chip.push_record(record({i, 0, 0}, {0, 0, 2048}));
    }
    const std::uint64_t now = 100'000U;
    rig.imu.on_data_ready(now);
    EXPECT_EQ(rig.chip.fifo_bytes(), 0U);
    const std::uint32_t period = odr_period_us(odr);
    hal::ImuSample s;
    for (std::uint32_t i = 0; i < 4; ++i) {
      ASSERT_TRUE(rig.imu.next(s)) << i;
      EXPECT_EQ(s.timestamp_us, now - (3U - i) * period);
      EXPECT_EQ(s.sequence, i);
      EXPECT_FLOAT_EQ(s.gyro_rad_s[0], static_cast<float>(static_cast<double>(i) * kRadPerLsb));
      EXPECT_FLOAT_EQ(s.dt_s, static_cast<float>(period) * 1e-6F);
    }
    EXPECT_FALSE(rig.imu.next(s));
    EXPECT_EQ(rig.imu.counters().samples, 4U);
    // The next burst continues the sequence.
    rig.chip.push_record(record({9, 0, 0}, {0, 0, 2048}));
    rig.imu.on_data_ready(now + period);
    ASSERT_TRUE(rig.imu.next(s));
    EXPECT_EQ(s.sequence, 4U);
    EXPECT_EQ(s.timestamp_us, now + period);
  }
}

TEST(Stm32Icm42688, BadHeadersAndInvalidSamplesAreDroppedAndCounted) {
  Rig rig;
  rig.start_ok();
  auto good = record({1, 2, 3}, {4, 5, 6});
  auto no_gyro = good;
  no_gyro.header = reg::kHeaderAccel | reg::kHeaderTimestampOdr;
  auto hires = good;
  hires.header |= reg::kHeader20;
  auto empty = good;
  empty.header = reg::kHeaderMsg;
  auto invalid = good;
  invalid.gyro[1] = -32768;
  rig.chip.push_record(no_gyro);
  rig.chip.push_record(hires);
  rig.chip.push_record(empty);
  rig.chip.push_record(good);
  rig.imu.on_data_ready(10'000U);
  rig.chip.push_record(invalid);
  rig.imu.on_data_ready(11'000U);
  EXPECT_EQ(rig.imu.counters().bad_packets, 4U);
  hal::ImuSample s;
  ASSERT_TRUE(rig.imu.next(s));
  EXPECT_EQ(s.sequence, 3U);  // the dropped records leave gaps
  EXPECT_EQ(s.timestamp_us, 10'000U);
  EXPECT_FALSE(rig.imu.next(s));
  // A record with the ODR-change flags is still good data.
  auto odr_changed = good;
  odr_changed.header |= reg::kHeaderOdrChanged;
  rig.chip.push_record(odr_changed);
  rig.imu.on_data_ready(12'000U);
  EXPECT_TRUE(rig.imu.next(s));
  EXPECT_EQ(rig.imu.counters().bad_packets, 4U);
}

TEST(Stm32Icm42688, DataReadyWithAnEmptyFifoIsCountedAndMakesTheDriverUnhealthy) {
  Rig rig;
  rig.start_ok();
  for (int i = 0; i < 2; ++i) {
    rig.imu.on_data_ready(1000U);
  }
  EXPECT_EQ(rig.imu.counters().empty_fifo, 2U);
  EXPECT_TRUE(rig.imu.healthy());
  rig.imu.on_data_ready(1000U);
  EXPECT_FALSE(rig.imu.healthy());
  rig.chip.push_record(record({1, 2, 3}, {4, 5, 6}));
  rig.imu.on_data_ready(2000U);  // good data again
  EXPECT_TRUE(rig.imu.healthy());
}

TEST(Stm32Icm42688, ChipFifoOverflowIsCounted) {
  Rig rig;
  rig.start_ok();
  for (std::int16_t i = 0; i < 130; ++i) {  // 2080 bytes into a 2048-byte FIFO
    rig.chip.push_record(record({i, 0, 0}, {0, 0, 2048}));
  }
  rig.imu.on_data_ready(500'000U);
  EXPECT_EQ(rig.imu.counters().fifo_full, 1U);
  // 128 records were waiting: 4 read (the rig's burst), the other 124 flushed and counted.
  EXPECT_EQ(rig.imu.counters().burst_overflow, 124U);
  EXPECT_EQ(rig.chip.fifo_bytes(), 0U);
  hal::ImuSample s;
  for (std::uint32_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(rig.imu.next(s));
    EXPECT_FLOAT_EQ(s.gyro_rad_s[0], static_cast<float>((2.0 + i) * kRadPerLsb));  // 2 oldest lost
    EXPECT_EQ(s.timestamp_us, 500'000U - (127U - i) * 1000U);
  }
  EXPECT_FALSE(rig.imu.next(s));
  rig.chip.push_record(record({0, 0, 0}, {0, 0, 2048}));
  rig.imu.on_data_ready(501'000U);
  ASSERT_TRUE(rig.imu.next(s));
  EXPECT_EQ(s.sequence, 128U);  // the flushed records are a gap in the sequence
  EXPECT_EQ(rig.imu.counters().fifo_full, 1U);
}

TEST(Stm32Icm42688, TheRingDropsTheOldestWhenFullAndCountsIt) {
  Rig rig;  // ring of 8
  rig.start_ok();
  for (std::int16_t burst = 0; burst < 3; ++burst) {
    for (std::int16_t i = 0; i < 4; ++i) {
      rig.chip.push_record(record({static_cast<std::int16_t>(burst * 4 + i), 0, 0}, {0, 0, 2048}));
    }
    rig.imu.on_data_ready(10'000U + 4000U * static_cast<std::uint64_t>(burst));
  }
  EXPECT_EQ(rig.imu.counters().ring_overflows, 4U);
  EXPECT_EQ(rig.imu.queued(), 8U);
  hal::ImuSample s;
  for (std::uint32_t i = 4; i < 12; ++i) {
    ASSERT_TRUE(rig.imu.next(s));
    EXPECT_EQ(s.sequence, i);
  }
  EXPECT_FALSE(rig.imu.next(s));
  EXPECT_EQ(rig.imu.counters().samples, 12U);
}

TEST(Stm32Icm42688, SpiErrorsAreCountedAndNothingIsQueued) {
  Rig rig;
  rig.start_ok();
  rig.chip.push_record(record({1, 2, 3}, {4, 5, 6}));
  rig.chip.fail_transfers = 1;
  rig.imu.on_data_ready(1000U);  // the status/count read fails
  rig.chip.fail_transfers = 0;
  EXPECT_EQ(rig.imu.counters().spi_errors, 1U);
  EXPECT_EQ(rig.imu.queued(), 0U);
  rig.imu.on_data_ready(2000U);
  EXPECT_EQ(rig.imu.queued(), 1U);
}

TEST(Stm32Icm42688, AChipResetIsDetectedOnDataReadyAndByThePeriodicCheck) {
  Rig rig;
  rig.start_ok();
  EXPECT_TRUE(rig.imu.check_alive());
  rig.chip.power_on_reset();  // brown-out: RESET_DONE set, configuration gone
  rig.imu.on_data_ready(1000U);
  EXPECT_EQ(rig.imu.counters().chip_resets, 1U);
  EXPECT_FALSE(rig.imu.healthy());
  EXPECT_FALSE(rig.imu.started());
  rig.chip.now_us += 2000U;
  rig.start_ok();  // the board restarts it
  EXPECT_TRUE(rig.imu.healthy());
  EXPECT_EQ(rig.imu.counters().starts, 2U);
  // A reset seen only by the periodic check (INT_STATUS read by someone else).
  rig.chip.power_on_reset();
  std::array<std::uint8_t, 2> tx{reg::kIntStatus | reg::kSpiRead, 0};
  std::array<std::uint8_t, 2> rx{};
  ASSERT_TRUE(rig.chip.transfer(tx, rx));
  EXPECT_FALSE(rig.imu.check_alive());
  EXPECT_EQ(rig.imu.counters().chip_resets, 2U);
  EXPECT_FALSE(rig.imu.healthy());
}

TEST(Stm32Icm42688, AWhoAmIThatChangesIsCountedByThePeriodicCheck) {
  Rig rig;
  rig.start_ok();
  rig.chip.who_am_i = 0x00U;  // the bus reads zeros: chip gone
  EXPECT_FALSE(rig.imu.check_alive());
  EXPECT_EQ(rig.imu.counters().who_am_i_mismatches, 1U);
  EXPECT_FALSE(rig.imu.healthy());
}

TEST(Stm32Icm42688, ModelSpiSemantics) {
  Icm42688Model chip;
  // Burst write with auto-increment, burst read back.
  const std::array<std::uint8_t, 3> w{reg::kGyroConfig0, 0x23U, 0x45U};
  std::array<std::uint8_t, 3> rx{};
  ASSERT_TRUE(chip.transfer(w, rx));
  EXPECT_EQ(chip.peek(reg::kGyroConfig0), 0x23U);
  EXPECT_EQ(chip.peek(reg::kAccelConfig0), 0x45U);
  const std::array<std::uint8_t, 3> r{reg::kGyroConfig0 | reg::kSpiRead, 0, 0};
  ASSERT_TRUE(chip.transfer(r, rx));
  EXPECT_EQ(rx[1], 0x23U);
  EXPECT_EQ(rx[2], 0x45U);
  // FIFO count in bytes, big endian by default; FIFO_DATA pops without advancing the address.
  chip.push_record(record({0x0102, 0, 0}, {0, 0, 0}));
  std::array<std::uint8_t, 3> count_tx{reg::kFifoCountH | reg::kSpiRead, 0, 0};
  ASSERT_TRUE(chip.transfer(count_tx, rx));
  EXPECT_EQ(rx[1], 0U);
  EXPECT_EQ(rx[2], 16U);
  std::array<std::uint8_t, 17> fifo_tx{reg::kFifoData | reg::kSpiRead};
  std::array<std::uint8_t, 17> fifo_rx{};
  ASSERT_TRUE(chip.transfer(fifo_tx, fifo_rx));
  EXPECT_EQ(fifo_rx[1], 0x68U);
  EXPECT_EQ(fifo_rx[8], 0x01U);
  EXPECT_EQ(fifo_rx[9], 0x02U);
  EXPECT_EQ(chip.fifo_bytes(), 0U);
  // Empty: the FIFO-empty header and -32768 samples.
  ASSERT_TRUE(chip.transfer(fifo_tx, fifo_rx));
  EXPECT_EQ(fifo_rx[1], 0x80U);
  EXPECT_EQ(fifo_rx[2], 0x80U);
  EXPECT_EQ(fifo_rx[3], 0x00U);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
