// windhover-plant --node-id auto[:N]: the plant gets its node ID from the bus's allocator by
// dynamic node ID allocation (firmware/app/dna_client.hpp, docs/dna.md) before it starts. Kept
// out of plant_main.cpp: the option's parsing and the allocation's wall-clock loop.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "firmware/app/node_unique_id.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace windhover::sil {

// The preferred node ID of --node-id auto (the plant's static default, so that a default SIL
// flight keeps node 20 and windhover-fc's --plant-node-id needs no change).
inline constexpr int kPlantPreferredNodeId = 20;

struct PlantNodeIdOption {
  bool automatic{false};
  int node_id{kPlantPreferredNodeId};  // the static ID, or the preferred one with automatic
};

// "N" (1..127), "auto" (preferred 20) or "auto:N" (preferred N, 1..125). Throws UsageError
// (sil/sim/sim_options.hpp) naming the option, the value and what is allowed.
[[nodiscard]] PlantNodeIdOption parse_plant_node_id(const std::string& option, const std::string& text);

// The node ID the allocator gave, or nullopt (after printing why) when none came within
// `timeout_s` or `stop` was set. Sends nothing but anonymous Allocation requests. Prints the
// result on stderr as "windhover-plant: node id N allocated by node M ...".
[[nodiscard]] std::optional<std::uint8_t> allocate_plant_node_id(hal::posix::SocketCanPort& can,
                                                                 const app::UniqueId& unique_id,
                                                                 std::uint8_t preferred_node_id, double timeout_s,
                                                                 const volatile bool& stop);

}  // namespace windhover::sil
