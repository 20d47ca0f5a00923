// A register-level model of one STM32H7 SPI (RM0433 chapter 50) as a master, for the host tests of
// BasicSpiPort: it is the port's `Bus` (SpiBus in spi_port.hpp), so every status read, control
// write and data access of the driver is answered the way the peripheral would, stepped by the
// driver itself (no thread, no time).
//
// Modelled: CFG1/CFG2 (and CR2) write-protected while SPE = 1 (writes ignored and counted);
// SPE = 0 flushes the FIFOs and ends a transfer; CSTART starts one only with SPE = 1, with
// TSIZE frames from CR2; TXP while frames remain to be written; each TXDR write clocks one frame
// at once (the slave's MISO byte into the 16-frame RxFIFO: full -> OVR, the frame lost); RXP
// while the RxFIFO holds a frame; TXTF and EOT after TSIZE frames; IFCR clears EOT, TXTF, OVR.
// Recorded: every frame clocked, each chip-select window (TSIZE at CS low, frames clocked in it),
// frames clocked with CS high or with a format other than 8-bit mode 3 MSB-first master, data
// accesses without TXP/RXP, status reads.
// Faults: TXP, RXP or EOT never raised; an overrun in the next transfer.
//
// The slave is byte level (SpiSlave). Icm42688SpiSlave joins the frame-level chip model
// (icm42688_model.hpp) to it: the ICM-42688-P's MISO after the first byte depends only on that
// byte (a read returns the registers from the address on, a write returns nothing), so the
// adapter hands the chip model a read whole at its first byte (its length from TSIZE, which the
// peripheral model passes on; a real slave does not need it) and a write whole at CS release.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "boards/stm32h743/drivers/spi_port.hpp"
#include "tests/boards/stm32h743/icm42688_model.hpp"

namespace windhover::boards::stm32h743::testing {

class SpiSlave {
 public:
  virtual ~SpiSlave() = default;
  virtual void select() {}
  // One frame: MOSI in, MISO out. `index` counts frames since select; `frames` is the TSIZE of the
  // transfer in progress.
  virtual std::uint8_t exchange(std::uint8_t mosi, std::size_t index, std::size_t frames) = 0;
  virtual void deselect() {}
};

// Answers frame i of each selection with `first + i` and keeps what it was sent.
class CountingSlave : public SpiSlave {
 public:
  explicit CountingSlave(std::uint8_t first) : first_(first) {}
  std::uint8_t exchange(std::uint8_t mosi, std::size_t index, std::size_t /*frames*/) override {
    received.push_back(mosi);
    return static_cast<std::uint8_t>(first_ + index);
  }
  std::vector<std::uint8_t> received;

 private:
  std::uint8_t first_;
};

class Icm42688SpiSlave : public SpiSlave {
 public:
  explicit Icm42688SpiSlave(Icm42688Model& chip) : chip_(chip) {}
  void select() override {
    tx_.clear();
    rx_.clear();
    read_ = false;
  }
  std::uint8_t exchange(std::uint8_t mosi, std::size_t index, std::size_t frames) override {
    tx_.push_back(mosi);
    if (index == 0U) {
      read_ = (mosi & icm42688::kSpiRead) != 0U;
      if (read_ && frames >= 2U) {
        std::vector<std::uint8_t> tx(frames, 0U);
        tx[0] = mosi;
        rx_.assign(frames, 0U);
        chip_.transfer(tx, rx_);
      }
      return 0U;
    }
    return read_ && index < rx_.size() ? rx_[index] : 0U;
  }
  void deselect() override {
    if (!read_ && tx_.size() >= 2U) {
      std::vector<std::uint8_t> rx(tx_.size(), 0U);
      chip_.transfer(tx_, rx);
    }
  }

 private:
  Icm42688Model& chip_;
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  bool read_{false};
};

class SpiPeripheralModel {
 public:
  static constexpr std::size_t kRxFifoFrames = 16;  // SPI1..3: 16 x 8 bits (RM0433 table "SPI features")
  static constexpr std::uint32_t kCfg1Reset = 0x00070007U;

  struct Window {
    std::uint32_t tsize_at_select{0};
    bool spe_at_select{false};
    std::size_t frames{0};
  };

  // ---- registers as last written ----
  std::uint32_t cr1{0};
  std::uint32_t cr2{0};
  std::uint32_t cfg1{kCfg1Reset};
  std::uint32_t cfg2{0};
  std::uint32_t ier{0};

  // ---- faults ----
  bool never_txp{false};
  bool never_rxp{false};
  bool never_eot{false};
  bool overrun_next_transfer{false};

  // ---- records ----
  SpiSlave* slave{nullptr};
  bool cs_low{false};
  bool cs_configured{false};
  std::vector<Window> windows;
  std::vector<std::uint8_t> mosi;  // every frame clocked
  std::uint32_t status_reads{0};
  std::uint32_t writes_while_enabled{0};  // CFG1/CFG2/CR2 while SPE = 1: ignored
  std::uint32_t frames_without_cs{0};
  std::uint32_t frames_bad_format{0};
  std::uint32_t writes_without_txp{0};
  std::uint32_t reads_without_rxp{0};
  std::uint32_t starts_without_spe{0};  // CSTART written with SPE = 0: no effect

  [[nodiscard]] bool enabled() const { return (cr1 & spi::kCr1Spe) != 0U; }
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] std::uint32_t flags() const { return flags_; }

  // ---- the port's Bus ----
  std::uint32_t status() {
    ++status_reads;
    std::uint32_t sr = flags_;
    if (txp() && !never_txp) {
      sr |= spi::kSrTxp;
    }
    if (!rx_fifo_.empty() && !never_rxp) {
      sr |= spi::kSrRxp;
    }
    if (never_eot) {
      sr &= ~spi::kSrEot;
    }
    return sr;
  }
  void write_cr1(std::uint32_t v) {
    if ((v & spi::kCr1Spe) == 0U) {
      // SPE = 0: any transfer stops, the FIFOs are flushed, the state machine reset.
      active_ = false;
      rx_fifo_.clear();
      cr1 = v & ~spi::kCr1Cstart;
      if ((v & spi::kCr1Cstart) != 0U) {
        ++starts_without_spe;
      }
      return;
    }
    cr1 = v & ~spi::kCr1Cstart;
    if ((v & spi::kCr1Cstart) != 0U && !active_) {
      active_ = true;
      tsize_ = spi::kCr2Tsize.get(cr2);
      written_ = 0;
      overrun_in_this_transfer_ = overrun_next_transfer;
      overrun_next_transfer = false;
    }
    if (active_) {
      cr1 |= spi::kCr1Cstart;  // reads 1 until EOT
    }
  }
  void write_cr2(std::uint32_t v) { protected_write(cr2, v); }
  void write_cfg1(std::uint32_t v) { protected_write(cfg1, v); }
  void write_cfg2(std::uint32_t v) { protected_write(cfg2, v); }
  void write_ier(std::uint32_t v) { ier = v; }
  void write_ifcr(std::uint32_t v) {
    flags_ &= ~(v & (spi::kSrEot | spi::kSrTxtf | spi::kSrOvr | spi::kSrUdr | spi::kSrModf));
  }
  void write_data8(std::uint8_t byte) {
    if (!txp()) {
      ++writes_without_txp;  // a real TxFIFO would hold it or drop it; here it is not clocked
      return;
    }
    if (!cs_low) {
      ++frames_without_cs;
    }
    if (!format_ok()) {
      ++frames_bad_format;
    }
    mosi.push_back(byte);
    std::uint8_t miso = 0xFFU;  // MISO pulled up, nobody driving
    if (slave != nullptr && cs_low) {
      miso = slave->exchange(byte, windows.empty() ? 0U : windows.back().frames, tsize_);
    }
    if (cs_low && !windows.empty()) {
      ++windows.back().frames;
    }
    if (overrun_in_this_transfer_) {
      flags_ |= spi::kSrOvr;  // as if a frame had been lost earlier
      overrun_in_this_transfer_ = false;
    }
    if (rx_fifo_.size() >= kRxFifoFrames) {
      flags_ |= spi::kSrOvr;
    } else {
      rx_fifo_.push_back(miso);
    }
    ++written_;
    if (written_ == tsize_) {
      flags_ |= spi::kSrTxtf | spi::kSrEot;
      active_ = false;
      cr1 &= ~spi::kCr1Cstart;
    }
  }
  std::uint8_t read_data8() {
    if (rx_fifo_.empty()) {
      ++reads_without_rxp;
      return 0U;  // "receive data register is read zero"
    }
    const std::uint8_t v = rx_fifo_.front();
    rx_fifo_.pop_front();
    return v;
  }
  void chip_select(bool asserted) {
    if (asserted && !cs_low) {
      windows.push_back({spi::kCr2Tsize.get(cr2), enabled(), 0U});
      if (slave != nullptr) {
        slave->select();
      }
    } else if (!asserted && cs_low && slave != nullptr) {
      slave->deselect();
    }
    cs_low = asserted;
  }
  void init_chip_select() {
    cs_configured = true;
    cs_low = false;
  }

 private:
  [[nodiscard]] bool txp() const { return enabled() && active_ && written_ < tsize_; }
  [[nodiscard]] bool format_ok() const {
    const std::uint32_t mode = spi::kCfg2Master | spi::kCfg2Cpol | spi::kCfg2Cpha;
    return spi::kCfg1Dsize.get(cfg1) == 7U && (cfg2 & mode) == mode && (cfg2 & spi::kCfg2Lsbfrst) == 0U &&
           spi::kCfg2Comm.get(cfg2) == 0U && spi::kCfg2Sp.get(cfg2) == 0U;
  }
  void protected_write(std::uint32_t& reg, std::uint32_t v) {
    if (enabled()) {
      ++writes_while_enabled;
      return;
    }
    reg = v;
  }

  bool active_{false};
  std::uint32_t tsize_{0};
  std::uint32_t written_{0};
  std::uint32_t flags_{0};
  bool overrun_in_this_transfer_{false};
  std::deque<std::uint8_t> rx_fifo_;
};

// The port's Bus: a handle on the model (BasicSpiPort keeps its Bus by value).
struct SpiModelBus {
  SpiPeripheralModel* model;
  std::uint32_t status() { return model->status(); }
  void write_cr1(std::uint32_t v) { model->write_cr1(v); }
  void write_cr2(std::uint32_t v) { model->write_cr2(v); }
  void write_cfg1(std::uint32_t v) { model->write_cfg1(v); }
  void write_cfg2(std::uint32_t v) { model->write_cfg2(v); }
  void write_ier(std::uint32_t v) { model->write_ier(v); }
  void write_ifcr(std::uint32_t v) { model->write_ifcr(v); }
  void write_data8(std::uint8_t b) { model->write_data8(b); }
  std::uint8_t read_data8() { return model->read_data8(); }
  void chip_select(bool asserted) { model->chip_select(asserted); }
  void init_chip_select() { model->init_chip_select(); }
};
static_assert(SpiBus<SpiModelBus>);

using ModelSpiPort = BasicSpiPort<SpiModelBus>;

}  // namespace windhover::boards::stm32h743::testing
