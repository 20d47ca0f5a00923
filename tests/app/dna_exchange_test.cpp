// Dynamic node ID allocation end to end on memory CAN ports (docs/dna.md): the flight
// controller's node with its allocator (FcNode + DnaServer) and allocatees (DnaClientNode), every
// frame through the real codec and transfer layer. Also the allocatee's timing rules on their own
// and the malformed Allocation frames the node counts and drops.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "firmware/app/dna_client.hpp"
#include "firmware/app/dna_server.hpp"
#include "firmware/app/fc_node.hpp"
#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/memory/memory_hal.hpp"
#include "hal/memory/memory_param_storage.hpp"

namespace windhover::app {
namespace {

using Port = hal::memory::MemoryCanPort<>;
using Allocation = dronecan::DynamicNodeIdAllocation;
using Fc = FcNode<Port, DnaServer>;
using Client = DnaClientNode<Port>;

UniqueId uid(std::uint8_t seed) {
  UniqueId id{};
  for (std::size_t i = 0; i < id.size(); ++i) {
    id[i] = static_cast<std::uint8_t>(0xC0U + seed + 7U * i);
  }
  return id;
}

// A bus of memory ports: what one sent, the others receive, stamped with the time it crossed.
// `drop` may discard a frame (a lost frame on the wire).
class Bus {
 public:
  void attach(Port& p) { ports_.push_back(&p); }
  template <typename Drop>
  void carry(std::uint64_t t_us, Drop&& drop) {
    for (Port* from : ports_) {
      for (std::size_t i = 0; i < from->sent_count(); ++i) {
        hal::CanFrame f = from->sent(i);
        frames_.push_back(f);
        if (drop(*from, f)) {
          continue;
        }
        f.timestamp_us = t_us;
        for (Port* to : ports_) {
          if (to != from) {
            ASSERT_TRUE(to->inject(f));
          }
        }
      }
      from->clear_sent();
    }
  }
  void carry(std::uint64_t t_us) {
    carry(t_us, [](const Port&, const hal::CanFrame&) { return false; });
  }
  // Every port has taken what it was given (a service() takes up to 256 frames; far more than
  // these tests put on the bus in one millisecond): its queue can start again.
  void reset_queues() {
    for (Port* p : ports_) {
      p->clear_received();
    }
  }
  [[nodiscard]] const std::vector<hal::CanFrame>& frames() const { return frames_; }

 private:
  std::vector<Port*> ports_;
  std::vector<hal::CanFrame> frames_;
};

constexpr std::uint64_t kStartUs = 1'000'000;
constexpr std::uint64_t kStepUs = 1'000;  // 1 ms: the resolution of the timers' test

struct Rig {
  Port fc_port;
  Port client_port;
  Bus bus;
  DnaServer server{10};
  std::unique_ptr<Fc> fc;
  Rig() {
    fc = std::make_unique<Fc>(fc_port, FcNodeConfig{});
    fc->attach_allocator(server);
    bus.attach(fc_port);
    bus.attach(client_port);
  }
};

// Runs the nodes until every client has an ID or `limit_us` passed; returns the time it took.
template <typename Drop>
std::uint64_t run(Bus& bus, Fc& fc, std::vector<Client*> clients, std::uint64_t from_us, std::uint64_t limit_us,
                  Drop&& drop) {
  for (std::uint64_t t = from_us; t < from_us + limit_us; t += kStepUs) {
    fc.service(t);
    bool all = true;
    for (Client* c : clients) {
      all = c->service(t).has_value() && all;
    }
    bus.reset_queues();
    bus.carry(t, drop);
    if (all) {
      return t - from_us;
    }
  }
  return limit_us;
}
std::uint64_t run(Bus& bus, Fc& fc, std::vector<Client*> clients, std::uint64_t from_us, std::uint64_t limit_us) {
  return run(bus, fc, std::move(clients), from_us, limit_us, [](const Port&, const hal::CanFrame&) { return false; });
}

TEST(DnaExchange, AClientGetsItsPreferredIdThroughTheThreeStages) {
  Rig s;
  Client client(s.client_port, uid(1), 20, 12345);
  const std::uint64_t took_us = run(s.bus, *s.fc, {&client}, kStartUs, 5'000'000);
  ASSERT_EQ(client.client().node_id(), std::optional<std::uint8_t>(20));
  EXPECT_EQ(client.client().allocator_node_id(), 10);
  // Trequest (600..1000 ms) before the first stage, then two follow-ups of at most 400 ms each.
  EXPECT_GE(took_us, 600'000U);
  EXPECT_LE(took_us, 1'000'000U + 2U * 400'000U + 10'000U);
  EXPECT_EQ(client.client().counters().first_stage_requests, 1U);
  EXPECT_EQ(client.client().counters().followups, 2U);
  EXPECT_EQ(s.server.counters().requests, 3U);
  EXPECT_EQ(s.server.counters().allocations, 1U);
  EXPECT_EQ(s.server.table().node_id_of(uid(1)), std::optional<std::uint8_t>(20));
  EXPECT_TRUE(s.server.table_changed());
  // On the wire: the client's frames are anonymous single-frame Allocation transfers with one
  // discriminator, the allocator's replies 1, 3 and 3 frames from node 10.
  int anonymous = 0;
  int from_fc = 0;
  for (const hal::CanFrame& f : s.bus.frames()) {
    const std::optional<dronecan::CanId> id = dronecan::parse_can_id(f.id);
    ASSERT_TRUE(id);
    if (id->anonymous()) {
      ++anonymous;
      EXPECT_EQ(id->data_type_id, 1U);
      EXPECT_EQ(id->discriminator, client.client().discriminator());
      EXPECT_EQ(f.data[f.dlc - 1U] & 0xC0U, 0xC0U);  // start and end of transfer: one frame
      EXPECT_EQ(id->priority, kPriorityAllocationRequest);
    } else if (id->data_type_id == Allocation::kDataTypeId && id->kind == dronecan::TransferKind::kMessage) {
      ++from_fc;
      EXPECT_EQ(id->source_node_id, 10);
    }
  }
  EXPECT_EQ(anonymous, 3);
  EXPECT_EQ(from_fc, 1 + 3 + 3);  // 7 B; 13 B and 17 B, 3 frames each (CRC + payload over 7-byte pieces)
  EXPECT_EQ(s.fc->rx_counters().total_rejections(), 0U);
  EXPECT_EQ(client.rx_counters().count(dronecan::RxError::kBadCrc), 0U);
}

TEST(DnaExchange, TheSameUniqueIdGetsTheSameIdAfterTheClientAndTheServerRestart) {
  hal::memory::MemoryParamStorage<4096> storage;
  {
    Rig s;
    Client client(s.client_port, uid(2), 20, 1);
    run(s.bus, *s.fc, {&client}, kStartUs, 5'000'000);
    ASSERT_EQ(client.client().node_id(), std::optional<std::uint8_t>(20));
    // The client restarts (another seed: other intervals), preferring another ID this time.
    Port port2;
    Bus bus2;
    bus2.attach(s.fc_port);
    bus2.attach(port2);
    Client again(port2, uid(2), 40, 999);
    s.fc_port.clear_sent();
    run(bus2, *s.fc, {&again}, 7'000'000, 5'000'000);
    EXPECT_EQ(again.client().node_id(), std::optional<std::uint8_t>(20));
    EXPECT_EQ(s.server.counters().known, 1U);
    ASSERT_EQ(save_dna_table(s.server.table(), storage), hal::StorageResult::kOk);
  }
  // The server restarts on the stored table; node 20 is not on the bus, and another unique_id
  // preferring 20 does not get it: it belongs to uid(2).
  Rig s;
  DnaTable table;
  ASSERT_TRUE(load_dna_table(table, storage).applied());
  s.server.replace_table(table);
  Client other(s.client_port, uid(3), 20, 5);
  run(s.bus, *s.fc, {&other}, kStartUs, 5'000'000);
  EXPECT_EQ(other.client().node_id(), std::optional<std::uint8_t>(21));
  Port port2;
  Bus bus2;
  bus2.attach(s.fc_port);
  bus2.attach(port2);
  Client first(port2, uid(2), 20, 77);
  s.fc_port.clear_sent();
  run(bus2, *s.fc, {&first}, 7'000'000, 5'000'000);
  EXPECT_EQ(first.client().node_id(), std::optional<std::uint8_t>(20));
}

TEST(DnaExchange, AnIdInUseOnTheBusIsNotGivenAndTheNearestFreeIs) {
  Rig s;
  Port other_port;
  s.bus.attach(other_port);
  // Node 20 has a static ID and sends NodeStatus.
  dronecan::NodeStatus status;
  std::array<hal::CanFrame, 1> frames{};
  dronecan::TxHeader h;
  h.priority = kPriorityNodeStatus;
  h.source_node_id = 20;
  ASSERT_TRUE(dronecan::make_message_frames(status, h, frames).ok());
  ASSERT_TRUE(other_port.send(frames[0]));
  s.bus.carry(kStartUs);
  s.fc->service(kStartUs);
  Client client(s.client_port, uid(4), 20, 42);
  run(s.bus, *s.fc, {&client}, kStartUs + kStepUs, 5'000'000);
  EXPECT_EQ(client.client().node_id(), std::optional<std::uint8_t>(21));
}

TEST(DnaExchange, ALostFollowUpRestartsTheExchangeAfterTheStageTimeout) {
  Rig s;
  Client client(s.client_port, uid(5), 20, 2024);
  // The client's first follow-up (its second request) is lost.
  int requests = 0;
  auto drop = [&](const Port& from, const hal::CanFrame&) { return &from == &s.client_port && ++requests == 2; };
  const std::uint64_t took_us = run(s.bus, *s.fc, {&client}, kStartUs, 10'000'000, drop);
  ASSERT_EQ(client.client().node_id(), std::optional<std::uint8_t>(20));
  // The server dropped the half exchange when the next first stage came later than 500 ms.
  EXPECT_EQ(s.server.counters().stage_timeouts, 1U);
  EXPECT_EQ(client.client().counters().first_stage_requests, 2U);
  EXPECT_GT(took_us, 1'200'000U);  // two request periods at least
  EXPECT_LE(took_us, 2U * 1'000'000U + 2U * 400'000U + 10'000U);
}

TEST(DnaExchange, TwoClientsStartingTogetherGetTwoIds) {
  Rig s;
  Port port2;
  s.bus.attach(port2);
  Client a(s.client_port, uid(6), 20, 1111);
  Client b(port2, uid(7), 20, 2222);
  const std::uint64_t took_us = run(s.bus, *s.fc, {&a, &b}, kStartUs, 20'000'000);
  ASSERT_LT(took_us, 20'000'000U);
  ASSERT_TRUE(a.client().node_id());
  ASSERT_TRUE(b.client().node_id());
  EXPECT_NE(*a.client().node_id(), *b.client().node_id());
  EXPECT_EQ(s.server.table().size(), 2U);
  EXPECT_EQ(s.server.table().node_id_of(uid(6)), a.client().node_id());
  EXPECT_EQ(s.server.table().node_id_of(uid(7)), b.client().node_id());
}

TEST(DnaExchange, ANodeWithoutAnAllocatorTakesAllocationsSilently) {
  Port port;
  auto fc = std::make_unique<FcNode<Port>>(port, FcNodeConfig{});
  std::array<hal::CanFrame, 1> frame{};
  dronecan::TxTransfer t;
  std::array<std::uint8_t, 7> payload{20, 1, 2, 3, 4, 5, 6};
  t.data_type_id = 1;
  t.source_node_id = 0;
  t.discriminator = 0x1234;
  t.payload = payload;
  ASSERT_TRUE(dronecan::make_frames(t, frame).ok());
  ASSERT_TRUE(port.inject(frame[0]));
  fc->service(kStartUs);
  EXPECT_EQ(fc->rx_counters().delivered(), 1U);
  EXPECT_EQ(fc->rx_counters().total_rejections(), 0U);
  EXPECT_EQ(fc->counters().decode_failures, 0U);
  for (std::size_t i = 0; i < port.sent_count(); ++i) {
    EXPECT_NE(dronecan::parse_can_id(port.sent(i).id)->data_type_id, Allocation::kDataTypeId);
  }
}

// Malformed Allocation frames reaching the allocator's node: each is counted once, where it is
// refused (the transfer layer, or the allocator for a request of no stage), none is answered.
TEST(DnaExchange, MalformedAllocationFramesAreCountedAndDropped) {
  Rig s;
  const std::uint32_t anonymous_id = *dronecan::make_anonymous_can_id(24, 0x2AAA, 1);
  auto frame = [&](std::initializer_list<std::uint8_t> bytes) {
    hal::CanFrame f;
    f.id = anonymous_id;
    f.extended = true;
    f.dlc = static_cast<std::uint8_t>(bytes.size());
    std::copy(bytes.begin(), bytes.end(), f.data.begin());
    f.timestamp_us = kStartUs;
    return f;
  };
  // A start frame without its end: anonymous transfers are single-frame.
  ASSERT_TRUE(s.fc_port.inject(frame({20, 1, 2, 3, 4, 5, 6, 0x80})));
  // Only the tail byte: no payload (the type's minimum is 1 byte).
  ASSERT_TRUE(s.fc_port.inject(frame({0xC0})));
  // The toggle set in a single frame.
  ASSERT_TRUE(s.fc_port.inject(frame({20, 0x80, 1, 2, 3, 4, 5, 0xE0})));
  // Well-formed frames whose request has 3 id bytes: no stage.
  ASSERT_TRUE(s.fc_port.inject(frame({20, 1, 2, 3, 0xC1})));
  // A standard (11-bit) frame.
  hal::CanFrame standard = frame({20, 1, 2, 3, 4, 5, 6, 0xC2});
  standard.extended = false;
  standard.id = 0x100;
  ASSERT_TRUE(s.fc_port.inject(standard));
  s.fc->service(kStartUs);
  const dronecan::RxCounters& rx = s.fc->rx_counters();
  EXPECT_EQ(rx.count(dronecan::RxError::kMalformedFrame), 2U);  // the start without end, the standard frame
  EXPECT_EQ(rx.count(dronecan::RxError::kPayloadTooShort), 1U);
  EXPECT_EQ(rx.count(dronecan::RxError::kBadToggle), 1U);
  EXPECT_EQ(rx.delivered(), 1U);
  EXPECT_EQ(s.server.counters().malformed, 1U);
  EXPECT_EQ(s.server.counters().requests, 0U);
  for (std::size_t i = 0; i < s.fc_port.sent_count(); ++i) {
    EXPECT_NE(dronecan::parse_can_id(s.fc_port.sent(i).id)->data_type_id, Allocation::kDataTypeId);
  }
  // The allocator still serves a good exchange afterwards.
  Client client(s.client_port, uid(9), 20, 8);
  s.fc_port.clear_sent();
  run(s.bus, *s.fc, {&client}, kStartUs + kStepUs, 5'000'000);
  EXPECT_EQ(client.client().node_id(), std::optional<std::uint8_t>(20));
}

// ---- The allocatee's rules on their own (no bus).

TEST(DnaClient, RequestsComeEveryRandomPeriodBetween600And1000Ms) {
  DnaClient c(uid(10), 20, 77);
  c.start(0);
  std::vector<std::uint64_t> at;
  for (std::uint64_t t = 0; t <= 30'000'000 && at.size() < 30; t += 1'000) {
    if (const auto m = c.poll(t)) {
      EXPECT_TRUE(m->first_part_of_unique_id);
      EXPECT_EQ(m->node_id, 20);
      ASSERT_EQ(m->unique_id.size(), 6U);
      EXPECT_TRUE(std::equal(m->unique_id.begin(), m->unique_id.end(), uid(10).begin()));
      at.push_back(t);
    }
  }
  ASSERT_EQ(at.size(), 30U);
  std::uint64_t lo = ~0ULL;
  std::uint64_t hi = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const std::uint64_t gap = i == 0 ? at[0] : at[i] - at[i - 1];
    EXPECT_GE(gap, 600'000U);
    EXPECT_LE(gap, 1'001'000U);  // + one poll step
    lo = std::min(lo, gap);
    hi = std::max(hi, gap);
  }
  EXPECT_GT(hi - lo, 100'000U);  // random, not one fixed period
}

TEST(DnaClient, AMatchingReplyBringsTheNextStageWithin400MsAndAnyAllocationCancelsIt) {
  DnaClient c(uid(11), 20, 5);
  c.start(0);
  Allocation reply;
  (void)reply.unique_id.assign(std::span<const std::uint8_t>(uid(11).data(), 6));
  c.on_allocation(10, reply, 100'000);
  // Rule C: the request timer restarted at 100 ms.
  EXPECT_GE(c.request_due_us(), 700'000U);
  std::optional<Allocation> next;
  std::uint64_t t = 100'000;
  for (; t <= 600'000 && !next; t += 1'000) {
    next = c.poll(t);
  }
  ASSERT_TRUE(next);
  EXPECT_LE(t - 1'000 - 100'000, 400'000U);
  EXPECT_FALSE(next->first_part_of_unique_id);
  ASSERT_EQ(next->unique_id.size(), 6U);
  EXPECT_TRUE(std::equal(next->unique_id.begin(), next->unique_id.end(), uid(11).begin() + 6));
  // A 12-byte reply, then another node's request before the follow-up is due: cancelled.
  (void)reply.unique_id.assign(std::span<const std::uint8_t>(uid(11).data(), 12));
  c.on_allocation(10, reply, 700'000);
  Allocation foreign;
  foreign.first_part_of_unique_id = true;
  (void)foreign.unique_id.resize(6);
  c.on_allocation(0, foreign, 700'000);
  EXPECT_EQ(c.counters().followups_cancelled, 1U);
  for (std::uint64_t u = 700'000; u < 1'200'000; u += 1'000) {
    EXPECT_FALSE(c.poll(u)) << u;  // the next request is the first stage again, >= 600 ms later
  }
}

TEST(DnaClient, OnlyAWholeMatchWithANonZeroIdFromANodeIsTaken) {
  DnaClient c(uid(12), 20, 6);
  c.start(0);
  Allocation m;
  (void)m.unique_id.assign(std::span<const std::uint8_t>(uid(12).data(), 16));
  m.node_id = 33;
  c.on_allocation(0, m, 10);  // anonymous: never an allocator's
  EXPECT_FALSE(c.node_id());
  m.node_id = 0;
  c.on_allocation(10, m, 20);  // no ID in it
  EXPECT_FALSE(c.node_id());
  UniqueId other = uid(12);
  other[15] ^= 1U;
  Allocation o = m;
  (void)o.unique_id.assign(std::span<const std::uint8_t>(other.data(), 16));
  o.node_id = 33;
  c.on_allocation(10, o, 30);  // another node's
  EXPECT_FALSE(c.node_id());
  EXPECT_EQ(c.counters().replies_for_others, 1U);
  m.node_id = 33;
  c.on_allocation(10, m, 40);
  EXPECT_EQ(c.node_id(), std::optional<std::uint8_t>(33));
  EXPECT_EQ(c.allocator_node_id(), 10);
  EXPECT_FALSE(c.poll(10'000'000));  // done: nothing more to send
}

}  // namespace
}  // namespace windhover::app
