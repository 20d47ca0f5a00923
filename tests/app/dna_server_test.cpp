// The dynamic node ID allocator's logic (firmware/app/dna_server.hpp, docs/dna.md): the three
// stages, the follow-up timeout, the DSDL's search for a free ID, known unique_ids, the IDs it
// keeps, a full table, and the requests it ignores.
#include "firmware/app/dna_server.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <optional>

namespace windhover::app {
namespace {

using Allocation = dronecan::DynamicNodeIdAllocation;

UniqueId uid(std::uint8_t seed) {
  UniqueId id{};
  for (std::size_t i = 0; i < id.size(); ++i) {
    id[i] = static_cast<std::uint8_t>(seed + 17U * i + 1U);
  }
  return id;
}

Allocation stage(const UniqueId& id, int n, std::uint8_t preferred) {
  Allocation m;
  m.node_id = preferred;
  m.first_part_of_unique_id = n == 1;
  const std::size_t offset = n == 1 ? 0 : (n == 2 ? 6 : 12);
  const std::size_t length = n == 3 ? 4 : 6;
  (void)m.unique_id.assign(std::span<const std::uint8_t>(id.data() + offset, length));
  return m;
}

// The three stages 100 ms apart from `t_us`; the last reply (the allocation), if any.
std::optional<Allocation> exchange(DnaServer& server, const UniqueId& id, std::uint8_t preferred, std::uint64_t t_us) {
  std::optional<Allocation> reply;
  for (int n = 1; n <= 3; ++n) {
    reply = server.on_allocation(0, stage(id, n, preferred), t_us + 100'000U * static_cast<std::uint64_t>(n - 1));
    if (!reply) {
      return reply;
    }
  }
  return reply;
}

TEST(DnaServer, ThreeStagesEchoTheBytesSoFarThenAllocateThePreferredId) {
  DnaServer server(10);
  const UniqueId id = uid(3);
  const auto r1 = server.on_allocation(0, stage(id, 1, 20), 1'000'000);
  ASSERT_TRUE(r1);
  EXPECT_EQ(r1->node_id, 0);
  EXPECT_FALSE(r1->first_part_of_unique_id);
  ASSERT_EQ(r1->unique_id.size(), 6U);
  EXPECT_TRUE(std::equal(r1->unique_id.begin(), r1->unique_id.end(), id.begin()));
  const auto r2 = server.on_allocation(0, stage(id, 2, 20), 1'300'000);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->node_id, 0);
  ASSERT_EQ(r2->unique_id.size(), 12U);
  EXPECT_TRUE(std::equal(r2->unique_id.begin(), r2->unique_id.end(), id.begin()));
  EXPECT_FALSE(server.table_changed());
  const auto r3 = server.on_allocation(0, stage(id, 3, 20), 1'790'000);
  ASSERT_TRUE(r3);
  EXPECT_EQ(r3->node_id, 20);
  ASSERT_EQ(r3->unique_id.size(), 16U);
  EXPECT_TRUE(std::equal(r3->unique_id.begin(), r3->unique_id.end(), id.begin()));
  EXPECT_EQ(server.table().size(), 1U);
  EXPECT_EQ(server.table().node_id_of(id), std::optional<std::uint8_t>(20));
  EXPECT_TRUE(server.table_changed());
  EXPECT_EQ(server.counters().requests, 3U);
  EXPECT_EQ(server.counters().allocations, 1U);
  EXPECT_EQ(server.exchange_bytes(), 0U);
}

TEST(DnaServer, AFollowUpLaterThan500MsRestartsTheExchange) {
  DnaServer server(10);
  const UniqueId id = uid(4);
  ASSERT_TRUE(server.on_allocation(0, stage(id, 1, 20), 1'000'000));
  // 500 ms is still in time (FOLLOWUP_TIMEOUT_MS: reset after "no follow-up in this amount of time").
  ASSERT_TRUE(server.on_allocation(0, stage(id, 2, 20), 1'500'000));
  // 500.001 ms after the second stage: the exchange is dropped, the third stage is not expected.
  EXPECT_FALSE(server.on_allocation(0, stage(id, 3, 20), 2'000'001));
  EXPECT_EQ(server.counters().stage_timeouts, 1U);
  EXPECT_EQ(server.counters().unexpected_stage, 1U);
  EXPECT_EQ(server.exchange_bytes(), 0U);
  EXPECT_EQ(server.table().size(), 0U);
  // The allocatee starts again at stage 1, and gets its ID.
  const auto r = exchange(server, id, 20, 2'700'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 20);
}

TEST(DnaServer, AFirstStageWhileAnExchangeRunsIsIgnoredUntilItTimesOut) {
  DnaServer server(10);
  const UniqueId a = uid(5);
  const UniqueId b = uid(6);
  ASSERT_TRUE(server.on_allocation(0, stage(a, 1, 20), 1'000'000));
  EXPECT_FALSE(server.on_allocation(0, stage(b, 1, 30), 1'200'000));  // another allocatee: not now
  EXPECT_EQ(server.counters().unexpected_stage, 1U);
  EXPECT_EQ(server.exchange_bytes(), 6U);
  // After the timeout B's first stage starts a new exchange (A's is dropped).
  const auto r = server.on_allocation(0, stage(b, 1, 30), 1'600'000);
  ASSERT_TRUE(r);
  EXPECT_TRUE(std::equal(r->unique_id.begin(), r->unique_id.end(), b.begin()));
}

TEST(DnaServer, FollowUpsWithoutAFirstStageAreIgnored) {
  DnaServer server(10);
  EXPECT_FALSE(server.on_allocation(0, stage(uid(7), 2, 20), 1'000'000));
  EXPECT_FALSE(server.on_allocation(0, stage(uid(7), 3, 20), 1'000'000));
  EXPECT_EQ(server.counters().unexpected_stage, 2U);
  EXPECT_EQ(server.counters().requests, 0U);
}

TEST(DnaServer, RequestsOfNoStageAreMalformedAndLeaveTheExchangeAsItWas) {
  DnaServer server(10);
  const UniqueId id = uid(8);
  ASSERT_TRUE(server.on_allocation(0, stage(id, 1, 20), 1'000'000));
  for (std::size_t n : {0U, 3U, 5U, 7U, 16U}) {
    for (bool first : {true, false}) {
      if ((n == 6 || n == 4) && !first) {
        continue;
      }
      Allocation m;
      m.first_part_of_unique_id = first;
      (void)m.unique_id.resize(n);
      EXPECT_FALSE(server.on_allocation(0, m, 1'100'000)) << n << " bytes, first " << first;
    }
  }
  Allocation four_first = stage(id, 3, 20);
  four_first.first_part_of_unique_id = true;
  EXPECT_FALSE(server.on_allocation(0, four_first, 1'100'000));
  EXPECT_EQ(server.counters().malformed, 11U);
  EXPECT_EQ(server.exchange_bytes(), 6U);
  // The exchange goes on.
  ASSERT_TRUE(server.on_allocation(0, stage(id, 2, 20), 1'200'000));
  const auto r = server.on_allocation(0, stage(id, 3, 20), 1'300'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 20);
}

TEST(DnaServer, AnAllZeroUniqueIdIsRefused) {
  DnaServer server(10);
  EXPECT_FALSE(exchange(server, UniqueId{}, 20, 1'000'000));
  EXPECT_EQ(server.counters().malformed, 1U);
  EXPECT_EQ(server.table().size(), 0U);
}

TEST(DnaServer, AllocationsFromNodesWithAnIdAreAnotherAllocatorsAndIgnored) {
  DnaServer server(10);
  EXPECT_FALSE(server.on_allocation(11, stage(uid(9), 1, 20), 1'000'000));
  EXPECT_EQ(server.counters().non_anonymous, 1U);
  EXPECT_EQ(server.exchange_bytes(), 0U);
}

TEST(DnaServer, PreferredIdTakenGivesTheNearestFreeUpwardThenDownward) {
  DnaServer server(10);
  server.on_node_status(20);  // in use on the bus
  server.on_node_status(21);
  auto r = exchange(server, uid(10), 20, 1'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 22);
  // The own ID is taken too: preferring 10 gives 11.
  r = exchange(server, uid(11), 10, 2'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 11);
  // Upward from 124: 124, 125 (126 and 127 are never given), then downward from 124.
  r = exchange(server, uid(12), 124, 3'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 124);
  r = exchange(server, uid(13), 124, 4'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 125);
  r = exchange(server, uid(14), 124, 5'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 123);
  // No preference: the highest free, downward from 125.
  r = exchange(server, uid(15), 0, 6'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 122);
  // A preference of 126 or 127 is searched as from 125.
  r = exchange(server, uid(16), 127, 7'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 121);
}

TEST(DnaServer, AKnownUniqueIdGetsItsIdAgainWhateverItPrefers) {
  DnaServer server(10);
  const UniqueId id = uid(20);
  auto r = exchange(server, id, 20, 1'000'000);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->node_id, 20);
  server.mark_saved();
  server.on_node_status(20);  // the node itself, running
  r = exchange(server, id, 40, 2'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 20);
  EXPECT_EQ(server.counters().known, 1U);
  EXPECT_EQ(server.counters().allocations, 1U);
  EXPECT_FALSE(server.table_changed());  // nothing new to save
  EXPECT_TRUE(server.last_grant().known);
  // Another unique_id preferring 20 does not get it.
  r = exchange(server, uid(21), 20, 3'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node_id, 21);
}

TEST(DnaServer, WhenEveryIdIsTakenNewNodesGetNoReplyAndKnownOnesStillDo) {
  auto server = std::make_unique<DnaServer>(10);
  const UniqueId first = uid(0);
  // 124 unique_ids fill 1..125 except the own 10.
  for (int i = 0; i < 124; ++i) {
    UniqueId id = uid(0);
    id[15] = static_cast<std::uint8_t>(i);
    id[14] = 0xA5;
    const auto r = exchange(*server, id, 1, 1'000'000U + 1'000'000U * static_cast<std::uint64_t>(i));
    ASSERT_TRUE(r) << i;
    EXPECT_NE(r->node_id, 10);
  }
  EXPECT_EQ(server->table().size(), 124U);
  EXPECT_FALSE(server->find_free_node_id(0));
  EXPECT_FALSE(exchange(*server, first, 20, 200'000'000));
  EXPECT_EQ(server->counters().no_free_id, 1U);
  UniqueId known = uid(0);
  known[15] = 77;
  known[14] = 0xA5;
  const auto r = exchange(*server, known, 1, 201'000'000);
  ASSERT_TRUE(r);
  EXPECT_EQ(server->table().node_id_of(known), std::optional<std::uint8_t>(r->node_id));
}

TEST(DnaServer, AFullTableOf125EntriesRefusesTheNext) {
  // A server with the ID 127 (outside the allocatable 1..125) can fill all 125 entries.
  auto server = std::make_unique<DnaServer>(127);
  for (int i = 0; i < 125; ++i) {
    UniqueId id = uid(1);
    id[15] = static_cast<std::uint8_t>(i);
    ASSERT_TRUE(exchange(*server, id, 0, 1'000'000U + 1'000'000U * static_cast<std::uint64_t>(i))) << i;
  }
  EXPECT_TRUE(server->table().full());
  EXPECT_FALSE(exchange(*server, uid(200), 0, 300'000'000));
  EXPECT_EQ(server->counters().no_free_id, 1U);
  EXPECT_EQ(server->counters().allocations, 125U);
}

}  // namespace
}  // namespace windhover::app
