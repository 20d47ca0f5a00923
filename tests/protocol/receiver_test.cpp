// Receive side of the transfer layer: reassembly, every rejection kind and its counter, and
// recovery afterwards (rules in firmware/protocol/receiver.hpp; docs/dronecan.md "Receivers differ").
#include "firmware/protocol/receiver.hpp"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>

#include "receiver_helpers.hpp"

namespace windhover::dronecan {
namespace {

using test::Bytes;
using test::Delivered;
using test::feed;
using test::Frames;
using test::frames_of;
using test::kSecondUs;
using test::message_frames;
using test::Outcome;
using test::sample_esc_status;

using TestReceiver = Receiver<8, 512>;
static_assert(TestReceiver::holds(kStandardAcceptedTypes));
static_assert(!Receiver<4, 100>::holds(kStandardAcceptedTypes));  // GetNodeInfo needs 377 B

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

// Receives one good esc.Status from `source` with `transfer_id` at `start_us`: the recovery
// check that follows every rejection below.
template <typename Rx>
bool delivers_good_esc_status(Rx& receiver, std::uint8_t source, std::uint8_t transfer_id, std::uint64_t start_us) {
  const EscStatus status = sample_esc_status(2);
  const std::vector<Delivered> delivered = feed(receiver, message_frames(status, source, transfer_id), start_us);
  if (delivered.size() != 1U) {
    return false;
  }
  EscStatus decoded;
  return decode(delivered[0].payload, decoded) == CodecError::kNone && decoded == status;
}

std::uint32_t count(const TestReceiver& receiver, RxError error) { return receiver.counters().count(error); }

// ---------------------------------------------------------------- delivery

TEST(Receiver, DeliversSingleFrameTransferWithAllHeaderFields) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(four_commands(), 101, 5, 0, 7);
  ASSERT_EQ(frames.size(), 1U);
  const RxResult result = receiver.receive(frames[0], 123456);
  ASSERT_EQ(result.status, RxStatus::kDelivered);
  EXPECT_EQ(result.error, RxError::kNone);
  EXPECT_EQ(result.transfer.data_type_id, EscRawCommand::kDataTypeId);
  EXPECT_EQ(result.transfer.kind, TransferKind::kMessage);
  EXPECT_EQ(result.transfer.source_node_id, 101);
  EXPECT_EQ(result.transfer.destination_node_id, 0);
  EXPECT_EQ(result.transfer.priority, 7);
  EXPECT_EQ(result.transfer.transfer_id, 5);
  EXPECT_EQ(result.transfer.timestamp_us, 123456U);
  EXPECT_EQ(Bytes(result.transfer.payload.begin(), result.transfer.payload.end()),
            (Bytes{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF}));  // docs/dronecan.md example
  EXPECT_EQ(receiver.counters().delivered(), 1U);
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
}

TEST(Receiver, ReassemblesEscStatusFromThreeFramesStampedWithTheFirstFrame) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(1), 42, 9);
  ASSERT_EQ(frames.size(), 3U);
  std::vector<Outcome> outcomes;
  const auto delivered = feed(receiver, frames, 5000, 250, &outcomes);
  ASSERT_EQ(delivered.size(), 1U);
  EXPECT_EQ(outcomes[0].status, RxStatus::kInProgress);
  EXPECT_EQ(outcomes[1].status, RxStatus::kInProgress);
  EXPECT_EQ(outcomes[2].status, RxStatus::kDelivered);
  EXPECT_EQ(delivered[0].transfer.timestamp_us, 5000U);
  EXPECT_EQ(delivered[0].payload.size(), 14U);
  EscStatus decoded;
  ASSERT_EQ(decode(delivered[0].payload, decoded), CodecError::kNone);
  EXPECT_EQ(decoded, sample_esc_status(1));
  EXPECT_EQ(receiver.transfers_in_progress(), 0U);
}

TEST(Receiver, ReassemblesNineFrameGetNodeInfoResponse) {
  TestReceiver receiver(standard_config());
  GetNodeInfoResponse info;
  info.status.uptime_sec = 77;
  info.software_version.major = 1;
  info.hardware_version.unique_id[15] = 0x5A;
  ASSERT_TRUE(info.name.assign("org.windhover.fc01"));
  const Frames frames = message_frames(info, 101, 3, 10, 30);
  ASSERT_EQ(frames.size(), 9U);  // docs/dronecan.md
  const auto delivered = feed(receiver, frames);
  ASSERT_EQ(delivered.size(), 1U);
  EXPECT_EQ(delivered[0].transfer.kind, TransferKind::kServiceResponse);
  EXPECT_EQ(delivered[0].transfer.source_node_id, 101);
  EXPECT_EQ(delivered[0].transfer.destination_node_id, 10);
  EXPECT_EQ(delivered[0].transfer.priority, 30);
  GetNodeInfoResponse decoded;
  ASSERT_EQ(decode(delivered[0].payload, decoded), CodecError::kNone);
  EXPECT_EQ(decoded, info);
}

TEST(Receiver, DeliversEmptyGetNodeInfoRequest) {
  TestReceiver receiver(standard_config());
  const auto delivered = feed(receiver, message_frames(GetNodeInfoRequest{}, 10, 0, 101));
  ASSERT_EQ(delivered.size(), 1U);
  EXPECT_EQ(delivered[0].transfer.kind, TransferKind::kServiceRequest);
  EXPECT_TRUE(delivered[0].payload.empty());
}

// ---------------------------------------------------------------- each rejection kind

TEST(ReceiverRejects, BadCrcThenRecovers) {
  TestReceiver receiver(standard_config());
  Frames frames = message_frames(sample_esc_status(0), 42, 1);
  frames[1].data[3] ^= 0x10U;  // corrupt a payload byte in the middle frame
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, frames, 0, 100, &outcomes).empty());
  EXPECT_EQ(outcomes[2].error, RxError::kBadCrc);
  EXPECT_EQ(count(receiver, RxError::kBadCrc), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, SingleFrameWithToggleSet) {
  // The rule chosen here (pydronecan's; libcanard would deliver it): first frames have toggle 0.
  TestReceiver receiver(standard_config());
  Frames frames = message_frames(four_commands(), 101, 5);
  frames[0].data[frames[0].dlc - 1U] |= 0x20U;
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kBadToggle);
  EXPECT_EQ(count(receiver, RxError::kBadToggle), 1U);
  EXPECT_EQ(feed(receiver, message_frames(four_commands(), 101, 6), 100).size(), 1U);
}

TEST(ReceiverRejects, MultiFrameStartWithToggleSet) {
  TestReceiver receiver(standard_config());
  Frames frames = message_frames(sample_esc_status(0), 42, 1);
  frames[0].data[frames[0].dlc - 1U] |= 0x20U;
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kBadToggle);
  EXPECT_EQ(count(receiver, RxError::kBadToggle), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, DuplicatedContinuationFrameButTheTransferCompletes) {
  // A CAN frame received twice repeats its toggle bit: dropped, the transfer goes on.
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(3), 42, 1);
  const Frames with_duplicate{frames[0], frames[1], frames[1], frames[2]};
  std::vector<Outcome> outcomes;
  const auto delivered = feed(receiver, with_duplicate, 0, 100, &outcomes);
  EXPECT_EQ(outcomes[2].error, RxError::kBadToggle);
  EXPECT_EQ(count(receiver, RxError::kBadToggle), 1U);
  ASSERT_EQ(delivered.size(), 1U);
  EscStatus decoded;
  ASSERT_EQ(decode(delivered[0].payload, decoded), CodecError::kNone);
  EXPECT_EQ(decoded, sample_esc_status(3));
}

TEST(ReceiverRejects, ContinuationWithoutStartAsMissingFrame) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(0), 42, 1);
  EXPECT_EQ(receiver.receive(frames[1], 0).error, RxError::kMissingFrame);
  EXPECT_EQ(receiver.receive(frames[2], 100).error, RxError::kMissingFrame);
  EXPECT_EQ(count(receiver, RxError::kMissingFrame), 2U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, LostEndFrameIsCountedWhenTheNextTransferStarts) {
  TestReceiver receiver(standard_config());
  const Frames first = message_frames(sample_esc_status(0), 42, 1);
  EXPECT_TRUE(feed(receiver, Frames{first[0], first[1]}).empty());
  EXPECT_EQ(receiver.transfers_in_progress(), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));  // abandons the partial one
  EXPECT_EQ(count(receiver, RxError::kMissingFrame), 1U);
  EXPECT_EQ(receiver.transfers_in_progress(), 0U);
}

TEST(ReceiverRejects, SingleFrameTransferAlsoAbandonsAnUnfinishedOne) {
  TestReceiver receiver(standard_config());
  EscRawCommand eight;
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(eight.cmd.push_back(100));
  const Frames multi = message_frames(eight, 101, 1);
  ASSERT_EQ(multi.size(), 3U);  // docs/dronecan.md: 8 ESCs, 14 B, 3 frames
  EXPECT_TRUE(feed(receiver, Frames{multi[0]}).empty());
  EXPECT_EQ(feed(receiver, message_frames(four_commands(), 101, 2), 1000).size(), 1U);
  EXPECT_EQ(count(receiver, RxError::kMissingFrame), 1U);
  EXPECT_EQ(receiver.transfers_in_progress(), 0U);
}

TEST(ReceiverRejects, ContinuationWithWrongTransferIdButTheTransferCompletes) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(0), 42, 1);
  const Frames stray = message_frames(sample_esc_status(0), 42, 7);
  std::vector<Outcome> outcomes;
  const auto delivered = feed(receiver, Frames{frames[0], stray[1], frames[1], frames[2]}, 0, 100, &outcomes);
  EXPECT_EQ(outcomes[1].error, RxError::kWrongTransferId);
  EXPECT_EQ(count(receiver, RxError::kWrongTransferId), 1U);
  EXPECT_EQ(delivered.size(), 1U);
}

TEST(ReceiverRejects, RepeatedMultiFrameTransferWithinTheTimeout) {
  // libcanard's rule: a multi-frame start repeating the last transfer id within 2 s.
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(0), 42, 5);
  EXPECT_EQ(feed(receiver, frames, 0).size(), 1U);
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, frames, kSecondUs / 10U, 100, &outcomes).empty());
  EXPECT_EQ(outcomes[0].error, RxError::kDuplicateTransfer);
  EXPECT_EQ(outcomes[1].error, RxError::kMissingFrame);  // nothing in progress
  EXPECT_EQ(count(receiver, RxError::kDuplicateTransfer), 1U);
  // The next transfer id is fine, and after the timeout the same id is a new transfer again.
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 6, kSecondUs / 5U));
  EXPECT_EQ(feed(receiver, frames, 3U * kSecondUs).size(), 1U);
}

TEST(Receiver, DoesNotDeduplicateSingleFrameTransfers) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(four_commands(), 101, 5);
  EXPECT_EQ(feed(receiver, Frames{frames[0], frames[0]}).size(), 2U);
}

TEST(ReceiverRejects, SingleFramePayloadTooLong) {
  TestReceiver receiver(standard_config());
  const Frames frames = frames_of(TransferKind::kMessage, ArmingStatus::kDataTypeId, ArmingStatus::kSignature, 50, 0, 0,
                                  Bytes{0xFF, 0x00});
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kPayloadTooLong);
  EXPECT_EQ(count(receiver, RxError::kPayloadTooLong), 1U);
  ArmingStatus armed;
  armed.status = ArmingStatus::kStatusFullyArmed;
  EXPECT_EQ(feed(receiver, message_frames(armed, 50, 1), 100).size(), 1U);
}

TEST(ReceiverRejects, MultiFramePayloadTooLong) {
  TestReceiver receiver(standard_config());
  const Frames frames =
      frames_of(TransferKind::kMessage, EscStatus::kDataTypeId, EscStatus::kSignature, 42, 0, 1, Bytes(15, 0x11));
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, frames, 0, 100, &outcomes).empty());
  EXPECT_EQ(outcomes.back().error, RxError::kPayloadTooLong);
  EXPECT_EQ(count(receiver, RxError::kPayloadTooLong), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, SingleFramePayloadTooShort) {
  TestReceiver receiver(standard_config());
  const Frames frames =
      frames_of(TransferKind::kMessage, NodeStatus::kDataTypeId, NodeStatus::kSignature, 10, 0, 0, Bytes(6, 0));
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kPayloadTooShort);
  EXPECT_EQ(count(receiver, RxError::kPayloadTooShort), 1U);
  EXPECT_EQ(feed(receiver, message_frames(NodeStatus{}, 10, 1), 100).size(), 1U);
}

TEST(ReceiverRejects, MultiFramePayloadTooShort) {
  TestReceiver receiver(standard_config());
  const Frames frames =
      frames_of(TransferKind::kMessage, EscStatus::kDataTypeId, EscStatus::kSignature, 42, 0, 1, Bytes(13, 0x22));
  std::vector<Outcome> outcomes;
  EXPECT_TRUE(feed(receiver, frames, 0, 100, &outcomes).empty());
  EXPECT_EQ(outcomes.back().error, RxError::kPayloadTooShort);
  EXPECT_EQ(count(receiver, RxError::kPayloadTooShort), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, PartialTransferThatTimedOut) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(0), 42, 1);
  EXPECT_EQ(receiver.receive(frames[0], 0).status, RxStatus::kInProgress);
  // Exactly at the 2 s default the transfer is still alive; one microsecond later it is not.
  EXPECT_EQ(receiver.receive(frames[1], 2 * kSecondUs).status, RxStatus::kInProgress);
  EXPECT_EQ(receiver.receive(frames[2], 2 * kSecondUs + 1U).error, RxError::kTimedOut);
  EXPECT_EQ(count(receiver, RxError::kTimedOut), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 3 * kSecondUs));
}

TEST(ReceiverRejects, PartialTransferTimedOutByExpire) {
  ReceiverConfig config = standard_config();
  config.transfer_timeout_us = 500'000U;  // configurable
  TestReceiver receiver(config);
  const Frames frames = message_frames(sample_esc_status(0), 42, 1);
  EXPECT_EQ(receiver.receive(frames[0], 0).status, RxStatus::kInProgress);
  EXPECT_EQ(receiver.expire(500'000U), 0U);
  EXPECT_EQ(receiver.expire(500'001U), 1U);
  EXPECT_EQ(count(receiver, RxError::kTimedOut), 1U);
  EXPECT_EQ(receiver.transfers_in_progress(), 0U);
  EXPECT_EQ(receiver.receive(frames[1], 500'002U).error, RxError::kMissingFrame);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, kSecondUs));
}

TEST(ReceiverRejects, UnacceptedDataType) {
  TestReceiver receiver(standard_config());
  const Frames frames = frames_of(TransferKind::kMessage, 1234, 0, 10, 0, 0, Bytes{1, 2, 3});
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kUnacceptedType);
  // The kind is part of the type: a param.GetSet-numbered message is not param.GetSet. (Message 1
  // is accepted: dynamic_node_id.Allocation shares its number with the GetNodeInfo service.)
  const Frames message_eleven = frames_of(TransferKind::kMessage, 11, 0, 10, 0, 0, Bytes{0, 0});
  EXPECT_EQ(receiver.receive(message_eleven[0], 100).error, RxError::kUnacceptedType);
  EXPECT_EQ(count(receiver, RxError::kUnacceptedType), 2U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 2, 1000));
}

TEST(ReceiverRejects, MalformedFrames) {
  TestReceiver receiver(standard_config());
  const hal::CanFrame good = message_frames(four_commands(), 101, 5)[0];
  hal::CanFrame standard = good;
  standard.extended = false;
  hal::CanFrame empty = good;
  empty.dlc = 0;
  hal::CanFrame too_long = good;
  too_long.dlc = 9;
  hal::CanFrame wide_id = good;
  wide_id.id |= 1U << 29U;
  hal::CanFrame short_start = message_frames(sample_esc_status(0), 42, 1)[0];
  short_start.data[1] = short_start.data[short_start.dlc - 1U];  // tail byte right after 1 byte
  short_start.dlc = 2;
  hal::CanFrame anonymous_start = short_start;  // a start frame that is not also an end frame
  anonymous_start.id = *make_anonymous_can_id(0, 77, 1);
  hal::CanFrame service_from_zero = good;
  service_from_zero.id = 0x1E01E580U;
  const std::array cases{standard, empty, too_long, wide_id, short_start, anonymous_start, service_from_zero};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(receiver.receive(cases[i], 100U * i).error, RxError::kMalformedFrame) << i;
  }
  EXPECT_EQ(count(receiver, RxError::kMalformedFrame), cases.size());
  EXPECT_EQ(receiver.receive(good, 10'000).status, RxStatus::kDelivered);
}

TEST(ReceiverRejects, NewTransferWhenEverySessionIsBusy) {
  Receiver<2, 64> receiver(standard_config());
  const Frames a = message_frames(sample_esc_status(0), 1, 0);
  const Frames b = message_frames(sample_esc_status(1), 2, 0);
  const Frames c = message_frames(sample_esc_status(2), 3, 0);
  EXPECT_EQ(receiver.receive(a[0], 0).status, RxStatus::kInProgress);
  EXPECT_EQ(receiver.receive(b[0], 10).status, RxStatus::kInProgress);
  EXPECT_EQ(receiver.receive(c[0], 20).error, RxError::kNoFreeSession);
  EXPECT_EQ(receiver.counters().count(RxError::kNoFreeSession), 1U);
  // Single-frame transfers need no session.
  EXPECT_EQ(feed(receiver, message_frames(four_commands(), 3, 0), 30).size(), 1U);
  // Finishing a frees its slot for c.
  EXPECT_EQ(feed(receiver, Frames{a[1], a[2]}, 40).size(), 1U);
  EXPECT_EQ(feed(receiver, c, 100).size(), 1U);
  EXPECT_EQ(feed(receiver, Frames{b[1], b[2]}, 200).size(), 1U);
}

TEST(ReceiverRejects, SourcesOutsideTheAllowList) {
  ReceiverConfig config = standard_config();
  config.source_filter = NodeIdFilter::only({42});
  TestReceiver receiver(config);
  const Frames frames = message_frames(sample_esc_status(0), 43, 0);
  EXPECT_EQ(receiver.receive(frames[0], 0).error, RxError::kSourceNotAllowed);
  EXPECT_EQ(count(receiver, RxError::kSourceNotAllowed), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 0, 1000));
}

TEST(ReceiverRejects, ServiceTransfersForAnotherNode) {
  ReceiverConfig config = standard_config();
  config.local_node_id = 101;
  TestReceiver receiver(config);
  const Frames to_other = message_frames(GetNodeInfoRequest{}, 10, 0, 102);
  EXPECT_EQ(receiver.receive(to_other[0], 0).error, RxError::kNotForThisNode);
  EXPECT_EQ(count(receiver, RxError::kNotForThisNode), 1U);
  EXPECT_EQ(feed(receiver, message_frames(GetNodeInfoRequest{}, 10, 1, 101), 100).size(), 1U);
  EXPECT_TRUE(delivers_good_esc_status(receiver, 42, 0, 1000));  // messages are for everyone
}

// ---------------------------------------------------------------- sessions

TEST(Receiver, TransferIdWrapsFrom31To0) {
  TestReceiver receiver(standard_config());
  std::uint64_t now_us = 0;
  for (const std::uint8_t transfer_id : std::initializer_list<std::uint8_t>{29, 30, 31, 0, 1}) {
    const auto delivered = feed(receiver, message_frames(sample_esc_status(0), 42, transfer_id), now_us);
    ASSERT_EQ(delivered.size(), 1U) << int{transfer_id};
    EXPECT_EQ(delivered[0].transfer.transfer_id, transfer_id);
    now_us += 10'000U;
  }
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
}

TEST(Receiver, ReassemblesInterleavedTransfersFromTwoSources) {
  TestReceiver receiver(standard_config());
  const Frames a = message_frames(sample_esc_status(0), 20, 4);
  const Frames b = message_frames(sample_esc_status(1), 21, 4);
  const auto delivered = feed(receiver, Frames{a[0], b[0], a[1], b[1], b[2], a[2]});
  ASSERT_EQ(delivered.size(), 2U);
  EXPECT_EQ(delivered[0].transfer.source_node_id, 21);
  EXPECT_EQ(delivered[1].transfer.source_node_id, 20);
  EscStatus first;
  EscStatus second;
  ASSERT_EQ(decode(delivered[0].payload, first), CodecError::kNone);
  ASSERT_EQ(decode(delivered[1].payload, second), CodecError::kNone);
  EXPECT_EQ(first.esc_index, 1);
  EXPECT_EQ(second.esc_index, 0);
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
}

TEST(Receiver, KeysServiceSessionsByDestination) {
  TestReceiver receiver(standard_config());
  GetNodeInfoResponse info;
  ASSERT_TRUE(info.name.assign("org.windhover.node"));
  const Frames to_10 = message_frames(info, 101, 2, 10);
  const Frames to_11 = message_frames(info, 101, 2, 11);
  Frames interleaved;
  for (std::size_t i = 0; i < to_10.size(); ++i) {
    interleaved.push_back(to_10[i]);
    interleaved.push_back(to_11[i]);
  }
  const auto delivered = feed(receiver, interleaved);
  ASSERT_EQ(delivered.size(), 2U);
  EXPECT_EQ(delivered[0].transfer.destination_node_id, 10);
  EXPECT_EQ(delivered[1].transfer.destination_node_id, 11);
}

TEST(Receiver, DeliversAnonymousSingleFrameTransfers) {
  // dynamic_node_id.Allocation (DTID 1, docs/dronecan.md) sent anonymously: only dtid & 3 on the wire.
  static constexpr std::array<AcceptedType, 1> kAllocation{
      AcceptedType{1, TransferKind::kMessage, 0x0B2A812620A11D40ULL, 1, 18}};
  ReceiverConfig config;
  config.accepted_types = kAllocation;
  TestReceiver receiver(config);
  hal::CanFrame frame;
  frame.id = *make_anonymous_can_id(0, 0x2AAA, 1);
  frame.dlc = 8;
  frame.data = {0x01, 1, 2, 3, 4, 5, 6, 0xC0};  // node_id 0 / first part, 6 id bytes, tail
  const RxResult result = receiver.receive(frame, 0);
  ASSERT_EQ(result.status, RxStatus::kDelivered);
  EXPECT_TRUE(result.transfer.anonymous());
  EXPECT_EQ(result.transfer.data_type_id, 1);
  EXPECT_EQ(result.transfer.payload.size(), 7U);
}

TEST(Receiver, ResetsCounters) {
  TestReceiver receiver(standard_config());
  const Frames frames = message_frames(sample_esc_status(0), 42, 1);
  EXPECT_EQ(receiver.receive(frames[2], 0).error, RxError::kMissingFrame);
  EXPECT_EQ(receiver.counters().total_rejections(), 1U);
  receiver.reset_counters();
  EXPECT_EQ(receiver.counters().total_rejections(), 0U);
  EXPECT_EQ(receiver.counters().count(RxError::kNone), 0U);
}

TEST(RxErrorNames, AreDistinctAndCoverEveryKind) {
  std::set<std::string> names;
  for (const RxError error : kAllRxErrors) {
    names.insert(rx_error_name(error));
  }
  EXPECT_EQ(names.size(), kRxErrorKindCount);
  EXPECT_EQ(names.count("unknown"), 0U);
  EXPECT_EQ(names.count("none"), 0U);
}

}  // namespace
}  // namespace windhover::dronecan
