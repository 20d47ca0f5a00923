// Shared helpers of the receiver tests: build frames with the library's own transmitter (its
// output is pinned byte-for-byte by transfer_tx_test.cpp) and feed them to a receiver.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "firmware/protocol/transfer.hpp"

namespace windhover::dronecan::test {

using Bytes = std::vector<std::uint8_t>;
using Frames = std::vector<hal::CanFrame>;

inline constexpr std::uint64_t kSecondUs = 1'000'000U;

/// Frames of an arbitrary payload (it need not be a valid message).
inline Frames frames_of(TransferKind kind, std::uint16_t data_type_id, std::uint64_t signature, std::uint8_t source,
                        std::uint8_t destination, std::uint8_t transfer_id, const Bytes& payload,
                        std::uint8_t priority = 16) {
  TxTransfer transfer;
  transfer.kind = kind;
  transfer.data_type_id = data_type_id;
  transfer.data_type_signature = signature;
  transfer.priority = priority;
  transfer.source_node_id = source;
  transfer.destination_node_id = destination;
  transfer.transfer_id = transfer_id;
  transfer.payload = std::span<const std::uint8_t>(payload.data(), payload.size());
  Frames frames(frame_count_for_payload(payload.size()));
  const TxResult result = make_frames(transfer, frames);
  EXPECT_TRUE(result.ok());
  frames.resize(result.frame_count);
  return frames;
}

/// Frames of a message from `source` (a service transfer when Message::kKind says so).
template <typename Message>
Frames message_frames(const Message& message, std::uint8_t source, std::uint8_t transfer_id,
                      std::uint8_t destination = 0, std::uint8_t priority = 16) {
  TxHeader header;
  header.priority = priority;
  header.source_node_id = source;
  header.destination_node_id = destination;
  header.transfer_id = transfer_id;
  Frames frames(max_frame_count_of<Message>());
  const TxResult result = make_message_frames(message, header, frames);
  EXPECT_TRUE(result.ok());
  frames.resize(result.frame_count);
  return frames;
}

/// A copy of a delivered transfer (the receiver's payload span is only valid until the next
/// receive()).
struct Delivered {
  RxTransfer transfer;
  Bytes payload;
};

/// Everything one receive() said.
struct Outcome {
  RxStatus status;
  RxError error;
};

/// Feeds frames `step_us` apart starting at `start_us`; returns the transfers delivered and,
/// through `outcomes` if given, what each frame did.
template <typename Rx>
std::vector<Delivered> feed(Rx& receiver, const Frames& frames, std::uint64_t start_us = 0, std::uint64_t step_us = 100,
                            std::vector<Outcome>* outcomes = nullptr) {
  std::vector<Delivered> delivered;
  std::uint64_t now_us = start_us;
  for (const hal::CanFrame& frame : frames) {
    const RxResult result = receiver.receive(frame, now_us);
    if (outcomes != nullptr) {
      outcomes->push_back({result.status, result.error});
    }
    if (result.status == RxStatus::kDelivered) {
      delivered.push_back({result.transfer, Bytes(result.transfer.payload.begin(), result.transfer.payload.end())});
    }
    now_us += step_us;
  }
  return delivered;
}

/// A typical esc.Status (14 bytes, 3 frames). Its floats are exact halves, so it compares equal
/// to its own decoded copy.
inline EscStatus sample_esc_status(std::uint8_t esc_index) {
  EscStatus status;
  status.error_count = 7;
  status.voltage = 16.75F;
  status.current = 3.5F;
  status.temperature = 313.25F;
  status.rpm = 4500;
  status.power_rating_pct = 42;
  status.esc_index = esc_index;
  return status;
}

}  // namespace windhover::dronecan::test
