// Property test: random frame streams never crash the receiver, never deliver a multi-frame
// transfer whose payload does not match the CRC its start frame carried, never deliver more
// than the type allows, and account for every frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "firmware/protocol/crc.hpp"
#include "receiver_helpers.hpp"

namespace windhover::dronecan {
namespace {

using test::Bytes;
using test::Frames;
using test::frames_of;

using Key = std::tuple<TransferKind, std::uint16_t, std::uint8_t, std::uint8_t>;

struct StreamStats {
  std::size_t frames = 0;
  std::size_t delivered = 0;
  std::size_t delivered_multi_frame = 0;
  std::size_t rejected = 0;
};

// A stream mixing well-formed transfers of the accepted types (then damaged: bit flips,
// dropped, duplicated, reordered and foreign frames) with pure garbage frames.
class FrameStream {
 public:
  explicit FrameStream(std::uint32_t seed) : rng_(seed) {}

  Frames next_burst() {
    const auto& types = kStandardAcceptedTypes;
    Frames burst;
    if (uniform(0, 9) == 0) {
      for (int i = 0; i < 3; ++i) burst.push_back(garbage());
      return burst;
    }
    const AcceptedType& type = types[static_cast<std::size_t>(uniform(0, types.size() - 1U))];
    // Mostly valid lengths, sometimes one too long or too short.
    std::size_t length =
        static_cast<std::size_t>(uniform(type.min_payload_bytes, std::min<std::size_t>(type.max_payload_bytes, 120U)));
    if (uniform(0, 7) == 0) length += 1U;
    if (uniform(0, 7) == 0 && length > 0U) length -= 1U;
    Bytes payload(length);
    for (auto& byte : payload) byte = static_cast<std::uint8_t>(uniform(0, 255));
    const auto source = static_cast<std::uint8_t>(uniform(1, 6));
    const auto destination = static_cast<std::uint8_t>(type.kind == TransferKind::kMessage ? 0 : uniform(1, 3));
    const auto transfer_id = static_cast<std::uint8_t>(uniform(0, 31));
    burst = frames_of(type.kind, type.data_type_id, type.signature, source, destination, transfer_id, payload);
    damage(burst);
    return burst;
  }

 private:
  std::uint64_t uniform(std::uint64_t low, std::uint64_t high) {
    return std::uniform_int_distribution<std::uint64_t>(low, high)(rng_);
  }

  hal::CanFrame garbage() {
    hal::CanFrame frame;
    frame.extended = uniform(0, 15) != 0;
    frame.id = static_cast<std::uint32_t>(uniform(0, 0x3FFFFFFFU));
    if (uniform(0, 1) == 0) {  // a plausible id: accepted type from a known source
      const AcceptedType& type =
          kStandardAcceptedTypes[static_cast<std::size_t>(uniform(0, kStandardAcceptedTypes.size() - 1U))];
      CanId id;
      id.kind = type.kind;
      id.data_type_id = type.data_type_id;
      id.priority = static_cast<std::uint8_t>(uniform(0, 31));
      id.source_node_id = static_cast<std::uint8_t>(uniform(1, 6));
      id.destination_node_id = static_cast<std::uint8_t>(type.kind == TransferKind::kMessage ? 0 : uniform(1, 3));
      frame.id = *make_can_id(id);
    }
    frame.dlc = static_cast<std::uint8_t>(uniform(0, 9));  // 9 is out of range on purpose
    for (auto& byte : frame.data) byte = static_cast<std::uint8_t>(uniform(0, 255));
    return frame;
  }

  void damage(Frames& frames) {
    switch (uniform(0, 7)) {
      case 0: {  // flip one bit anywhere in one frame (payload, CRC or tail)
        hal::CanFrame& frame = frames[static_cast<std::size_t>(uniform(0, frames.size() - 1U))];
        if (frame.dlc > 0U) {
          frame.data[static_cast<std::size_t>(uniform(0, frame.dlc - 1U))] ^=
              static_cast<std::uint8_t>(1U << uniform(0, 7));
        }
        break;
      }
      case 1:  // drop a frame
        frames.erase(frames.begin() + static_cast<std::ptrdiff_t>(uniform(0, frames.size() - 1U)));
        break;
      case 2: {  // duplicate a frame
        const auto index = static_cast<std::ptrdiff_t>(uniform(0, frames.size() - 1U));
        frames.insert(frames.begin() + index, frames[static_cast<std::size_t>(index)]);
        break;
      }
      case 3:  // swap two frames
        if (frames.size() > 1U) {
          std::swap(frames[static_cast<std::size_t>(uniform(0, frames.size() - 1U))],
                    frames[static_cast<std::size_t>(uniform(0, frames.size() - 1U))]);
        }
        break;
      case 4:  // a garbage frame in the middle
        frames.insert(frames.begin() + static_cast<std::ptrdiff_t>(uniform(0, frames.size())), garbage());
        break;
      default:  // intact
        break;
    }
  }

  std::mt19937 rng_;
};

// Runs one stream; ASSERTs inside need a void function, hence the out parameter.
void run_stream(std::uint32_t seed, std::size_t burst_count, StreamStats& stats) {
  Receiver<4, 400> receiver([] {
    ReceiverConfig config;
    config.accepted_types = kStandardAcceptedTypes;
    return config;
  }());
  FrameStream stream(seed);
  std::mt19937 interleave(seed + 1U);
  std::map<Key, std::uint16_t> start_crc;  // CRC of the start frame the receiver accepted last
  std::uint64_t now_us = 0;
  // Two bursts in flight at once, interleaved frame by frame at random.
  Frames pending_a;
  Frames pending_b;
  std::size_t bursts = 0;
  while (bursts < burst_count || !pending_a.empty() || !pending_b.empty()) {
    if (pending_a.empty() && bursts < burst_count) {
      pending_a = stream.next_burst();
      ++bursts;
    }
    if (pending_b.empty() && bursts < burst_count) {
      pending_b = stream.next_burst();
      ++bursts;
    }
    Frames& source = (pending_b.empty() || (!pending_a.empty() && (interleave() & 1U) == 0U)) ? pending_a : pending_b;
    if (source.empty()) continue;
    const hal::CanFrame frame = source.front();
    source.erase(source.begin());
    now_us += 50U + interleave() % 20'000U;  // sometimes long gaps: timeouts happen too
    const RxResult result = receiver.receive(frame, now_us);
    ++stats.frames;
    const std::optional<CanId> id = parse_can_id(frame.id);
    const bool usable = frame.extended && frame.dlc >= 1U && frame.dlc <= 8U && id.has_value();
    const TailByte tail = usable ? TailByte::decode(frame.data[frame.dlc - 1U]) : TailByte{};
    const Key key = usable ? Key{id->kind, id->data_type_id, id->source_node_id, id->destination_node_id} : Key{};
    switch (result.status) {
      case RxStatus::kRejected:
        EXPECT_NE(result.error, RxError::kNone);
        ++stats.rejected;
        break;
      case RxStatus::kInProgress:
        EXPECT_TRUE(usable);
        if (tail.start_of_transfer) {
          start_crc[key] = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8U));
        }
        break;
      case RxStatus::kDelivered: {
        EXPECT_TRUE(usable);
        ++stats.delivered;
        const RxTransfer& transfer = result.transfer;
        const auto type = std::find_if(
            kStandardAcceptedTypes.begin(), kStandardAcceptedTypes.end(),
            [&](const AcceptedType& t) { return t.data_type_id == transfer.data_type_id && t.kind == transfer.kind; });
        ASSERT_NE(type, kStandardAcceptedTypes.end());
        EXPECT_GE(transfer.payload.size(), type->min_payload_bytes);
        EXPECT_LE(transfer.payload.size(), type->max_payload_bytes);
        if (!tail.start_of_transfer) {  // completed a multi-frame transfer
          ++stats.delivered_multi_frame;
          ASSERT_TRUE(start_crc.count(key) == 1U);
          EXPECT_EQ(transfer_crc(type->signature, transfer.payload), start_crc[key])
              << "delivered a transfer whose CRC does not match";
        } else {
          EXPECT_LE(transfer.payload.size(), kFramePayloadBytes);
        }
        break;
      }
    }
  }
  // Every frame gets exactly one verdict; abandoned partial transfers add counts on top.
  EXPECT_EQ(stats.delivered, receiver.counters().delivered());
  EXPECT_GE(receiver.counters().total_rejections(), stats.rejected);
}

TEST(ReceiverProperty, RandomStreamsNeverDeliverATransferWithAWrongCrc) {
  StreamStats total;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    StreamStats stats;
    run_stream(seed, 1500, stats);
    ASSERT_FALSE(HasFatalFailure()) << "seed " << seed;
    total.frames += stats.frames;
    total.delivered += stats.delivered;
    total.delivered_multi_frame += stats.delivered_multi_frame;
    total.rejected += stats.rejected;
  }
  RecordProperty("frames", static_cast<int>(total.frames));
  RecordProperty("delivered_multi_frame", static_cast<int>(total.delivered_multi_frame));
  RecordProperty("rejected", static_cast<int>(total.rejected));
  // The streams exercise both paths (otherwise the property above would be vacuous).
  EXPECT_GT(total.frames, 500'000U);
  EXPECT_GT(total.delivered_multi_frame, 20'000U);
  EXPECT_GT(total.rejected, 100'000U);
}

}  // namespace
}  // namespace windhover::dronecan
