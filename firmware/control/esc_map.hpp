// ESC command map: rotor speed <-> normalized throttle <-> DroneCAN RawCommand units, from the
// motor's steady-state model (vehicle_params.hpp): u = k_e*Omega + R*c_o*Omega^2/k_e with
// u = throttle * V_batt. uavcan.equipment.esc.RawCommand carries int14 cmd, 8191 = full throttle
// (negative values mean reverse, which a multirotor never sends).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "firmware/control/vehicle_params.hpp"

namespace windhover::control {

inline constexpr std::int16_t kRawCommandFull = 8191;

class EscMap {
 public:
  void configure(const VehicleParams<float>& params) {
    ke_ = params.motor_ke_V_s_rad;
    quad_ = params.motor_resistance_ohm * params.torque_coeff_Nm_s2 / params.motor_ke_V_s_rad;
    inv_battery_V_ = 1.0F / params.battery_voltage_V;
    battery_V_ = params.battery_voltage_V;
  }

  // Throttle in [0, 1] that holds omega in steady state.
  [[nodiscard]] float throttle_for_speed(float omega_rad_s) const {
    const float u = ke_ * omega_rad_s + quad_ * omega_rad_s * omega_rad_s;
    return std::clamp(u * inv_battery_V_, 0.0F, 1.0F);
  }

  // Steady-state rotor speed for a throttle in [0, 1]: the positive root of
  // quad*Omega^2 + k_e*Omega - u = 0, in the form 2u/(k_e + sqrt(k_e^2 + 4*quad*u)) that has no
  // cancellation.
  [[nodiscard]] float speed_for_throttle(float throttle) const {
    const float u = std::clamp(throttle, 0.0F, 1.0F) * battery_V_;
    return 2.0F * u / (ke_ + std::sqrt(ke_ * ke_ + 4.0F * quad_ * u));
  }

  [[nodiscard]] static std::int16_t raw_from_throttle(float throttle) {
    const float raw = std::round(std::clamp(throttle, 0.0F, 1.0F) * static_cast<float>(kRawCommandFull));
    return static_cast<std::int16_t>(raw);
  }

  [[nodiscard]] static float throttle_from_raw(std::int16_t raw) {
    return std::clamp(static_cast<float>(raw) / static_cast<float>(kRawCommandFull), 0.0F, 1.0F);
  }

 private:
  float ke_{1.0F};
  float quad_{0.0F};
  float inv_battery_V_{1.0F};
  float battery_V_{1.0F};
};

}  // namespace windhover::control
