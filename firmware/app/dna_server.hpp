// The dynamic node ID allocator (server) of the flight controller (docs/dna.md): serves
// uavcan.protocol.dynamic_node_id.Allocation requests, which nodes without a node ID send
// anonymously, from a fixed table of unique_id -> node ID (dna_table.hpp). No allocation, no
// clock read: every call gets the time. Pure logic; FcNode (fc_node.hpp) feeds it the transfers
// and broadcasts its replies, the board saves the table when it changed (table_changed()).
//
// The exchange (the DSDL, docs/dna.md "Allocator"):
//   stage 1  first_part_of_unique_id = 1, unique_id bytes 0..5   -> reply: those 6 bytes, node_id 0
//   stage 2  first_part_of_unique_id = 0, unique_id bytes 6..11  -> reply: the 12 bytes, node_id 0
//   stage 3  first_part_of_unique_id = 0, unique_id bytes 12..15 -> reply: all 16, node_id allocated
// A request that is not the stage expected is ignored (the allocatee restarts by its own timer);
// one whose id bytes are not 6, 6, 4 is malformed and ignored. When the last accepted request is
// older than FOLLOWUP_TIMEOUT_MS (500 ms) the exchange starts again at stage 1. Only anonymous
// transfers are requests: an Allocation from a node with an ID is another allocator's reply, and
// is counted and ignored.
// Allocation: a unique_id the table holds gets its node ID again; a new one gets the preferred ID
// if free, else the DSDL's search (upward from the preferred ID to 125, then downward to 1; with
// no preference, downward from 125). Taken: the table's IDs, this node's own and every ID seen in a
// NodeStatus on the bus. No free ID (or a full table): no reply; the allocatee keeps asking.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/app/dna_table.hpp"
#include "firmware/app/node_unique_id.hpp"
#include "firmware/protocol/messages/dynamic_node_id_allocation.hpp"

namespace windhover::app {

struct DnaServerCounters {
  std::uint64_t requests{0};          // anonymous requests taken into an exchange
  std::uint64_t allocations{0};       // new entries added to the table
  std::uint64_t known{0};             // a unique_id the table held got its node ID again
  std::uint64_t stage_timeouts{0};    // an exchange dropped: its follow-up came after 500 ms
  std::uint64_t unexpected_stage{0};  // a well-formed request of another stage than expected
  std::uint64_t malformed{0};         // a request with a number of id bytes no stage has, or an
                                      // all-zero unique_id
  std::uint64_t non_anonymous{0};     // an Allocation from a node with an ID (another allocator)
  std::uint64_t no_free_id{0};        // a complete unique_id with no node ID left to give
};

// What the last allocation was (for the board's log line).
struct DnaGrant {
  UniqueId unique_id{};
  std::uint8_t node_id{0};
  bool known{false};  // the table already held it
};

class DnaServer {
 public:
  using Allocation = dronecan::DynamicNodeIdAllocation;
  static constexpr std::uint64_t kFollowupTimeoutUs = Allocation::kFollowupTimeoutMs * 1000ULL;
  static constexpr std::uint8_t kRequestBytes = Allocation::kMaxLengthOfUniqueIdInRequest;          // 6
  static constexpr std::uint8_t kLastStageBytes = kUniqueIdBytes - std::size_t{2} * kRequestBytes;  // 4

  explicit DnaServer(std::uint8_t own_node_id) : own_node_id_(own_node_id) {}

  // At start-up: the stored table (load_dna_table()).
  void replace_table(const DnaTable& table) { table_ = table; }
  [[nodiscard]] const DnaTable& table() const { return table_; }

  // A NodeStatus from `node_id`: that ID is in use on the bus and is not given to anybody else.
  void on_node_status(std::uint8_t node_id) {
    if (node_id <= dronecan::kMaxNodeId) {
      seen_[node_id / 64U] |= std::uint64_t{1} << (node_id % 64U);
    }
  }

  // One Allocation transfer from `source_node_id` (0: anonymous), received at `now_us`
  // (monotonic wall time: the allocatee's timers run on it). Returns the reply to broadcast.
  [[nodiscard]] std::optional<Allocation> on_allocation(std::uint8_t source_node_id, const Allocation& m,
                                                        std::uint64_t now_us) {
    if (source_node_id != dronecan::kAnonymousNodeId) {
      ++counters_.non_anonymous;
      return std::nullopt;
    }
    const std::optional<std::size_t> stage_offset = offset_of_stage(m);
    if (!stage_offset) {
      ++counters_.malformed;
      return std::nullopt;
    }
    // (A clock that steps back gives 0 rather than a huge unsigned difference.)
    const std::uint64_t since_us = now_us >= last_request_us_ ? now_us - last_request_us_ : 0U;
    if (received_ != 0 && since_us > kFollowupTimeoutUs) {
      ++counters_.stage_timeouts;
      received_ = 0;
    }
    if (*stage_offset != received_) {
      ++counters_.unexpected_stage;
      return std::nullopt;
    }
    ++counters_.requests;
    last_request_us_ = now_us;
    for (std::size_t i = 0; i < m.unique_id.size(); ++i) {
      unique_id_[received_ + i] = m.unique_id[i];
    }
    received_ += m.unique_id.size();
    Allocation reply;
    reply.first_part_of_unique_id = false;
    (void)reply.unique_id.assign(std::span<const std::uint8_t>(unique_id_.data(), received_));
    if (received_ < kUniqueIdBytes) {
      return reply;  // a follow-up: the bytes so far, node_id 0
    }
    received_ = 0;
    if (!is_defined(unique_id_)) {
      ++counters_.malformed;  // all zeros: "not a valid UID" (HardwareVersion's DSDL)
      return std::nullopt;
    }
    const std::optional<std::uint8_t> id = allocate(unique_id_, m.node_id);
    if (!id) {
      ++counters_.no_free_id;
      return std::nullopt;
    }
    reply.node_id = *id;
    return reply;
  }

  // The DSDL's search for a free node ID from `preferred` (0: no preference); nullopt if none.
  [[nodiscard]] std::optional<std::uint8_t> find_free_node_id(std::uint8_t preferred) const {
    const int start = preferred == 0 || preferred > kDnaMaxNodeId ? kDnaMaxNodeId : preferred;
    for (int c = start; c <= kDnaMaxNodeId; ++c) {
      if (!taken(static_cast<std::uint8_t>(c))) {
        return static_cast<std::uint8_t>(c);
      }
    }
    for (int c = start; c > 0; --c) {
      if (!taken(static_cast<std::uint8_t>(c))) {
        return static_cast<std::uint8_t>(c);
      }
    }
    return std::nullopt;
  }

  [[nodiscard]] bool taken(std::uint8_t node_id) const {
    return node_id == own_node_id_ || ((seen_[node_id / 64U] >> (node_id % 64U)) & 1U) != 0U ||
           table_.holds_node_id(node_id);
  }

  // True once after the table gained an entry: the board saves it between two steps.
  [[nodiscard]] bool table_changed() const { return changed_; }
  void mark_saved() { changed_ = false; }

  [[nodiscard]] const DnaServerCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint64_t grants() const { return counters_.allocations + counters_.known; }
  [[nodiscard]] const DnaGrant& last_grant() const { return last_grant_; }
  // Bytes of the unique_id received in the exchange in progress (0: none).
  [[nodiscard]] std::size_t exchange_bytes() const { return received_; }

 private:
  // Where a request's id bytes go: 0, 6 or 12; nullopt when they fit no stage.
  [[nodiscard]] static std::optional<std::size_t> offset_of_stage(const Allocation& m) {
    const std::size_t n = m.unique_id.size();
    if (m.first_part_of_unique_id) {
      return n == kRequestBytes ? std::optional<std::size_t>(0) : std::nullopt;
    }
    if (n == kRequestBytes) {
      return kRequestBytes;
    }
    if (n == kLastStageBytes) {
      return 2U * kRequestBytes;
    }
    return std::nullopt;
  }

  std::optional<std::uint8_t> allocate(const UniqueId& id, std::uint8_t preferred) {
    if (const std::optional<std::uint8_t> known = table_.node_id_of(id)) {
      ++counters_.known;
      last_grant_ = DnaGrant{id, *known, true};
      return known;
    }
    const std::optional<std::uint8_t> free = find_free_node_id(preferred);
    if (!free || !table_.add(DnaEntry{id, *free})) {
      return std::nullopt;  // no ID left, or the table is full
    }
    ++counters_.allocations;
    changed_ = true;
    last_grant_ = DnaGrant{id, *free, false};
    return free;
  }

  std::uint8_t own_node_id_;
  DnaTable table_{};
  std::array<std::uint64_t, 2> seen_{};
  UniqueId unique_id_{};
  std::size_t received_{0};
  std::uint64_t last_request_us_{0};
  bool changed_{false};
  DnaGrant last_grant_{};
  DnaServerCounters counters_{};
};

}  // namespace windhover::app
