// Transmit side of the transfer layer (docs/dronecan.md "Tail byte", "Transfer CRC", frame counts).
#include "firmware/protocol/transfer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "firmware/protocol/crc.hpp"
#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"

namespace windhover::dronecan {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes data_of(const hal::CanFrame& frame) { return Bytes(frame.data.begin(), frame.data.begin() + frame.dlc); }

TEST(TailByte, PacksStartEndToggleAndTransferId) {
  EXPECT_EQ((TailByte{true, true, false, 5}.encode()), 0xC5);
  EXPECT_EQ((TailByte{false, false, true, 31}.encode()), 0x3F);
  EXPECT_EQ(TailByte::decode(0xA9), (TailByte{true, false, true, 9}));
}

TEST(TransferId, WrapsFrom31To0) {
  EXPECT_EQ(next_transfer_id(30), 31);
  EXPECT_EQ(next_transfer_id(31), 0);
}

TEST(FrameCount, MatchesFacts) {
  // docs/dronecan.md: <= 7 B -> 1 frame, else ceil((payload + 2) / 7).
  EXPECT_EQ(frame_count_for_payload(0), 1U);
  EXPECT_EQ(frame_count_for_payload(7), 1U);   // RawCommand, 4 ESCs
  EXPECT_EQ(frame_count_for_payload(9), 2U);   // RawCommand, 5 ESCs
  EXPECT_EQ(frame_count_for_payload(14), 3U);  // esc.Status; RawCommand, 8 ESCs
  EXPECT_EQ(frame_count_for_payload(29), 5U);  // ahrs.Solution without covariance
  EXPECT_EQ(frame_count_for_payload(47), 7U);  // ahrs.RawIMU
  EXPECT_EQ(frame_count_for_payload(50), 8U);  // gnss.Fix2
  EXPECT_EQ(frame_count_for_payload(59), 9U);  // GetNodeInfo response, 18-char name
  EXPECT_EQ(frame_count_for_payload(12), 2U);  // CRC + 12 = 14 = exactly two frames
}

TEST(MakeFrames, SingleFrameHasNoCrc) {
  const std::array<std::uint8_t, 7> payload{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF};
  TxTransfer transfer;
  transfer.data_type_id = EscRawCommand::kDataTypeId;
  transfer.data_type_signature = EscRawCommand::kSignature;
  transfer.priority = 7;
  transfer.source_node_id = 101;
  transfer.transfer_id = 5;
  transfer.payload = payload;
  std::array<hal::CanFrame, 1> frames{};
  const TxResult result = make_frames(transfer, frames);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.frame_count, 1U);
  EXPECT_EQ(frames[0].id, 0x07040665U);  // 7<<24 | 1030<<8 | 101
  EXPECT_TRUE(frames[0].extended);
  EXPECT_EQ(data_of(frames[0]), (Bytes{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF, 0xC5}));
}

TEST(MakeFrames, EscStatusGoesOutAsThreeFramesWithCrcFirst) {
  // Expected frames computed independently (python3): CRC = binascii.crc_hqx(signature LE +
  // payload, 0xFFFF) = 0xF569, stream = CRC LE + payload, 7-byte chunks + tail (tid 9):
  //   69 F5 01 02 03 04 33 | 89   start, toggle 0
  //   4C 00 3C E5 5C FE FF | 29   toggle 1
  //   EA 8C                | 49   end, toggle 0
  const std::array<std::uint8_t, 14> payload{0x01, 0x02, 0x03, 0x04, 0x33, 0x4C, 0x00,
                                             0x3C, 0xE5, 0x5C, 0xFE, 0xFF, 0xEA, 0x8C};
  TxTransfer transfer;
  transfer.data_type_id = EscStatus::kDataTypeId;
  transfer.data_type_signature = EscStatus::kSignature;
  transfer.priority = 16;
  transfer.source_node_id = 42;
  transfer.transfer_id = 9;
  transfer.payload = payload;
  std::array<hal::CanFrame, 3> frames{};
  const TxResult result = make_frames(transfer, frames);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.frame_count, 3U);
  for (const hal::CanFrame& frame : frames) {
    EXPECT_EQ(frame.id, 0x10040A2AU);  // 16<<24 | 1034<<8 | 42
  }
  EXPECT_EQ(data_of(frames[0]), (Bytes{0x69, 0xF5, 0x01, 0x02, 0x03, 0x04, 0x33, 0x89}));
  EXPECT_EQ(data_of(frames[1]), (Bytes{0x4C, 0x00, 0x3C, 0xE5, 0x5C, 0xFE, 0xFF, 0x29}));
  EXPECT_EQ(data_of(frames[2]), (Bytes{0xEA, 0x8C, 0x49}));
}

TEST(MakeFrames, NineFrameGetNodeInfoResponseTogglesAndEnds) {
  GetNodeInfoResponse info;
  ASSERT_TRUE(info.name.assign("org.windhover.fc01"));  // 18 chars -> 59 B (docs/dronecan.md)
  TxHeader header;
  header.priority = 30;
  header.source_node_id = 101;
  header.destination_node_id = 10;
  header.transfer_id = 31;
  std::array<hal::CanFrame, max_frame_count_of<GetNodeInfoResponse>()> frames{};
  const TxResult result = make_message_frames(info, header, frames);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.frame_count, 9U);
  for (std::size_t i = 0; i < result.frame_count; ++i) {
    const hal::CanFrame& frame = frames[i];
    EXPECT_EQ(frame.id, 0x1E010AE5U);  // response, dtid 1, to 10 from 101
    // 2 CRC + 59 payload = 61 bytes: 8 full frames of 7, then 5 bytes + tail.
    EXPECT_EQ(frame.dlc, i + 1U < result.frame_count ? 8U : 6U);
    const TailByte tail = TailByte::decode(frame.data[frame.dlc - 1U]);
    EXPECT_EQ(tail.start_of_transfer, i == 0U);
    EXPECT_EQ(tail.end_of_transfer, i == 8U);
    EXPECT_EQ(tail.toggle, i % 2U == 1U);
    EXPECT_EQ(tail.transfer_id, 31);
  }
  // CRC first, little-endian.
  const std::uint16_t crc = static_cast<std::uint16_t>(frames[0].data[0] | (frames[0].data[1] << 8));
  std::array<std::uint8_t, GetNodeInfoResponse::kMaxPayloadBytes> payload{};
  const EncodeResult encoded = encode(info, payload);
  ASSERT_EQ(encoded.payload_bytes, 59U);
  EXPECT_EQ(crc, transfer_crc(GetNodeInfoResponse::kSignature, std::span<const std::uint8_t>(payload.data(), 59U)));
}

TEST(MakeFrames, ReportsErrors) {
  const std::array<std::uint8_t, 8> eight{};
  std::array<hal::CanFrame, 1> one_frame{};
  TxTransfer transfer;
  transfer.source_node_id = 1;
  transfer.payload = eight;
  EXPECT_EQ(make_frames(transfer, one_frame).error, TxError::kOutputTooSmall);
  transfer.priority = 32;
  EXPECT_EQ(make_frames(transfer, one_frame).error, TxError::kInvalidCanId);
  transfer.priority = 0;
  transfer.transfer_id = 32;
  EXPECT_EQ(make_frames(transfer, one_frame).error, TxError::kInvalidTransferId);
  transfer.transfer_id = 0;
  transfer.source_node_id = 0;  // anonymous
  std::array<hal::CanFrame, 2> two_frames{};
  EXPECT_EQ(make_frames(transfer, two_frames).error, TxError::kAnonymousMultiFrame);
  transfer.kind = TransferKind::kServiceRequest;
  transfer.source_node_id = 1;
  transfer.destination_node_id = 0;
  EXPECT_EQ(make_frames(transfer, two_frames).error, TxError::kInvalidCanId);
}

TEST(MakeFrames, AnonymousSingleFrameUsesTheDiscriminator) {
  const std::array<std::uint8_t, 2> payload{0x00, 0x80};
  TxTransfer transfer;
  transfer.data_type_id = 1;
  transfer.discriminator = 0x1234;
  transfer.payload = payload;
  std::array<hal::CanFrame, 1> frames{};
  ASSERT_TRUE(make_frames(transfer, frames).ok());
  EXPECT_EQ(frames[0].id, 0x0048D100U);
}

TEST(TransferIdCounters, CountPerDataTypeKindAndDestination) {
  TransferIdCounters<3> counters;
  for (int i = 0; i < 32; ++i) {
    EXPECT_EQ(counters.take(1030, TransferKind::kMessage, 0), i);
  }
  EXPECT_EQ(counters.take(1030, TransferKind::kMessage, 0), 0);  // wrapped 31 -> 0
  EXPECT_EQ(counters.take(1, TransferKind::kServiceRequest, 10), 0);
  EXPECT_EQ(counters.take(1, TransferKind::kServiceRequest, 11), 0);
  EXPECT_EQ(counters.take(1, TransferKind::kServiceRequest, 10), 1);
  EXPECT_FALSE(counters.take(341, TransferKind::kMessage, 0));  // capacity 3 reached
  EXPECT_EQ(counters.size(), 3U);
}

}  // namespace
}  // namespace windhover::dronecan
