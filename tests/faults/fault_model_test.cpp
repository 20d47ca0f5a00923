// The fault model of windhover-faultbridge (tools/faultbridge/fault_model.hpp), without a bus:
// frames of real DroneCAN transfers go in, the model's output goes into the library's receiver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "tools/faultbridge/fault_model.hpp"

namespace {

using namespace windhover;
using namespace windhover::dronecan;
using windhover::tools::faultbridge::CorruptKind;
using windhover::tools::faultbridge::data_type_id_of;
using windhover::tools::faultbridge::Direction;
using windhover::tools::faultbridge::FaultModel;
using windhover::tools::faultbridge::FaultSpec;
using windhover::tools::faultbridge::Scheduled;
using windhover::tools::faultbridge::Selector;

constexpr std::uint64_t kPeriodUs = 2500;  // one plant step at 400 Hz

// The plant's traffic of `steps` steps: one VehicleState (7 frames) per step, from node 20.
std::vector<hal::CanFrame> state_frames(std::size_t steps) {
  std::vector<hal::CanFrame> all;
  for (std::size_t k = 0; k < steps; ++k) {
    VehicleState m;
    m.sequence = static_cast<std::uint32_t>(k);
    m.position_m = {0.1F * static_cast<float>(k % 7), 0.2F, 1.5F};
    m.flags = VehicleState::kFlagValid;
    std::array<hal::CanFrame, 7> frames{};
    const TxResult r = make_message_frames(m, TxHeader{8, 20, 0, static_cast<std::uint8_t>(k % 32)}, frames);
    EXPECT_TRUE(r.ok());
    all.insert(all.end(), frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(r.frame_count));
  }
  return all;
}

struct Outcome {
  std::vector<Scheduled> out;
  std::vector<std::uint64_t> arrival_us;  // per input frame
};

Outcome run(FaultModel& model, const std::vector<hal::CanFrame>& frames, Direction d = Direction::kBToA) {
  Outcome r;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::uint64_t t = (i / 7) * kPeriodUs + (i % 7) * 30;  // 7 frames 30 us apart each step
    r.arrival_us.push_back(t);
    model.on_frame(d, frames[i], t, r.out);
    model.on_time(d, t, r.out);
  }
  model.flush(d, frames.size() * kPeriodUs, r.out);
  return r;
}

struct Received {
  std::size_t delivered{0};
  RxCounters counters;
};

Received receive(const std::vector<Scheduled>& out) {
  static constexpr std::array kTypes{accepted_type_of<VehicleState>(), accepted_type_of<ArmingStatus>(),
                                     accepted_type_of<EscRawCommand>()};
  ReceiverConfig config;
  config.accepted_types = kTypes;
  config.local_node_id = 10;
  auto rx = std::make_unique<Receiver<8, 64>>(config);
  Received r;
  for (const Scheduled& s : out) {
    const RxResult result = rx->receive(s.frame, s.release_us);
    if (result.status != RxStatus::kDelivered) {
      continue;
    }
    ++r.delivered;
    // Whatever arrives is what was sent: never a spliced or altered state.
    if (result.transfer.data_type_id == VehicleState::kDataTypeId) {
      VehicleState m;
      EXPECT_EQ(decode(result.transfer.payload, m), CodecError::kNone);
      EXPECT_EQ(m.position_m[0], 0.1F * static_cast<float>(m.sequence % 7)) << m.sequence;
      EXPECT_EQ(result.transfer.transfer_id, m.sequence % 32);
    }
  }
  r.counters = rx->counters();
  return r;
}

TEST(FaultModel, WithoutFaultsForwardsEveryFrameInOrderAtOnce) {
  const std::vector<hal::CanFrame> frames = state_frames(100);
  FaultModel model(FaultSpec{}, Selector{}, 1);
  const Outcome r = run(model, frames);
  ASSERT_EQ(r.out.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(r.out[i].frame.id, frames[i].id);
    EXPECT_EQ(r.out[i].frame.data, frames[i].data);
    EXPECT_EQ(r.out[i].release_us, r.arrival_us[i]);
  }
  EXPECT_EQ(receive(r.out).delivered, 100U);
}

TEST(FaultModel, SameSeedAndTrafficGiveTheSameFaultsAnotherSeedOthers) {
  const std::vector<hal::CanFrame> frames = state_frames(300);
  FaultSpec spec;
  spec.loss = 0.05;
  spec.duplicate = 0.05;
  spec.reorder = 0.05;
  spec.corrupt = 0.05;
  spec.jitter_us = 500;
  FaultModel a(spec, Selector{}, 42);
  FaultModel b(spec, Selector{}, 42);
  FaultModel c(spec, Selector{}, 43);
  const Outcome ra = run(a, frames);
  const Outcome rb = run(b, frames);
  const Outcome rc = run(c, frames);
  ASSERT_EQ(ra.out.size(), rb.out.size());
  for (std::size_t i = 0; i < ra.out.size(); ++i) {
    EXPECT_EQ(ra.out[i].frame.id, rb.out[i].frame.id);
    EXPECT_EQ(ra.out[i].frame.data, rb.out[i].frame.data);
    EXPECT_EQ(ra.out[i].frame.dlc, rb.out[i].frame.dlc);
    EXPECT_EQ(ra.out[i].release_us, rb.out[i].release_us);
  }
  bool differs = ra.out.size() != rc.out.size();
  for (std::size_t i = 0; !differs && i < ra.out.size(); ++i) {
    differs = ra.out[i].frame.data != rc.out[i].frame.data || ra.out[i].release_us != rc.out[i].release_us;
  }
  EXPECT_TRUE(differs);
}

TEST(FaultModel, RandomFrameLossMatchesTheRateAndBreaksWholeTransfers) {
  const std::vector<hal::CanFrame> frames = state_frames(20000);  // 140000 frames
  FaultSpec spec;
  spec.loss = 0.05;
  FaultModel model(spec, Selector{}, 7);
  const Outcome r = run(model, frames);
  const double lost = static_cast<double>(model.counters(Direction::kBToA).lost) / static_cast<double>(frames.size());
  EXPECT_NEAR(lost, 0.05, 0.003);  // 5 standard deviations of a binomial(140000, 0.05)
  // A transfer survives only if its 7 frames do: 0.95^7 = 69.8 %.
  const Received got = receive(r.out);
  EXPECT_NEAR(static_cast<double>(got.delivered) / 20000.0, 0.698, 0.02);
  // A lost continuation: the next frame repeats the toggle the receiver saw last (dropped as a
  // duplicate), the one after is taken, and the transfer CRC catches the gap at the end frame.
  EXPECT_GT(got.counters.count(RxError::kBadToggle), 0U);
  EXPECT_GT(got.counters.count(RxError::kBadCrc), 0U);
}

TEST(FaultModel, PerTransferLossDropsWholeTransfersOnly) {
  const std::vector<hal::CanFrame> frames = state_frames(20000);
  FaultSpec spec;
  spec.loss = 0.10;
  spec.per_transfer = true;
  FaultModel model(spec, Selector{}, 7);
  const Outcome r = run(model, frames);
  const auto& c = model.counters(Direction::kBToA);
  EXPECT_NEAR(static_cast<double>(c.transfers_lost) / 20000.0, 0.10, 0.011);
  EXPECT_EQ(c.lost, c.transfers_lost * 7U);
  const Received got = receive(r.out);
  EXPECT_EQ(got.delivered, 20000U - c.transfers_lost);
  EXPECT_EQ(got.counters.total_rejections(), 0U);  // nothing half-delivered
}

TEST(FaultModel, BurstsDropRunsOfExactlyTheirLength) {
  const std::vector<hal::CanFrame> frames = state_frames(5000);
  FaultSpec spec;
  spec.burst_start = 0.002;
  spec.burst_length = 25;
  FaultModel model(spec, Selector{}, 3);
  const Outcome r = run(model, frames);
  const auto& c = model.counters(Direction::kBToA);
  ASSERT_GT(c.bursts, 20U);
  EXPECT_EQ(c.lost, c.lost_in_bursts);
  EXPECT_LE(c.lost, c.bursts * 25U);
  EXPECT_GE(c.lost, (c.bursts - 1U) * 25U);  // only the last one may be cut by the end of input
  EXPECT_EQ(r.out.size(), frames.size() - c.lost);
  // No two bursts touch: the longest run of lost frames is one burst.
  std::size_t run = 0;
  std::size_t longest = 0;
  std::size_t next = 0;
  for (const hal::CanFrame& f : frames) {
    const bool arrived = next < r.out.size() && r.out[next].frame.data == f.data && r.out[next].frame.id == f.id;
    next += arrived ? 1U : 0U;
    run = arrived ? 0U : run + 1U;
    longest = std::max(longest, run);
  }
  EXPECT_EQ(longest, 25U);
}

TEST(FaultModel, BurstsOfWholeTransfersNeverExceedTheirLengthEvenWhenEveryFrameMayStartOne) {
  const std::vector<hal::CanFrame> frames = state_frames(2000);
  FaultSpec spec;
  spec.burst_start = 1.0;  // a burst wherever one may start
  spec.burst_length = 3;
  spec.per_transfer = true;
  FaultModel model(spec, Selector{}, 3);
  const Outcome r = run(model, frames);
  const auto& c = model.counters(Direction::kBToA);
  EXPECT_EQ(c.transfers_lost, 1500U);  // 3 of every 4 transfers
  EXPECT_EQ(receive(r.out).delivered, 500U);
}

TEST(FaultModel, DelayAndJitterNeverReorderAndAddAtMostTheirSum) {
  const std::vector<hal::CanFrame> frames = state_frames(2000);
  FaultSpec spec;
  spec.delay_us = 3000;
  spec.jitter_us = 4000;  // more than the gap between frames: order must still hold
  FaultModel model(spec, Selector{}, 11);
  const Outcome r = run(model, frames);
  ASSERT_EQ(r.out.size(), frames.size());
  std::uint64_t previous = 0;
  std::uint64_t max_extra = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(r.out[i].frame.data, frames[i].data) << i;
    EXPECT_GE(r.out[i].release_us, previous);
    EXPECT_GE(r.out[i].release_us, r.arrival_us[i] + 3000U);
    max_extra = std::max(max_extra, r.out[i].release_us - r.arrival_us[i]);
    previous = r.out[i].release_us;
  }
  EXPECT_LE(max_extra, 7000U + 7U * 30U);  // delay + jitter, plus waiting behind a late predecessor
  EXPECT_EQ(receive(r.out).delivered, 2000U);
}

TEST(FaultModel, DuplicatesAndReorderingReachTheReceiverAsItsDocumentedRejections) {
  const std::vector<hal::CanFrame> frames = state_frames(3000);
  FaultSpec dup;
  dup.duplicate = 0.05;
  FaultModel d(dup, Selector{}, 5);
  const Outcome rd = run(d, frames);
  EXPECT_EQ(rd.out.size(), frames.size() + d.counters(Direction::kBToA).duplicated);
  const Received got_d = receive(rd.out);
  // A duplicated continuation is dropped as a repeated toggle and the transfer goes on; a
  // duplicated start restarts its transfer; a duplicated end finds nothing in progress.
  EXPECT_EQ(got_d.delivered, 3000U);
  EXPECT_GT(got_d.counters.count(RxError::kBadToggle), 0U);

  FaultSpec reorder;
  reorder.reorder = 0.02;
  FaultModel o(reorder, Selector{}, 5);
  const Outcome ro = run(o, frames);
  EXPECT_EQ(ro.out.size(), frames.size());
  const Received got_o = receive(ro.out);
  EXPECT_LT(got_o.delivered, 3000U);
  EXPECT_GT(got_o.counters.count(RxError::kBadToggle) + got_o.counters.count(RxError::kMissingFrame), 0U);
  // A frame held back behind the next one breaks its own transfer and at most the next.
  EXPECT_GE(got_o.delivered, 3000U - 2U * o.counters(Direction::kBToA).reordered);
}

struct KindCase {
  CorruptKind kind;
  RxError error;
};

class Corruption : public ::testing::TestWithParam<KindCase> {};

TEST_P(Corruption, EachKindIsCaughtByTheReceiverAsItsError) {
  const std::vector<hal::CanFrame> frames = state_frames(1000);
  FaultSpec spec;
  spec.corrupt = 0.01;
  spec.corrupt_kinds = {GetParam().kind};
  FaultModel model(spec, Selector{}, 9);
  const Outcome r = run(model, frames);
  const auto corrupted = model.counters(Direction::kBToA).corrupted[static_cast<std::size_t>(GetParam().kind)];
  ASSERT_GT(corrupted, 30U);
  const Received got = receive(r.out);
  EXPECT_GT(got.counters.count(GetParam().error), 0U) << rx_error_name(GetParam().error);
  // A transfer hit by one corrupted frame never arrives (no transfer is delivered wrong).
  EXPECT_LE(got.delivered, 1000U - corrupted / 2U);
  EXPECT_GE(got.delivered, 1000U - corrupted);
}

INSTANTIATE_TEST_SUITE_P(Kinds, Corruption,
                         ::testing::Values(KindCase{CorruptKind::kPayload, RxError::kBadCrc},
                                           KindCase{CorruptKind::kToggle, RxError::kBadToggle},
                                           KindCase{CorruptKind::kTruncate, RxError::kBadCrc},
                                           KindCase{CorruptKind::kTransferId, RxError::kWrongTransferId}),
                         [](const ::testing::TestParamInfo<KindCase>& param_info) {
                           return std::string(
                               tools::faultbridge::kCorruptKindNames[static_cast<std::size_t>(param_info.param.kind)]);
                         });

TEST(FaultModel, SelectorLimitsFaultsToTheChosenTypeDirectionAndWindow) {
  std::vector<hal::CanFrame> frames = state_frames(1000);
  // Interleave ArmingStatus frames from node 10 (one per step).
  std::vector<hal::CanFrame> mixed;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    mixed.push_back(frames[i]);
    if (i % 7 == 6) {
      std::array<hal::CanFrame, 1> f{};
      ArmingStatus a;
      a.status = ArmingStatus::kStatusFullyArmed;
      EXPECT_TRUE(make_message_frames(a, TxHeader{16, 10, 0, 0}, f).ok());
      mixed.push_back(f[0]);
    }
  }
  FaultSpec spec;
  spec.loss = 1.0;
  Selector only_state;
  only_state.data_type_ids = {VehicleState::kDataTypeId};
  only_state.a_to_b = false;
  only_state.start_us = 1'000'000;  // one second into the run: from step 400 on
  only_state.end_us = 1'500'000;
  FaultModel model(spec, only_state, 1);
  std::vector<Scheduled> out;
  std::size_t arming_in = 0;
  for (std::size_t i = 0; i < mixed.size(); ++i) {
    const std::uint64_t t = (i / 8) * kPeriodUs;
    arming_in += data_type_id_of(mixed[i].id) == ArmingStatus::kDataTypeId ? 1U : 0U;
    model.on_frame(Direction::kBToA, mixed[i], t, out);
  }
  const auto& c = model.counters(Direction::kBToA);
  EXPECT_EQ(c.lost, 200U * 7U);  // 0.5 s of 400 Hz state, 7 frames each: a silence window
  const auto arming_out = static_cast<std::size_t>(std::count_if(out.begin(), out.end(), [](const Scheduled& s) {
    return tools::faultbridge::data_type_id_of(s.frame.id) == ArmingStatus::kDataTypeId;
  }));
  EXPECT_EQ(arming_out, arming_in);
  // The other direction is untouched.
  FaultModel other(spec, only_state, 1);
  std::vector<Scheduled> out_ab;
  for (std::size_t i = 0; i < mixed.size(); ++i) {
    other.on_frame(Direction::kAToB, mixed[i], 1'200'000, out_ab);
  }
  EXPECT_EQ(out_ab.size(), mixed.size());
}

}  // namespace
