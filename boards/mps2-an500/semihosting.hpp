// Arm semihosting (Arm "Semihosting for AArch32 and AArch64", version 2.0): the image asks the
// debugger, here qemu -semihosting, to do I/O and to exit. Thumb state: BKPT 0xAB, operation in
// r0, parameter (block) address in r1, result in r0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::boards::mps2 {

// Operation numbers (semihosting spec, section 5).
enum class SemihostingOp : std::uint32_t {
  kOpen = 0x01,
  kClose = 0x02,
  kWrite0 = 0x04,  // null-terminated string to the console
  kWrite = 0x05,
  kRead = 0x06,
  kGetCmdline = 0x15,
  kExit = 0x18,
  kExitExtended = 0x20,
};

// SYS_EXIT reasons (semihosting spec, table 5-6).
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026U;

// Console output.
void write0(const char* text);

// Files on the host: handle, or -1. mode 0 = "r", 1 = "rb" (spec 5.1, SYS_OPEN).
[[nodiscard]] int open_file(const char* path, std::uint32_t mode);
// Bytes actually read (0 at end of file or on error).
[[nodiscard]] std::size_t read_file(int handle, std::span<std::uint8_t> out);
void close_file(int handle);

// The command line qemu passes (-semihosting-config arg=...), null-terminated in `out`.
[[nodiscard]] bool command_line(std::span<char> out);

// Ends the emulation with this exit status (SYS_EXIT_EXTENDED: qemu exits with `status`).
[[noreturn]] void exit(int status);

}  // namespace windhover::boards::mps2
