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
#include "tests/boards/qemu/measurement.hpp"

#ifndef WINDHOVER_STEP_BUDGET_INSTRUCTIONS
#define WINDHOVER_STEP_BUDGET_INSTRUCTIONS 5000
#endif

namespace {

namespace eq = windhover::boards::equivalence;
namespace mps2 = windhover::boards::mps2;
namespace cortex_m = windhover::boards::cortex_m;
namespace qemu = windhover::boards::qemu;
using windhover::control::Cascade;

using qemu::kInstructionsPerTick;
using qemu::SemihostingFile;
using qemu::StepTimes;

// Static: their size is counted as RAM, not as stack.
Cascade g_cascade;
eq::LoopReplay g_loop;

void print_times(mps2::Console& out, const char* what, const StepTimes& t) {
  out.text("instructions per ")
      .text(what)
      .text(": mean ")
      .u64(t.mean_instructions())
      .text(", min ")
      .u64(t.min_instructions())
      .text(", max ")
      .u64(t.max_instructions())
      .text(" (budget ")
      .u64(WINDHOVER_STEP_BUDGET_INSTRUCTIONS)
      .text(", resolution ")
      .u64(kInstructionsPerTick)
      .text(")")
      .end_line();
}

}  // namespace

int main() {
  mps2::Console out;
  const int handle = qemu::open_stimulus(out, "equivalence");
  SemihostingFile file(handle);
  eq::StimulusReader<SemihostingFile> reader(file);
  const eq::ReplayError open_error = reader.open(g_cascade);
  if (open_error != eq::ReplayError::kNone) {
    out.text("equivalence: ").text(eq::to_string(open_error)).end_line();
    mps2::exit(2);
  }

  if (!g_loop
           .configure(reader.nominal(), reader.config(), reader.header().rate_hz,
                      static_cast<windhover::missions::Mission>(reader.header().mission))
           .ok()) {
    out.text("equivalence: the flight loop rejected the recorded configuration").end_line();
    mps2::exit(2);
  }

  mps2::TickCounter timer;
  timer.start();
  const bool dwt_counts = cortex_m::start_cycle_counter();

  qemu::TimerCalibration calibration;
  calibration.run();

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

  out.text("equivalence: ")
      .u64(step)
      .text(" steps of control::Cascade::step and app::FlightLoop::step on Cortex-M7 (qemu mps2-an500)")
      .end_line();
  out.text("output")
      .pad_to(20)
      .text("max_abs_diff")
      .pad_to(34)
      .text("max_rel_diff")
      .pad_to(48)
      .text("steps_differing")
      .pad_to(66)
      .text("outside_tolerance")
      .end_line();
  for (std::size_t i = 0; i < eq::kOutputFloats; ++i) {
    const eq::OutputStats& s = comparison.stats(static_cast<eq::Output>(i));
    out.text(eq::kOutputNames[i])
        .pad_to(20)
        .sci(s.max_abs_diff)
        .pad_to(34)
        .sci(s.max_rel_diff)
        .pad_to(48)
        .u64(s.differing_steps)
        .pad_to(66)
        .u64(s.failures);
    if (s.failures > 0U) {
      out.text(" (first at step ").u64(s.first_failure_step).text(")");
    }
    out.end_line();
  }

  out.text("timer calibration: ")
      .u64(calibration.counted_instructions)
      .text(" counted for ")
      .u64(2U * qemu::TimerCalibration::kSpinIterations)
      .text(" executed instructions")
      .end_line();
  out.text("timer read overhead: ")
      .u64(static_cast<std::uint64_t>(calibration.overhead_ticks) * kInstructionsPerTick)
      .text(" instructions (not subtracted)")
      .end_line();
  out.text("DWT CYCCNT: ").text(dwt_counts ? "counts" : "does not count under qemu (not emulated)").end_line();
  print_times(out, "Cascade::step", cascade_times);
  print_times(out, "FlightLoop::step (memory HAL, telemetry every 10th step)", loop_times);

  const bool calibrated = calibration.calibrated();
  const bool within_budget = cascade_times.mean_instructions() <= WINDHOVER_STEP_BUDGET_INSTRUCTIONS &&
                             loop_times.mean_instructions() <= WINDHOVER_STEP_BUDGET_INSTRUCTIONS;
  const bool passed = comparison.passed() && calibrated && within_budget;
  if (!calibrated) {
    out.text("FAIL: the timer does not count 1 instruction per ns (run qemu with -icount shift=0)").end_line();
  }
  if (!within_budget) {
    out.text("FAIL: mean instructions per step above the budget").end_line();
  }
  out.text(passed ? "PASS" : "FAIL")
      .text(": ")
      .u64(comparison.total_failures())
      .text(" values outside tolerance")
      .end_line();
  mps2::exit(passed ? 0 : 1);
}
