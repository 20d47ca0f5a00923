// Polled full-duplex SPI master on an STM32H7 SPI (RM0433 chapter 50), the transport of the
// ICM-42688-P driver (icm42688.hpp, SpiTransport): mode 3 (CPOL = 1, CPHA = 1: what the chip
// uses), 8-bit frames, MSB first, software slave management (SSM = 1, SSI = 1) with the chip
// select a GPIO output the port drives, FIFO threshold 1 frame. No interrupt, no DMA: a transfer
// of n bytes is TSIZE = n, SPE = 1, CS low, CSTART, then per byte TXP -> TXDR, RXP -> RXDR, then
// EOT, EOT/TXTF cleared, SPE = 0, CS high (RM0433 chapter 50, "Procedure for enabling SPI" and
// "SPI status flags"; ST's HAL polls the same way). Every wait polls SR at most `spin_limit`
// times: a peripheral that never answers makes transfer() return false with CS high and SPE off,
// and counts it; it never hangs.
//
// Why one byte in flight at a time (write one, read one) rather than filling the 16-frame FIFO:
// the RxFIFO then never holds more than one frame, so it cannot overrun whatever the CPU is
// doing, and there is no RXPLVL/RXWNE bookkeeping. The price: SCK pauses between bytes for the
// CPU's RXDR read, SR poll and TXDR write (a few APB accesses, of the order of 0.1 us; not
// measured) on top of the 0.4 us a byte takes at 20 MHz (the board's SCK), so the IMU's 257-byte
// burst takes somewhat more than its 103 us of clocking. Keeping several frames in the TxFIFO, or DMA, is the
// optimisation when that matters; neither is done.
//
// Register access goes through `Bus` (SpiBus below): SpiMmio on the chip (volatile accesses to
// the register block and the chip select's BSRR), a model of the peripheral in the host tests
// (tests/boards/stm32h743/spi_peripheral_model.hpp) that answers every status read and data
// write the way the peripheral does, so the same sequence is stepped there byte by byte.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boards/stm32h743/drivers/gpio_io.hpp"
#include "boards/stm32h743/registers/gpio.hpp"
#include "boards/stm32h743/registers/spi.hpp"

namespace windhover::boards::stm32h743 {

struct SpiConfig {
  // spi_ker_ck: for SPI1..3 the clock RCC_D2CCIP1R.SPI123SEL selects (pll1_q_ck after reset).
  std::uint32_t kernel_clock_hz{0};
  // The fastest SCK the device allows (ICM-42688-P: 24 MHz); the port takes the fastest
  // prescaler whose SCK is not above it.
  std::uint32_t max_sck_hz{0};
};

enum class SpiStartError : std::uint8_t {
  kNone = 0,
  kZeroClock,       // kernel_clock_hz or max_sck_hz is 0
  kSckUnreachable,  // even spi_ker_ck / 256 (the largest MBR) is faster than max_sck_hz
  kZeroSpinLimit,   // every wait would time out at once
};

struct SpiClockChoice {
  SpiStartError error{SpiStartError::kNone};
  std::uint8_t mbr{0};      // CFG1.MBR: SCK = spi_ker_ck / 2^(mbr + 1), /2 .. /256
  std::uint32_t sck_hz{0};  // the SCK that gives (rounded down)
};

// The prescaler: the smallest MBR with spi_ker_ck / 2^(MBR + 1) <= max_sck_hz, compared exactly
// (kernel <= max * 2^(MBR + 1)), so a kernel clock of 96 000 001 Hz and 24 MHz gives /8, not /4.
[[nodiscard]] constexpr SpiClockChoice spi_clock_choice(std::uint32_t kernel_clock_hz, std::uint32_t max_sck_hz) {
  if (kernel_clock_hz == 0U || max_sck_hz == 0U) {
    return {SpiStartError::kZeroClock, 0, 0};
  }
  for (unsigned mbr = 0; mbr < 8U; ++mbr) {
    if ((static_cast<std::uint64_t>(max_sck_hz) << (mbr + 1U)) >= kernel_clock_hz) {
      return {SpiStartError::kNone, static_cast<std::uint8_t>(mbr), kernel_clock_hz >> (mbr + 1U)};
    }
  }
  return {SpiStartError::kSckUnreachable, 0, 0};
}

// What start() writes (the host tests compare against literal values).
// CFG1: 8-bit frames (DSIZE = 7), RXP/TXP per frame (FTHLV = 0), CRC off with CRCSIZE at its
// reset value 7, no DMA, MBR.
[[nodiscard]] constexpr std::uint32_t spi_cfg1_value(std::uint8_t mbr) {
  return spi::kCfg1Dsize(7U) | spi::kCfg1Fthlv(0U) | spi::kCfg1Crcsize(7U) | spi::kCfg1Mbr(mbr);
}
// CFG2: master, full duplex (COMM = 0), Motorola (SP = 0), MSB first, CPOL = CPHA = 1, SSM = 1
// (no NSS pin: SSOE = 0), AFCNTR = 1. AFCNTR matters because SPE goes to 0 after every transfer:
// without it the SPI lets go of its pins while disabled (SPI_CFG2.AFCNTR description) and SCK would float
// between transfers, an edge the chip could clock when CS next falls; with it SCK stays driven at
// its idle level (high in mode 3).
inline constexpr std::uint32_t kSpiCfg2Mode3Master =
    spi::kCfg2Master | spi::kCfg2Cpol | spi::kCfg2Cpha | spi::kCfg2Ssm | spi::kCfg2Afcntr;
// CR1 between transfers: SSI = 1, the internal SS input inactive (with SSM = 1 a master whose SS
// reads active takes a mode fault and clears SPE: RM0433 chapter 50, "Mode fault (MODF)").
inline constexpr std::uint32_t kSpiCr1Idle = spi::kCr1Ssi;

struct SpiCounters {
  std::uint32_t transfers{0};  // completed
  std::uint32_t bytes{0};      // moved by completed transfers
  std::uint32_t timeouts{0};   // a wait for TXP, RXP or EOT ran out of spins
  std::uint32_t rejected{0};   // not started, empty, tx/rx of different sizes, more than 65535 bytes
  std::uint32_t overruns{0};   // SR.OVR seen at the end (cleared through IFCR); the transfer failed
};

// What BasicSpiPort needs from the hardware.
template <typename T>
concept SpiBus = requires(T& bus, std::uint32_t value, std::uint8_t byte, bool asserted) {
  { bus.status() } -> std::same_as<std::uint32_t>;  // SR
  bus.write_cr1(value);
  bus.write_cr2(value);
  bus.write_cfg1(value);
  bus.write_cfg2(value);
  bus.write_ier(value);
  bus.write_ifcr(value);
  bus.write_data8(byte);                               // one frame into TXDR
  { bus.read_data8() } -> std::same_as<std::uint8_t>;  // one frame from RXDR
  bus.chip_select(asserted);                           // true: CS low
  bus.init_chip_select();                              // CS pin to an output, deasserted
};

// The chip: the SPI block and the chip select's port and pin.
class SpiMmio {
 public:
  SpiMmio(SpiRegisters& spi, GpioRegisters& cs_port, std::uint8_t cs_pin)
      : spi_(&spi), cs_port_(&cs_port), cs_pin_(cs_pin) {}

  [[nodiscard]] std::uint32_t status() const { return spi_->SR; }
  void write_cr1(std::uint32_t v) { spi_->CR1 = v; }
  void write_cr2(std::uint32_t v) { spi_->CR2 = v; }
  void write_cfg1(std::uint32_t v) { spi_->CFG1 = v; }
  void write_cfg2(std::uint32_t v) { spi_->CFG2 = v; }
  void write_ier(std::uint32_t v) { spi_->IER = v; }
  void write_ifcr(std::uint32_t v) { spi_->IFCR = v; }
  // Byte-wide accesses: with 8-bit frames the access size is the number of frames, so a 32-bit
  // store to TXDR would push four frames and a 32-bit load from RXDR pop up to four (RM0433
  // chapter 50, "Data packing"). The low byte is at the register's address (little-endian core).
  void write_data8(std::uint8_t byte) { *reinterpret_cast<volatile std::uint8_t*>(&spi_->TXDR) = byte; }
  [[nodiscard]] std::uint8_t read_data8() { return *reinterpret_cast<const volatile std::uint8_t*>(&spi_->RXDR); }
  void chip_select(bool asserted) { write_pin(*cs_port_, cs_pin_, !asserted); }
  void init_chip_select() { configure_output(*cs_port_, cs_pin_, true); }

 private:
  SpiRegisters* spi_;
  GpioRegisters* cs_port_;
  std::uint8_t cs_pin_;
};

template <SpiBus Bus>
class BasicSpiPort {
 public:
  explicit BasicSpiPort(Bus bus) : bus_(bus) {}

  // The SPI's clock (RCC APB2ENR.SPI1EN for SPI1) and its SCK/MISO/MOSI pins (spi_pins.hpp) are
  // the board's; start() configures the chip select pin and the peripheral and leaves it disabled.
  [[nodiscard]] SpiStartError start(const SpiConfig& config, std::uint32_t spin_limit);

  // Icm42688's SpiTransport: tx.size() == rx.size(), 1..65535 bytes, CS low for exactly the
  // transfer. False (and counted) when refused, on a timeout or an overrun; rx is then undefined.
  [[nodiscard]] bool transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx);

  [[nodiscard]] const SpiCounters& counters() const { return counters_; }
  [[nodiscard]] bool started() const { return started_; }
  [[nodiscard]] std::uint32_t sck_hz() const { return sck_hz_; }
  [[nodiscard]] Bus& bus() { return bus_; }

 private:
  [[nodiscard]] bool wait_for(std::uint32_t flag);
  bool abort_transfer();

  Bus bus_;
  std::uint32_t spin_limit_{0};
  std::uint32_t sck_hz_{0};
  bool started_{false};
  SpiCounters counters_{};
};

template <SpiBus Bus>
SpiStartError BasicSpiPort<Bus>::start(const SpiConfig& config, std::uint32_t spin_limit) {
  started_ = false;
  const SpiClockChoice clock = spi_clock_choice(config.kernel_clock_hz, config.max_sck_hz);
  if (clock.error != SpiStartError::kNone) {
    return clock.error;
  }
  if (spin_limit == 0U) {
    return SpiStartError::kZeroSpinLimit;
  }
  bus_.init_chip_select();  // CS high before anything can clock
  // SPE = 0 first: CFG1/CFG2 are write-protected while SPE = 1 (SPI_CR1.SPE description). SSI = 1 before
  // MASTER is set, as ST's HAL orders it, so SS never reads active in master mode.
  bus_.write_cr1(kSpiCr1Idle);
  bus_.write_ier(0U);  // polled
  bus_.write_cfg1(spi_cfg1_value(clock.mbr));
  bus_.write_cfg2(kSpiCfg2Mode3Master);
  bus_.write_ifcr(spi::kIfcrAll);
  spin_limit_ = spin_limit;
  sck_hz_ = clock.sck_hz;
  started_ = true;
  return SpiStartError::kNone;
}

template <SpiBus Bus>
bool BasicSpiPort<Bus>::wait_for(std::uint32_t flag) {
  for (std::uint32_t i = 0; i < spin_limit_; ++i) {
    if ((bus_.status() & flag) != 0U) {
      return true;
    }
  }
  return false;
}

template <SpiBus Bus>
bool BasicSpiPort<Bus>::abort_transfer() {
  // SPE = 0 stops the transfer, flushes both FIFOs and resets the state machine (SPI_CR1.SPE); a
  // suspend request (CSUSP, then wait for SUSP) is the gentler stop of a live transfer but is one
  // more wait on a peripheral that has just failed one. Flags cleared so the next transfer starts
  // clean, then CS released.
  bus_.write_ifcr(spi::kIfcrAll);
  bus_.write_cr1(kSpiCr1Idle);
  bus_.chip_select(false);
  ++counters_.timeouts;
  return false;
}

template <SpiBus Bus>
bool BasicSpiPort<Bus>::transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  if (!started_ || tx.empty() || tx.size() != rx.size() || tx.size() > spi::kMaxTransferFrames) {
    ++counters_.rejected;
    return false;
  }
  const std::size_t n = tx.size();
  // TSIZE while SPE = 0, then enable, select, start (CSTART only has an effect with SPE = 1).
  bus_.write_cr2(spi::kCr2Tsize(static_cast<std::uint32_t>(n)));
  bus_.write_cr1(kSpiCr1Idle | spi::kCr1Spe);
  bus_.chip_select(true);
  bus_.write_cr1(kSpiCr1Idle | spi::kCr1Spe | spi::kCr1Cstart);
  for (std::size_t i = 0; i < n; ++i) {
    if (!wait_for(spi::kSrTxp)) {
      return abort_transfer();
    }
    bus_.write_data8(tx[i]);
    if (!wait_for(spi::kSrRxp)) {
      return abort_transfer();
    }
    rx[i] = bus_.read_data8();
  }
  if (!wait_for(spi::kSrEot)) {
    return abort_transfer();
  }
  const bool overrun = (bus_.status() & spi::kSrOvr) != 0U;
  // EOT and TXTF must be cleared before the next transfer is enabled ("SPI status flags"); OVR too if set.
  bus_.write_ifcr(spi::kIfcrEotc | spi::kIfcrTxtfc | (overrun ? spi::kIfcrOvrc : 0U));
  bus_.write_cr1(kSpiCr1Idle);  // SPE = 0; SCK stays high (AFCNTR)
  bus_.chip_select(false);
  if (overrun) {
    ++counters_.overruns;
    return false;
  }
  ++counters_.transfers;
  counters_.bytes += static_cast<std::uint32_t>(n);
  return true;
}

// The image's port: compiled once, in spi_port.cpp.
using SpiPort = BasicSpiPort<SpiMmio>;
extern template class BasicSpiPort<SpiMmio>;

}  // namespace windhover::boards::stm32h743
