// Codecs of the operator-facing DroneCAN types: param.GetSet (with the param.Value and
// param.NumericValue unions), param.ExecuteOpcode, RestartNode, GetTransportStats,
// dronecan.sensors.rc.RCInput and dynamic_node_id.Allocation. Exact bit layouts for typical and
// edge values (every union tag, max-length names and strings, negative int48, 32 RC channels),
// tail-array rules, round trips and malformed payloads (truncated, bad union tag, arrays beyond
// their capacity).
//
// Layouts from the .uavcan files in firmware/protocol/dsdl/. The expected bytes were worked out by
// hand from the bit-order rule (fields back to back, each value cut into little-endian 8-bit pieces
// written MSB-first; see bit_codec.hpp); the RCInput and Allocation vectors were cross-checked with
// the independent python3 packer pack() of tests/protocol/data/make_example_candump.py.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "firmware/protocol/crc.hpp"
#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/transfer.hpp"
#include "tests/protocol/codec_helpers.hpp"

namespace windhover::dronecan {
namespace {

using test::Bytes;
using test::decoded;
using test::encoded;

Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Bytes ascii(const std::string& text) { return Bytes(text.begin(), text.end()); }

template <typename Message>
void expect_round_trip(const Message& message) {
  Message back;
  ASSERT_EQ(decoded(encoded(message), back), CodecError::kNone);
  EXPECT_EQ(back, message);
}

// ---------------------------------------------------------------- constants

TEST(OperatorMessageConstants, MatchFacts) {
  // kMaxPayloadBytes = ceil(docs/dronecan.md max bits / 8); kMinPayloadBytes = shortest valid encoding.
  // dsdl_signature_test.cpp recomputes both, and the signatures, from the .uavcan files.
  EXPECT_EQ(ParamGetSetRequest::kDataTypeId, 11);
  EXPECT_EQ(ParamGetSetRequest::kKind, TransferKind::kServiceRequest);
  EXPECT_EQ(ParamGetSetRequest::kMaxPayloadBytes, 224U);   // 1791 bits
  EXPECT_EQ(ParamGetSetRequest::kMinPayloadBytes, 2U);     // 16 bits
  EXPECT_EQ(ParamGetSetResponse::kMaxPayloadBytes, 371U);  // 2967 bits
  EXPECT_EQ(ParamGetSetResponse::kMinPayloadBytes, 4U);    // 32 bits
  EXPECT_EQ(ParamGetSetResponse::kSignature, 0xA7B622F939D1A4D5ULL);
  EXPECT_EQ(transfer_crc_seed(ParamGetSetRequest::kSignature), 0xFB10U);
  EXPECT_EQ(ParamExecuteOpcodeRequest::kDataTypeId, 10);
  EXPECT_EQ(ParamExecuteOpcodeRequest::kMaxPayloadBytes, 7U);   // 56 bits
  EXPECT_EQ(ParamExecuteOpcodeResponse::kMaxPayloadBytes, 7U);  // 49 bits
  EXPECT_EQ(transfer_crc_seed(ParamExecuteOpcodeRequest::kSignature), 0xD7D4U);
  EXPECT_EQ(RestartNodeRequest::kDataTypeId, 5);
  EXPECT_EQ(RestartNodeRequest::kMaxPayloadBytes, 5U);  // 40 bits
  EXPECT_EQ(RestartNodeResponse::kMaxPayloadBytes, 1U);
  EXPECT_EQ(RestartNodeRequest::kMagicNumber, 0xACCE551B1EULL);
  EXPECT_EQ(transfer_crc_seed(RestartNodeRequest::kSignature), 0x1F7FU);
  EXPECT_EQ(GetTransportStatsRequest::kDataTypeId, 4);
  EXPECT_EQ(GetTransportStatsRequest::kMaxPayloadBytes, 0U);
  EXPECT_EQ(GetTransportStatsResponse::kMaxPayloadBytes, 73U);  // 578 bits
  EXPECT_EQ(GetTransportStatsResponse::kMinPayloadBytes, 18U);  // 144 bits
  EXPECT_EQ(transfer_crc_seed(GetTransportStatsRequest::kSignature), 0x4D73U);
  EXPECT_EQ(RcInput::kDataTypeId, 1140);
  EXPECT_EQ(RcInput::kMaxPayloadBytes, 53U);  // 418 bits
  EXPECT_EQ(RcInput::kMinPayloadBytes, 4U);   // 28 bits
  EXPECT_EQ(transfer_crc_seed(RcInput::kSignature), 0x235DU);
  EXPECT_EQ(DynamicNodeIdAllocation::kDataTypeId, 1);
  EXPECT_EQ(DynamicNodeIdAllocation::kKind, TransferKind::kMessage);
  EXPECT_EQ(DynamicNodeIdAllocation::kMaxPayloadBytes, 18U);  // 141 bits
  EXPECT_EQ(DynamicNodeIdAllocation::kMinPayloadBytes, 1U);
  EXPECT_EQ(transfer_crc_seed(DynamicNodeIdAllocation::kSignature), 0xF258U);
  // The DSDL constants of Allocation.
  EXPECT_EQ(DynamicNodeIdAllocation::kMaxRequestPeriodMs, 1000U);
  EXPECT_EQ(DynamicNodeIdAllocation::kMinRequestPeriodMs, 600U);
  EXPECT_EQ(DynamicNodeIdAllocation::kMaxFollowupDelayMs, 400U);
  EXPECT_EQ(DynamicNodeIdAllocation::kMinFollowupDelayMs, 0U);
  EXPECT_EQ(DynamicNodeIdAllocation::kFollowupTimeoutMs, 500U);
  EXPECT_EQ(DynamicNodeIdAllocation::kMaxLengthOfUniqueIdInRequest, 6U);
  EXPECT_EQ(DynamicNodeIdAllocation::kAnyNodeId, 0U);
  EXPECT_GE(DynamicNodeIdAllocation::kMinRequestPeriodMs, DynamicNodeIdAllocation::kFollowupTimeoutMs);
  // The RCInput constants.
  EXPECT_EQ(RcInput::kStatusQualityValid, 1U);
  EXPECT_EQ(RcInput::kStatusFailsafe, 2U);
  EXPECT_EQ(RcInput::kStatusQualityType, 28U);
  EXPECT_EQ(RcInput::kQualityTypeTxPower, 16U);
}

TEST(OperatorMessageConstants, FrameCountsMatchFacts) {
  // docs/dronecan.md: GetSet by index 2 B, 1 frame; by a 12-character name 14 B, 3 frames; GetTransportStats
  // with one interface 36 B, 6 frames; RCInput with 8 channels 16 B, 3 frames; Allocation first
  // stage (6 id bytes) 7 B, one frame; ExecuteOpcode and RestartNode single frames.
  EXPECT_EQ(encoded(ParamGetSetRequest::get_by_index(3)).size(), 2U);
  const Bytes by_name = encoded(*ParamGetSetRequest::get_by_name("abcdefghijkl"));
  EXPECT_EQ(by_name.size(), 14U);
  EXPECT_EQ(frame_count_for_payload(by_name.size()), 3U);
  GetTransportStatsResponse stats;
  ASSERT_TRUE(stats.can_iface_stats.push_back(CanIfaceStats{}));
  EXPECT_EQ(encoded(stats).size(), 36U);
  EXPECT_EQ(frame_count_for_payload(36U), 6U);
  RcInput rc;
  ASSERT_TRUE(rc.rcin.resize(8));
  EXPECT_EQ(encoded(rc).size(), 16U);
  EXPECT_EQ(frame_count_for_payload(16U), 3U);
  DynamicNodeIdAllocation allocation;
  ASSERT_TRUE(allocation.unique_id.resize(DynamicNodeIdAllocation::kMaxLengthOfUniqueIdInRequest));
  EXPECT_EQ(encoded(allocation).size(), 7U);
  EXPECT_EQ(frame_count_for_payload(7U), 1U);
  EXPECT_EQ(frame_count_for_payload(encoded(ParamExecuteOpcodeRequest{}).size()), 1U);
  EXPECT_EQ(frame_count_for_payload(encoded(RestartNodeRequest::restart()).size()), 1U);
  // The largest of each, one byte under kMaxPayloadBytes where TAO drops a length prefix.
  EXPECT_EQ(max_frame_count_of<ParamGetSetResponse>(), 54U);
  EXPECT_EQ(max_frame_count_of<RcInput>(), 8U);
}

// ---------------------------------------------------------------- param.GetSet request

TEST(ParamGetSetRequestCodec, GetByIndexPacksThirteenBitsThenTheTag) {
  // uint13 index @0: its low 8 bits are byte 0, its top 5 bits the top of byte 1, then the 3-bit
  // tag of Value (0 = empty). No name: nothing follows (TAO).
  EXPECT_EQ(encoded(ParamGetSetRequest::get_by_index(5)), (Bytes{0x05, 0x00}));
  // 2748 = 0x0ABC: byte 0 = 0xBC, top 5 bits 01010, tag 010 (real) -> 0101'0010 = 0x52, then the
  // float32 0.5 (0x3F000000, little-endian).
  ParamGetSetRequest request = ParamGetSetRequest::get_by_index(0x0ABC);
  request.value = ParamValue::of_real(0.5F);
  EXPECT_EQ(encoded(request), (Bytes{0xBC, 0x52, 0x00, 0x00, 0x00, 0x3F}));
  // The largest index, 8191: 0xFF, then 11111'000.
  EXPECT_EQ(encoded(ParamGetSetRequest::get_by_index(ParamGetSetRequest::kMaxIndex)), (Bytes{0xFF, 0xF8}));
  // Saturated: 9000 does not fit 13 bits.
  EXPECT_EQ(encoded(ParamGetSetRequest::get_by_index(9000)), (Bytes{0xFF, 0xF8}));
}

TEST(ParamGetSetRequestCodec, GetByNameIsTheNameBytesAfterTwoZeroBytes) {
  // index 0, empty value (tag 0), name tail-optimised: no length prefix.
  const auto request = ParamGetSetRequest::get_by_name("rate_roll_p");
  ASSERT_TRUE(request.has_value());
  EXPECT_EQ(encoded(*request), concat(Bytes{0x00, 0x00}, ascii("rate_roll_p")));
  ParamGetSetRequest back;
  ASSERT_EQ(decoded(concat(Bytes{0x00, 0x00}, ascii("rate_roll_p")), back), CodecError::kNone);
  EXPECT_EQ(back.name.view(), "rate_roll_p");
  EXPECT_TRUE(back.value.is_empty());
}

TEST(ParamGetSetRequestCodec, SetByNameEncodesEachUnionTag) {
  const std::string name = "gain";
  // Byte 1 is 00000'ttt: index 0's top bits, then the tag.
  // tag 1 integer_value: int64 -2 = FE FF FF FF FF FF FF FF.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name(name, ParamValue::of_integer(-2))),
            concat(Bytes{0x00, 0x01, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}, ascii(name)));
  // tag 2 real_value: float32 -1.5 = 0xBFC00000.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name(name, ParamValue::of_real(-1.5F))),
            concat(Bytes{0x00, 0x02, 0x00, 0x00, 0xC0, 0xBF}, ascii(name)));
  // tag 3 boolean_value: uint8 1.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name(name, ParamValue::of_boolean(true))),
            concat(Bytes{0x00, 0x03, 0x01}, ascii(name)));
  // tag 4 string_value: 8-bit length prefix (not tail-optimised: Value is not the last field),
  // then the bytes, then the name.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name(name, *ParamValue::of_string("abc"))),
            concat(Bytes{0x00, 0x04, 0x03, 'a', 'b', 'c'}, ascii(name)));
  // An empty string is still a string: tag 4, length 0.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name(name, *ParamValue::of_string(""))),
            concat(Bytes{0x00, 0x04, 0x00}, ascii(name)));
  // int64 extremes.
  EXPECT_EQ(encoded(*ParamGetSetRequest::set_by_name("", ParamValue::of_integer(INT64_MIN))),
            (Bytes{0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80}));
}

TEST(ParamGetSetRequestCodec, EveryTagRoundTrips) {
  for (const ParamValue& value :
       {ParamValue::empty(), ParamValue::of_integer(INT64_MAX), ParamValue::of_integer(-123456789012LL),
        ParamValue::of_real(3.25F), ParamValue::of_boolean(false), ParamValue::of_boolean(true),
        *ParamValue::of_string("hello"), *ParamValue::of_string(std::string(128, 'z'))}) {
    SCOPED_TRACE(static_cast<int>(value.tag));
    expect_round_trip(*ParamGetSetRequest::set_by_name("some.param_name", value));
    ParamGetSetRequest by_index = ParamGetSetRequest::get_by_index(77);
    by_index.value = value;
    expect_round_trip(by_index);
  }
}

TEST(ParamGetSetRequestCodec, MaxLengthNameAndStringFillTheLargestPayload) {
  // 2 + 1 + 128 string bytes + 92 name bytes = 223 B (kMaxPayloadBytes 224 counts the 7-bit name
  // prefix TAO leaves out), 33 frames.
  const std::string name(ParamGetSetRequest::kMaxNameLength, 'n');
  const auto request = ParamGetSetRequest::set_by_name(name, *ParamValue::of_string(std::string(128, 's')));
  ASSERT_TRUE(request.has_value());
  const Bytes bytes = encoded(*request);
  ASSERT_EQ(bytes.size(), 223U);
  EXPECT_EQ(frame_count_for_payload(bytes.size()), 33U);
  EXPECT_EQ(bytes[1], 0x04);
  EXPECT_EQ(bytes[2], 128);
  EXPECT_EQ(bytes[3], 's');
  EXPECT_EQ(bytes[130], 's');
  EXPECT_EQ(bytes[131], 'n');
  EXPECT_EQ(bytes[222], 'n');
  expect_round_trip(*request);
}

TEST(ParamGetSetRequestCodec, RefusesNamesAndStringsBeyondTheirCapacity) {
  EXPECT_FALSE(ParamGetSetRequest::get_by_name(std::string(93, 'n')).has_value());
  EXPECT_FALSE(ParamGetSetRequest::set_by_name(std::string(93, 'n'), ParamValue::of_integer(1)).has_value());
  EXPECT_TRUE(ParamGetSetRequest::get_by_name(std::string(92, 'n')).has_value());
  EXPECT_FALSE(ParamValue::of_string(std::string(129, 's')).has_value());
  EXPECT_TRUE(ParamValue::of_string(std::string(128, 's')).has_value());
}

TEST(ParamGetSetRequestCodec, RejectsMalformedPayloadsAndLeavesOutputUntouched) {
  ParamGetSetRequest out = ParamGetSetRequest::get_by_index(42);
  const ParamGetSetRequest before = out;
  // Shorter than index + tag.
  EXPECT_EQ(decoded(Bytes{}, out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{0x05}, out), CodecError::kTruncated);
  // Tags 5, 6 and 7 name no field of Value.
  for (std::uint8_t tag = 5; tag <= 7; ++tag) {
    SCOPED_TRACE(tag);
    EXPECT_EQ(decoded(Bytes{0x00, tag, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}, out),
              CodecError::kInvalidUnionTag);
  }
  // An int64 cut short, a float32 cut short, a boolean missing.
  EXPECT_EQ(decoded(Bytes{0x00, 0x01, 0xFF, 0xFF, 0xFF, 0xFF}, out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{0x00, 0x02, 0x00, 0x00, 0x80}, out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{0x00, 0x03}, out), CodecError::kTruncated);
  // A string whose prefix promises more bytes than there are; the length byte itself missing.
  EXPECT_EQ(decoded(Bytes{0x00, 0x04, 10, 'a', 'b', 'c'}, out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{0x00, 0x04}, out), CodecError::kTruncated);
  // A string length prefix above 128 (the prefix is 8 bits, so 129..255 fit on the wire).
  Bytes long_string{0x00, 0x04, 129};
  long_string.resize(long_string.size() + 129U, 's');
  EXPECT_EQ(decoded(long_string, out), CodecError::kArrayTooLong);
  // 93 name bytes (a 95-byte payload: the receiver allows up to 224).
  EXPECT_EQ(decoded(concat(Bytes{0x00, 0x00}, Bytes(93, 'n')), out), CodecError::kArrayTooLong);
  EXPECT_EQ(out, before);  // all or nothing
  // 92 name bytes decode.
  EXPECT_EQ(decoded(concat(Bytes{0x00, 0x00}, Bytes(92, 'n')), out), CodecError::kNone);
  EXPECT_EQ(out.name.size(), 92U);
}

TEST(ParamGetSetRequestCodec, EncodeRefusesATagOutsideTheUnion) {
  ParamGetSetRequest request;
  request.value.tag = static_cast<ParamValue::Tag>(5);
  std::array<std::uint8_t, ParamGetSetRequest::kMaxPayloadBytes> buffer{};
  const EncodeResult result = encode(request, std::span<std::uint8_t>(buffer));
  EXPECT_EQ(result.error, CodecError::kInvalidUnionTag);
  EXPECT_EQ(result.payload_bytes, 0U);
  EXPECT_STREQ(codec_error_name(CodecError::kInvalidUnionTag), "invalid_union_tag");
}

// ---------------------------------------------------------------- param.GetSet response

ParamGetSetResponse sample_response() {
  ParamGetSetResponse r;
  r.value = ParamValue::of_real(0.5F);
  r.default_value = ParamValue::of_real(0.25F);
  r.max_value = ParamNumericValue::of_real(10.0F);
  r.min_value = ParamNumericValue::of_integer(0);
  (void)r.name.assign(std::string_view("rate_roll_p"));
  return r;
}

TEST(ParamGetSetResponseCodec, PadsEachUnionToAWholeByte) {
  // void5 + tag 010 = 0x02, float32 0.5 = 00 00 00 3F      (value)
  // void5 + tag 010 = 0x02, float32 0.25 = 00 00 80 3E     (default_value)
  // void6 + tag 10  = 0x02, float32 10.0 = 00 00 20 41     (max_value, NumericValue)
  // void6 + tag 01  = 0x01, int64 0 = 00 x 8               (min_value, NumericValue)
  // "rate_roll_p" (tail-optimised: no prefix)
  const Bytes expected = concat(Bytes{0x02, 0x00, 0x00, 0x00, 0x3F, 0x02, 0x00, 0x00, 0x80, 0x3E, 0x02, 0x00,
                                      0x00, 0x20, 0x41, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},
                                ascii("rate_roll_p"));
  EXPECT_EQ(encoded(sample_response()), expected);
  ParamGetSetResponse back;
  ASSERT_EQ(decoded(expected, back), CodecError::kNone);
  EXPECT_EQ(back, sample_response());
  EXPECT_TRUE(back.exists());
}

TEST(ParamGetSetResponseCodec, NoSuchParameterIsFourZeroBytes) {
  // Every union empty, no name: 5+3, 5+3, 6+2, 6+2 zero bits.
  const ParamGetSetResponse none;
  EXPECT_EQ(encoded(none), (Bytes{0x00, 0x00, 0x00, 0x00}));
  EXPECT_FALSE(none.exists());
  ParamGetSetResponse named_but_empty;
  (void)named_but_empty.name.assign(std::string_view("x"));
  EXPECT_FALSE(named_but_empty.exists());  // empty value: no such parameter either
}

TEST(ParamGetSetResponseCodec, EncodesEveryTagOfBothUnions) {
  ParamGetSetResponse r;
  r.value = ParamValue::of_integer(-1);
  r.default_value = ParamValue::of_boolean(true);
  r.max_value = ParamNumericValue::of_integer(INT64_MAX);
  EXPECT_EQ(encoded(r), (Bytes{0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // value int64 -1
                               0x03, 0x01,                                            // default bool
                               0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F,  // max int64
                               0x00}));                                               // min empty
  r.value = *ParamValue::of_string("on");
  r.default_value = ParamValue::empty();
  r.max_value = ParamNumericValue::empty();
  r.min_value = ParamNumericValue::of_real(-2.0F);  // 0xC0000000
  EXPECT_EQ(encoded(r), (Bytes{0x04, 0x02, 'o', 'n', 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0xC0}));
  expect_round_trip(r);
}

TEST(ParamGetSetResponseCodec, LargestResponseRoundTrips) {
  // Two 128-byte strings, two int64 bounds, a 92-byte name: 130 + 130 + 9 + 9 + 92 = 370 B,
  // 54 frames (kMaxPayloadBytes 371 counts the name prefix TAO leaves out).
  ParamGetSetResponse r;
  r.value = *ParamValue::of_string(std::string(128, 'v'));
  r.default_value = *ParamValue::of_string(std::string(128, 'd'));
  r.max_value = ParamNumericValue::of_integer(INT64_MAX);
  r.min_value = ParamNumericValue::of_integer(INT64_MIN);
  (void)r.name.assign(std::string(92, 'n'));
  const Bytes bytes = encoded(r);
  ASSERT_EQ(bytes.size(), 370U);
  EXPECT_EQ(frame_count_for_payload(bytes.size()), 54U);
  EXPECT_EQ(bytes[277], 0x80);  // the top byte of INT64_MIN ends the unions
  EXPECT_EQ(bytes[278], 'n');
  expect_round_trip(r);
}

TEST(ParamGetSetResponseCodec, IgnoresNonZeroPaddingBits) {
  // pydronecan ignores the void bits; so does the decoder (they are written as zeros).
  ParamGetSetResponse out;
  ASSERT_EQ(decoded(Bytes{0xF8 | 0x03, 0x01, 0xF8, 0xFC, 0xFC}, out), CodecError::kNone);
  EXPECT_EQ(out.value, ParamValue::of_boolean(true));
  EXPECT_TRUE(out.default_value.is_empty());
  EXPECT_TRUE(out.max_value.is_empty());
  EXPECT_TRUE(out.min_value.is_empty());
  EXPECT_EQ(encoded(out), (Bytes{0x03, 0x01, 0x00, 0x00, 0x00}));
}

TEST(ParamGetSetResponseCodec, RejectsMalformedPayloads) {
  ParamGetSetResponse out = sample_response();
  EXPECT_EQ(decoded(Bytes{0x00, 0x00, 0x00}, out), CodecError::kTruncated);
  // Value tag 7 in value, 5 in default_value; NumericValue tag 3 in max_value and in min_value.
  EXPECT_EQ(decoded(Bytes{0x07, 0x00, 0x00, 0x00}, out), CodecError::kInvalidUnionTag);
  EXPECT_EQ(decoded(Bytes{0x00, 0x05, 0x00, 0x00}, out), CodecError::kInvalidUnionTag);
  EXPECT_EQ(decoded(Bytes{0x00, 0x00, 0x03, 0x00}, out), CodecError::kInvalidUnionTag);
  EXPECT_EQ(decoded(Bytes{0x00, 0x00, 0x00, 0x03}, out), CodecError::kInvalidUnionTag);
  // A float32 max_value cut short.
  EXPECT_EQ(decoded(Bytes{0x00, 0x00, 0x02, 0x00, 0x00}, out), CodecError::kTruncated);
  // A string prefix above 128 in default_value.
  Bytes long_default{0x00, 0x04, 200};
  long_default.resize(long_default.size() + 200U, 'd');
  EXPECT_EQ(decoded(long_default, out), CodecError::kArrayTooLong);
  // 93 name bytes.
  EXPECT_EQ(decoded(concat(Bytes{0x00, 0x00, 0x00, 0x00}, Bytes(93, 'n')), out), CodecError::kArrayTooLong);
  EXPECT_EQ(out, sample_response());
}

// ---------------------------------------------------------------- param.ExecuteOpcode

TEST(ParamExecuteOpcodeCodec, RequestIsOpcodeThenInt48) {
  // uint8 opcode @0, int48 argument @8, little-endian.
  EXPECT_EQ(encoded(ParamExecuteOpcodeRequest{}), (Bytes{0x00, 0, 0, 0, 0, 0, 0}));  // SAVE, 0
  ParamExecuteOpcodeRequest erase;
  erase.opcode = ParamExecuteOpcodeRequest::kOpcodeErase;
  erase.argument = -2;  // int48 two's complement: FE FF FF FF FF FF
  EXPECT_EQ(encoded(erase), (Bytes{0x01, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  expect_round_trip(erase);
  // The int48 range: -2^47 = 00 00 00 00 00 80, 2^47 - 1 = FF FF FF FF FF 7F; beyond saturates.
  ParamExecuteOpcodeRequest edge;
  edge.argument = ParamExecuteOpcodeRequest::kMinArgument;
  EXPECT_EQ(encoded(edge), (Bytes{0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80}));
  expect_round_trip(edge);
  edge.argument = ParamExecuteOpcodeRequest::kMaxArgument;
  EXPECT_EQ(encoded(edge), (Bytes{0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F}));
  edge.argument = std::int64_t{1} << 50;
  EXPECT_EQ(encoded(edge), (Bytes{0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F}));
  edge.argument = -(std::int64_t{1} << 50);
  EXPECT_EQ(encoded(edge), (Bytes{0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80}));
  // An opcode the DSDL does not define yet still decodes (the server decides).
  ParamExecuteOpcodeRequest out;
  ASSERT_EQ(decoded(Bytes{0x07, 0x05, 0, 0, 0, 0, 0}, out), CodecError::kNone);
  EXPECT_EQ(out.opcode, 7);
  EXPECT_EQ(out.argument, 5);
}

TEST(ParamExecuteOpcodeCodec, ResponseIsInt48ThenOkInTheMsbOfByteSix) {
  // int48 argument @0, bool ok @48 (the MSB of byte 6), 7 zero padding bits.
  ParamExecuteOpcodeResponse ok;
  ok.ok = true;
  EXPECT_EQ(encoded(ok), (Bytes{0, 0, 0, 0, 0, 0, 0x80}));
  ParamExecuteOpcodeResponse failed;
  failed.argument = -1;
  EXPECT_EQ(encoded(failed), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00}));
  expect_round_trip(ok);
  expect_round_trip(failed);
  ParamExecuteOpcodeResponse out;
  ASSERT_EQ(decoded(Bytes{0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}, out), CodecError::kNone);  // padding ignored
  EXPECT_EQ(out.argument, -2);
  EXPECT_TRUE(out.ok);
}

TEST(ParamExecuteOpcodeCodec, RejectsTruncatedPayloads) {
  ParamExecuteOpcodeRequest request;
  request.opcode = 9;
  EXPECT_EQ(decoded(Bytes{0x01, 0, 0, 0, 0, 0}, request), CodecError::kTruncated);
  EXPECT_EQ(request.opcode, 9);
  ParamExecuteOpcodeResponse response;
  EXPECT_EQ(decoded(Bytes{0, 0, 0, 0, 0, 0}, response), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{}, response), CodecError::kTruncated);
}

// ---------------------------------------------------------------- RestartNode

TEST(RestartNodeCodec, MagicNumberIsFortyBitsLittleEndian) {
  EXPECT_EQ(encoded(RestartNodeRequest::restart()), (Bytes{0x1E, 0x1B, 0x55, 0xCE, 0xAC}));
  RestartNodeRequest out;
  ASSERT_EQ(decoded(Bytes{0x1E, 0x1B, 0x55, 0xCE, 0xAC}, out), CodecError::kNone);
  EXPECT_TRUE(out.magic_number_valid());
  // A wrong magic number decodes; the node must refuse it.
  ASSERT_EQ(decoded(Bytes{0x1E, 0x1B, 0x55, 0xCE, 0xAD}, out), CodecError::kNone);
  EXPECT_FALSE(out.magic_number_valid());
  EXPECT_FALSE(RestartNodeRequest{}.magic_number_valid());
  // uint40 saturates.
  RestartNodeRequest big;
  big.magic_number = std::uint64_t{1} << 41;
  EXPECT_EQ(encoded(big), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(decoded(Bytes{0x1E, 0x1B, 0x55, 0xCE}, out), CodecError::kTruncated);
}

TEST(RestartNodeCodec, ResponseIsOneBit) {
  RestartNodeResponse ok;
  ok.ok = true;
  EXPECT_EQ(encoded(ok), (Bytes{0x80}));
  EXPECT_EQ(encoded(RestartNodeResponse{}), (Bytes{0x00}));
  RestartNodeResponse out;
  ASSERT_EQ(decoded(Bytes{0xFF}, out), CodecError::kNone);
  EXPECT_TRUE(out.ok);
  EXPECT_EQ(decoded(Bytes{}, out), CodecError::kTruncated);
}

// ---------------------------------------------------------------- GetTransportStats

TEST(GetTransportStatsCodec, RequestIsEmpty) {
  EXPECT_TRUE(encoded(GetTransportStatsRequest{}).empty());
  GetTransportStatsRequest out;
  EXPECT_EQ(decoded(Bytes{}, out), CodecError::kNone);
}

TEST(GetTransportStatsCodec, ResponseWithOneInterface) {
  // Three uint48 counters, then one 18-byte CANIfaceStats (tail-optimised: no count).
  GetTransportStatsResponse r;
  r.transfers_tx = 0x010203040506ULL;
  r.transfers_rx = 7;
  r.transfer_errors = 0xFFFFFFFFFFFFULL;  // uint48 maximum
  ASSERT_TRUE(r.can_iface_stats.push_back(CanIfaceStats{100, 0x0A0B0C0D0E0FULL, 2}));
  const Bytes expected{0x06, 0x05, 0x04, 0x03, 0x02, 0x01, 0x07, 0x00, 0x00, 0x00, 0x00, 0x00,
                       0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x64, 0x00, 0x00, 0x00, 0x00, 0x00,
                       0x0F, 0x0E, 0x0D, 0x0C, 0x0B, 0x0A, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(encoded(r), expected);
  GetTransportStatsResponse back;
  ASSERT_EQ(decoded(expected, back), CodecError::kNone);
  EXPECT_EQ(back, r);
}

TEST(GetTransportStatsCodec, TailArrayCountComesFromThePayloadLength) {
  GetTransportStatsResponse r;
  for (std::size_t interfaces = 0; interfaces <= GetTransportStatsResponse::kMaxIfaceCount; ++interfaces) {
    SCOPED_TRACE(interfaces);
    ASSERT_TRUE(r.can_iface_stats.resize(interfaces));
    for (std::size_t i = 0; i < interfaces; ++i) {
      r.can_iface_stats[i] = CanIfaceStats{i + 1U, 2U * i, 3U};
    }
    EXPECT_EQ(encoded(r).size(), 18U + 18U * interfaces);
    expect_round_trip(r);
  }
  // Counters saturate at 2^48 - 1.
  GetTransportStatsResponse big;
  big.transfers_tx = std::uint64_t{1} << 50;
  GetTransportStatsResponse back;
  ASSERT_EQ(decoded(encoded(big), back), CodecError::kNone);
  EXPECT_EQ(back.transfers_tx, 0xFFFFFFFFFFFFULL);
}

TEST(GetTransportStatsCodec, RejectsMalformedPayloads) {
  GetTransportStatsResponse out;
  out.transfers_tx = 99;
  EXPECT_EQ(decoded(Bytes(17, 0), out), CodecError::kTruncated);
  // A partial interface element (18 + 10 bytes) is truncated, not padding (composite TAO rule).
  EXPECT_EQ(decoded(Bytes(28, 0), out), CodecError::kTruncated);
  // A fourth interface (18 + 4 x 18 bytes): beyond the capacity.
  EXPECT_EQ(decoded(Bytes(90, 0), out), CodecError::kArrayTooLong);
  EXPECT_EQ(out.transfers_tx, 99U);
  ASSERT_EQ(decoded(Bytes(72, 0), out), CodecError::kNone);
  EXPECT_EQ(out.can_iface_stats.size(), 3U);
}

// ---------------------------------------------------------------- rc.RCInput

TEST(RcInputCodec, OneChannelStraddlesTheIdNibble) {
  // uint16 status 3 (QUALITY_VALID | FAILSAFE) -> 03 00; uint8 quality 200 -> C8;
  // uint4 id 1 -> bits 24..27 = 0001; uint12 rcin[0] 1500 = 0x5DC @28: low piece 0xDC written
  // MSB-first over bits 28..35 (1101 | 1100), then the top 4 bits 0101 over 36..39:
  // byte 3 = 0001'1101 = 0x1D, byte 4 = 1100'0101 = 0xC5.
  RcInput m;
  m.status = RcInput::kStatusQualityValid | RcInput::kStatusFailsafe;
  m.quality = 200;
  m.id = 1;
  ASSERT_TRUE(m.rcin.push_back(1500));
  EXPECT_EQ(encoded(m), (Bytes{0x03, 0x00, 0xC8, 0x1D, 0xC5}));
  EXPECT_TRUE(m.failsafe());
  EXPECT_TRUE(m.quality_valid());
  EXPECT_EQ(m.quality_type(), RcInput::kQualityTypeRssi);
  // A second channel, 1000 = 0x3E8: low piece E8 = byte 5, top 0011 + 4 padding bits = 0x30.
  ASSERT_TRUE(m.rcin.push_back(1000));
  EXPECT_EQ(encoded(m), (Bytes{0x03, 0x00, 0xC8, 0x1D, 0xC5, 0xE8, 0x30}));
  expect_round_trip(m);
}

TEST(RcInputCodec, EightChannelsAreSixteenBytes) {
  // status 2 (FAILSAFE, quality type RSSI), quality 50, id 15, rcin 100..800: 28 + 96 = 124 bits,
  // 16 B, 3 frames (docs/dronecan.md). Bytes cross-checked with pack() of make_example_candump.py.
  RcInput m;
  m.status = RcInput::kStatusFailsafe;
  m.quality = 50;
  m.id = 15;
  for (std::uint16_t i = 1; i <= 8; ++i) {
    ASSERT_TRUE(m.rcin.push_back(static_cast<std::uint16_t>(i * 100U)));
  }
  EXPECT_EQ(encoded(m),
            (Bytes{0x02, 0x00, 0x32, 0xF6, 0x40, 0xC8, 0x02, 0xC1, 0x90, 0x1F, 0x41, 0x58, 0x2B, 0xC2, 0x20, 0x30}));
  EXPECT_TRUE(m.failsafe());
  EXPECT_FALSE(m.quality_valid());
  expect_round_trip(m);
}

TEST(RcInputCodec, ThirtyTwoChannelsAtTheMaximum) {
  // id 0, 32 x 4095: byte 3 = 0000'1111, then ones up to bit 411, then 4 padding zeros: 52 B.
  RcInput m;
  for (std::size_t i = 0; i < RcInput::kMaxChannels; ++i) {
    ASSERT_TRUE(m.rcin.push_back(RcInput::kMaxChannelValue));
  }
  Bytes expected{0x00, 0x00, 0x00, 0x0F};
  expected.resize(51U, 0xFF);
  expected.push_back(0xF0);
  EXPECT_EQ(encoded(m), expected);
  EXPECT_EQ(frame_count_for_payload(expected.size()), 8U);
  expect_round_trip(m);
}

TEST(RcInputCodec, SaturatesChannelsAndId) {
  RcInput m;
  m.id = 20;                            // uint4
  ASSERT_TRUE(m.rcin.push_back(5000));  // uint12
  RcInput back;
  ASSERT_EQ(decoded(encoded(m), back), CodecError::kNone);
  EXPECT_EQ(back.id, 15);
  EXPECT_EQ(back.rcin[0], 4095);
}

TEST(RcInputCodec, TailArrayLengthComesFromThePayloadLength) {
  // count = (payload bits - 28) / 12; fewer than 12 bits left over are padding.
  RcInput out;
  ASSERT_EQ(decoded(Bytes{0x00, 0x00, 0x00, 0x00}, out), CodecError::kNone);  // no channel
  EXPECT_TRUE(out.rcin.empty());
  ASSERT_EQ(decoded(Bytes{0x03, 0x00, 0xC8, 0x1D, 0xC5, 0x00}, out), CodecError::kNone);  // 20 bits: 1 channel
  ASSERT_EQ(out.rcin.size(), 1U);
  EXPECT_EQ(out.rcin[0], 1500);
  ASSERT_EQ(decoded(Bytes{0x03, 0x00, 0xC8, 0x1D, 0xC5, 0xE8, 0x30}, out), CodecError::kNone);  // 28 bits: 2
  EXPECT_EQ(out.rcin.size(), 2U);
}

TEST(RcInputCodec, RejectsMalformedPayloads) {
  RcInput out;
  out.quality = 77;
  EXPECT_EQ(decoded(Bytes{0x00, 0x00, 0x00}, out), CodecError::kTruncated);
  // 53 bytes (kMaxPayloadBytes) hold 396 bits of channels = 33: one beyond the capacity.
  EXPECT_EQ(decoded(Bytes(RcInput::kMaxPayloadBytes, 0xFF), out), CodecError::kArrayTooLong);
  EXPECT_EQ(out.quality, 77);
}

// ---------------------------------------------------------------- dynamic_node_id.Allocation

TEST(DynamicNodeIdAllocationCodec, FirstStageRequestFitsOneFrame) {
  // uint7 node_id in the top 7 bits of byte 0, bool first_part_of_unique_id in its LSB, then the
  // unique ID bytes (tail-optimised). node_id 0 (any), first part: 0000000'1 = 0x01.
  DynamicNodeIdAllocation request;
  request.first_part_of_unique_id = true;
  for (std::uint8_t b = 0xA0; b < 0xA6; ++b) {
    ASSERT_TRUE(request.unique_id.push_back(b));
  }
  EXPECT_EQ(encoded(request), (Bytes{0x01, 0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5}));
  expect_round_trip(request);
}

TEST(DynamicNodeIdAllocationCodec, AllocatorReplyWithTheFullUniqueId) {
  // node_id 125 = 1111101, not first part: 1111101'0 = 0xFA, then 16 bytes: 17 B, 3 frames.
  DynamicNodeIdAllocation reply;
  reply.node_id = 125;
  for (std::uint8_t b = 0; b < 16; ++b) {
    ASSERT_TRUE(reply.unique_id.push_back(static_cast<std::uint8_t>(0x10U + b)));
  }
  const Bytes bytes = encoded(reply);
  ASSERT_EQ(bytes.size(), 17U);
  EXPECT_EQ(bytes[0], 0xFA);
  EXPECT_EQ(bytes[1], 0x10);
  EXPECT_EQ(bytes[16], 0x1F);
  EXPECT_EQ(frame_count_for_payload(bytes.size()), 3U);
  expect_round_trip(reply);
  // node_id saturates at 127: 1111111'1 = 0xFF with the flag.
  DynamicNodeIdAllocation wide;
  wide.node_id = 200;
  wide.first_part_of_unique_id = true;
  EXPECT_EQ(encoded(wide), (Bytes{0xFF}));
}

TEST(DynamicNodeIdAllocationCodec, RejectsMalformedPayloads) {
  DynamicNodeIdAllocation out;
  out.node_id = 9;
  EXPECT_EQ(decoded(Bytes{}, out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes(18, 0x00), out), CodecError::kArrayTooLong);  // 17 unique ID bytes
  EXPECT_EQ(out.node_id, 9);
  ASSERT_EQ(decoded(Bytes(17, 0x00), out), CodecError::kNone);
  EXPECT_EQ(out.unique_id.size(), 16U);
}

}  // namespace
}  // namespace windhover::dronecan
