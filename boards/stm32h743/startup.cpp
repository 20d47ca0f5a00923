// Vector table and reset handler of the STM32H743: 16 system exceptions and the 150 device
// interrupts of RM0433 table 145 ("NVIC"); the image uses SysTick only (FDCAN and the timers
// are polled or free-running), every other vector traps.
#include <array>

#include "boards/common/cortex_m/core_registers.hpp"
#include "boards/common/cortex_m/runtime.hpp"
#include "boards/stm32h743/drivers/cycle_clock.hpp"

namespace {

constexpr std::size_t kDeviceInterrupts = 150;

struct VectorTable {
  const void* initial_stack_pointer;
  std::array<ExceptionHandler, 15> system;  // Reset .. SysTick (ARMv7-M B1.5.3)
  std::array<ExceptionHandler, kDeviceInterrupts> device;
};

constexpr std::array<ExceptionHandler, kDeviceInterrupts> all_default() {
  std::array<ExceptionHandler, kDeviceInterrupts> handlers{};
  for (ExceptionHandler& h : handlers) {
    h = Default_Handler;
  }
  return handlers;
}

}  // namespace

extern "C" {

void SysTick_Handler() { windhover::boards::stm32h743::CycleClock::on_tick(); }

[[gnu::section(".vectors"), gnu::used]] const VectorTable g_vector_table{
    __stack_top__,
    {Reset_Handler, Default_Handler /* NMI */, HardFault_Handler, Default_Handler /* MemManage */,
     Default_Handler /* BusFault */, Default_Handler /* UsageFault */, nullptr, nullptr, nullptr, nullptr,
     Default_Handler /* SVCall */, Default_Handler /* DebugMonitor */, nullptr, Default_Handler /* PendSV */,
     SysTick_Handler},
    all_default()};

[[noreturn]] void Reset_Handler() {
  namespace cm = windhover::boards::cortex_m;
  cm::at<cm::ScbRegisters>(cm::kScbAddress).VTOR = reinterpret_cast<std::uintptr_t>(&g_vector_table);
  cm::runtime_init();
  cm::call_main();
  cm::trap(cm::kTrapMainReturned);
}
}
