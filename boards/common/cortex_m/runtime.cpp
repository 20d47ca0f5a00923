#include "boards/common/cortex_m/runtime.hpp"

#include <cstddef>

#include "boards/common/cortex_m/core_registers.hpp"

extern "C" {
extern std::uint32_t __data_load__[];
extern std::uint32_t __data_start__[];
extern std::uint32_t __data_end__[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];
extern ExceptionHandler __init_array_start[];
extern ExceptionHandler __init_array_end[];

// Read by a debugger after a trap.
volatile std::uint32_t g_trap_reason = 0U;

// A board may report traps (mps2-an500 ends the emulation with a status); default: nothing.
[[gnu::weak]] void windhover_board_on_trap(std::uint32_t /*reason*/) {}
}

namespace windhover::boards::cortex_m {

void runtime_init() {
  // Word copies through volatile pointers: the compiler must not turn these loops into calls to
  // memcpy/memset before .data exists (newlib's are fine afterwards).
  const volatile std::uint32_t* src = __data_load__;
  for (volatile std::uint32_t* dst = __data_start__; dst < __data_end__;) {
    *dst++ = *src++;
  }
  for (volatile std::uint32_t* dst = __bss_start__; dst < __bss_end__;) {
    *dst++ = 0U;
  }
  enable_fpu();
  for (ExceptionHandler* ctor = __init_array_start; ctor < __init_array_end; ++ctor) {
    (*ctor)();
  }
}

[[noreturn]] void trap(std::uint32_t reason) {
  disable_interrupts();
  g_trap_reason = reason;
  windhover_board_on_trap(reason);
  for (;;) {
    asm volatile("bkpt 0x01");  // halts under a debugger; a HardFault (ending here again) without one
  }
}

}  // namespace windhover::boards::cortex_m

extern "C" {

void Default_Handler() { windhover::boards::cortex_m::trap(windhover::boards::cortex_m::kTrapUnexpectedException); }
void HardFault_Handler() { windhover::boards::cortex_m::trap(windhover::boards::cortex_m::kTrapHardFault); }

// C++ ABI hooks of a freestanding image. Static objects are never destroyed (main never returns),
// so registering their destructors does nothing; newlib's atexit would need malloc beyond 32
// entries.
int __aeabi_atexit(void* /*object*/, void (* /*destructor*/)(void*), void* /*dso*/) { return 0; }
void* __dso_handle = nullptr;
void __cxa_pure_virtual() { windhover::boards::cortex_m::trap(windhover::boards::cortex_m::kTrapPureVirtual); }
// abort() from libstdc++/newlib paths (e.g. a failed assertion in a debug build).
[[noreturn]] void abort() { windhover::boards::cortex_m::trap(windhover::boards::cortex_m::kTrapAbort); }
}
