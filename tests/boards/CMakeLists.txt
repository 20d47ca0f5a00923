# Tests of the boards that run on the build machine (host and linux-aarch64 builds):
#   stm32h743/    the STM32H743 drivers' logic (clock tree, FDCAN bit timing, message RAM,
#                 filters, TX/RX, PWM, SPI, the IMU, the parameters' flash sector pair) against
#                 fake register blocks and register-level models in RAM
#   equivalence/  the stimulus recorders of the qemu equivalence tests (controller, estimator)
#                 and their host replays
# The Cortex-M7 images of the equivalence tests themselves are in qemu/, built by boards/mps2-an500.
add_subdirectory(stm32h743)
add_subdirectory(equivalence)
