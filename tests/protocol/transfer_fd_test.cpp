// DroneCAN over CAN FD (docs/canfd.md "Wire rules"): frame counts, byte-exact single- and
// multi-frame transfers with their padding before the tail byte and the CRC over it, tail array
// optimisation off, and the receiver's FD rules (hal/can_frame.hpp, firmware/protocol/receiver.hpp).
// The expected bytes were worked out by hand from the rules (the bit order of docs/dronecan.md,
// the CRC seed 0xD9A7 of its table), not by running this library.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "firmware/protocol/transfer.hpp"
#include "receiver_helpers.hpp"

namespace windhover::dronecan {
namespace {

using test::Bytes;
using test::Delivered;
using test::feed;
using test::Frames;
using test::Outcome;

using TestReceiver = Receiver<8, 512>;

Bytes data_of(const hal::CanFrame& frame) { return Bytes(frame.data.begin(), frame.data.begin() + frame.dlc); }

ReceiverConfig standard_config() {
  ReceiverConfig config;
  config.accepted_types = kStandardAcceptedTypes;
  return config;
}

EscRawCommand four_commands() {
  EscRawCommand command;
  for (const std::int16_t c : std::initializer_list<std::int16_t>{8191, -8192, 4096, -1}) {
    EXPECT_TRUE(command.cmd.push_back(c));
  }
  return command;
}

template <typename Message>
Frames fd_message_frames(const Message& message, std::uint8_t source, std::uint8_t transfer_id) {
  TxHeader header;
  header.priority = 7;
  header.source_node_id = source;
  header.transfer_id = transfer_id;
  Frames frames(max_frame_count_of<Message>());
  const TxResult result = make_message_frames(message, header, frames, FrameFormat::kFd);
  EXPECT_TRUE(result.ok());
  frames.resize(result.frame_count);
  return frames;
}

// 70 bytes of a GetNodeInfo response (any bytes: the transfer layer does not decode them).
Bytes seventy_bytes() {
  Bytes payload(70);
  for (std::size_t i = 0; i < payload.size(); ++i) {
    payload[i] = static_cast<std::uint8_t>(i * 7U + 3U);
  }
  return payload;
}

Frames fd_node_info_frames(const Bytes& payload) {
  TxTransfer transfer;
  transfer.kind = TransferKind::kServiceResponse;
  transfer.data_type_id = GetNodeInfoResponse::kDataTypeId;
  transfer.data_type_signature = GetNodeInfoResponse::kSignature;
  transfer.priority = 16;
  transfer.source_node_id = 10;
  transfer.destination_node_id = 20;
  transfer.transfer_id = 3;
  transfer.payload = payload;
  transfer.format = FrameFormat::kFd;
  Frames frames(frame_count_for_payload(payload.size(), FrameFormat::kFd));
  const TxResult result = make_frames(transfer, frames);
  EXPECT_TRUE(result.ok());
  frames.resize(result.frame_count);
  return frames;
}

TEST(FdLength, ValidLengthsAndPadding) {
  for (std::size_t length = 0; length <= 8; ++length) {
    EXPECT_TRUE(hal::is_valid_fd_length(length));
    EXPECT_EQ(hal::fd_length_for(length), length);
  }
  EXPECT_FALSE(hal::is_valid_fd_length(9));
  EXPECT_FALSE(hal::is_valid_fd_length(33));
  EXPECT_FALSE(hal::is_valid_fd_length(65));
  EXPECT_EQ(hal::fd_length_for(9), 12U);
  EXPECT_EQ(hal::fd_length_for(15), 16U);
  EXPECT_EQ(hal::fd_length_for(25), 32U);
  EXPECT_EQ(hal::fd_length_for(33), 48U);
  EXPECT_EQ(hal::fd_length_for(49), 64U);
  EXPECT_EQ(hal::fd_length_below(12), 8U);
  EXPECT_EQ(hal::fd_length_below(48), 32U);
  EXPECT_EQ(hal::fd_length_below(64), 48U);
}

TEST(FdFrameCount, SixtyThreeBytesPerFrame) {
  EXPECT_EQ(frame_count_for_payload(63, FrameFormat::kFd), 1U);
  EXPECT_EQ(frame_count_for_payload(64, FrameFormat::kFd), 2U);
  EXPECT_EQ(frame_count_for_payload(124, FrameFormat::kFd), 2U);  // CRC + 124 = 126 = two full frames
  EXPECT_EQ(frame_count_for_payload(125, FrameFormat::kFd), 3U);
  // The SIL's traffic: VehicleState (47 B) and esc.Status (14 B) become single frames.
  EXPECT_EQ(frame_count_for_payload(VehicleState::kMaxPayloadBytes, FrameFormat::kFd), 1U);
  EXPECT_EQ(frame_count_for_payload(VehicleState::kMaxPayloadBytes), 7U);
  EXPECT_EQ(frame_count_for_payload(EscStatus::kMaxPayloadBytes, FrameFormat::kFd), 1U);
  EXPECT_EQ(frame_count_for_payload(GetNodeInfoResponse::kMaxPayloadBytes, FrameFormat::kFd), 7U);
}

TEST(FdMakeFrames, SingleFramePadsBeforeTheTailByteWithoutTao) {
  // RawCommand [8191, -8192, 4096, -1] on FD keeps its 5-bit length prefix (4): 61 bits, 8 bytes;
  // with the tail byte 9, padded to 12 with three zeros in front of the tail byte.
  const Frames frames = fd_message_frames(four_commands(), 101, 5);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_TRUE(frames[0].fd);
  EXPECT_EQ(frames[0].id, 0x07040665U);
  EXPECT_EQ(data_of(frames[0]), (Bytes{0x27, 0xFB, 0xE0, 0x10, 0x00, 0x21, 0xFF, 0xF8, 0x00, 0x00, 0x00, 0xC5}));
}

TEST(FdMakeFrames, SingleFrameOfAValidLengthIsNotPadded) {
  VehicleState state;
  const Frames frames = fd_message_frames(state, 10, 0);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].dlc, 48U);  // 47 + tail: a valid FD length already
  EXPECT_EQ(frames[0].data[47], 0xC0);
}

TEST(FdMakeFrames, MultiFrameCrcCoversTheLastFramesPadding) {
  // CRC + 70 bytes = 72: 63 in a full first frame, 9 in the last, padded 10 -> 12. The CRC runs
  // from the seed 0xD9A7 over the 70 bytes and the two padding zeros: 0xA79D (without them it
  // would be 0x7730).
  const Bytes payload = seventy_bytes();
  const Frames frames = fd_node_info_frames(payload);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].id, 0x1001148AU);  // 16<<24 | 1<<16 | response | 20<<8 | service | 10
  Bytes first{0x9D, 0xA7};
  first.insert(first.end(), payload.begin(), payload.begin() + 61);
  first.push_back(0x83);  // start, toggle 0, transfer id 3
  EXPECT_TRUE(frames[0].fd);
  EXPECT_EQ(data_of(frames[0]), first);
  EXPECT_EQ(data_of(frames[1]), (Bytes{0xAE, 0xB5, 0xBC, 0xC3, 0xCA, 0xD1, 0xD8, 0xDF, 0xE6, 0x00, 0x00, 0x63}));
}

TEST(FdReceiver, DeliversSingleAndMultiFrameFdTransfers) {
  TestReceiver receiver(standard_config());
  const std::vector<Delivered> command = feed(receiver, fd_message_frames(four_commands(), 101, 5));
  ASSERT_EQ(command.size(), 1U);
  EXPECT_EQ(command[0].transfer.format, FrameFormat::kFd);
  EscRawCommand decoded;
  ASSERT_EQ(decode(command[0].payload, decoded, tail_arrays_for(command[0].transfer.format)), CodecError::kNone);
  EXPECT_EQ(decoded, four_commands());  // the padding after the 61 bits is ignored

  const Bytes payload = seventy_bytes();
  const std::vector<Delivered> info = feed(receiver, fd_node_info_frames(payload), 1000);
  ASSERT_EQ(info.size(), 1U);
  // The last frame's two padding zeros are below GetNodeInfo's maximum: delivered with the payload.
  Bytes padded = payload;
  padded.insert(padded.end(), 2U, std::uint8_t{0});
  EXPECT_EQ(info[0].payload, padded);
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
}

TEST(FdReceiver, StillDeliversClassicFrames) {
  TestReceiver receiver(standard_config());
  EXPECT_EQ(feed(receiver, test::message_frames(four_commands(), 101, 5)).size(), 1U);
  EXPECT_EQ(feed(receiver, test::message_frames(test::sample_esc_status(1), 20, 0)).size(), 1U);
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
}

TEST(FdReceiver, TrimsPaddingBeyondTheTypesMaximum) {
  // esc.Status (14 B) + tail = 15 -> 16: one padding byte beyond the type's 14.
  TestReceiver receiver(standard_config());
  const Frames frames = fd_message_frames(test::sample_esc_status(1), 20, 0);
  ASSERT_EQ(frames.size(), 1U);
  ASSERT_EQ(frames[0].dlc, 16U);
  const std::vector<Delivered> delivered = feed(receiver, frames);
  ASSERT_EQ(delivered.size(), 1U);
  EXPECT_EQ(delivered[0].payload.size(), 14U);
}

Outcome receive_one(TestReceiver& receiver, const hal::CanFrame& frame) {
  const RxResult result = receiver.receive(frame, 0);
  return {result.status, result.error};
}

TEST(FdReceiver, CountsAndDropsAnInvalidFdLength) {
  TestReceiver receiver(standard_config());
  hal::CanFrame frame = fd_message_frames(test::sample_esc_status(1), 20, 0)[0];
  frame.dlc = 15;  // not an FD length (a DLC maps 15 bytes nowhere)
  frame.data[14] = 0xC0;
  EXPECT_EQ(receive_one(receiver, frame).error, RxError::kMalformedFrame);
  frame.dlc = 65;
  EXPECT_EQ(receive_one(receiver, frame).error, RxError::kMalformedFrame);
  hal::CanFrame classic = frame;
  classic.fd = false;
  classic.dlc = 12;  // a classic frame carries at most 8
  EXPECT_EQ(receive_one(receiver, classic).error, RxError::kMalformedFrame);
  EXPECT_EQ(receiver.counters().count(RxError::kMalformedFrame), 3U);
  EXPECT_EQ(receiver.counters().delivered(), 0U);
}

TEST(FdReceiver, CountsAndDropsNonZeroPadding) {
  TestReceiver receiver(standard_config());
  hal::CanFrame frame = fd_message_frames(test::sample_esc_status(1), 20, 0)[0];
  frame.data[14] = 0x01;  // the padding byte between esc.Status's 14 bytes and the tail byte
  EXPECT_EQ(receive_one(receiver, frame).error, RxError::kBadPadding);
  EXPECT_EQ(receiver.counters().count(RxError::kBadPadding), 1U);
  frame.data[14] = 0x00;
  EXPECT_EQ(receive_one(receiver, frame).status, RxStatus::kDelivered);  // and it recovers
}

TEST(FdReceiver, CountsAndDropsAFrameLongerThanItsPaddingAllows) {
  // esc.Status in 32 bytes: padding reaches back at most to 24, which is more than 14 already.
  TestReceiver receiver(standard_config());
  hal::CanFrame frame = fd_message_frames(test::sample_esc_status(1), 20, 0)[0];
  frame.data[15] = 0;
  frame.data[31] = 0xC0;
  frame.dlc = 32;
  EXPECT_EQ(receive_one(receiver, frame).error, RxError::kPayloadTooLong);
}

TEST(FdReceiver, CountsAndDropsAShortNonFinalFrame) {
  // Only the last frame of an FD transfer is padded; a first frame of 48 bytes is malformed.
  TestReceiver receiver(standard_config());
  Frames frames = fd_node_info_frames(seventy_bytes());
  frames[0].data[47] = frames[0].data[63];
  frames[0].dlc = 48;
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, frames, 0, 100, &outcomes).empty());
  EXPECT_EQ(outcomes[0].error, RxError::kMalformedFrame);
  EXPECT_EQ(outcomes[1].error, RxError::kMissingFrame);
}

TEST(FdReceiver, CountsAndDropsAClassicFrameInAnFdTransfer) {
  TestReceiver receiver(standard_config());
  Frames frames = fd_node_info_frames(seventy_bytes());
  hal::CanFrame classic = frames[1];
  classic.fd = false;
  classic.data[7] = classic.data[11];
  classic.dlc = 8;
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, Frames{frames[0], classic}, 0, 100, &outcomes).empty());
  EXPECT_EQ(outcomes[1].error, RxError::kMalformedFrame);
  // The transfer goes on: its real last frame still completes it.
  EXPECT_EQ(feed(receiver, Frames{frames[1]}, 300).size(), 1U);
}

TEST(FdReceiver, CountsAndDropsABadCrcWhenPaddingIsLeftOut) {
  // A sender that leaves the padding out of the CRC (the classic rule) is caught at the end frame.
  TestReceiver receiver(standard_config());
  Frames frames = fd_node_info_frames(seventy_bytes());
  frames[0].data[0] = 0x30;  // 0x7730: the CRC without the two padding zeros
  frames[0].data[1] = 0x77;
  EXPECT_TRUE(feed(receiver, frames).empty());
  EXPECT_EQ(receiver.counters().count(RxError::kBadCrc), 1U);
}

}  // namespace
}  // namespace windhover::dronecan
