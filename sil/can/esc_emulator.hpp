// Four simulated DroneCAN ESCs, as the plant node plays them: each takes its channel of
// uavcan.equipment.esc.RawCommand (from the flight controller's node only), drives its motor only
// while the controller's uavcan.equipment.safety.ArmingStatus says armed and commands keep coming,
// and reports uavcan.equipment.esc.Status (rpm, voltage, current, temperature) like a real ESC.
// A real ESC stops its motor when commands stop arriving; so does this one, after command_timeout.
// Only a command that decodes refreshes that timeout: a stream of frames that fail to decode is
// counted and stops the motor as silence does (tests/plant/esc_emulator_test.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>

#include "firmware/control/vehicle_params.hpp"
#include "firmware/protocol/messages/esc_raw_command.hpp"
#include "firmware/protocol/messages/esc_status.hpp"
#include "firmware/protocol/transfer.hpp"

namespace windhover::sil {

struct EscEmulatorConfig {
  std::uint64_t command_timeout_us{100'000};   // no RawCommand for this long: motor off
  std::uint64_t arming_timeout_us{1'000'000};  // no ArmingStatus for this long: disarmed
  double ambient_K{298.15};
  double thermal_resistance_K_W{2.0};  // winding + ESC to air
  double thermal_time_constant_s{30.0};
  // esc.Status per ESC in real time: the plant node sends them at this rate (lockstep: every step).
  std::uint32_t status_rate_hz{50};
};

// Every setting with its range, f(key, field, min, max), as the other config lists: the plant
// node's parameter table walks it (sil/can/plant_params.hpp, docs/parameters.md). The timeout's
// and the status rate's ranges are those of windhover-plant's --esc-timeout-ms (1 to 10000 ms)
// and --esc-status-hz (1 to 1000); a thermal time constant of 0 would divide by zero.
template <typename Config, typename F>
constexpr void for_each_esc_field(Config& c, F&& f) {
  f("command_timeout_us", c.command_timeout_us, 1'000.0, 10'000'000.0);
  f("arming_timeout_us", c.arming_timeout_us, 1'000.0, 10'000'000.0);
  f("ambient_K", c.ambient_K, 200.0, 400.0);
  f("thermal_resistance_K_W", c.thermal_resistance_K_W, 0.0, 100.0);
  f("thermal_time_constant_s", c.thermal_time_constant_s, 0.1, 3600.0);
  f("status_rate_hz", c.status_rate_hz, 1.0, 1000.0);
}

struct EscCounters {
  std::uint64_t commands{0};
  std::uint64_t short_commands{0};        // fewer than 4 channels: the missing ones read as 0
  std::uint64_t negative_commands{0};     // reverse requested: a multirotor ESC clamps to 0
  std::uint64_t timeouts{0};              // motor stopped for want of commands
  std::uint64_t undecodable_commands{0};  // RawCommand payloads that failed to decode: ignored
};

class EscEmulator {
 public:
  EscEmulator(const control::VehicleParams<double>& motor, const EscEmulatorConfig& config)
      : motor_(motor), config_(config) {
    temperature_K_.fill(config.ambient_K);
  }

  void on_raw_command(const dronecan::EscRawCommand& c, std::uint64_t now_us) {
    ++counters_.commands;
    if (c.cmd.size() < 4) {
      ++counters_.short_commands;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      std::int16_t v = i < c.cmd.size() ? c.cmd[i] : std::int16_t{0};
      if (v < 0) {
        ++counters_.negative_commands;
        v = 0;
      }
      raw_[i] = v;
    }
    last_command_us_ = now_us;
    has_command_ = true;
    timed_out_ = false;
  }

  // A RawCommand transfer's payload as it came off the bus (on CAN FD its array has a length
  // prefix: docs/canfd.md); true if it decoded and was applied.
  bool on_raw_command_payload(std::span<const std::uint8_t> payload, std::uint64_t now_us,
                              dronecan::FrameFormat format = dronecan::FrameFormat::kClassic) {
    dronecan::EscRawCommand c;
    if (decode(payload, c, dronecan::tail_arrays_for(format)) != dronecan::CodecError::kNone) {
      ++counters_.undecodable_commands;  // neither applied nor a sign of life: the timeout runs on
      return false;
    }
    on_raw_command(c, now_us);
    return true;
  }

  void on_arming_status(bool armed, std::uint64_t now_us) {
    armed_ = armed;
    last_arming_us_ = now_us;
    has_arming_ = true;
  }

  // Throttle per motor now: commanded and armed, or 0.
  [[nodiscard]] std::array<double, 4> throttle(std::uint64_t now_us) {
    std::array<double, 4> t{};
    const bool armed = has_arming_ && armed_ && now_us - last_arming_us_ <= config_.arming_timeout_us;
    const bool fresh = has_command_ && now_us - last_command_us_ <= config_.command_timeout_us;
    if (has_command_ && !fresh && !timed_out_) {
      timed_out_ = true;
      ++counters_.timeouts;
    }
    if (armed && fresh) {
      for (std::size_t i = 0; i < 4; ++i) {
        t[i] = static_cast<double>(raw_[i]) / 8191.0;
      }
    }
    last_throttle_ = t;
    return t;
  }

  // Status of ESC i for rotor speed omega, updating its thermal model over dt.
  [[nodiscard]] dronecan::EscStatus status(std::size_t i, double omega_rad_s, double dt_s) {
    const double u = last_throttle_[i] * motor_.battery_voltage_V;
    // Winding current (u - ke omega) / R. A hobby ESC does not brake regeneratively: when the
    // back-EMF exceeds the applied voltage (throttle cut on a spinning rotor) the phases float and
    // no current flows, so the reported current is never negative.
    const double current_A = std::max(0.0, (u - motor_.motor_ke_V_s_rad * omega_rad_s) / motor_.motor_resistance_ohm);
    const double loss_W = current_A * current_A * motor_.motor_resistance_ohm;
    const double target_K = config_.ambient_K + config_.thermal_resistance_K_W * loss_W;
    temperature_K_[i] += (target_K - temperature_K_[i]) * std::min(1.0, dt_s / config_.thermal_time_constant_s);
    dronecan::EscStatus s;
    s.error_count = static_cast<std::uint32_t>(counters_.timeouts);
    s.voltage = static_cast<float>(motor_.battery_voltage_V);
    s.current = static_cast<float>(current_A);
    s.temperature = static_cast<float>(temperature_K_[i]);
    s.rpm = static_cast<std::int32_t>(std::lround(omega_rad_s * 60.0 / (2.0 * std::numbers::pi)));
    s.power_rating_pct = static_cast<std::uint8_t>(std::lround(std::clamp(last_throttle_[i], 0.0, 1.0) * 100.0));
    s.esc_index = static_cast<std::uint8_t>(i);
    return s;
  }

  [[nodiscard]] const EscCounters& counters() const { return counters_; }
  [[nodiscard]] bool armed() const { return armed_; }
  // The last RawCommand's channels as held (negative ones clamped to 0): the plant's log.
  [[nodiscard]] const std::array<std::int16_t, 4>& raw_command() const { return raw_; }

  // New settings between two steps (the plant's parameters): every one is read afresh by
  // throttle() and status(); the motors' temperatures carry on from where they are.
  void configure(const EscEmulatorConfig& config) { config_ = config; }
  [[nodiscard]] const EscEmulatorConfig& config() const { return config_; }

 private:
  control::VehicleParams<double> motor_;
  EscEmulatorConfig config_;
  std::array<std::int16_t, 4> raw_{};
  std::array<double, 4> last_throttle_{};
  std::array<double, 4> temperature_K_{};
  std::uint64_t last_command_us_{0};
  std::uint64_t last_arming_us_{0};
  bool has_command_{false};
  bool has_arming_{false};
  bool armed_{false};
  bool timed_out_{false};
  EscCounters counters_{};
};

}  // namespace windhover::sil
