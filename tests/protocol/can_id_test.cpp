// CAN identifier composition and parsing (docs/dronecan.md "CAN ID"; UAVCAN v0 spec 4.2.1).
#include "firmware/protocol/can_id.hpp"

#include <gtest/gtest.h>

namespace windhover::dronecan {
namespace {

// Expected identifiers written out from the bit formulas of docs/dronecan.md:
//   message  7<<24 | 1034<<8 | 42                               = 0x07040A2A
//   request  30<<24 | 1<<16 | 1<<15 | 101<<8 | 1<<7 | 10         = 0x1E01E58A
//   response 30<<24 | 1<<16 | 0<<15 | 10<<8 | 1<<7 | 101         = 0x1E010AE5
//   anonymous 0<<24 | 0x1234<<10 | (1 & 3)<<8                    = 0x0048D100
TEST(CanId, ComposesMessageIdentifier) { EXPECT_EQ(make_message_can_id(7, 1034, 42), 0x07040A2AU); }

TEST(CanId, ComposesServiceIdentifiers) {
  EXPECT_EQ(make_service_can_id(30, 1, true, 101, 10), 0x1E01E58AU);
  EXPECT_EQ(make_service_can_id(30, 1, false, 10, 101), 0x1E010AE5U);
}

TEST(CanId, ComposesAnonymousIdentifierWithTwoDataTypeBits) {
  EXPECT_EQ(make_anonymous_can_id(0, 0x1234, 1), 0x0048D100U);
  EXPECT_EQ(make_anonymous_can_id(0, 0x1234, 5), 0x0048D100U);  // only dtid & 3 is sent
}

TEST(CanId, RejectsOutOfRangeFields) {
  EXPECT_FALSE(make_message_can_id(32, 1, 1));            // priority is 5 bits
  EXPECT_FALSE(make_message_can_id(0, 1, 0));             // 0 is anonymous, not a source
  EXPECT_FALSE(make_message_can_id(0, 1, 128));           // node ids are 7 bits
  EXPECT_FALSE(make_service_can_id(0, 256, true, 1, 2));  // service dtid is 8 bits
  EXPECT_FALSE(make_service_can_id(0, 1, true, 0, 2));    // no broadcast service
  EXPECT_FALSE(make_service_can_id(0, 1, true, 1, 0));
  EXPECT_FALSE(make_anonymous_can_id(0, 0x4000, 1));  // discriminator is 14 bits
}

TEST(CanId, ParsesMessage) {
  const auto id = parse_can_id(0x07040A2AU);
  ASSERT_TRUE(id);
  EXPECT_EQ(id->kind, TransferKind::kMessage);
  EXPECT_EQ(id->priority, 7);
  EXPECT_EQ(id->data_type_id, 1034);
  EXPECT_EQ(id->source_node_id, 42);
  EXPECT_EQ(id->destination_node_id, 0);
  EXPECT_FALSE(id->anonymous());
}

TEST(CanId, ParsesServiceRequestAndResponse) {
  const auto request = parse_can_id(0x1E01E58AU);
  ASSERT_TRUE(request);
  EXPECT_EQ(request->kind, TransferKind::kServiceRequest);
  EXPECT_EQ(request->priority, 30);
  EXPECT_EQ(request->data_type_id, 1);
  EXPECT_EQ(request->destination_node_id, 101);
  EXPECT_EQ(request->source_node_id, 10);
  const auto response = parse_can_id(0x1E010AE5U);
  ASSERT_TRUE(response);
  EXPECT_EQ(response->kind, TransferKind::kServiceResponse);
  EXPECT_EQ(response->destination_node_id, 10);
  EXPECT_EQ(response->source_node_id, 101);
}

TEST(CanId, ParsesAnonymousMessage) {
  const auto id = parse_can_id(0x0048D100U);
  ASSERT_TRUE(id);
  EXPECT_TRUE(id->anonymous());
  EXPECT_EQ(id->data_type_id, 1);
  EXPECT_EQ(id->discriminator, 0x1234);
}

TEST(CanId, RejectsIdentifiersAbove29BitsAndAnonymousServices) {
  EXPECT_FALSE(parse_can_id(0x20000000U));
  EXPECT_FALSE(parse_can_id(0x1E01E580U));  // service from node 0
  EXPECT_FALSE(parse_can_id(0x1E01808AU));  // service to node 0
}

TEST(CanId, ComposeThenParseIsIdentityForAllKinds) {
  for (const TransferKind kind :
       {TransferKind::kMessage, TransferKind::kServiceRequest, TransferKind::kServiceResponse}) {
    CanId id;
    id.kind = kind;
    id.priority = 31;
    id.data_type_id = kind == TransferKind::kMessage ? 0xFFFF : 0xFF;
    id.source_node_id = 127;
    id.destination_node_id = kind == TransferKind::kMessage ? 0 : 1;
    const auto raw = make_can_id(id);
    ASSERT_TRUE(raw);
    EXPECT_EQ(parse_can_id(*raw), id);
  }
}

}  // namespace
}  // namespace windhover::dronecan
