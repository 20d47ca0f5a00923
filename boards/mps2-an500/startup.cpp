// Vector table and reset handler of the mps2-an500 board. The AN500 has 32 external interrupts
// (qemu hw/arm/mps2.c, "num-irq"); none is used: the equivalence harness polls its timer.
#include <array>

#include "boards/common/cortex_m/runtime.hpp"

namespace {

constexpr std::size_t kExternalInterrupts = 32;

struct VectorTable {
  const void* initial_stack_pointer;
  std::array<ExceptionHandler, 15> system;  // Reset .. SysTick (ARMv7-M B1.5.3)
  std::array<ExceptionHandler, kExternalInterrupts> external;
};

constexpr std::array<ExceptionHandler, kExternalInterrupts> all_default() {
  std::array<ExceptionHandler, kExternalInterrupts> handlers{};
  for (ExceptionHandler& h : handlers) {
    h = Default_Handler;
  }
  return handlers;
}

}  // namespace

extern "C" {

[[noreturn]] void Reset_Handler() {
  windhover::boards::cortex_m::runtime_init();
  windhover::boards::cortex_m::call_main();
  windhover::boards::cortex_m::trap(windhover::boards::cortex_m::kTrapMainReturned);
}

[[gnu::section(".vectors"), gnu::used]] const VectorTable g_vector_table{
    __stack_top__,
    {Reset_Handler, Default_Handler /* NMI */, HardFault_Handler, Default_Handler /* MemManage */,
     Default_Handler /* BusFault */, Default_Handler /* UsageFault */, nullptr, nullptr, nullptr, nullptr,
     Default_Handler /* SVCall */, Default_Handler /* DebugMonitor */, nullptr, Default_Handler /* PendSV */,
     Default_Handler /* SysTick */},
    all_default()};
}
