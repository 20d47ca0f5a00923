// TDK InvenSense ICM-42688-P IMU on SPI as a hal::ImuInput (hal/sensor_input.hpp).
//
// Configuration: SPI only (I2C disabled), gyro +-2000 dps and accel +-16 g at one ODR (1 kHz
// default; 2, 4, 8 kHz), the UI filter bandwidth as configured (the anti-alias filter stays at its
// reset setting), low-noise mode for both, the FIFO in stream mode with packet 3 (header, accel,
// gyro, 8-bit temperature, 16-bit timestamp: 16 bytes), FIFO count in records, and the FIFO
// threshold interrupt on INT1 (push-pull, active high, 8 us pulse) at every ODR while the FIFO
// holds `records_per_interrupt` records or more.
//
// Why packet 3 and not packet 4 (20-bit data, 20 bytes): 16-bit data at +-2000 dps is
// 0.061 deg/s per LSB, the same size as the gyro noise over the filter bandwidth (2.8 mdps/rtHz
// over a few hundred Hz), and 0.49 mg per LSB at +-16 g, under the accel noise; packet 4 would
// cost 25 % more SPI time per sample for resolution below the noise, and its scale (fixed
// full-scale, 19/18 significant bits) is one more thing to get wrong.
//
// Timestamps: from the data-ready time and the ODR. The newest record in the FIFO is taken at
// now_us, the earlier ones one ODR period apart. The FIFO's own 16-bit timestamp counts the chip's
// clock (its RC oscillator, a few percent off), wraps every 65 ms and would need a mapping to the
// board's clock that the data-ready time gives for free; it is read and ignored.
//
// Transport: `Spi` has `bool transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t>
// rx)`, full duplex, the two of the same length, chip select held for the whole transfer; `Delay`
// has `void delay_us(std::uint32_t)`. Both are template parameters: no virtual call, no heap.
//
// Context: on_data_ready() is made by the board's EXTI handler for INT1; next() by the loop. The
// ring is not lock-free across the two (an overflowing push moves the read index): the board masks
// the EXTI line around next(), or calls on_data_ready() from the loop when the EXTI flag is set.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boards/stm32h743/drivers/icm42688_registers.hpp"
#include "hal/sensor_input.hpp"

namespace windhover::boards::stm32h743 {

template <typename T>
concept SpiTransport = requires(T& spi, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  { spi.transfer(tx, rx) } -> std::same_as<bool>;
};

template <typename T>
concept MicrosecondDelay = requires(T& delay, std::uint32_t us) {
  delay.delay_us(us);
};

enum class Icm42688Odr : std::uint8_t { k1kHz, k2kHz, k4kHz, k8kHz };

// GYRO_ACCEL_CONFIG0's UI filter bandwidth codes (icm42688_registers.hpp).
enum class Icm42688UiFilter : std::uint8_t {
  kOdrDiv2 = 0,
  kOdrDiv4 = 1,  // max(400 Hz, ODR) / 4: the reset value
  kOdrDiv5 = 2,
  kOdrDiv8 = 3,
  kOdrDiv10 = 4,
  kOdrDiv16 = 5,
  kOdrDiv20 = 6,
  kOdrDiv40 = 7,
  kLowLatency = 14,    // max(400 Hz, ODR)
  kLowLatency8x = 15,  // max(200 Hz, 8 ODR)
};

[[nodiscard]] constexpr std::uint8_t odr_code(Icm42688Odr odr) {
  switch (odr) {
    case Icm42688Odr::k2kHz:
      return 5U;
    case Icm42688Odr::k4kHz:
      return 4U;
    case Icm42688Odr::k8kHz:
      return 3U;
    case Icm42688Odr::k1kHz:
      break;
  }
  return 6U;
}
[[nodiscard]] constexpr std::uint32_t odr_period_us(Icm42688Odr odr) {
  switch (odr) {
    case Icm42688Odr::k2kHz:
      return 500U;
    case Icm42688Odr::k4kHz:
      return 250U;
    case Icm42688Odr::k8kHz:
      return 125U;
    case Icm42688Odr::k1kHz:
      break;
  }
  return 1000U;
}

// The chip's axes to the body frame (x forward, y left, z up): body = R * chip, R a signed
// permutation matrix (one +-1 per row and column), as PX4's SENS_BOARD_ROT / rotation enum.
using AxisRotation = std::array<std::array<std::int8_t, 3>, 3>;
inline constexpr AxisRotation kRotationIdentity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
inline constexpr AxisRotation kRotationYaw90{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};  // chip x = body y
inline constexpr AxisRotation kRotationYaw180{{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
inline constexpr AxisRotation kRotationYaw270{{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}};
inline constexpr AxisRotation kRotationRoll180{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};  // chip upside down
[[nodiscard]] bool valid_rotation(const AxisRotation& r);

struct Icm42688Config {
  Icm42688Odr odr{Icm42688Odr::k1kHz};
  Icm42688UiFilter gyro_filter{Icm42688UiFilter::kOdrDiv4};
  Icm42688UiFilter accel_filter{Icm42688UiFilter::kOdrDiv4};
  // FIFO watermark: INT1 fires at each ODR while the FIFO holds this many records or more.
  std::uint16_t records_per_interrupt{1};
  AxisRotation rotation{kRotationIdentity};
};

enum class Icm42688StartError : std::uint8_t {
  kNone = 0,
  kBadConfig,  // rotation not a signed permutation, or watermark 0 or beyond a burst
  kSpi,        // a transfer failed
  kWhoAmI,     // WHO_AM_I is not 0x47: `read` has what it was
  kReadBack,   // a configuration register did not read back: `reg` names it
};

struct Icm42688StartResult {
  Icm42688StartError error{Icm42688StartError::kNone};
  std::uint8_t reg{0};  // the register concerned (kWhoAmI, kReadBack, kSpi)
  std::uint8_t expected{0};
  std::uint8_t read{0};
  [[nodiscard]] bool ok() const { return error == Icm42688StartError::kNone; }
};

// The datasheet name of a bank 0 register the driver touches ("?" for others).
[[nodiscard]] const char* icm42688_register_name(std::uint8_t address);

struct Icm42688Write {
  std::uint8_t reg;
  std::uint8_t value;
};
// The configuration writes in order, before PWR_MGMT0 (each one read back afterwards).
inline constexpr std::size_t kIcm42688ConfigWrites = 12;
[[nodiscard]] std::array<Icm42688Write, kIcm42688ConfigWrites> icm42688_config_writes(const Icm42688Config& c);
inline constexpr std::uint8_t kIcm42688PwrMgmt0Value = icm42688::kGyroLowNoise | icm42688::kAccelLowNoise;

enum class PacketStatus : std::uint8_t { kOk, kEmpty, kBadHeader, kInvalidSample };
// One packet 3 in the chip's format to body-frame SI units (rates rad/s, specific force m/s^2);
// fills only gyro_rad_s and accel_m_s2.
[[nodiscard]] PacketStatus decode_packet3(std::span<const std::uint8_t, icm42688::kPacket3Bytes> packet,
                                          const AxisRotation& rotation, hal::ImuSample& out);

struct Icm42688Counters {
  std::uint32_t samples{0};         // samples queued
  std::uint32_t fifo_full{0};       // INT_STATUS FIFO_FULL seen (records lost in the chip)
  std::uint32_t burst_overflow{0};  // records beyond one burst, flushed unread
  std::uint32_t bad_packets{0};     // wrong header, FIFO-empty marker or -32768 sample
  std::uint32_t spi_errors{0};
  std::uint32_t empty_fifo{0};           // data-ready with a FIFO count of 0
  std::uint32_t who_am_i_mismatches{0};  // periodic check read something else than 0x47
  std::uint32_t chip_resets{0};          // RESET_DONE seen, or PWR_MGMT0 lost, after start
  std::uint32_t ring_overflows{0};       // oldest queued sample dropped for a new one
  std::uint32_t starts{0};               // successful start() calls
};

template <SpiTransport Spi, MicrosecondDelay Delay, std::size_t kRingSize = 32, std::size_t kMaxBurst = 16>
class Icm42688 {
 public:
  static_assert(kRingSize >= 2 && kMaxBurst >= 1);
  static constexpr std::size_t kBurstBytes = 1 + kMaxBurst * icm42688::kPacket3Bytes;
  // Unhealthy after this many data-ready events in a row with an SPI error or an empty FIFO.
  static constexpr std::uint32_t kUnhealthyAfter = 3;

  Icm42688(Spi& spi, Delay& delay) : spi_(spi), delay_(delay) {}

  // WHO_AM_I, soft reset, configuration, read-back, low-noise mode, start-up wait, FIFO flush.
  [[nodiscard]] Icm42688StartResult start(const Icm42688Config& config) {
    using namespace icm42688;
    started_ = false;
    fault_latched_ = false;
    consecutive_failures_ = 0;
    if (!valid_rotation(config.rotation) || config.records_per_interrupt == 0U ||
        config.records_per_interrupt > kMaxBurst) {
      return {Icm42688StartError::kBadConfig, 0, 0, 0};
    }
    config_ = config;
    period_us_ = odr_period_us(config.odr);
    // Bank 0 first: after an MCU reset the chip may still be in another bank (REG_BANK_SEL is at
    // 0x76 in every bank).
    if (!write(kRegBankSel, 0U)) {
      return spi_failed(kRegBankSel);
    }
    std::uint8_t who = 0;
    if (!read(kWhoAmI, who)) {
      return spi_failed(kWhoAmI);
    }
    if (who != kWhoAmIValue) {
      return {Icm42688StartError::kWhoAmI, kWhoAmI, kWhoAmIValue, who};
    }
    if (!write(kDeviceConfig, kSoftReset)) {
      return spi_failed(kDeviceConfig);
    }
    delay_.delay_us(kSoftResetWaitUs);
    std::uint8_t status = 0;
    if (!read(kIntStatus, status)) {  // clears RESET_DONE: seen again later means a chip reset
      return spi_failed(kIntStatus);
    }
    const auto writes = icm42688_config_writes(config);
    for (const auto& w : writes) {
      if (!write(w.reg, w.value)) {
        return spi_failed(w.reg);
      }
    }
    for (const auto& w : writes) {
      if (auto r = check(w.reg, w.value); !r.ok()) {
        return r;
      }
    }
    if (!write(kPwrMgmt0, kIcm42688PwrMgmt0Value)) {
      return spi_failed(kPwrMgmt0);
    }
    delay_.delay_us(kModeChangeWaitUs);
    if (auto r = check(kPwrMgmt0, kIcm42688PwrMgmt0Value); !r.ok()) {
      return r;
    }
    delay_.delay_us(kGyroStartupUs - kModeChangeWaitUs);
    // What the FIFO holds from the start-up is dropped; the first interrupt brings fresh data.
    if (!write(kSignalPathReset, kFifoFlush) || !read(kIntStatus, status)) {
      return spi_failed(kSignalPathReset);
    }
    started_ = true;
    ++counters_.starts;
    return {};
  }

  // INT1: reads INT_STATUS and FIFO_COUNT, then the FIFO in one burst (at most kMaxBurst
  // records: the rest is flushed and counted), queues the samples.
  void on_data_ready(std::uint64_t now_us) {
    using namespace icm42688;
    if (!started_) {
      return;
    }
    std::array<std::uint8_t, 4> tx{static_cast<std::uint8_t>(kIntStatus | kSpiRead), 0, 0, 0};
    std::array<std::uint8_t, 4> rx{};
    if (!spi_.transfer(tx, rx)) {
      ++counters_.spi_errors;
      ++consecutive_failures_;
      return;
    }
    const std::uint8_t status = rx[1];
    if ((status & kIntStatusResetDone) != 0U) {
      // The chip reset itself (brown-out): its configuration is gone; start() again.
      ++counters_.chip_resets;
      fault_latched_ = true;
      started_ = false;
      return;
    }
    if ((status & kIntStatusFifoFull) != 0U) {
      ++counters_.fifo_full;
    }
    const std::uint32_t count = (static_cast<std::uint32_t>(rx[2]) << 8U) | rx[3];
    if (count == 0U) {
      ++counters_.empty_fifo;
      ++consecutive_failures_;
      return;
    }
    const std::uint32_t n = count < kMaxBurst ? count : static_cast<std::uint32_t>(kMaxBurst);
    const std::size_t bytes = 1U + n * kPacket3Bytes;
    burst_tx_[0] = static_cast<std::uint8_t>(kFifoData | kSpiRead);
    if (!spi_.transfer(std::span<const std::uint8_t>(burst_tx_.data(), bytes),
                       std::span<std::uint8_t>(burst_rx_.data(), bytes))) {
      ++counters_.spi_errors;
      ++consecutive_failures_;
      return;
    }
    if (count > n) {
      // Reading on would hand out records older than the timing assumes: flush them.
      counters_.burst_overflow += count - n;
      if (!write(kSignalPathReset, kFifoFlush)) {
        ++counters_.spi_errors;
      }
    }
    consecutive_failures_ = 0;
    const float dt_s = static_cast<float>(period_us_) * 1e-6F;
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t sequence = sequence_++;
      const std::span<const std::uint8_t, kPacket3Bytes> packet(burst_rx_.data() + 1U + i * kPacket3Bytes,
                                                                kPacket3Bytes);
      hal::ImuSample s;
      if (decode_packet3(packet, config_.rotation, s) != PacketStatus::kOk) {
        ++counters_.bad_packets;
        continue;
      }
      const std::uint64_t age_us = static_cast<std::uint64_t>(count - 1U - i) * period_us_;
      s.timestamp_us = now_us >= age_us ? now_us - age_us : 0U;
      s.sequence = sequence;
      s.valid = true;
      s.dt_s = dt_s;
      push(s);
    }
    sequence_ += count - n;  // the flushed records leave a gap in the sequence
  }

  // Periodic check (e.g. 1 Hz): WHO_AM_I still 0x47 and PWR_MGMT0 still as written (a chip that
  // reset reads 0 there). False, counted and unhealthy if not.
  bool check_alive() {
    using namespace icm42688;
    if (!started_) {
      return false;
    }
    std::uint8_t who = 0;
    std::uint8_t pwr = 0;
    if (!read(kWhoAmI, who) || !read(kPwrMgmt0, pwr)) {
      ++counters_.spi_errors;
      ++consecutive_failures_;
      return false;
    }
    bool alive = true;
    if (who != kWhoAmIValue) {
      ++counters_.who_am_i_mismatches;
      fault_latched_ = true;
      alive = false;
    } else if (pwr != kIcm42688PwrMgmt0Value) {
      ++counters_.chip_resets;
      fault_latched_ = true;
      started_ = false;
      alive = false;
    }
    return alive;
  }

  // hal::ImuInput: the oldest queued sample.
  bool next(hal::ImuSample& out) {
    if (count_ == 0U) {
      return false;
    }
    out = ring_[head_];
    head_ = (head_ + 1U) % kRingSize;
    --count_;
    return true;
  }

  [[nodiscard]] bool healthy() const { return started_ && !fault_latched_ && consecutive_failures_ < kUnhealthyAfter; }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] const Icm42688Counters& counters() const { return counters_; }
  [[nodiscard]] std::size_t queued() const { return count_; }
  [[nodiscard]] std::uint32_t period_us() const { return period_us_; }

 private:
  bool write(std::uint8_t reg, std::uint8_t value) {
    const std::array<std::uint8_t, 2> tx{reg, value};
    std::array<std::uint8_t, 2> rx{};
    return spi_.transfer(tx, rx);
  }
  bool read(std::uint8_t reg, std::uint8_t& value) {
    const std::array<std::uint8_t, 2> tx{static_cast<std::uint8_t>(reg | icm42688::kSpiRead), 0U};
    std::array<std::uint8_t, 2> rx{};
    if (!spi_.transfer(tx, rx)) {
      return false;
    }
    value = rx[1];
    return true;
  }
  Icm42688StartResult check(std::uint8_t reg, std::uint8_t expected) {
    std::uint8_t value = 0;
    if (!read(reg, value)) {
      return spi_failed(reg);
    }
    if (value != expected) {
      return {Icm42688StartError::kReadBack, reg, expected, value};
    }
    return {};
  }
  Icm42688StartResult spi_failed(std::uint8_t reg) {
    ++counters_.spi_errors;
    return {Icm42688StartError::kSpi, reg, 0, 0};
  }
  void push(const hal::ImuSample& s) {
    if (count_ == kRingSize) {
      head_ = (head_ + 1U) % kRingSize;  // drop the oldest
      --count_;
      ++counters_.ring_overflows;
    }
    ring_[(head_ + count_) % kRingSize] = s;
    ++count_;
    ++counters_.samples;
  }

  Spi& spi_;
  Delay& delay_;
  Icm42688Config config_{};
  std::uint32_t period_us_{1000U};
  bool started_{false};
  bool fault_latched_{false};
  std::uint32_t consecutive_failures_{0};
  std::uint32_t sequence_{0};
  Icm42688Counters counters_{};
  std::array<hal::ImuSample, kRingSize> ring_{};
  std::size_t head_{0};
  std::size_t count_{0};
  std::array<std::uint8_t, kBurstBytes> burst_tx_{};  // zeros after the address byte
  std::array<std::uint8_t, kBurstBytes> burst_rx_{};
};

}  // namespace windhover::boards::stm32h743
