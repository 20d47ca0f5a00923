// windhover-fc's transitions as text lines stamped with the loop's time (docs/ulog.md, "Logged
// text"; docs/pilot.md): armed, disarmed, failsafe with its reason, an arm refused, a landing
// detected, and with a pilot the pilot mode, the RC link and the arm switch; between steps the
// parameters put into force and the SAVE/ERASE of the parameter file. With a pilot the flight's
// lines go to stderr as they always have (the bus tests read them); every line goes into the ULog
// file as logged text at its level, as PX4 logs its events for Flight Review, at the loop's clock
// (the clock of windhover_fc_step). Formatted into a fixed buffer and copied into the file sink's
// ring: no allocation and no wait in the loop.
#pragma once

#include <algorithm>
#include <array>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "boards/linux/fc_ulog.hpp"
#include "firmware/app/params.hpp"
#include "firmware/app/safety.hpp"
#include "firmware/log/ulog.hpp"
#include "hal/pilot_input.hpp"

namespace windhover::fc {

class FlightEvents {
 public:
  // `pilot`: print the flight's lines to stderr (windhover-fc --pilot rc); `log`: the ULog file, or
  // nullptr for none.
  FlightEvents(bool pilot, FcUlog* log) : pilot_(pilot), log_(log) {}

  // After every step. `node`'s last RCInput: the RC-driven lines say when it arrived (on the
  // loop's clock), so a reaction is judged against what the controller received, not against when
  // a pilot process (which may lag a lockstep flight) meant to send it.
  template <typename Loop, typename Node>
  void after_step(const Loop& loop, std::uint64_t now_us, const Node& node) {
    using ulog::Level;
    const app::FlightMode mode = loop.safety().mode();
    const app::PilotMode pilot = loop.pilot_mode();
    const bool rc = loop.rc_usable();
    const std::uint64_t refusals = loop.safety().counters().arm_refusals;
    const std::uint64_t landed = loop.land_disarms();
    hal::PilotSample sample;
    const bool have_sample = pilot_ && node.latest_pilot(sample);
    const double received_s = static_cast<double>(sample.timestamp_us) * 1e-6;
    if (pilot_ && (first_ || rc != rc_)) {
      if (!rc && have_sample) {
        line(Level::kWarning, now_us, "rc lost (last RCInput received t=%.3f s)", received_s);
      } else {
        line(rc ? Level::kInfo : Level::kWarning, now_us, "rc %s", rc ? "usable" : "lost");
      }
    }
    const bool arm_switch = have_sample && sample.valid && sample.arm_switch;
    if (arm_switch && !arm_switch_) {
      line(Level::kInfo, now_us, "arm switch on (RCInput received t=%.3f s)", received_s);
    }
    arm_switch_ = arm_switch;
    if (refusals != refusals_) {
      line(Level::kWarning, now_us, "arm refused: %s", app::to_string(loop.safety().last_refusal()));
    }
    if (landed != landed_) {
      line(Level::kNotice, now_us, "landed: disarming");
    }
    if (first_ || mode != mode_) {
      const bool failsafe = mode == app::FlightMode::kFailsafe;
      line(failsafe ? Level::kCritical : Level::kNotice, now_us, "%s%s%s", app::to_string(mode), failsafe ? ": " : "",
           failsafe ? app::to_string(loop.safety().failsafe_reason()) : "");
    }
    if (pilot_ && (first_ || pilot != pilot_mode_)) {
      line(Level::kInfo, now_us, "mode %s", app::to_string(pilot));
    }
    first_ = false;
    mode_ = mode;
    pilot_mode_ = pilot;
    rc_ = rc;
    refusals_ = refusals;
    landed_ = landed;
  }

  // Between steps: `commit` puts staged parameters into force; each parameter it changed is logged
  // ("param ctrl.roll.c1 = 1.5 (was 1.2)").
  template <typename Commit>
  void commit_logged(const app::ParamTable& params, std::uint64_t now_us, Commit&& commit) {
    if (log_ == nullptr) {
      commit();
      return;
    }
    std::array<double, app::ParamTable::kCapacity> before{};
    for (std::size_t i = 0; i < params.size(); ++i) before[i] = params.active_value(i);
    commit();
    for (std::size_t i = 0; i < params.size(); ++i) {
      if (params.active_value(i) != before[i]) {
        logged(ulog::Level::kInfo, now_us, "param %s = %.9g (was %.9g)", params.info(i).name.data(),
               params.active_value(i), before[i]);
      }
    }
  }

  // A line for the ULog file only (what windhover-fc prints itself, such as a parameter SAVE).
  [[gnu::format(printf, 4, 5)]] void logged(ulog::Level level, std::uint64_t now_us, const char* format, ...) {
    if (log_ == nullptr) return;
    va_list args;
    va_start(args, format);
    const std::string_view text = vformat(format, args);
    va_end(args);
    log_->text(level, now_us, text);
  }

 private:
  // A flight line: stderr with a pilot ("windhover-fc: pilot t=1.234 s armed"), and the ULog file.
  [[gnu::format(printf, 4, 5)]] void line(ulog::Level level, std::uint64_t now_us, const char* format, ...) {
    va_list args;
    va_start(args, format);
    const std::string_view text = vformat(format, args);
    va_end(args);
    if (pilot_) {
      std::fprintf(stderr, "windhover-fc: pilot t=%.3f s %.*s\n", static_cast<double>(now_us) * 1e-6,
                   static_cast<int>(text.size()), text.data());
    }
    if (log_ != nullptr) log_->text(level, now_us, text);
  }

  std::string_view vformat(const char* format, va_list args) {
    const int n = std::vsnprintf(text_.data(), text_.size(), format, args);
    const std::size_t length = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), text_.size() - 1);
    return {text_.data(), length};  // a longer line is cut at the buffer, never allocated
  }

  bool pilot_;
  FcUlog* log_;
  std::array<char, 192> text_{};
  bool first_{true};
  bool arm_switch_{false};
  app::FlightMode mode_{app::FlightMode::kDisarmed};
  app::PilotMode pilot_mode_{app::PilotMode::kNone};
  bool rc_{false};
  std::uint64_t refusals_{0};
  std::uint64_t landed_{0};
};

}  // namespace windhover::fc
