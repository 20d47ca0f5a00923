// HAL contract: the pilot's sticks and switches (an RC receiver: on a DroneCAN bus its RCInput
// messages, firmware/app/rc_mapping.hpp), normalised, with their time and validity
// (docs/pilot.md, "The contract").
//
//   roll, pitch, yaw  [-1, 1], 0 at the stick's centre; roll right, pitch forward and yaw
//                     clockwise seen from above (nose right) positive
//   throttle          [0, 1], 0 at the stick's bottom
//   arm_switch        true in the ARM position
//   mode_switch       0, 1 or 2: the position of a three-position switch (low, middle, high)
//   receiver_failsafe the receiver says it lost the transmitter (its channels are then its own
//                     failsafe values, not the pilot's: they are not flown on)
//   valid             the sample decoded and every mapped channel was present and in range
//
// latest(out) copies the newest sample; false while there has never been one. The flight code
// judges its age against its own clock (timestamp_us, on this board's monotonic clock).
#pragma once

#include <concepts>
#include <cstdint>

namespace windhover::hal {

struct PilotSample {
  std::uint64_t timestamp_us{0};  // when it arrived, on this board's monotonic clock
  std::uint32_t sequence{0};      // increments with every new sample
  float roll{0.0F};
  float pitch{0.0F};
  float yaw{0.0F};
  float throttle{0.0F};
  bool arm_switch{false};
  std::uint8_t mode_switch{0};
  bool receiver_failsafe{false};
  bool valid{false};
};

template <typename P>
concept PilotInput = requires(const P& input, PilotSample& out) {
  { input.latest(out) } -> std::same_as<bool>;
};

// A board with a pilot: FlightBoard plus a `pilot` member (hal/board.hpp). Boards without one
// (the simulators, the STM32 image) fly missions only.
template <typename B>
concept HasPilotInput = requires(B& board) {
  board.pilot;
}
&&PilotInput<decltype(B::pilot)>;

}  // namespace windhover::hal
