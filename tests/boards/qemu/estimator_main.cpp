// The Cortex-M7 side of the estimator's cross-target test (boards/mps2-an500, run by ctest in
// qemu-system-arm -M mps2-an500 -icount shift=0 -semihosting):
//   1. reads the estimator stimulus recorded on the host (path from the semihosting command line:
//      a synthetic figure-eight flight, 1 kHz IMU, 50 Hz baro and magnetometer, 10 Hz GNSS
//      position and velocity arriving 110 ms late; tests/boards/equivalence/estimator_stimulus.hpp),
//   2. runs every 1 ms step through estimation::Eskf compiled for Cortex-M7 FPv5 as a 1 kHz loop
//      would: add_imu (prediction), then add_baro / add_mag / add_gnss when a sample arrived in the
//      step, then state_sample() for the controller,
//   3. compares the estimate after every step with the host's (tolerance: EstimatorComparison),
//      and the estimate with the simulation's truth (accuracy bounds below),
//   4. measures the instructions per call and per step (CMSDK timer 0 under -icount shift=0, as
//      equivalence_main.cpp does) over the steps after alignment, and checks the budgets,
//   5. prints a report and exits with 0 (pass) or 1 (fail) through semihosting.
#include <array>
#include <cmath>
#include <cstdint>

#include "boards/mps2-an500/cmsdk_timer.hpp"
#include "boards/mps2-an500/console.hpp"
#include "boards/mps2-an500/semihosting.hpp"
#include "firmware/estimation/eskf.hpp"
#include "tests/boards/equivalence/estimator_stimulus.hpp"
#include "tests/boards/qemu/measurement.hpp"

// Budgets in instructions. The M7 runs at 480 MHz (STM32H743): one 1 ms period is 480,000 cycles,
// at about one instruction per cycle (the M7 dual-issues; flash wait states and cache misses cost
// cycles back) 480,000 instructions. The flight loop around the controller takes ~3,800 per step,
// 9,000 at most (docs/boards.md). The estimator's mean per step must stay under a tenth of the
// period, so that estimator + controller use well under a fifth of the CPU on average; its worst
// step (IMU, baro, magnetometer and GNSS fused in the same millisecond) under half the period, so
// that even that step leaves the loop, the controller and the drivers the other half.
#ifndef WINDHOVER_ESTIMATOR_STEP_BUDGET_INSTRUCTIONS
#define WINDHOVER_ESTIMATOR_STEP_BUDGET_INSTRUCTIONS 48000
#endif
#ifndef WINDHOVER_ESTIMATOR_WORST_STEP_BUDGET_INSTRUCTIONS
#define WINDHOVER_ESTIMATOR_WORST_STEP_BUDGET_INSTRUCTIONS 240000
#endif

namespace {

namespace eq = windhover::boards::equivalence;
namespace mps2 = windhover::boards::mps2;
namespace qemu = windhover::boards::qemu;
namespace est = windhover::estimation;
using qemu::kInstructionsPerTick;
using qemu::StepTimes;

// Accuracy against the truth, from kScoreFromUs on (alignment at 1 s, motion from 2 s, the
// first GNSS fixes and the biases settled by then). The host measures 0.26 m position and
// 0.3/0.3/0.8 deg roll/pitch/yaw RMS on this flight (the recorder prints them); the bounds are a
// few times that, far below what a broken filter (diverged, or running without GNSS) shows.
constexpr std::uint64_t kScoreFromUs = 6'000'000;
constexpr float kMaxPositionRmsM = 1.0F;
constexpr float kMaxAttitudeRmsDeg = 3.0F;
constexpr float kRadToDeg = 57.29578F;

// Static: their size is counted as RAM, not as stack.
est::Eskf g_eskf;
eq::EstimatorRecord g_record;

void print_times(mps2::Console& out, const char* what, const StepTimes& t) {
  out.text("instructions per ")
      .text(what)
      .text(": mean ")
      .u64(t.mean_instructions())
      .text(", min ")
      .u64(t.min_instructions())
      .text(", max ")
      .u64(t.max_instructions())
      .text(" (")
      .u64(t.count)
      .text(" calls, resolution ")
      .u64(kInstructionsPerTick)
      .text(")")
      .end_line();
}

bool finite(const est::NominalState& x) {
  const auto ok = [](const est::Vec3f& v) { return v.allFinite(); };
  return ok(x.position_m) && ok(x.velocity_m_s) && x.attitude.coeffs().allFinite() && ok(x.gyro_bias_rad_s) &&
         ok(x.accel_bias_m_s2) && std::isfinite(x.baro_offset_m);
}

}  // namespace

int main() {
  mps2::Console out;
  const int handle = qemu::open_stimulus(out, "estimator");
  qemu::SemihostingFile file(handle);
  eq::EstimatorStimulusReader<qemu::SemihostingFile> reader(file);
  const eq::EstimatorReplayError open_error = reader.open(g_eskf);
  if (open_error != eq::EstimatorReplayError::kNone) {
    out.text("estimator: ").text(eq::to_string(open_error)).end_line();
    mps2::exit(2);
  }

  mps2::TickCounter timer;
  timer.start();
  qemu::TimerCalibration calibration;
  calibration.run();

  eq::EstimatorComparison comparison;
  StepTimes imu_times;    // add_imu, running (prediction)
  StepTimes align_times;  // add_imu while aligning
  StepTimes baro_times;
  StepTimes mag_times;
  StepTimes gnss_times;
  StepTimes sample_times;     // state_sample
  StepTimes step_times;       // the whole 1 ms step
  StepTimes gnss_step_times;  // the steps with a GNSS sample
  double position_sq = 0.0;
  double attitude_sq = 0.0;
  std::uint32_t scored = 0;
  std::uint32_t valid_samples = 0;
  bool all_finite = true;
  std::uint32_t step = 0;
  while (reader.next(g_record)) {
    const eq::EstimatorRecord& r = g_record;
    const bool running = g_eskf.aligned();
    const std::uint32_t t0 = mps2::TickCounter::ticks();
    g_eskf.add_imu(r.imu);
    const std::uint32_t t1 = mps2::TickCounter::ticks();
    if (r.has_baro) {
      g_eskf.add_baro(r.baro);
    }
    const std::uint32_t t2 = mps2::TickCounter::ticks();
    if (r.has_mag) {
      g_eskf.add_mag(r.mag);
    }
    const std::uint32_t t3 = mps2::TickCounter::ticks();
    if (r.has_gnss) {
      g_eskf.add_gnss(r.gnss);
    }
    const std::uint32_t t4 = mps2::TickCounter::ticks();
    const windhover::hal::StateSample sample = g_eskf.state_sample(r.imu.timestamp_us);
    const std::uint32_t t5 = mps2::TickCounter::ticks();

    if (running) {
      imu_times.add(t1 - t0);
      if (r.has_baro) {
        baro_times.add(t2 - t1);
      }
      if (r.has_mag) {
        mag_times.add(t3 - t2);
      }
      if (r.has_gnss) {
        gnss_times.add(t4 - t3);
        gnss_step_times.add(t5 - t0);
      }
      sample_times.add(t5 - t4);
      step_times.add(t5 - t0);
    } else {
      align_times.add(t1 - t0);
    }
    valid_samples += sample.valid ? 1U : 0U;

    const eq::EstimateValues target = eq::estimate_values(g_eskf);
    comparison.add(step, target, r.host);
    all_finite = all_finite && finite(target.x);
    if (r.imu.timestamp_us >= kScoreFromUs && g_eskf.aligned()) {
      const est::Vec3f truth_p(r.truth.position_m[0], r.truth.position_m[1], r.truth.position_m[2]);
      const est::Quatf truth_q(r.truth.attitude_wxyz[0], r.truth.attitude_wxyz[1], r.truth.attitude_wxyz[2],
                               r.truth.attitude_wxyz[3]);
      const float dp = (target.x.position_m - truth_p).norm();
      const float da = eq::attitude_angle(truth_q, target.x.attitude);
      position_sq += static_cast<double>(dp * dp);
      attitude_sq += static_cast<double>(da * da);
      ++scored;
    }
    ++step;
  }
  mps2::close_file(handle);
  if (reader.error() != eq::EstimatorReplayError::kNone || step != reader.header().record_count) {
    out.text("estimator: ").text(eq::to_string(reader.error())).text(" after ").u64(step).text(" steps").end_line();
    mps2::exit(2);
  }

  out.text("estimator: ")
      .u64(step)
      .text(" steps of 1 ms through estimation::Eskf on Cortex-M7 (qemu mps2-an500), ")
      .u64(comparison.compared_steps())
      .text(" compared with the host's estimate after alignment")
      .end_line();
  out.text("quantity")
      .pad_to(20)
      .text("max_abs_diff")
      .pad_to(34)
      .text("max_diff/sigma")
      .pad_to(50)
      .text("(tolerance)")
      .pad_to(64)
      .text("at_step")
      .pad_to(74)
      .text("steps_differing")
      .pad_to(92)
      .text("outside_tolerance")
      .end_line();
  for (std::size_t i = 0; i < eq::kEstimateQuantities; ++i) {
    const auto q = static_cast<eq::EstimateQuantity>(i);
    const eq::QuantityStats& s = comparison.stats(q);
    out.text(eq::kEstimateQuantityNames[i])
        .pad_to(20)
        .sci(s.max_diff)
        .pad_to(34)
        .sci(s.max_normalized)
        .text(" [")
        .u64(s.index_of_max)
        .text("]")
        .pad_to(50)
        .sci(eq::tolerance(q))
        .pad_to(64)
        .u64(s.step_of_max)
        .pad_to(74)
        .u64(s.differing_steps)
        .pad_to(92)
        .u64(s.failures);
    if (s.failures > 0U) {
      out.text(" (first at step ").u64(s.first_failure_step).text(")");
    }
    out.end_line();
  }
  out.text(
         "(max_diff/sigma: |target - host| / sqrt(P_ii of the host), [i] its error-state index; P_diag_rel: "
         "|dP_ii| / P_ii)")
      .end_line();

  const double n = scored > 0U ? static_cast<double>(scored) : 1.0;
  const double position_rms = scored > 0U ? std::sqrt(position_sq / n) : static_cast<double>(INFINITY);
  const double attitude_rms_deg =
      scored > 0U ? std::sqrt(attitude_sq / n) * static_cast<double>(kRadToDeg) : static_cast<double>(INFINITY);
  const est::Health health = g_eskf.health(g_eskf.time_us());
  const std::uint32_t gnss_accepted = health.accepted[static_cast<std::size_t>(est::Sensor::kGnssPosition)];
  out.text("against the truth from 6 s (")
      .u64(scored)
      .text(" steps): position RMS ")
      .fixed(position_rms, 3)
      .text(" m (bound ")
      .fixed(static_cast<double>(kMaxPositionRmsM), 1)
      .text("), attitude RMS ")
      .fixed(attitude_rms_deg, 3)
      .text(" deg (bound ")
      .fixed(static_cast<double>(kMaxAttitudeRmsDeg), 1)
      .text("); state finite: ")
      .text(all_finite ? "yes" : "NO")
      .text("; aligned: ")
      .text(g_eskf.aligned() ? "yes" : "NO")
      .text("; valid state samples ")
      .u64(valid_samples)
      .text("; GNSS positions accepted ")
      .u64(gnss_accepted)
      .end_line();

  out.text("timer calibration: ")
      .u64(calibration.counted_instructions)
      .text(" counted for ")
      .u64(2U * qemu::TimerCalibration::kSpinIterations)
      .text(" executed instructions")
      .end_line();
  out.text("timer read overhead: ")
      .u64(static_cast<std::uint64_t>(calibration.overhead_ticks) * kInstructionsPerTick)
      .text(" instructions per read (not subtracted; a step spans six reads)")
      .end_line();
  out.text("sizeof(Eskf): ").u64(sizeof(est::Eskf)).text(" bytes").end_line();
  print_times(out, "add_imu (prediction)", imu_times);
  print_times(out, "add_imu (aligning)", align_times);
  print_times(out, "add_baro", baro_times);
  print_times(out, "add_mag", mag_times);
  print_times(out, "add_gnss (position + velocity, 110 ms late)", gnss_times);
  print_times(out, "state_sample", sample_times);
  print_times(out, "1 ms step (add_imu, due add_baro/add_mag/add_gnss, state_sample)", step_times);
  print_times(out, "1 ms step with a GNSS sample", gnss_step_times);
  out.text("step budget: mean ")
      .u64(WINDHOVER_ESTIMATOR_STEP_BUDGET_INSTRUCTIONS)
      .text(", worst ")
      .u64(WINDHOVER_ESTIMATOR_WORST_STEP_BUDGET_INSTRUCTIONS)
      .text(" instructions (1 ms at 480 MHz: 480000 cycles)")
      .end_line();

  const bool calibrated = calibration.calibrated();
  const bool within_budget = step_times.count > 0U &&
                             step_times.mean_instructions() <= WINDHOVER_ESTIMATOR_STEP_BUDGET_INSTRUCTIONS &&
                             step_times.max_instructions() <= WINDHOVER_ESTIMATOR_WORST_STEP_BUDGET_INSTRUCTIONS;
  const bool accurate = all_finite && g_eskf.aligned() && scored > 0U &&
                        position_rms <= static_cast<double>(kMaxPositionRmsM) &&
                        attitude_rms_deg <= static_cast<double>(kMaxAttitudeRmsDeg) && gnss_accepted > 0U &&
                        gnss_times.count > 0U && baro_times.count > 0U && mag_times.count > 0U;
  const bool passed = comparison.passed() && calibrated && within_budget && accurate;
  if (!calibrated) {
    out.text("FAIL: the timer does not count 1 instruction per ns (run qemu with -icount shift=0)").end_line();
  }
  if (!within_budget) {
    out.text("FAIL: instructions per step above the budget").end_line();
  }
  if (!accurate) {
    out.text("FAIL: the estimate is not finite, not aligned or too far from the truth").end_line();
  }
  out.text(passed ? "PASS" : "FAIL")
      .text(": ")
      .u64(comparison.total_failures())
      .text(" values outside tolerance")
      .end_line();
  mps2::exit(passed ? 0 : 1);
}
