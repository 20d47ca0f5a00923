#include "boards/mps2-an500/semihosting.hpp"

#include <array>

namespace windhover::boards::mps2 {
namespace {

std::uint32_t call(SemihostingOp op, const void* parameter) {
  std::uint32_t result = 0;
  asm volatile(
      "mov r0, %1\n"
      "mov r1, %2\n"
      "bkpt 0xAB\n"
      "mov %0, r0"
      : "=r"(result)
      : "r"(static_cast<std::uint32_t>(op)), "r"(parameter)
      : "r0", "r1", "memory");
  return result;
}

std::size_t length(const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0') {
    ++n;
  }
  return n;
}

}  // namespace

void write0(const char* text) { call(SemihostingOp::kWrite0, text); }

int open_file(const char* path, std::uint32_t mode) {
  const std::array<std::uint32_t, 3> block{reinterpret_cast<std::uintptr_t>(path), mode,
                                           static_cast<std::uint32_t>(length(path))};
  return static_cast<int>(call(SemihostingOp::kOpen, block.data()));
}

std::size_t read_file(int handle, std::span<std::uint8_t> out) {
  const std::array<std::uint32_t, 3> block{static_cast<std::uint32_t>(handle),
                                           reinterpret_cast<std::uintptr_t>(out.data()),
                                           static_cast<std::uint32_t>(out.size())};
  const std::uint32_t not_read = call(SemihostingOp::kRead, block.data());  // bytes NOT read
  return not_read <= out.size() ? out.size() - not_read : 0U;
}

void close_file(int handle) {
  const std::array<std::uint32_t, 1> block{static_cast<std::uint32_t>(handle)};
  call(SemihostingOp::kClose, block.data());
}

bool command_line(std::span<char> out) {
  std::array<std::uint32_t, 2> block{reinterpret_cast<std::uintptr_t>(out.data()),
                                     static_cast<std::uint32_t>(out.size())};
  return call(SemihostingOp::kGetCmdline, block.data()) == 0U;
}

void exit(int status) {
  const std::array<std::uint32_t, 2> block{kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  call(SemihostingOp::kExitExtended, block.data());
  // A debugger without SYS_EXIT_EXTENDED: plain SYS_EXIT (status lost when it is not 0).
  call(SemihostingOp::kExit, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(kAdpStoppedApplicationExit)));
  for (;;) {
  }
}

}  // namespace windhover::boards::mps2

// A trap (HardFault, unexpected exception, abort) ends the emulation with status 100 + reason,
// so that a crashing test fails at once instead of spinning until ctest's timeout.
extern "C" void windhover_board_on_trap(std::uint32_t reason) {
  windhover::boards::mps2::write0("trap: unexpected exception or abort, exiting\n");
  windhover::boards::mps2::exit(100 + static_cast<int>(reason));
}
