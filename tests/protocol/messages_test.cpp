// Message codecs: exact bit layouts, TAO, truncation, constants.
// Layouts from docs/dronecan.md "Fixed layouts" and the .uavcan files in firmware/protocol/dsdl/.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/transfer.hpp"
#include "tests/protocol/codec_helpers.hpp"

namespace windhover::dronecan {
namespace {

using test::Bytes;
using test::decoded;
using test::encoded;

// ---------------------------------------------------------------- constants

TEST(MessageConstants, MatchFacts) {
  // Payload bytes = ceil(docs/dronecan.md max bits / 8) (dronecan_dsdlc *_MAX_SIZE); minimum = shortest
  // valid encoding (for fixed-size types: ceil(bits / 8)). The signature test
  // (dsdl_signature_test.cpp) recomputes all of these from the DSDL text.
  EXPECT_EQ(NodeStatus::kDataTypeId, 341);
  EXPECT_EQ(NodeStatus::kMaxPayloadBytes, 7U);  // 56 bits
  EXPECT_EQ(GetNodeInfoRequest::kDataTypeId, 1);
  EXPECT_EQ(GetNodeInfoResponse::kMaxPayloadBytes, 377U);  // 3015 bits
  EXPECT_EQ(EscRawCommand::kDataTypeId, 1030);
  EXPECT_EQ(EscRawCommand::kMaxPayloadBytes, 36U);  // 285 bits
  EXPECT_EQ(EscStatus::kDataTypeId, 1034);
  EXPECT_EQ(EscStatus::kMaxPayloadBytes, 14U);  // 110 bits
  EXPECT_EQ(ArmingStatus::kDataTypeId, 1100);
  EXPECT_EQ(ArmingStatus::kMaxPayloadBytes, 1U);
  EXPECT_EQ(AhrsSolution::kDataTypeId, 1000);
  EXPECT_EQ(AhrsSolution::kMaxPayloadBytes, 84U);  // 668 bits
  EXPECT_EQ(EscStatus::kName, "uavcan.equipment.esc.Status");
  EXPECT_EQ(max_payload_bytes_of(kStandardAcceptedTypes), 377U);
}

// ---------------------------------------------------------------- NodeStatus

TEST(NodeStatusCodec, FieldsSitAtTheFactsOffsets) {
  // uint32 uptime_sec @0, uint2 health @32, uint3 mode @34, uint3 sub_mode @37, uint16 @40.
  // Each field alone, at its maximum, lights exactly its own bits of byte 4 (MSB first).
  NodeStatus health_only;
  health_only.health = 3;
  EXPECT_EQ(encoded(health_only), (Bytes{0, 0, 0, 0, 0b1100'0000, 0, 0}));
  NodeStatus mode_only;
  mode_only.mode = 7;
  EXPECT_EQ(encoded(mode_only), (Bytes{0, 0, 0, 0, 0b0011'1000, 0, 0}));
  NodeStatus sub_mode_only;
  sub_mode_only.sub_mode = 7;
  EXPECT_EQ(encoded(sub_mode_only), (Bytes{0, 0, 0, 0, 0b0000'0111, 0, 0}));
  NodeStatus all;
  all.uptime_sec = 0x12345678U;
  all.health = NodeStatus::kHealthWarning;  // 01
  all.mode = NodeStatus::kModeMaintenance;  // 010
  all.sub_mode = 3;                         // 011
  all.vendor_specific_status_code = 0xBEEF;
  EXPECT_EQ(encoded(all), (Bytes{0x78, 0x56, 0x34, 0x12, 0b01'010'011, 0xEF, 0xBE}));
}

TEST(NodeStatusCodec, DecodesWhatItEncodes) {
  NodeStatus status;
  status.uptime_sec = 86400;
  status.health = NodeStatus::kHealthCritical;
  status.mode = NodeStatus::kModeOffline;
  status.vendor_specific_status_code = 0x1234;
  NodeStatus back;
  ASSERT_EQ(decoded(encoded(status), back), CodecError::kNone);
  EXPECT_EQ(back, status);
}

TEST(NodeStatusCodec, SaturatesNarrowFields) {
  NodeStatus status;
  status.health = 9;  // uint2
  status.mode = 200;  // uint3
  NodeStatus back;
  ASSERT_EQ(decoded(encoded(status), back), CodecError::kNone);
  EXPECT_EQ(back.health, 3);
  EXPECT_EQ(back.mode, 7);
}

TEST(NodeStatusCodec, RejectsTruncatedPayloadAndLeavesOutputUntouched) {
  NodeStatus out;
  out.uptime_sec = 42;
  EXPECT_EQ(decoded(Bytes{1, 2, 3, 4, 5, 6}, out), CodecError::kTruncated);
  EXPECT_EQ(out.uptime_sec, 42U);  // all or nothing
}

TEST(NodeStatusCodec, IgnoresSurplusBytes) {
  NodeStatus out;
  EXPECT_EQ(decoded(Bytes{1, 0, 0, 0, 0, 0, 0, 0xAA}, out), CodecError::kNone);
  EXPECT_EQ(out.uptime_sec, 1U);
}

// ---------------------------------------------------------------- esc.RawCommand

TEST(EscRawCommandCodec, EncodesFactsExample) {
  // docs/dronecan.md: [8191, -8192, 4096, -1] -> FF 7C 02 00 04 3F FF.
  EscRawCommand command;
  for (const std::int16_t c : std::initializer_list<std::int16_t>{8191, -8192, 4096, -1}) {
    ASSERT_TRUE(command.cmd.push_back(c));
  }
  EXPECT_EQ(encoded(command), (Bytes{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF}));
}

TEST(EscRawCommandCodec, TailArrayLengthComesFromThePayloadLength) {
  // docs/dronecan.md: count = payload_bits // 14; 4 ESCs 7 B, 5 ESCs 9 B, 8 ESCs 14 B.
  EscRawCommand four;
  ASSERT_EQ(decoded(Bytes{0xFF, 0x7C, 0x02, 0x00, 0x04, 0x3F, 0xFF}, four), CodecError::kNone);
  ASSERT_EQ(four.cmd.size(), 4U);
  EXPECT_EQ(four.cmd[0], 8191);
  EXPECT_EQ(four.cmd[1], -8192);
  EXPECT_EQ(four.cmd[2], 4096);
  EXPECT_EQ(four.cmd[3], -1);
  for (const std::size_t escs : {5U, 8U, 20U}) {
    EscRawCommand command;
    for (std::size_t i = 0; i < escs; ++i) {
      ASSERT_TRUE(command.cmd.push_back(static_cast<std::int16_t>(i * 100U)));
    }
    const Bytes payload = encoded(command);
    EXPECT_EQ(payload.size(), (escs * 14U + 7U) / 8U);
    EscRawCommand back;
    ASSERT_EQ(decoded(payload, back), CodecError::kNone);
    EXPECT_EQ(back, command);
  }
  EXPECT_EQ(encoded(EscRawCommand{}).size(), 0U);
}

TEST(EscRawCommandCodec, SaturatesCommandsToInt14) {
  // docs/dronecan.md: 10000 -> 8191 (a C++ sender must clamp; this encoder does).
  EscRawCommand command;
  ASSERT_TRUE(command.cmd.push_back(10000));
  ASSERT_TRUE(command.cmd.push_back(-10000));
  EscRawCommand back;
  ASSERT_EQ(decoded(encoded(command), back), CodecError::kNone);
  EXPECT_EQ(back.cmd[0], 8191);
  EXPECT_EQ(back.cmd[1], -8192);
}

TEST(EscRawCommandCodec, RejectsMoreThanTwentyCommands) {
  EscRawCommand out;
  EXPECT_EQ(decoded(Bytes(36, 0), out), CodecError::kNone);  // 288 bits: 20 commands + padding
  EXPECT_EQ(out.cmd.size(), 20U);
  EXPECT_EQ(decoded(Bytes(37, 0), out), CodecError::kArrayTooLong);  // 21 commands
}

// ---------------------------------------------------------------- esc.Status

// error_count 0x04030201, voltage 16.8 V (half 0x4C33), current 1 A (0x3C00),
// temperature 313.15 K (0x5CE5), rpm -2, power_rating_pct 0x55, esc_index 3. Bytes from the
// docs/dronecan.md offsets; cross-checked with an independent python3 packer of the bit-order rule.
const Bytes kEscStatusPayload{0x01, 0x02, 0x03, 0x04, 0x33, 0x4C, 0x00, 0x3C, 0xE5, 0x5C, 0xFE, 0xFF, 0xEA, 0x8C};

TEST(EscStatusCodec, EncodesFieldsAtTheFactsOffsets) {
  EscStatus status;
  status.error_count = 0x04030201U;
  status.voltage = 16.8F;
  status.current = 1.0F;
  status.temperature = 313.15F;
  status.rpm = -2;
  status.power_rating_pct = 0x55;
  status.esc_index = 3;
  EXPECT_EQ(encoded(status), kEscStatusPayload);
}

TEST(EscStatusCodec, IsolatedFieldsLightTheirOwnBits) {
  // rpm int18 @80: bytes 10, 11 and the top 2 bits of byte 12.
  EscStatus rpm;
  rpm.rpm = -1;
  Bytes expected(14, 0);
  expected[10] = 0xFF;
  expected[11] = 0xFF;
  expected[12] = 0b1100'0000;
  EXPECT_EQ(encoded(rpm), expected);
  // power_rating_pct uint7 @98: the low 6 bits of byte 12 and the top bit of byte 13.
  EscStatus power;
  power.power_rating_pct = 127;
  expected.assign(14, 0);
  expected[12] = 0b0011'1111;
  expected[13] = 0b1000'0000;
  EXPECT_EQ(encoded(power), expected);
  // esc_index uint5 @105: bits 1..5 of byte 13; bits 6, 7 are padding.
  EscStatus index;
  index.esc_index = 31;
  expected.assign(14, 0);
  expected[13] = 0b0111'1100;
  EXPECT_EQ(encoded(index), expected);
}

TEST(EscStatusCodec, DecodesFloat16FieldsToTheirHalfPrecisionValues) {
  EscStatus status;
  ASSERT_EQ(decoded(kEscStatusPayload, status), CodecError::kNone);
  EXPECT_EQ(status.error_count, 0x04030201U);
  EXPECT_EQ(status.voltage, 16.796875F);  // docs/dronecan.md
  EXPECT_EQ(status.current, 1.0F);
  EXPECT_EQ(status.temperature, 313.25F);  // docs/dronecan.md
  EXPECT_EQ(status.rpm, -2);
  EXPECT_EQ(status.power_rating_pct, 0x55);
  EXPECT_EQ(status.esc_index, 3);
}

TEST(EscStatusCodec, RejectsThirteenBytes) {
  EscStatus status;
  const Bytes short_payload(kEscStatusPayload.begin(), kEscStatusPayload.end() - 1);
  EXPECT_EQ(decoded(short_payload, status), CodecError::kTruncated);
}

// ---------------------------------------------------------------- ArmingStatus

TEST(ArmingStatusCodec, IsOneByte) {
  ArmingStatus armed;
  armed.status = ArmingStatus::kStatusFullyArmed;
  EXPECT_EQ(encoded(armed), (Bytes{0xFF}));
  ArmingStatus back;
  ASSERT_EQ(decoded(Bytes{0x00}, back), CodecError::kNone);
  EXPECT_EQ(back.status, ArmingStatus::kStatusDisarmed);
  EXPECT_EQ(decoded(Bytes{}, back), CodecError::kTruncated);
}

// ---------------------------------------------------------------- GetNodeInfo

GetNodeInfoResponse sample_node_info(std::string_view name) {
  GetNodeInfoResponse info;
  info.status.uptime_sec = 1234;
  info.status.mode = NodeStatus::kModeOperational;
  info.software_version.major = 0;
  info.software_version.minor = 1;
  info.software_version.optional_field_flags = SoftwareVersion::kOptionalFieldFlagVcsCommit;
  info.software_version.vcs_commit = 0xDEADBEEFU;
  info.software_version.image_crc = 0x0123456789ABCDEFULL;
  info.hardware_version.major = 2;
  info.hardware_version.minor = 3;
  for (std::size_t i = 0; i < info.hardware_version.unique_id.size(); ++i) {
    info.hardware_version.unique_id[i] = static_cast<std::uint8_t>(0xA0U + i);
  }
  EXPECT_TRUE(info.name.assign(name));
  return info;
}

TEST(GetNodeInfoCodec, RequestIsEmpty) {
  EXPECT_EQ(encoded(GetNodeInfoRequest{}).size(), 0U);
  GetNodeInfoRequest request;
  EXPECT_EQ(decoded(Bytes{}, request), CodecError::kNone);
}

TEST(GetNodeInfoCodec, ResponseLayoutIsByteAlignedWithTailOptimisedName) {
  // docs/dronecan.md: an 18-character name gives 59 bytes. NodeStatus @0 (7 B), SoftwareVersion @7
  // (15 B), HardwareVersion @22: major, minor, unique_id[16], certificate length byte @40 (not
  // tail-optimised), name @41 without a length prefix.
  const GetNodeInfoResponse info = sample_node_info("org.windhover.fc01");
  ASSERT_EQ(info.name.size(), 18U);
  const Bytes payload = encoded(info);
  ASSERT_EQ(payload.size(), 59U);
  EXPECT_EQ(Bytes(payload.begin(), payload.begin() + 4), (Bytes{0xD2, 0x04, 0x00, 0x00}));
  EXPECT_EQ(Bytes(payload.begin() + 7, payload.begin() + 14), (Bytes{0x00, 0x01, 0x01, 0xEF, 0xBE, 0xAD, 0xDE}));
  EXPECT_EQ(payload[14], 0xEF);  // image_crc, little-endian
  EXPECT_EQ(payload[21], 0x01);
  EXPECT_EQ(payload[22], 2);
  EXPECT_EQ(payload[23], 3);
  EXPECT_EQ(payload[24], 0xA0);
  EXPECT_EQ(payload[39], 0xAF);
  EXPECT_EQ(payload[40], 0);  // empty certificate_of_authenticity
  EXPECT_EQ(std::string(payload.begin() + 41, payload.end()), "org.windhover.fc01");
}

TEST(GetNodeInfoCodec, ResponseRoundTripsWithCertificate) {
  GetNodeInfoResponse info = sample_node_info("x");
  const std::array<std::uint8_t, 3> certificate{7, 8, 9};
  ASSERT_TRUE(info.hardware_version.certificate_of_authenticity.assign(certificate));
  const Bytes payload = encoded(info);
  ASSERT_EQ(payload.size(), 41U + 3U + 1U);
  EXPECT_EQ(payload[40], 3);
  GetNodeInfoResponse back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, info);
  EXPECT_EQ(back.name.view(), "x");
}

TEST(GetNodeInfoCodec, ResponseOfMaximumSizeRoundTrips) {
  GetNodeInfoResponse info = sample_node_info(std::string(80, 'n'));
  ASSERT_TRUE(info.hardware_version.certificate_of_authenticity.resize(255));
  const Bytes payload = encoded(info);
  EXPECT_EQ(payload.size(), 376U);  // 3015 bits minus the 7-bit name prefix TAO drops
  GetNodeInfoResponse back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, info);
}

TEST(GetNodeInfoCodec, RejectsTruncatedAndOverlongResponses) {
  Bytes payload = encoded(sample_node_info("abc"));
  GetNodeInfoResponse back;
  // Certificate length byte claims 10 bytes but only 3 (the name) follow.
  payload[40] = 10;
  EXPECT_EQ(decoded(payload, back), CodecError::kTruncated);
  // Fewer than the 41 fixed bytes.
  EXPECT_EQ(decoded(Bytes(40, 0), back), CodecError::kTruncated);
  // 81 name bytes.
  EXPECT_EQ(decoded(Bytes(41U + 81U, 0), back), CodecError::kArrayTooLong);
}

TEST(GetNodeInfoCodec, EncoderReportsSmallBuffer) {
  std::array<std::uint8_t, 40> buffer{};
  EXPECT_EQ(encode(sample_node_info("abc"), buffer).error, CodecError::kBufferTooSmall);
}

// ---------------------------------------------------------------- ahrs.Solution

TEST(AhrsSolutionCodec, WithoutCovarianceIs29Bytes) {
  // docs/dronecan.md: 29 B (no covariance). 56 + 64 + 4 + 4 + 48 + 4 + 4 + 48 = 232 bits.
  AhrsSolution solution;
  solution.timestamp_usec = (1ULL << 56U) + 5U;  // truncated uint56: wraps to 5
  const Bytes payload = encoded(solution);
  ASSERT_EQ(payload.size(), 29U);
  EXPECT_EQ(Bytes(payload.begin(), payload.begin() + 7), (Bytes{5, 0, 0, 0, 0, 0, 0}));
  // orientation w = 1.0 (half 0x3C00) is the 4th float16: bytes 13, 14.
  EXPECT_EQ(payload[13], 0x00);
  EXPECT_EQ(payload[14], 0x3C);
  AhrsSolution back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back.timestamp_usec, 5U);
  EXPECT_EQ(back.orientation_xyzw[3], 1.0F);
}

TEST(AhrsSolutionCodec, CovariancesRoundTripIncludingTheTailArray) {
  AhrsSolution solution;
  solution.timestamp_usec = 123456789;
  solution.orientation_xyzw = {0.5F, -0.5F, 0.5F, 0.5F};
  solution.angular_velocity = {0.25F, -1.0F, 2.0F};
  solution.linear_acceleration = {0.0F, 0.0F, -9.8125F};
  ASSERT_TRUE(solution.orientation_covariance.push_back(0.001F));
  for (int i = 0; i < 9; ++i) {
    ASSERT_TRUE(solution.angular_velocity_covariance.push_back(static_cast<float>(i)));
  }
  ASSERT_TRUE(solution.linear_acceleration_covariance.push_back(3.0F));
  ASSERT_TRUE(solution.linear_acceleration_covariance.push_back(4.0F));
  const Bytes payload = encoded(solution);
  EXPECT_EQ(payload.size(), (232U + 16U + 9U * 16U + 2U * 16U) / 8U);
  AhrsSolution back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back.orientation_covariance.size(), 1U);
  EXPECT_NEAR(back.orientation_covariance[0], 0.001F, 1e-6F);
  EXPECT_EQ(back.angular_velocity_covariance, solution.angular_velocity_covariance);
  EXPECT_EQ(back.linear_acceleration_covariance, solution.linear_acceleration_covariance);
  EXPECT_EQ(back.linear_acceleration[2], -9.8125F);
}

TEST(AhrsSolutionCodec, RejectsCovariancePrefixAboveNine) {
  Bytes payload = encoded(AhrsSolution{});
  // The first covariance prefix is the low 4 bits of byte 15 (after 56 + 64 + void4 bits).
  payload[15] = 0x0A;
  AhrsSolution back;
  EXPECT_EQ(decoded(payload, back), CodecError::kArrayTooLong);
}

TEST(VehicleStateCodec, LaysOutFloat32FieldsLittleEndianAndRatesAsFloat16) {
  VehicleState m;
  m.sequence = 0x01020304U;
  m.position_m = {1.0F, -2.0F, 1.5F};
  m.velocity_m_s = {0.25F, 0.0F, -0.5F};
  m.attitude_rad = {0.1F, -0.2F, 3.0F};
  m.body_rate_rad_s = {1.0F, -0.5F, 0.0F};
  m.flags = VehicleState::kFlagValid;
  std::array<std::uint8_t, 47> payload{};
  const EncodeResult r = encode(m, payload);
  ASSERT_EQ(r.error, CodecError::kNone);
  ASSERT_EQ(r.payload_bytes, 47U);
  // Byte-aligned integers and float32 are plain little-endian (docs/dronecan.md bit order).
  EXPECT_EQ((std::array<std::uint8_t, 4>{payload[0], payload[1], payload[2], payload[3]}),
            (std::array<std::uint8_t, 4>{0x04, 0x03, 0x02, 0x01}));
  EXPECT_EQ((std::array<std::uint8_t, 4>{payload[4], payload[5], payload[6], payload[7]}),
            (std::array<std::uint8_t, 4>{0x00, 0x00, 0x80, 0x3F}));  // 1.0f
  // float16 1.0 = 0x3C00, -0.5 = 0xB800, little-endian at byte 40.
  EXPECT_EQ(payload[40], 0x00);
  EXPECT_EQ(payload[41], 0x3C);
  EXPECT_EQ(payload[42], 0x00);
  EXPECT_EQ(payload[43], 0xB8);
  EXPECT_EQ(payload[46], 0x01);
  VehicleState back;
  ASSERT_EQ(decode(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);  // every value chosen is exact in float16
  EXPECT_EQ(frame_count_for_payload(47U), 7U);
}

TEST(VehicleStateCodec, RejectsATruncatedPayload) {
  std::array<std::uint8_t, 46> payload{};
  VehicleState out;
  out.flags = 7;
  EXPECT_EQ(decode(payload, out), CodecError::kTruncated);
  EXPECT_EQ(out.flags, 7);
}

}  // namespace
}  // namespace windhover::dronecan
