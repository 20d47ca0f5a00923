#include "sil/can/plant_dna.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "firmware/app/dna_client.hpp"
#include "firmware/app/dna_table.hpp"
#include "hal/linux/posix_clock.hpp"
#include "sil/sim/sim_options.hpp"

namespace windhover::sil {
namespace {

// A whole number in [min, max] (all of `text`), or nullopt.
std::optional<int> whole_in(const std::string& text, int min, int max) {
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || n < min || n > max) {
    return std::nullopt;
  }
  return static_cast<int>(n);
}

}  // namespace

PlantNodeIdOption parse_plant_node_id(const std::string& option, const std::string& text) {
  PlantNodeIdOption o;
  if (text == "auto") {
    o.automatic = true;
    return o;
  }
  if (text.rfind("auto:", 0) == 0) {
    const std::optional<int> preferred = whole_in(text.substr(5), 1, app::kDnaMaxNodeId);
    if (!preferred) {
      throw UsageError(
          option + " = '" + text + "': the preferred node id after 'auto:' must be a whole number in [1, " +
          std::to_string(app::kDnaMaxNodeId) + "] (126 and 127 are kept for maintenance tools), e.g. auto:20");
    }
    o.automatic = true;
    o.node_id = *preferred;
    return o;
  }
  const std::optional<int> id = whole_in(text, 1, 127);
  if (!id) {
    throw UsageError(option + " = '" + text + "' is not a whole number in [1, 127], 'auto' or 'auto:N'");
  }
  o.node_id = *id;
  return o;
}

std::optional<std::uint8_t> allocate_plant_node_id(hal::posix::SocketCanPort& can, const app::UniqueId& unique_id,
                                                   std::uint8_t preferred_node_id, double timeout_s,
                                                   const volatile bool& stop) {
  const hal::posix::MonotonicClock wall;
  const std::uint64_t start_us = wall.now_ns() / 1000U;
  // The seed: the unique_id (differs from node to node) and the start time (differs from run to
  // run), so that two allocatees started together do not draw the same intervals.
  std::uint32_t seed = static_cast<std::uint32_t>(wall.now_ns());
  for (std::size_t i = 0; i < unique_id.size(); ++i) {
    seed ^= static_cast<std::uint32_t>(unique_id[i]) << (8U * (i % 4U));
  }
  auto node = std::make_unique<app::DnaClientNode<hal::posix::SocketCanPort>>(can, unique_id, preferred_node_id, seed);
  std::fprintf(stderr,
               "windhover-plant: no node id yet: asking the allocator (dynamic node ID allocation, preferred id %d, "
               "discriminator 0x%04x)\n",
               preferred_node_id, node->client().discriminator());
  const auto timeout_us = static_cast<std::uint64_t>(timeout_s * 1e6);
  while (!stop) {
    const std::uint64_t now_us = wall.now_ns() / 1000U;
    if (const std::optional<std::uint8_t> id = node->service(now_us)) {
      const app::DnaClientCounters& c = node->client().counters();
      std::fprintf(stderr,
                   "windhover-plant: node id %d allocated by node %d in %.3f s (%llu first-stage requests, %llu "
                   "follow-ups)\n",
                   *id, node->client().allocator_node_id(), static_cast<double>(now_us - start_us) * 1e-6,
                   static_cast<unsigned long long>(c.first_stage_requests),
                   static_cast<unsigned long long>(c.followups));
      return id;
    }
    if (now_us - start_us > timeout_us) {
      std::fprintf(stderr,
                   "windhover-plant: no node id allocated within %.0f s (%llu requests sent): is an allocator on the "
                   "bus (windhover-fc --dna-table FILE)? Or give a static --node-id N\n",
                   timeout_s, static_cast<unsigned long long>(node->client().counters().first_stage_requests));
      return std::nullopt;
    }
    (void)can.wait_readable(5'000);  // the timers need a few milliseconds' resolution, no more
  }
  return std::nullopt;
}

}  // namespace windhover::sil
