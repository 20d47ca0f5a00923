// A register-level model of the ICM-42688-P for the driver's host tests: user bank 0 (and the
// other banks as plain memory behind REG_BANK_SEL), SPI framing (bit 7 of the first byte = read,
// auto-increment, FIFO_DATA a continuous read register), soft reset back to the reset values,
// INT_STATUS cleared on read, a FIFO of packet-3 records that the test fills in the chip's own
// format, FIFO_COUNT in bytes or records and either endianness as INTF_CONFIG0 says, FIFO flush,
// and a log of every write with the model's time, so a test can check order and timing.
// Timing rules enforced: writes within 1 ms of a soft reset, and within 200 us of PWR_MGMT0 taking
// a sensor out of off, are ignored (and counted), as the datasheet forbids them.
// Faults to inject: a different WHO_AM_I, register bits that do not hold, failing transfers,
// a power-on reset.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "boards/stm32h743/drivers/icm42688_registers.hpp"

namespace windhover::boards::stm32h743::testing {

namespace reg = icm42688;

class Icm42688Model {
 public:
  struct Write {
    std::uint64_t time_us;
    std::uint8_t bank;
    std::uint8_t reg;
    std::uint8_t value;
  };
  // One FIFO record in the chip's axes and LSBs.
  struct Record {
    std::array<std::int16_t, 3> accel{};
    std::array<std::int16_t, 3> gyro{};
    std::int8_t temperature{0};
    std::uint16_t timestamp{0};
    std::uint8_t header{reg::kHeaderAccel | reg::kHeaderGyro | reg::kHeaderTimestampOdr};  // 0x68
  };
  static constexpr std::size_t kFifoBytes = 2048;

  Icm42688Model() { power_on_reset(); }

  // ---- SPI slave: one transfer with chip select asserted throughout ----
  bool transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
    ++transfers;
    if (tx.size() != rx.size() || tx.empty()) {
      ++framing_errors;
      return false;
    }
    if (fail_transfers > 0U) {
      --fail_transfers;
      return false;
    }
    const bool is_read = (tx[0] & reg::kSpiRead) != 0U;
    std::uint8_t address = tx[0] & 0x7FU;
    rx[0] = 0U;
    for (std::size_t i = 1; i < tx.size(); ++i) {
      if (is_read) {
        rx[i] = read_register(address);
      } else {
        rx[i] = 0U;
        write_register(address, tx[i]);
      }
      if (!(is_read && address == reg::kFifoData && bank() == 0U)) {
        address = static_cast<std::uint8_t>((address + 1U) & 0x7FU);
      }
    }
    return true;
  }

  // ---- time (advanced by the test's delay) ----
  std::uint64_t now_us{0};

  // ---- the test's side ----
  void push_record(const Record& r) {
    std::array<std::uint8_t, reg::kPacket3Bytes> p{};
    p[0] = r.header;
    for (std::size_t i = 0; i < 3; ++i) {
      put_be16(&p[1 + 2 * i], static_cast<std::uint16_t>(r.accel[i]));
      put_be16(&p[7 + 2 * i], static_cast<std::uint16_t>(r.gyro[i]));
    }
    p[13] = static_cast<std::uint8_t>(r.temperature);
    put_be16(&p[14], r.timestamp);
    if (fifo_.size() + p.size() > kFifoBytes) {
      // Stream mode, full: the model drops the oldest record and flags FIFO_FULL.
      for (std::size_t i = 0; i < p.size() && !fifo_.empty(); ++i) {
        fifo_.pop_front();
      }
      bank_[0][reg::kIntStatus] |= reg::kIntStatusFifoFull;
    }
    fifo_.insert(fifo_.end(), p.begin(), p.end());
  }
  [[nodiscard]] std::size_t fifo_bytes() const { return fifo_.size(); }

  void power_on_reset() {
    for (auto& b : bank_) {
      b.fill(0U);
    }
    load_reset_values();
    fifo_.clear();
    reset_time_us_ = now_us;
    ++resets;
  }

  [[nodiscard]] std::uint8_t peek(std::uint8_t address, std::uint8_t bank = 0) const { return bank_[bank][address]; }
  [[nodiscard]] std::uint8_t bank() const { return bank_[0][reg::kRegBankSel] & 0x07U; }

  // Faults
  std::uint8_t who_am_i{reg::kWhoAmIValue};
  std::array<std::uint8_t, 128> stuck_low{};  // bank 0 bits that read 0 whatever is written
  std::uint32_t fail_transfers{0};            // the next N transfers fail

  // Records
  std::vector<Write> writes;
  std::uint32_t transfers{0};
  std::uint32_t framing_errors{0};
  std::uint32_t writes_ignored_after_reset{0};
  std::uint32_t writes_ignored_after_mode_change{0};
  std::uint32_t resets{0};
  std::uint32_t fifo_flushes{0};

 private:
  static void put_be16(std::uint8_t* p, std::uint16_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 8U);
    p[1] = static_cast<std::uint8_t>(v & 0xFFU);
  }

  // Reset values of the registers the driver writes. DS-000347's register pages were not
  // reachable to confirm them; the ones the vendor's Linux driver states are INTF_CONFIG0's
  // big-endian bits and the 1 kHz ODRs; INT_CONFIG1's INT_ASYNC_RESET = 1 is quoted by PX4. The
  // others are the model's assumption (the driver writes whole values, so it does not rely on
  // them, and the soft-reset test checks that the model restores them).
  void load_reset_values() {
    auto& b0 = bank_[0];
    b0[reg::kDeviceConfig] = 0x00U;
    b0[reg::kIntConfig] = 0x00U;
    b0[reg::kFifoConfig] = 0x00U;
    b0[reg::kIntfConfig0] = reg::kFifoCountBigEndian | reg::kSensorDataBigEndian;  // 0x30
    b0[reg::kPwrMgmt0] = 0x00U;
    b0[reg::kGyroConfig0] = 0x06U;
    b0[reg::kAccelConfig0] = 0x06U;
    b0[reg::kGyroAccelConfig0] = 0x11U;
    b0[reg::kFifoConfig1] = 0x00U;
    b0[reg::kIntConfig0] = 0x00U;
    b0[reg::kIntConfig1] = 0x10U;
    b0[reg::kIntSource0] = 0x10U;
    b0[reg::kRegBankSel] = 0x00U;
    b0[reg::kIntStatus] = reg::kIntStatusResetDone;
  }

  [[nodiscard]] bool records_mode() const { return (bank_[0][reg::kIntfConfig0] & reg::kFifoCountRecords) != 0U; }
  [[nodiscard]] std::uint16_t fifo_count() const {
    return static_cast<std::uint16_t>(records_mode() ? fifo_.size() / reg::kPacket3Bytes : fifo_.size());
  }

  std::uint8_t read_register(std::uint8_t address) {
    const std::uint8_t b = bank();
    if (address == reg::kRegBankSel) {
      return bank_[0][reg::kRegBankSel];
    }
    if (b != 0U) {
      return bank_[b][address];
    }
    switch (address) {
      case reg::kWhoAmI:
        return who_am_i;
      case reg::kIntStatus: {
        const std::uint8_t v = bank_[0][reg::kIntStatus];
        bank_[0][reg::kIntStatus] = 0U;  // clear on read
        return v;
      }
      case reg::kFifoCountH:
      case reg::kFifoCountL: {
        const std::uint16_t c = fifo_count();
        const bool big = (bank_[0][reg::kIntfConfig0] & reg::kFifoCountBigEndian) != 0U;
        const bool high = (address == reg::kFifoCountH) == big;
        return static_cast<std::uint8_t>(high ? c >> 8U : c & 0xFFU);
      }
      case reg::kFifoData: {
        if (fifo_.empty()) {
          // Empty: the "FIFO empty" header and -32768 in every field.
          const std::uint8_t v = empty_pattern_index_ == 0U          ? reg::kHeaderMsg
                                 : (empty_pattern_index_ % 2U) == 1U ? 0x80U
                                                                     : 0x00U;
          empty_pattern_index_ = (empty_pattern_index_ + 1U) % reg::kPacket3Bytes;
          return v;
        }
        const std::uint8_t v = fifo_.front();
        fifo_.pop_front();
        return v;
      }
      case reg::kSignalPathReset:
        return 0U;  // self-clearing bits
      default:
        return bank_[0][address];
    }
  }

  void write_register(std::uint8_t address, std::uint8_t value) {
    const std::uint8_t b = bank();
    writes.push_back({now_us, b, address, value});
    if (now_us < reset_time_us_ + reg::kSoftResetWaitUs && resets_by_software_ > 0U) {
      ++writes_ignored_after_reset;
      return;
    }
    if (now_us < mode_change_time_us_ + reg::kModeChangeWaitUs && mode_changes_ > 0U) {
      ++writes_ignored_after_mode_change;
      return;
    }
    if (address == reg::kRegBankSel) {
      bank_[0][reg::kRegBankSel] = value & 0x07U;
      return;
    }
    if (b != 0U) {
      bank_[b][address] = value;
      return;
    }
    switch (address) {
      case reg::kWhoAmI:
      case reg::kIntStatus:
      case reg::kFifoCountH:
      case reg::kFifoCountL:
      case reg::kFifoData:
        return;  // read only
      case reg::kDeviceConfig:
        if ((value & reg::kSoftReset) != 0U) {
          const std::uint64_t t = now_us;
          power_on_reset();
          reset_time_us_ = t;
          ++resets_by_software_;
          return;
        }
        break;
      case reg::kSignalPathReset:
        if ((value & reg::kFifoFlush) != 0U) {
          fifo_.clear();
          ++fifo_flushes;
        }
        return;
      case reg::kPwrMgmt0:
        if ((bank_[0][reg::kPwrMgmt0] & 0x0FU) == 0U && (value & 0x0FU) != 0U) {
          mode_change_time_us_ = now_us;
          ++mode_changes_;
        }
        break;
      default:
        break;
    }
    bank_[0][address] = static_cast<std::uint8_t>(value & ~stuck_low[address]);
  }

  std::array<std::array<std::uint8_t, 128>, 5> bank_{};
  std::deque<std::uint8_t> fifo_;
  std::uint64_t reset_time_us_{0};
  std::uint32_t resets_by_software_{0};
  std::uint64_t mode_change_time_us_{0};
  std::uint32_t mode_changes_{0};
  std::uint32_t empty_pattern_index_{0};
};

// The delay the driver is given: advances the model's clock.
struct ModelDelay {
  Icm42688Model* chip;
  std::uint64_t total_us{0};
  void delay_us(std::uint32_t us) {
    chip->now_us += us;
    total_us += us;
  }
};

}  // namespace windhover::boards::stm32h743::testing
