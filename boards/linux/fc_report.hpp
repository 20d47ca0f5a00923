// windhover-fc's exit report (template part of fc_options.hpp).
#pragma once

#include <cstddef>
#include <cstdio>

#include "firmware/protocol/receiver.hpp"

namespace windhover::boards::linux_board {

template <typename Loop>
void print_exit_report(const Loop& loop, const Node& node, const SocketCanPort& can) {
  const auto& sup = loop.supervisor();
  const auto& safety = loop.safety();
  auto us = [](std::uint64_t ns) { return static_cast<double>(ns) / 1e3; };
  std::fprintf(stderr, "windhover-fc: exit after %llu steps; mode %s", static_cast<unsigned long long>(loop.steps()),
               app::to_string(safety.mode()));
  if (safety.mode() == app::FlightMode::kFailsafe) {
    std::fprintf(stderr, " (reason: %s)", app::to_string(safety.failsafe_reason()));
  }
  std::fprintf(stderr,
               "\n  safety: %llu samples rejected, %llu repeated, %llu arm refusals (last: %s), %llu failsafes\n",
               static_cast<unsigned long long>(safety.counters().rejected_samples),
               static_cast<unsigned long long>(safety.counters().repeated_samples),
               static_cast<unsigned long long>(safety.counters().arm_refusals), app::to_string(safety.last_refusal()),
               static_cast<unsigned long long>(safety.counters().failsafes));
  // Each outcome of the sample check, named (a count of rejections alone hides which check fired).
  std::fprintf(stderr, "  samples by check:");
  for (std::size_t i = 0; i < app::kSampleCheckCount; ++i) {
    std::fprintf(stderr, "%s %s %llu", i == 0 ? "" : ",", app::to_string(static_cast<app::SampleCheck>(i)),
                 static_cast<unsigned long long>(safety.counters().by_check[i]));
  }
  std::fprintf(stderr, "\n");
  std::fprintf(stderr, "  arm refusals by reason:");
  for (std::size_t i = 1; i < app::kArmRefusalCount; ++i) {  // 0 is kNone, never counted
    std::fprintf(stderr, "%s %s %llu", i == 1 ? "" : ",", app::to_string(static_cast<app::ArmRefusal>(i)),
                 static_cast<unsigned long long>(safety.counters().count(static_cast<app::ArmRefusal>(i))));
  }
  std::fprintf(stderr, "\n");
  std::fprintf(
      stderr,
      "  loop: execution us min/mean/p99/max %.1f/%.1f/%.1f/%.1f; period error us min/mean/p99/max "
      "%.1f/%.1f/%.1f/%.1f; %llu overruns; rate windows %llu (%llu off by more than 1%%); dt guard %llu\n",
      us(sup.execution().min_ns), sup.execution().mean_ns() / 1e3, us(sup.execution().histogram.quantile_ns(0.99)),
      us(sup.execution().max_ns), us(sup.period_error().min_ns), sup.period_error().mean_ns() / 1e3,
      us(sup.period_error().histogram.quantile_ns(0.99)), us(sup.period_error().max_ns),
      static_cast<unsigned long long>(sup.overruns()), static_cast<unsigned long long>(sup.rate_windows()),
      static_cast<unsigned long long>(sup.rate_violations()), static_cast<unsigned long long>(loop.dt_guard_trips()));
  const app::FcNodeCounters& n = node.counters();
  std::fprintf(stderr, "  node: %llu states, %llu esc.Status, %llu RawCommand sent, %llu untrusted, %llu undecodable\n",
               static_cast<unsigned long long>(n.states), static_cast<unsigned long long>(n.esc_status),
               static_cast<unsigned long long>(n.raw_commands), static_cast<unsigned long long>(n.untrusted),
               static_cast<unsigned long long>(n.decode_failures));
  std::fprintf(stderr, "  dronecan rx: %u delivered", node.rx_counters().delivered());
  for (dronecan::RxError e : dronecan::kAllRxErrors) {
    if (node.rx_counters().count(e) != 0) {
      std::fprintf(stderr, ", %u %s", node.rx_counters().count(e), dronecan::rx_error_name(e));
    }
  }
  const hal::CanErrorCounters c = can.error_counters();
  std::fprintf(stderr, "\n  can: tx %llu ok, %llu dropped, %llu errors; rx %llu ok, %llu overflow, %llu errors\n",
               static_cast<unsigned long long>(c.tx_ok), static_cast<unsigned long long>(c.tx_dropped),
               static_cast<unsigned long long>(c.tx_errors), static_cast<unsigned long long>(c.rx_ok),
               static_cast<unsigned long long>(c.rx_overflow), static_cast<unsigned long long>(c.rx_errors));
}

}  // namespace windhover::boards::linux_board
