// The Cortex-M7 side of the cross-target equivalence test (boards/mps2-an500, run by ctest in
// qemu-system-arm -M mps2-an500 -icount shift=0 -semihosting):
//   1. reads the stimulus recorded on the host (path from the semihosting command line),
//   2. replays every step through control::Cascade::step compiled for Cortex-M7 FPv5, and the
//      same states through the whole flight loop (app::FlightLoop on memory HAL parts, which
//      computes its own setpoints and checks each sample: loop_replay.hpp),
//   3. compares each output with the host's (tolerance: tests/boards/equivalence/equivalence.hpp),
//   4. measures the instructions per step (CMSDK timer 0 under -icount shift=0: 40 instructions
//      per 25 MHz tick, calibrated against a loop of known length) and checks the budget,
//   5. prints a report and exits with 0 (pass) or 1 (fail) through semihosting.
#include <array>
#include <cstdint>
#include <span>

#include "boards/common/cortex_m/core_registers.hpp"
#include "boards/mps2-an500/cmsdk_timer.hpp"
#include "boards/mps2-an500/console.hpp"
#include "boards/mps2-an500/semihosting.hpp"
#include "firmware/control/cascade.hpp"
#include "tests/boards/equivalence/equivalence.hpp"
#include "tests/boards/equivalence/loop_replay.hpp"
#include "tests/boards/equivalence/replay.hpp"

#ifndef WINDHOVER_STEP_BUDGET_INSTRUCTIONS
#define WINDHOVER_STEP_BUDGET_INSTRUCTIONS 5000
#endif

namespace {

namespace eq = windhover::boards::equivalence;
namespace mps2 = windhover::boards::mps2;
namespace cortex_m = windhover::boards::cortex_m;
using windhover::control::Cascade;

// Under -icount shift=0 one instruction is 1 ns of virtual time; the timer ticks at 25 MHz.
constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000U / mps2::kPclkHz;

class SemihostingFile {
 public:
  explicit SemihostingFile(int handle) : handle_(handle) {}
  std::size_t read(std::span<std::uint8_t> out) { return mps2::read_file(handle_, out); }

 private:
  int handle_;
};

// Loop of exactly 2 instructions per iteration (SUBS, BNE), to check the timer's instruction rate.
[[gnu::noinline]] void spin(std::uint32_t iterations) {
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(iterations)
      :
      : "cc");
}

// The second word of the command line ("<elf> <stimulus>").
const char* stimulus_path(std::span<char> cmdline) {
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

// Static: their size is counted as RAM, not as stack.
Cascade g_cascade;
eq::LoopReplay g_loop;

struct StepTimes {
  std::uint64_t total_ticks{0};
  std::uint32_t min_ticks{0xFFFFFFFFU};
  std::uint32_t max_ticks{0};
  void add(std::uint32_t ticks) {
    total_ticks += ticks;
    min_ticks = ticks < min_ticks ? ticks : min_ticks;
    max_ticks = ticks > max_ticks ? ticks : max_ticks;
  }
  [[nodiscard]] std::uint64_t mean_instructions(std::uint32_t steps) const {
    return (total_ticks * kInstructionsPerTick + steps / 2U) / (steps > 0U ? steps : 1U);
  }
};

void print_times(mps2::Console& out, const char* what, const StepTimes& t, std::uint32_t steps) {
  out.text("instructions per ").text(what).text(": mean ").u64(t.mean_instructions(steps)).text(", min ")
      .u64(static_cast<std::uint64_t>(t.min_ticks) * kInstructionsPerTick).text(", max ")
      .u64(static_cast<std::uint64_t>(t.max_ticks) * kInstructionsPerTick).text(" (budget ")
      .u64(WINDHOVER_STEP_BUDGET_INSTRUCTIONS).text(", resolution ").u64(kInstructionsPerTick).text(")").end_line();
}

}  // namespace

int main() {
  mps2::Console out;
  std::array<char, 512> cmdline{};
  const char* path = stimulus_path(cmdline);
  if (path == nullptr) {
    out.text("equivalence: no stimulus file on the command line (-semihosting-config arg=app.elf,arg=FILE)").end_line();
    mps2::exit(2);
  }
  const int handle = mps2::open_file(path, 1U);
  if (handle < 0) {
    out.text("equivalence: cannot open ").text(path).end_line();
    mps2::exit(2);
  }
  SemihostingFile file(handle);
  eq::StimulusReader<SemihostingFile> reader(file);
  const eq::ReplayError open_error = reader.open(g_cascade);
  if (open_error != eq::ReplayError::kNone) {
    out.text("equivalence: ").text(eq::to_string(open_error)).end_line();
    mps2::exit(2);
  }

  if (!g_loop.configure(reader.nominal(), reader.config(), reader.header().rate_hz,
                        static_cast<windhover::app::Mission>(reader.header().mission))
           .ok()) {
    out.text("equivalence: the flight loop rejected the recorded configuration").end_line();
    mps2::exit(2);
  }

  mps2::TickCounter timer;
  timer.start();
  const bool dwt_counts = cortex_m::start_cycle_counter();

  // Calibration: 2,000,000 instructions of known length.
  constexpr std::uint32_t kSpinIterations = 1'000'000U;
  const std::uint32_t cal0 = mps2::TickCounter::ticks();
  spin(kSpinIterations);
  const std::uint32_t cal1 = mps2::TickCounter::ticks();
  const std::uint64_t calibration_instructions = static_cast<std::uint64_t>(cal1 - cal0) * kInstructionsPerTick;

  // Cost of the measurement itself (two timer reads back to back).
  const std::uint32_t z0 = mps2::TickCounter::ticks();
  const std::uint32_t z1 = mps2::TickCounter::ticks();
  const std::uint32_t overhead_ticks = z1 - z0;

  eq::Comparison comparison;
  eq::StepInputs inputs;
  eq::OutputValues host{};
  StepTimes cascade_times;
  StepTimes loop_times;
  std::uint32_t step = 0;
  while (reader.next(inputs, host)) {
    const std::uint32_t t0 = mps2::TickCounter::ticks();
    const windhover::control::CascadeOutput& result = g_cascade.step(inputs.state, inputs.setpoint);
    const std::uint32_t t1 = mps2::TickCounter::ticks();
    eq::OutputValues target = eq::output_values(result);
    const std::uint32_t t2 = mps2::TickCounter::ticks();
    const windhover::hal::EscCommand& command = g_loop.step(inputs.state);
    const std::uint32_t t3 = mps2::TickCounter::ticks();
    eq::set_loop_outputs(command, target);
    cascade_times.add(t1 - t0);
    loop_times.add(t3 - t2);
    comparison.add(step, target, host);
    ++step;
  }
  mps2::close_file(handle);
  if (reader.error() != eq::ReplayError::kNone || step != reader.header().record_count) {
    out.text("equivalence: ").text(eq::to_string(reader.error())).text(" after ").u64(step).text(" steps").end_line();
    mps2::exit(2);
  }

  out.text("equivalence: ").u64(step)
      .text(" steps of control::Cascade::step and app::FlightLoop::step on Cortex-M7 (qemu mps2-an500)").end_line();
  out.text("output").pad_to(20).text("max_abs_diff").pad_to(34).text("max_rel_diff").pad_to(48).text("steps_differing")
      .pad_to(66).text("outside_tolerance").end_line();
  for (std::size_t i = 0; i < eq::kOutputFloats; ++i) {
    const eq::OutputStats& s = comparison.stats(static_cast<eq::Output>(i));
    out.text(eq::kOutputNames[i]).pad_to(20).sci(s.max_abs_diff).pad_to(34).sci(s.max_rel_diff).pad_to(48)
        .u64(s.differing_steps).pad_to(66).u64(s.failures);
    if (s.failures > 0U) {
      out.text(" (first at step ").u64(s.first_failure_step).text(")");
    }
    out.end_line();
  }

  out.text("timer calibration: ").u64(calibration_instructions).text(" counted for ").u64(2U * kSpinIterations)
      .text(" executed instructions").end_line();
  out.text("timer read overhead: ").u64(static_cast<std::uint64_t>(overhead_ticks) * kInstructionsPerTick)
      .text(" instructions (not subtracted)").end_line();
  out.text("DWT CYCCNT: ").text(dwt_counts ? "counts" : "does not count under qemu (not emulated)").end_line();
  print_times(out, "Cascade::step", cascade_times, step);
  print_times(out, "FlightLoop::step (memory HAL, telemetry every 10th step)", loop_times, step);

  const bool calibrated = calibration_instructions + 2U * kInstructionsPerTick >= 2U * kSpinIterations &&
                          calibration_instructions <= 2U * kSpinIterations + 2U * kInstructionsPerTick;
  const bool within_budget = cascade_times.mean_instructions(step) <= WINDHOVER_STEP_BUDGET_INSTRUCTIONS &&
                             loop_times.mean_instructions(step) <= WINDHOVER_STEP_BUDGET_INSTRUCTIONS;
  const bool passed = comparison.passed() && calibrated && within_budget;
  if (!calibrated) {
    out.text("FAIL: the timer does not count 1 instruction per ns (run qemu with -icount shift=0)").end_line();
  }
  if (!within_budget) {
    out.text("FAIL: mean instructions per step above the budget").end_line();
  }
  out.text(passed ? "PASS" : "FAIL").text(": ").u64(comparison.total_failures()).text(" values outside tolerance")
      .end_line();
  mps2::exit(passed ? 0 : 1);
}
