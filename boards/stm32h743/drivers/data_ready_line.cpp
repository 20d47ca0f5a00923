#include "boards/stm32h743/drivers/data_ready_line.hpp"

namespace windhover::boards::stm32h743 {

bool DataReadyLine::configure() {
  const unsigned line = pin_.number;
  if (line >= exti::kGpioLines) {
    return false;
  }
  const std::uint32_t mask = exti::line_bit(line);
  // Routing first, with the line's triggers still as they were, then the edge, then the mask.
  const Field field = exti::exticr_field(line);
  modify(syscfg_->EXTICR[exti::exticr_index(line)], field.mask(), field(static_cast<std::uint32_t>(pin_.port)));
  modify(exti_->RTSR1, mask, mask);
  modify(exti_->FTSR1, mask, 0U);
  modify(exti_->CPUEMR1, mask, 0U);  // no event (WFE wake-up) from this line
  exti_->CPUPR1 = mask;              // an edge from before the routing is not data
  modify(exti_->CPUIMR1, mask, mask);
  return true;
}

bool DataReadyLine::take_pending() {
  const std::uint32_t mask = exti::line_bit(pin_.number);
  if ((exti_->CPUPR1 & mask) == 0U) {
    return false;
  }
  // Cleared before the FIFO is read: an edge during the read sets it again and is seen next time.
  exti_->CPUPR1 = mask;
  return true;
}

}  // namespace windhover::boards::stm32h743
