// What the Cortex-M7 images of the cross-target tests share (tests/boards/qemu): the stimulus file
// through semihosting, and the instruction counter (CMSDK timer 0 under qemu -icount shift=0:
// 1 ns of virtual time per instruction, 40 instructions per 25 MHz tick, calibrated against a
// loop of known length), with min/mean/max per measured call.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "boards/mps2-an500/cmsdk_timer.hpp"
#include "boards/mps2-an500/console.hpp"
#include "boards/mps2-an500/semihosting.hpp"

namespace windhover::boards::qemu {

namespace mps2 = windhover::boards::mps2;

// Under -icount shift=0 one instruction is 1 ns of virtual time; the timer ticks at 25 MHz.
inline constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000U / mps2::kPclkHz;

class SemihostingFile {
 public:
  explicit SemihostingFile(int handle) : handle_(handle) {}
  std::size_t read(std::span<std::uint8_t> out) { return mps2::read_file(handle_, out); }

 private:
  int handle_;
};

// Loop of exactly 2 instructions per iteration (SUBS, BNE), to check the timer's instruction rate.
[[gnu::noinline]] inline void spin(std::uint32_t iterations) {
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
}

// The second word of the command line ("<elf> <stimulus>").
inline const char* stimulus_path(std::span<char> cmdline) {
  if (!mps2::command_line(cmdline)) {
    return nullptr;
  }
  char* p = cmdline.data();
  while (*p != '\0' && *p != ' ') {
    ++p;
  }
  while (*p == ' ') {
    ++p;
  }
  return *p == '\0' ? nullptr : p;
}

// Opens the stimulus file named on the command line for reading; on failure says what is missing
// (prefixed with `program`) and ends the run with status 2.
inline int open_stimulus(mps2::Console& out, const char* program) {
  std::array<char, 512> cmdline{};
  const char* path = stimulus_path(cmdline);
  if (path == nullptr) {
    out.text(program)
        .text(": no stimulus file on the command line (-semihosting-config arg=app.elf,arg=FILE)")
        .end_line();
    mps2::exit(2);
  }
  const int handle = mps2::open_file(path, 1U);
  if (handle < 0) {
    out.text(program).text(": cannot open ").text(path).end_line();
    mps2::exit(2);
  }
  return handle;
}

// Instructions per call of one measured function: count, total, min, max (in timer ticks).
struct StepTimes {
  std::uint32_t count{0};
  std::uint64_t total_ticks{0};
  std::uint32_t min_ticks{0xFFFFFFFFU};
  std::uint32_t max_ticks{0};
  void add(std::uint32_t ticks) {
    ++count;
    total_ticks += ticks;
    min_ticks = ticks < min_ticks ? ticks : min_ticks;
    max_ticks = ticks > max_ticks ? ticks : max_ticks;
  }
  [[nodiscard]] std::uint64_t mean_instructions() const {
    return (total_ticks * kInstructionsPerTick + count / 2U) / (count > 0U ? count : 1U);
  }
  [[nodiscard]] std::uint64_t min_instructions() const {
    return count > 0U ? static_cast<std::uint64_t>(min_ticks) * kInstructionsPerTick : 0U;
  }
  [[nodiscard]] std::uint64_t max_instructions() const {
    return static_cast<std::uint64_t>(max_ticks) * kInstructionsPerTick;
  }
};

// The timer's check: 2,000,000 instructions of known length, and the cost of two reads.
struct TimerCalibration {
  static constexpr std::uint32_t kSpinIterations = 1'000'000U;
  std::uint64_t counted_instructions{0};
  std::uint32_t overhead_ticks{0};

  void run() {
    const std::uint32_t cal0 = mps2::TickCounter::ticks();
    spin(kSpinIterations);
    const std::uint32_t cal1 = mps2::TickCounter::ticks();
    counted_instructions = static_cast<std::uint64_t>(cal1 - cal0) * kInstructionsPerTick;
    const std::uint32_t z0 = mps2::TickCounter::ticks();
    const std::uint32_t z1 = mps2::TickCounter::ticks();
    overhead_ticks = z1 - z0;
  }
  // Within one tick either side of the 2,000,000 executed.
  [[nodiscard]] bool calibrated() const {
    return counted_instructions + 2U * kInstructionsPerTick >= 2U * kSpinIterations &&
           counted_instructions <= 2U * kSpinIterations + 2U * kInstructionsPerTick;
  }
};

}  // namespace windhover::boards::qemu
