// What a board gives the flight loop: one implementation of each HAL contract, chosen at compile
// time. A board is a struct with these members; FlightLoop<Board> is instantiated once per binary,
// so every call into the HAL is a direct (inlinable) call, never a virtual one in the hot loop.
//
//   struct MyBoard {
//     Clock clock; State state; Esc esc; Arming arming; Telemetry telemetry;
//     void service(std::uint64_t now_us);  // before each step: drain receive queues, run drivers
//   };
#pragma once

#include <cstdint>

#include "hal/arming_input.hpp"
#include "hal/clock.hpp"
#include "hal/esc_output.hpp"
#include "hal/state_input.hpp"
#include "hal/telemetry.hpp"

namespace windhover::hal {

template <typename B, typename Record>
concept FlightBoard = requires(B& board, std::uint64_t now_us) {
  { board.service(now_us) } -> std::same_as<void>;
}
&&MonotonicClock<decltype(B::clock)>&& StateInput<decltype(B::state)>&& EscOutput<decltype(B::esc)>&&
    ArmingInput<decltype(B::arming)>&& TelemetrySink<decltype(B::telemetry), Record>;

}  // namespace windhover::hal
