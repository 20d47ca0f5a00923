// What every Windhover DroneCAN node does over a HAL CanPort: send messages with their own
// transfer ids, broadcast uavcan.protocol.NodeStatus once a second, answer
// uavcan.protocol.GetNodeInfo. The flight controller's node (fc_node.hpp) and the SIL plant node
// (sil/can) are built on it. No allocation, no exceptions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "firmware/app/node_unique_id.hpp"
#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/transfer.hpp"
#include "hal/can.hpp"

namespace windhover::app {

// A node's service() takes at most this many frames from the receive queue per call, so that a bus
// that delivers frames faster than this node can process them (a babbling node) cannot keep
// one loop step from ending: the rest wait for the next step, and what the queue cannot hold is
// dropped and counted by the CAN driver. The most a 1 Mbit/s classic CAN bus carries is about
// 8,900 frames/s, 89 per step at windhover-fc's lowest loop rate (100 Hz), so 256 never defers
// a real bus's traffic. (Measured: under a 16,000 frames/s flood inside the qemu guest an unbounded
// drain held the lockstep wait for 970 ms past its 20 ms timeout.)
inline constexpr std::size_t kMaxFramesPerService = 256;

// Transfer priorities (0 highest .. 31 lowest). RawCommand at 7 as ArduPilot sends it
// (CANARD_TRANSFER_PRIORITY_HIGH - 1, docs/dronecan.md); state just after it; status traffic medium;
// NodeStatus low (CANARD_TRANSFER_PRIORITY_LOW).
inline constexpr std::uint8_t kPriorityEscCommand = 7;
inline constexpr std::uint8_t kPriorityState = 8;
inline constexpr std::uint8_t kPriorityStatus = 16;
inline constexpr std::uint8_t kPriorityNodeStatus = 24;

// What GetNodeInfo answers about a node. The board fills unique_id (node_unique_id.hpp: its chip's
// UID, or a keyed hash of its host's machine id) and the build fills vcs_commit (the generated
// windhover/build_revision.hpp); left at their defaults they go out as "undefined" (all-zero
// unique_id) and "not set" (no OPTIONAL_FIELD_FLAG_VCS_COMMIT), as the DSDL defines them.
struct NodeIdentity {
  std::uint8_t node_id{10};  // 1..127
  std::string_view name{"org.windhover.node"};
  std::uint8_t software_major{0};
  std::uint8_t software_minor{1};
  UniqueId unique_id{};                       // HardwareVersion.unique_id; all zeros = undefined
  std::optional<std::uint32_t> vcs_commit{};  // SoftwareVersion.vcs_commit (git short hash); empty = unknown
};
static_assert(kUniqueIdBytes == dronecan::HardwareVersion::kUniqueIdBytes);

// Who asked, for a service response (the request's sender, transfer id and priority).
struct ServiceRequestHeader {
  std::uint8_t priority{0};
  std::uint8_t source_node_id{0};
  std::uint8_t transfer_id{0};
  [[nodiscard]] static ServiceRequestHeader of(const dronecan::RxTransfer& t) {
    return {t.priority, t.source_node_id, t.transfer_id};
  }
};

// The largest service response other than GetNodeInfo's that NodeCore::respond() sends:
// uavcan.protocol.param.GetSet's (firmware/protocol/messages/param_get_set.hpp, 371 bytes).
inline constexpr std::size_t kMaxOtherResponseBytes = 371;

struct NodeTxCounters {
  std::uint64_t transfers{0};
  std::uint64_t frames{0};
  std::uint64_t dropped_frames{0};  // the port refused them (queue full): counted, never waited for
  std::uint64_t encode_failures{0};
};

// kMaxFrames: the largest broadcast's frame count (the flight controller's 7-frame VehicleState
// by default; a sensor node's Fix2 needs more); kTransferIdSlots: how many message types it sends
// (each keeps its own transfer ID counter).
template <hal::CanPort Can, std::size_t kMaxFrames = 8, std::size_t kTransferIdSlots = 8>
class NodeCore {
 public:
  NodeCore(Can& can, const NodeIdentity& identity) : can_(can), identity_(identity) {}

  // Broadcasts a message; returns false if any frame was dropped.
  template <typename Message>
  bool publish(const Message& message, std::uint8_t priority) {
    static_assert(dronecan::max_frame_count_of<Message>() <= kMaxMessageFrames, "frame buffer too small");
    const std::optional<std::uint8_t> tid = transfer_ids_.take(Message::kDataTypeId, Message::kKind, 0);
    dronecan::TxHeader header;
    header.priority = priority;
    header.source_node_id = identity_.node_id;
    header.transfer_id = tid.value_or(0);
    return send_frames(dronecan::make_message_frames(message, header, frames_, format_));
  }

  // Once a second (and at the first call): uavcan.protocol.NodeStatus.
  void maybe_publish_node_status(std::uint64_t now_us, std::uint8_t health, std::uint16_t vendor_code) {
    if (has_started_ && now_us < next_status_us_) {
      return;
    }
    if (!has_started_) {
      has_started_ = true;
      start_us_ = now_us;
      next_status_us_ = now_us;
    }
    next_status_us_ += 1'000'000U;
    if (next_status_us_ <= now_us) {
      next_status_us_ = now_us + 1'000'000U;  // after a stall: no burst
    }
    status_.uptime_sec = static_cast<std::uint32_t>((now_us - start_us_) / 1'000'000U);
    status_.health = health;
    status_.mode = dronecan::NodeStatus::kModeOperational;
    status_.vendor_specific_status_code = vendor_code;
    (void)publish(status_, kPriorityNodeStatus);
  }

  // Answers a GetNodeInfo request addressed to us; true if `t` was one.
  bool handle_get_node_info(const dronecan::RxTransfer& t) {
    if (t.kind != dronecan::TransferKind::kServiceRequest ||
        t.data_type_id != dronecan::GetNodeInfoRequest::kDataTypeId || t.destination_node_id != identity_.node_id) {
      return false;
    }
    dronecan::GetNodeInfoResponse response;
    response.status = status_;
    response.software_version.major = identity_.software_major;
    response.software_version.minor = identity_.software_minor;
    for (char c : identity_.name.substr(0, dronecan::GetNodeInfoResponse::kMaxNameLength)) {
      (void)response.name.push_back(c);
    }
    if (identity_.vcs_commit.has_value()) {
      response.software_version.vcs_commit = *identity_.vcs_commit;
      response.software_version.optional_field_flags |= dronecan::SoftwareVersion::kOptionalFieldFlagVcsCommit;
    }
    response.hardware_version.unique_id = identity_.unique_id;
    std::array<std::uint8_t, dronecan::GetNodeInfoResponse::kMaxPayloadBytes> payload{};
    const dronecan::EncodeResult encoded =
        encode(response, std::span<std::uint8_t>(payload), dronecan::tail_arrays_for(format_));
    if (!encoded.ok()) {
      ++tx_.encode_failures;
      return true;
    }
    dronecan::TxTransfer transfer;
    transfer.kind = dronecan::TransferKind::kServiceResponse;
    transfer.data_type_id = dronecan::GetNodeInfoResponse::kDataTypeId;
    transfer.data_type_signature = dronecan::GetNodeInfoResponse::kSignature;
    transfer.priority = t.priority;
    transfer.source_node_id = identity_.node_id;
    transfer.destination_node_id = t.source_node_id;
    transfer.transfer_id = t.transfer_id;  // a response repeats its request's transfer id
    transfer.payload = std::span<const std::uint8_t>(payload.data(), encoded.payload_bytes);
    transfer.format = format_;
    (void)send_frames(dronecan::make_frames(transfer, response_frames_), response_frames_);
    return true;
  }

  // Answers a service request (`request` as the receiver delivered it, or kept for a later
  // answer): the response goes to its sender with its transfer id and priority, as
  // handle_get_node_info() answers. False if it did not encode or a frame was dropped.
  template <typename Response>
  bool respond(const ServiceRequestHeader& request, const Response& response) {
    static_assert(dronecan::frame_count_for_payload(Response::kMaxPayloadBytes) <= kMaxResponseFrames,
                  "response frame buffer too small");
    std::array<std::uint8_t, Response::kMaxPayloadBytes == 0 ? 1 : Response::kMaxPayloadBytes> payload{};
    const dronecan::EncodeResult encoded =
        encode(response, std::span<std::uint8_t>(payload), dronecan::tail_arrays_for(format_));
    if (!encoded.ok()) {
      ++tx_.encode_failures;
      return false;
    }
    dronecan::TxTransfer transfer;
    transfer.kind = dronecan::TransferKind::kServiceResponse;
    transfer.data_type_id = Response::kDataTypeId;
    transfer.data_type_signature = Response::kSignature;
    transfer.priority = request.priority;
    transfer.source_node_id = identity_.node_id;
    transfer.destination_node_id = request.source_node_id;
    transfer.transfer_id = request.transfer_id;
    transfer.payload = std::span<const std::uint8_t>(payload.data(), encoded.payload_bytes);
    transfer.format = format_;
    return send_frames(dronecan::make_frames(transfer, response_frames_), response_frames_);
  }

  // Classic CAN (the default) or CAN FD for everything this node sends (docs/canfd.md); every
  // node on the bus must agree. Receiving takes both.
  void set_frame_format(dronecan::FrameFormat format) { format_ = format; }
  [[nodiscard]] dronecan::FrameFormat frame_format() const { return format_; }

  [[nodiscard]] const NodeTxCounters& tx_counters() const { return tx_; }
  [[nodiscard]] const NodeIdentity& identity() const { return identity_; }

 private:
  template <std::size_t N>
  bool send_frames(const dronecan::TxResult& result, const std::array<hal::CanFrame, N>& frames) {
    if (!result.ok()) {
      ++tx_.encode_failures;
      return false;
    }
    bool all = true;
    for (std::size_t i = 0; i < result.frame_count; ++i) {
      if (can_.send(frames[i])) {
        ++tx_.frames;
      } else {
        ++tx_.dropped_frames;
        all = false;
      }
    }
    ++tx_.transfers;
    return all;
  }
  bool send_frames(const dronecan::TxResult& result) { return send_frames(result, frames_); }

  static constexpr std::size_t kMaxMessageFrames = kMaxFrames;
  // GetNodeInfo's answer, or the largest other response a node sends (GetSet with two strings).
  static constexpr std::size_t kMaxResponseFrames =
      dronecan::frame_count_for_payload(dronecan::GetNodeInfoResponse::kMaxPayloadBytes > kMaxOtherResponseBytes
                                            ? dronecan::GetNodeInfoResponse::kMaxPayloadBytes
                                            : kMaxOtherResponseBytes);

  Can& can_;
  NodeIdentity identity_;
  dronecan::TransferIdCounters<kTransferIdSlots> transfer_ids_{};
  std::array<hal::CanFrame, kMaxMessageFrames> frames_{};
  std::array<hal::CanFrame, kMaxResponseFrames> response_frames_{};
  dronecan::NodeStatus status_{};
  bool has_started_{false};
  std::uint64_t start_us_{0};
  std::uint64_t next_status_us_{0};
  NodeTxCounters tx_{};
  dronecan::FrameFormat format_{dronecan::FrameFormat::kClassic};
};

}  // namespace windhover::app
