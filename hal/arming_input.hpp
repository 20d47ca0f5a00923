// HAL contract: arming requests (a switch, a ground-station command, a bus message). poll()
// returns each request once (an edge), kNone otherwise.
#pragma once

#include <concepts>
#include <cstdint>

namespace windhover::hal {

enum class ArmRequest : std::uint8_t { kNone = 0, kArm = 1, kDisarm = 2 };

template <typename A>
concept ArmingInput = requires(A& input) {
  { input.poll() } -> std::same_as<ArmRequest>;
};

}  // namespace windhover::hal
