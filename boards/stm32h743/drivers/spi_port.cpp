#include "boards/stm32h743/drivers/spi_port.hpp"

#include "boards/stm32h743/drivers/icm42688.hpp"

namespace windhover::boards::stm32h743 {

// The one instantiation the image links: start(), transfer() and the waits for the chip's SPI.
template class BasicSpiPort<SpiMmio>;

static_assert(SpiTransport<SpiPort>);

}  // namespace windhover::boards::stm32h743
