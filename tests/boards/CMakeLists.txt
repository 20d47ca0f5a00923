# Tests of the boards that run on the build machine (host and linux-aarch64 builds):
#   stm32h743/    the STM32H743 drivers' logic (clock tree, FDCAN bit timing, message RAM,
#                 filters, TX/RX, PWM) against fake register blocks in RAM
#   equivalence/  the stimulus recorder for the qemu equivalence test, and its host replay
# The Cortex-M7 image of the equivalence test itself is in qemu/, built by boards/mps2-an500.
add_subdirectory(stm32h743)
add_subdirectory(equivalence)
