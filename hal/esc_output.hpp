// HAL contract: one command per rotor to the ESCs. The flight code always writes a command, every
// step: the rotor commands while armed, the safe command (all zero, armed = false) otherwise.
// Implementations: DroneCAN RawCommand over a CanPort (firmware/app/dronecan_node), timer PWM and
// DShot600 on TIM1 with DMA (boards/stm32h743: drivers/pwm_output.hpp, drivers/dshot_output.hpp),
// memory (hal/memory).
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

namespace windhover::hal {

inline constexpr std::size_t kEscCount = 4;

struct EscCommand {
  std::array<std::int16_t, kEscCount> raw{};  // uavcan.equipment.esc.RawCommand units, 0..8191
  bool armed{false};                          // false: raw is all zero, the motors stop
};

template <typename E>
concept EscOutput = requires(E& esc, const EscCommand& command) {
  { esc.write(command) } -> std::same_as<void>;
};

}  // namespace windhover::hal
