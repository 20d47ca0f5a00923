// The allocatee (client) side of DroneCAN dynamic node ID allocation (docs/dna.md): a node without
// a node ID asks the bus's allocator for one with anonymous
// uavcan.protocol.dynamic_node_id.Allocation requests. No allocation, no clock read.
//
// DnaClient is the DSDL's rules A to E on its own (pure logic, every call gets the time):
//   A  at start the request timer runs for a random Trequest (600..1000 ms)
//   B  when it expires: restart it, broadcast a first-stage request (preferred ID, unique_id 0..5)
//   C  every Allocation message received restarts the request timer
//   D  an allocator's reply (non-anonymous) whose unique_id is a prefix of ours, shorter than 16:
//      after a random Tfollowup (0..400 ms) send the next stage (the next at most 6 bytes from the
//      reply's length on); any Allocation message received in the meantime cancels it
//   E  an allocator's reply with our whole unique_id and a node ID other than 0: that is our ID
// DnaClientNode<Can> puts it on a CAN port: receives the replies through the transfer layer (an
// allocator's 16-byte reply is 3 frames), sends the requests as anonymous single-frame transfers
// (source 0, a random 14-bit discriminator in the CAN ID, firmware/protocol/can_id.hpp). It sends
// nothing else: a node without an ID must not.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "firmware/app/dronecan_node.hpp"
#include "firmware/app/node_unique_id.hpp"
#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/messages/dynamic_node_id_allocation.hpp"
#include "firmware/protocol/receiver.hpp"
#include "firmware/protocol/transfer.hpp"
#include "hal/can.hpp"

namespace windhover::app {

struct DnaClientCounters {
  std::uint64_t first_stage_requests{0};  // rule B
  std::uint64_t followups{0};             // rule D (second and third stages)
  std::uint64_t followups_cancelled{0};   // another Allocation arrived during the follow-up delay
  std::uint64_t replies_for_others{0};    // an allocator's reply with another node's unique_id
  std::uint64_t decode_failures{0};       // a delivered Allocation that did not decode
  std::uint64_t dropped_frames{0};        // the port refused a request frame
};

// xorshift32: the random intervals and the discriminator (no quality needed beyond "differs from
// node to node and from one request to the next"; the seed decides).
class DnaRandom {
 public:
  explicit DnaRandom(std::uint32_t seed) : state_(seed == 0 ? 0x9E3779B9U : seed) {}
  std::uint32_t next() {
    state_ ^= state_ << 13U;
    state_ ^= state_ >> 17U;
    state_ ^= state_ << 5U;
    return state_;
  }
  // Uniform enough in [lo_us, hi_us].
  std::uint64_t between_us(std::uint64_t lo_us, std::uint64_t hi_us) { return lo_us + next() % (hi_us - lo_us + 1U); }

 private:
  std::uint32_t state_;
};

class DnaClient {
 public:
  using Allocation = dronecan::DynamicNodeIdAllocation;
  static constexpr std::uint64_t kMinRequestPeriodUs = Allocation::kMinRequestPeriodMs * 1000ULL;
  static constexpr std::uint64_t kMaxRequestPeriodUs = Allocation::kMaxRequestPeriodMs * 1000ULL;
  static constexpr std::uint64_t kMinFollowupDelayUs = Allocation::kMinFollowupDelayMs * 1000ULL;
  static constexpr std::uint64_t kMaxFollowupDelayUs = Allocation::kMaxFollowupDelayMs * 1000ULL;

  // `preferred_node_id`: 1..125, or 0 for no preference (the allocator then gives the highest free).
  DnaClient(const UniqueId& unique_id, std::uint8_t preferred_node_id, std::uint32_t seed)
      : unique_id_(unique_id), preferred_(preferred_node_id), random_(seed) {
    discriminator_ = static_cast<std::uint16_t>(random_.next() & dronecan::kMaxDiscriminator);
  }

  // Rule A.
  void start(std::uint64_t now_us) {
    started_ = true;
    restart_request_timer(now_us);
  }

  // The request due at `now_us`, if any (rules B and D). Call it often (every few milliseconds).
  [[nodiscard]] std::optional<Allocation> poll(std::uint64_t now_us) {
    if (node_id_ || !started_) {
      return std::nullopt;
    }
    if (followup_pending_ && now_us >= followup_at_us_) {
      followup_pending_ = false;
      ++counters_.followups;
      return request(false, followup_offset_);
    }
    if (now_us >= request_at_us_) {
      restart_request_timer(now_us);
      ++counters_.first_stage_requests;
      return request(true, 0);
    }
    return std::nullopt;
  }

  // Every Allocation message received, from anybody (rules C, D, E).
  void on_allocation(std::uint8_t source_node_id, const Allocation& m, std::uint64_t now_us) {
    if (node_id_ || !started_) {
      return;
    }
    restart_request_timer(now_us);  // C
    if (followup_pending_) {
      followup_pending_ = false;  // D.1: the rule's execution ends with any Allocation message
      ++counters_.followups_cancelled;
    }
    if (source_node_id == dronecan::kAnonymousNodeId) {
      return;  // another allocatee's request
    }
    const std::size_t n = m.unique_id.size();
    if (n == 0 || !std::equal(m.unique_id.begin(), m.unique_id.end(), unique_id_.begin())) {
      ++counters_.replies_for_others;
      return;
    }
    if (n < kUniqueIdBytes) {  // D
      followup_pending_ = true;
      followup_offset_ = n;
      followup_at_us_ = now_us + random_.between_us(kMinFollowupDelayUs, kMaxFollowupDelayUs);
      return;
    }
    if (m.node_id != 0) {  // E
      node_id_ = m.node_id;
      allocator_node_id_ = source_node_id;
    }
  }

  [[nodiscard]] std::optional<std::uint8_t> node_id() const { return node_id_; }
  [[nodiscard]] std::uint8_t allocator_node_id() const { return allocator_node_id_; }
  [[nodiscard]] std::uint16_t discriminator() const { return discriminator_; }
  [[nodiscard]] std::uint8_t preferred_node_id() const { return preferred_; }
  [[nodiscard]] const UniqueId& unique_id() const { return unique_id_; }
  [[nodiscard]] DnaClientCounters& counters() { return counters_; }
  [[nodiscard]] const DnaClientCounters& counters() const { return counters_; }
  // When the next first-stage request is due (for tests and for a caller's wait).
  [[nodiscard]] std::uint64_t request_due_us() const { return request_at_us_; }

 private:
  void restart_request_timer(std::uint64_t now_us) {
    request_at_us_ = now_us + random_.between_us(kMinRequestPeriodUs, kMaxRequestPeriodUs);
  }

  [[nodiscard]] Allocation request(bool first, std::size_t offset) const {
    Allocation m;
    m.node_id = preferred_;
    m.first_part_of_unique_id = first;
    const std::size_t n = std::min<std::size_t>(Allocation::kMaxLengthOfUniqueIdInRequest, kUniqueIdBytes - offset);
    (void)m.unique_id.assign(std::span<const std::uint8_t>(unique_id_.data() + offset, n));
    return m;
  }

  UniqueId unique_id_;
  std::uint8_t preferred_;
  DnaRandom random_;
  std::uint16_t discriminator_{0};
  bool started_{false};
  std::uint64_t request_at_us_{0};
  bool followup_pending_{false};
  std::size_t followup_offset_{0};
  std::uint64_t followup_at_us_{0};
  std::optional<std::uint8_t> node_id_{};
  std::uint8_t allocator_node_id_{0};
  DnaClientCounters counters_{};
};

// Requests leave at a low priority: a node without an ID must not crowd the bus's traffic
// (docs/dna.md, "Priorities").
inline constexpr std::uint8_t kPriorityAllocationRequest = kPriorityNodeStatus;

template <hal::CanPort Can>
class DnaClientNode {
 public:
  using Allocation = dronecan::DynamicNodeIdAllocation;
  static constexpr std::array kAcceptedTypes{dronecan::accepted_type_of<Allocation>()};

  DnaClientNode(Can& can, const UniqueId& unique_id, std::uint8_t preferred_node_id, std::uint32_t seed)
      : can_(can), client_(unique_id, preferred_node_id, seed), receiver_(receiver_config()) {}

  // Takes what the port holds (at most kMaxFramesPerService frames), then sends the request that
  // is due. Returns the node ID once allocated (then it neither takes nor sends anything).
  std::optional<std::uint8_t> service(std::uint64_t now_us) {
    if (client_.node_id()) {
      return client_.node_id();
    }
    if (!started_) {
      started_ = true;
      client_.start(now_us);
    }
    hal::CanFrame frame;
    std::size_t taken = 0;
    while (taken < kMaxFramesPerService && can_.receive(frame)) {
      ++taken;
      const dronecan::RxResult r = receiver_.receive(frame, now_us);
      if (r.status != dronecan::RxStatus::kDelivered) {
        continue;
      }
      Allocation m;
      if (decode(r.transfer.payload, m, dronecan::tail_arrays_for(r.transfer.format)) != dronecan::CodecError::kNone) {
        ++client_.counters().decode_failures;
        continue;
      }
      client_.on_allocation(r.transfer.source_node_id, m, now_us);
      if (client_.node_id()) {
        return client_.node_id();
      }
    }
    (void)receiver_.expire(now_us);
    if (const std::optional<Allocation> m = client_.poll(now_us)) {
      send(*m);
    }
    return client_.node_id();
  }

  [[nodiscard]] const DnaClient& client() const { return client_; }
  [[nodiscard]] const dronecan::RxCounters& rx_counters() const { return receiver_.counters(); }

 private:
  static dronecan::ReceiverConfig receiver_config() {
    dronecan::ReceiverConfig r;
    r.accepted_types = kAcceptedTypes;
    return r;
  }

  void send(const Allocation& m) {
    std::array<std::uint8_t, Allocation::kMaxPayloadBytes> payload{};
    const dronecan::EncodeResult encoded = encode(m, std::span<std::uint8_t>(payload));
    dronecan::TxTransfer t;
    t.kind = dronecan::TransferKind::kMessage;
    t.data_type_id = Allocation::kDataTypeId;
    t.data_type_signature = Allocation::kSignature;
    t.priority = kPriorityAllocationRequest;
    t.source_node_id = dronecan::kAnonymousNodeId;
    t.discriminator = client_.discriminator();
    t.transfer_id = transfer_id_;
    t.payload = std::span<const std::uint8_t>(payload.data(), encoded.payload_bytes);
    std::array<hal::CanFrame, 1> frames{};
    const dronecan::TxResult r = make_frames(t, frames);
    if (!encoded.ok() || !r.ok()) {
      return;  // cannot happen: a request is at most 7 bytes (one frame)
    }
    transfer_id_ = dronecan::next_transfer_id(transfer_id_);
    if (!can_.send(frames[0])) {
      ++client_.counters().dropped_frames;
    }
  }

  Can& can_;
  DnaClient client_;
  // The allocator's 16-byte reply is 17 bytes, 3 frames: one session slot of 18 bytes is enough
  // for one allocator; a second for another allocator's replies.
  dronecan::Receiver<2, Allocation::kMaxPayloadBytes> receiver_;
  bool started_{false};
  std::uint8_t transfer_id_{0};
};

}  // namespace windhover::app
