#include "boards/stm32h743/drivers/fdcan_port.hpp"

namespace windhover::boards::stm32h743 {

bool FdcanPort::wait_init(bool set, std::uint32_t spin_limit) const {
  for (std::uint32_t i = 0; i < spin_limit; ++i) {
    if (((regs_.CCCR & fdcan::kCccrInit) != 0U) == set) {
      return true;
    }
  }
  return false;
}

FdcanStartError FdcanPort::start(const FdcanConfig& config, std::uint32_t spin_limit) {
  started_ = false;
  const MessageRamLayout layout = layout_message_ram(config.ram);
  if (!layout.ok) {
    return FdcanStartError::kBadLayout;
  }
  if (config.filters.size() > config.ram.extended_filters) {
    return FdcanStartError::kTooManyFilters;
  }
  // Initialization mode, then configuration change enable (RM0433 56.5.6: CCE only with INIT).
  regs_.CCCR = regs_.CCCR | fdcan::kCccrInit;
  if (!wait_init(true, spin_limit)) {
    return FdcanStartError::kInitTimeout;
  }
  regs_.CCCR = regs_.CCCR | fdcan::kCccrCce;
  // Classic CAN: no FD operation, no bit rate switching; optional no-retransmission.
  modify(regs_.CCCR, fdcan::kCccrFdoe | fdcan::kCccrBrse | fdcan::kCccrDar | fdcan::kCccrTxp,
         config.disable_automatic_retransmission ? fdcan::kCccrDar : 0U);
  regs_.NBTP = config.timing.nbtp();

  // Message RAM: clear this instance's part (its content is undefined after reset, 56.4.11).
  for (std::uint32_t w = layout.standard_filter_word; w < layout.end_word; ++w) {
    ram_[w] = 0U;
  }
  for (std::size_t i = 0; i < config.filters.size(); ++i) {
    const auto element = extended_filter_element(config.filters[i]);
    ram_[layout.extended_filter_word + kExtendedFilterWords * i] = element[0];
    ram_[layout.extended_filter_word + kExtendedFilterWords * i + 1] = element[1];
  }
  regs_.SIDFC = fdcan::kStartAddress(layout.standard_filter_word) | fdcan::kSidfcLss(0U);
  regs_.XIDFC = fdcan::kStartAddress(layout.extended_filter_word) |
                fdcan::kXidfcLse(static_cast<std::uint32_t>(config.filters.size()));
  regs_.XIDAM = fdcan::kXidamEidm(0x1FFFFFFFU);
  // Standard frames and remote frames are not DroneCAN: rejected; unmatched extended as asked.
  regs_.GFC = fdcan::kGfcRrfe | fdcan::kGfcRrfs | fdcan::kGfcAnfs(fdcan::kGfcReject) |
              fdcan::kGfcAnfe(config.accept_unfiltered_extended ? fdcan::kGfcAcceptFifo0 : fdcan::kGfcReject);
  regs_.RXF0C = fdcan::kStartAddress(layout.rx_fifo0_word) | fdcan::kRxf0cF0s(config.ram.rx_fifo0_elements);
  regs_.RXF1C = 0U;
  regs_.RXBC = 0U;
  regs_.RXESC = fdcan::kRxescF0ds(0U);  // 8-byte data fields
  regs_.TXBC = fdcan::kStartAddress(layout.tx_buffer_word) | fdcan::kTxbcNdtb(0U) |
               fdcan::kTxbcTfqs(config.ram.tx_fifo_elements);  // TFQM = 0: FIFO, in order
  regs_.TXESC = fdcan::kTxescTbds(0U);
  regs_.TXEFC = 0U;
  regs_.IE = 0U;           // polled
  regs_.IR = 0xFFFFFFFFU;  // clear every flag (write 1 to clear)

  // Leave initialization: the core joins the bus after 11 recessive bits (CCE clears itself).
  regs_.CCCR = regs_.CCCR & ~fdcan::kCccrInit;
  if (!wait_init(false, spin_limit)) {
    return FdcanStartError::kInitTimeout;
  }
  layout_ = layout;
  config_ = config;
  counters_ = hal::CanErrorCounters{};
  started_ = true;
  return FdcanStartError::kNone;
}

bool FdcanPort::send(const hal::CanFrame& frame) {
  const bool valid = !frame.fd && frame.dlc <= hal::kClassicMaxDataBytes &&
                     frame.id <= (frame.extended ? hal::CanFrame::kExtendedIdMask : 0x7FFU);
  if (!started_ || !valid || (regs_.CCCR & fdcan::kCccrInit) != 0U) {
    ++counters_.tx_errors;  // not started, bus off (the core set INIT) or not a classic frame
    return false;
  }
  const std::uint32_t status = regs_.TXFQS;
  if ((status & fdcan::kTxfqsTfqf) != 0U) {
    ++counters_.tx_dropped;
    return false;
  }
  const std::uint32_t index = fdcan::kTxfqsTfqpi.get(status);
  const ElementWords element = tx_element(frame);
  const std::uint32_t base = layout_.tx_buffer_word + index * kTxElementWords;
  for (std::uint32_t w = 0; w < kTxElementWords; ++w) {
    ram_[base + w] = element.words[w];
  }
  regs_.TXBAR = 1U << index;  // request transmission of that buffer (RM0433 56.4.14)
  ++counters_.tx_ok;
  return true;
}

bool FdcanPort::receive(hal::CanFrame& out) {
  if (!started_) {
    return false;
  }
  // Bounded: at most one FIFO's worth of elements is skipped in one call.
  for (std::uint32_t attempt = 0; attempt <= config_.ram.rx_fifo0_elements; ++attempt) {
    const std::uint32_t status = regs_.RXF0S;
    if ((status & fdcan::kRxf0sRf0l) != 0U || (regs_.IR & fdcan::kIrRf0l) != 0U) {
      ++counters_.rx_overflow;  // at least one frame lost: the FIFO was full (RM0433 56.5.30)
      regs_.IR = fdcan::kIrRf0l;
    }
    if (fdcan::kRxf0sF0fl.get(status) == 0U) {
      return false;
    }
    const std::uint32_t index = fdcan::kRxf0sF0gi.get(status);
    const std::uint32_t base = layout_.rx_fifo0_word + index * kRxElementWords;
    std::array<std::uint32_t, kRxElementWords> words{};
    for (std::uint32_t w = 0; w < kRxElementWords; ++w) {
      words[w] = ram_[base + w];
    }
    regs_.RXF0A = fdcan::kRxf0aF0ai(index);  // frees the element, advances the get index
    hal::CanFrame frame;
    if (rx_frame(words, frame) != RxElementKind::kClassic) {
      ++counters_.rx_errors;  // remote or FD frame: not for the flight code
      continue;
    }
    out = frame;
    ++counters_.rx_ok;
    return true;
  }
  return false;
}

void FdcanPort::service() {
  if (!started_) {
    return;
  }
  (void)read_ecr();
  // Bus off: the core has set INIT; clearing it starts the recovery sequence (128 x 11
  // recessive bits, RM0433 56.4.1 "Bus-off recovery").
  if ((regs_.PSR & fdcan::kPsrBo) != 0U && (regs_.CCCR & fdcan::kCccrInit) != 0U) {
    regs_.CCCR = regs_.CCCR & ~fdcan::kCccrInit;
    ++bus_off_events_;
  }
}

// ECR.CEL counts protocol errors since ECR was last read (reading clears it), up to 255.
std::uint32_t FdcanPort::read_ecr() {
  const std::uint32_t ecr = regs_.ECR;
  counters_.rx_errors += fdcan::kEcrCel.get(ecr);
  return ecr;
}

FdcanBusStatus FdcanPort::bus_status() {
  const std::uint32_t psr = regs_.PSR;
  const std::uint32_t ecr = read_ecr();
  FdcanBusStatus s;
  s.transmit_error_count = fdcan::kEcrTec.get(ecr);
  s.receive_error_count = fdcan::kEcrRec.get(ecr);
  s.error_passive = (psr & fdcan::kPsrEp) != 0U;
  s.warning = (psr & fdcan::kPsrEw) != 0U;
  s.bus_off = (psr & fdcan::kPsrBo) != 0U;
  s.bus_off_events = bus_off_events_;
  return s;
}

}  // namespace windhover::boards::stm32h743
