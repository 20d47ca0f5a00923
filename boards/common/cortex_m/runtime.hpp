// Start-up and run-time support shared by the Cortex-M boards (no crt0, no CMSIS): what the reset
// handler does before main(), the trap every unexpected exception ends in, and the few C++ ABI
// hooks a freestanding image needs. Symbols come from the board's linker script:
//   __data_load__  where .data is stored in flash    __data_start__/__data_end__  its RAM copy
//   __bss_start__/__bss_end__                        __init_array_start/__init_array_end
//   __stack_top__  initial main stack pointer (first word of the vector table)
#pragma once

#include <cstdint>

extern "C" {
extern std::uint32_t __stack_top__[];
using ExceptionHandler = void (*)();
[[noreturn]] void Reset_Handler();
}

namespace windhover::boards::cortex_m {

// Copies .data, zeroes .bss, enables the FPU, runs the static constructors. Call first thing
// from the reset handler (before touching a global or a float).
void runtime_init();

// Calls the application's main() (ISO C++ forbids calling main from C++; the branch is asm).
inline void call_main() { asm volatile("bl main" ::: "r0", "r1", "r2", "r3", "r12", "lr", "memory", "cc"); }

// Where unexpected exceptions and failed invariants end: interrupts off, spin (a debugger sees
// the reason in `g_trap_reason`; a watchdog, where the board has one, resets).
[[noreturn]] void trap(std::uint32_t reason);

inline constexpr std::uint32_t kTrapUnexpectedException = 1U;
inline constexpr std::uint32_t kTrapHardFault = 2U;
inline constexpr std::uint32_t kTrapMainReturned = 3U;
inline constexpr std::uint32_t kTrapAbort = 4U;
inline constexpr std::uint32_t kTrapPureVirtual = 5U;

}  // namespace windhover::boards::cortex_m

extern "C" {
void Default_Handler();
void HardFault_Handler();
// Called by trap() before it spins; weak and empty unless the board defines it.
void windhover_board_on_trap(std::uint32_t reason);
}
