// Codecs of the sensor messages a DroneCAN GNSS/compass/baro/IMU node sends (ahrs.RawIMU,
// air_data.StaticPressure, air_data.StaticTemperature, ahrs.MagneticFieldStrength2, gnss.Fix2) and
// of the vendor windhover.sil.ExternalPose: exact bit layouts, payload lengths and frame counts,
// tail arrays, truncation and over-long arrays.
//
// Layouts from the .uavcan files in firmware/protocol/dsdl/. The expected bytes were worked out by
// hand from the bit-order rule (fields back to back, each value cut into little-endian 8-bit
// pieces written MSB-first; see bit_codec.hpp) and cross-checked with the independent python3
// packer pack() of tests/protocol/data/make_example_candump.py.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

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

// `payload` with one byte replaced (the index is checked, which also keeps GCC's null-dereference
// analysis quiet about indexing a copied vector).
Bytes with_byte(Bytes payload, std::size_t index, std::uint8_t value) {
  EXPECT_LT(index, payload.size());
  if (index < payload.size()) {
    payload[index] = value;
  }
  return payload;
}

// ---------------------------------------------------------------- constants

TEST(SensorMessageConstants, MatchTheDsdl) {
  // kMaxPayloadBytes = ceil(DSDL max bits / 8) (dronecan_dsdlc *_MAX_SIZE); kMinPayloadBytes =
  // shortest valid encoding. dsdl_signature_test.cpp recomputes both from the .uavcan files.
  EXPECT_EQ(RawImu::kDataTypeId, 1003);
  EXPECT_EQ(RawImu::kMaxPayloadBytes, 120U);  // 958 bits
  EXPECT_EQ(RawImu::kMinPayloadBytes, 47U);
  EXPECT_EQ(StaticPressure::kDataTypeId, 1028);
  EXPECT_EQ(StaticPressure::kMaxPayloadBytes, 6U);
  EXPECT_EQ(StaticPressure::kMinPayloadBytes, 6U);
  EXPECT_EQ(StaticTemperature::kDataTypeId, 1029);
  EXPECT_EQ(StaticTemperature::kMaxPayloadBytes, 4U);
  EXPECT_EQ(StaticTemperature::kMinPayloadBytes, 4U);
  EXPECT_EQ(MagneticFieldStrength2::kDataTypeId, 1002);
  EXPECT_EQ(MagneticFieldStrength2::kMaxPayloadBytes, 26U);  // 204 bits
  EXPECT_EQ(MagneticFieldStrength2::kMinPayloadBytes, 7U);
  EXPECT_EQ(GnssFix2::kDataTypeId, 1063);
  EXPECT_EQ(GnssFix2::kMaxPayloadBytes, 222U);  // 1769 bits
  EXPECT_EQ(GnssFix2::kMinPayloadBytes, 50U);
  EXPECT_EQ(ExternalPose::kDataTypeId, 20918);
  EXPECT_NE(ExternalPose::kDataTypeId, VehicleState::kDataTypeId);
  EXPECT_EQ(ExternalPose::kMaxPayloadBytes, 32U);
  EXPECT_EQ(ExternalPose::kMinPayloadBytes, 32U);
  EXPECT_EQ(kStandardAcceptedTypes.size(), 24U);  // + the operator types of operator_messages_test.cpp
  // GetNodeInfo.Response is still the largest: receiver buffers need not grow.
  EXPECT_EQ(max_payload_bytes_of(kStandardAcceptedTypes), 377U);
}

// ---------------------------------------------------------------- ahrs.RawIMU

RawImu sample_raw_imu() {
  RawImu m;
  m.timestamp_usec = 0x0102030405060708ULL;  // truncated uint56: the top byte is dropped
  m.integration_interval = 0.5F;
  m.rate_gyro_latest = {1.0F, -2.0F, 0.5F};
  m.rate_gyro_integral = {0.25F, 0.0F, -1.0F};
  m.accelerometer_latest = {0.0F, 0.0F, -9.8125F};
  m.accelerometer_integral = {0.125F, 0.0F, -2.0F};
  EXPECT_TRUE(m.covariance.push_back(2.0F));
  return m;
}

// Every field is byte-aligned: timestamp @0 (7 B), integration_interval @7, rate_gyro_latest @11,
// rate_gyro_integral @17, accelerometer_latest @29, accelerometer_integral @35, covariance @47
// without a length prefix. Halves: 1 0x3C00, -2 0xC000, 0.5 0x3800, -9.8125 0xC8E8, 2 0x4000.
const Bytes kRawImuPayload{
    0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02,                             // timestamp 0x02030405060708
    0x00, 0x00, 0x00, 0x3F,                                               // integration_interval 0.5f
    0x00, 0x3C, 0x00, 0xC0, 0x00, 0x38,                                   // rate_gyro_latest
    0x00, 0x00, 0x80, 0x3E, 0,    0,    0,    0, 0x00, 0x00, 0x80, 0xBF,  // rate_gyro_integral 0.25, 0, -1
    0x00, 0x00, 0x00, 0x00, 0xE8, 0xC8,                                   // accelerometer_latest
    0x00, 0x00, 0x00, 0x3E, 0,    0,    0,    0, 0x00, 0x00, 0x00, 0xC0,  // accelerometer_integral 0.125, 0, -2
    0x00, 0x40,                                                           // covariance [2]
};

TEST(RawImuCodec, EncodesTheHandComputedLayout) {
  ASSERT_EQ(kRawImuPayload.size(), 49U);
  EXPECT_EQ(encoded(sample_raw_imu()), kRawImuPayload);
  RawImu back;
  ASSERT_EQ(decoded(kRawImuPayload, back), CodecError::kNone);
  EXPECT_EQ(back.timestamp_usec, 0x02030405060708ULL);
  EXPECT_EQ(back.accelerometer_latest[2], -9.8125F);
  ASSERT_EQ(back.covariance.size(), 1U);
  EXPECT_EQ(back.covariance[0], 2.0F);
}

TEST(RawImuCodec, WithoutCovarianceIs47BytesAnd7Frames) {
  RawImu m = sample_raw_imu();
  m.covariance.clear();
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload, Bytes(kRawImuPayload.begin(), kRawImuPayload.end() - 2));
  EXPECT_EQ(payload.size(), 47U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 7U);
}

TEST(RawImuCodec, FullyPopulatedRoundTripsIn119BytesAnd18Frames) {
  RawImu m = sample_raw_imu();
  m.timestamp_usec = (1ULL << 56U) - 1U;
  m.integration_interval = 0.0025F;  // float32 fields keep any value
  m.rate_gyro_integral = {1e-6F, -3.25e-3F, 0.1F};
  m.accelerometer_integral = {-0.0245F, 0.049F, 12.5F};
  m.covariance.clear();
  for (std::size_t i = 0; i < RawImu::kMaxCovarianceLength; ++i) {
    ASSERT_TRUE(m.covariance.push_back(static_cast<float>(i) * 0.25F - 4.0F));  // exact in float16
  }
  EXPECT_FALSE(m.covariance.push_back(1.0F));  // [<=36]
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload.size(), 47U + 36U * 2U);  // the 6-bit length prefix is left out (TAO)
  EXPECT_EQ(frame_count_for_payload(payload.size()), 18U);
  RawImu back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
}

TEST(RawImuCodec, CovarianceLengthComesFromThePayloadLength) {
  for (std::size_t count = 0; count <= RawImu::kMaxCovarianceLength; ++count) {
    SCOPED_TRACE(count);
    Bytes payload(kRawImuPayload.begin(), kRawImuPayload.begin() + 47);
    for (std::size_t i = 0; i < count; ++i) {
      payload.push_back(0x00);
      payload.push_back(0x3C);  // 1.0
    }
    RawImu back;
    ASSERT_EQ(decoded(payload, back), CodecError::kNone);
    EXPECT_EQ(back.covariance.size(), count);
    // A trailing byte short of a whole float16 is padding, not an element.
    payload.push_back(0x3C);
    ASSERT_EQ(decoded(payload, back), CodecError::kNone);
    EXPECT_EQ(back.covariance.size(), count);
  }
}

TEST(RawImuCodec, RejectsATruncatedPayloadAndLeavesTheOutputUntouched) {
  RawImu out;
  out.integration_interval = 7.0F;
  EXPECT_EQ(decoded(Bytes(kRawImuPayload.begin(), kRawImuPayload.begin() + 46), out), CodecError::kTruncated);
  EXPECT_EQ(decoded(Bytes{}, out), CodecError::kTruncated);
  EXPECT_EQ(out.integration_interval, 7.0F);
}

TEST(RawImuCodec, RejectsMoreThan36CovarianceEntries) {
  RawImu out;
  EXPECT_EQ(decoded(Bytes(47U + 36U * 2U, 0), out), CodecError::kNone);
  EXPECT_EQ(out.covariance.size(), 36U);
  EXPECT_EQ(decoded(Bytes(47U + 37U * 2U, 0), out), CodecError::kArrayTooLong);
  EXPECT_EQ(out.covariance.size(), 36U);  // all or nothing
}

TEST(RawImuCodec, EncoderReportsASmallBuffer) {
  std::array<std::uint8_t, 48> buffer{};
  EXPECT_EQ(encode(sample_raw_imu(), buffer).error, CodecError::kBufferTooSmall);
  std::array<std::uint8_t, 49> exact{};
  EXPECT_EQ(encode(sample_raw_imu(), exact).payload_bytes, 49U);
}

// ---------------------------------------------------------------- air_data.StaticPressure

TEST(StaticPressureCodec, EncodesTheHandComputedLayout) {
  // float32 101325 Pa = 0x47C5E680 @0, float16 4 Pa^2 = 0x4400 @32, both little-endian.
  StaticPressure m;
  m.static_pressure = 101325.0F;
  m.static_pressure_variance = 4.0F;
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload, (Bytes{0x80, 0xE6, 0xC5, 0x47, 0x00, 0x44}));
  EXPECT_EQ(frame_count_for_payload(payload.size()), 1U);
  StaticPressure back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
}

TEST(StaticPressureCodec, RoundTripsAndSaturatesTheFloat16Variance) {
  StaticPressure m;
  m.static_pressure = 95123.4375F;
  m.static_pressure_variance = 2.5e5F;  // above float16's range: saturated to 65504 (DSDL default)
  StaticPressure back;
  ASSERT_EQ(decoded(encoded(m), back), CodecError::kNone);
  EXPECT_EQ(back.static_pressure, 95123.4375F);
  EXPECT_EQ(back.static_pressure_variance, 65504.0F);
}

TEST(StaticPressureCodec, RejectsFiveBytes) {
  StaticPressure out;
  out.static_pressure = 1.0F;
  EXPECT_EQ(decoded(Bytes{0x80, 0xE6, 0xC5, 0x47, 0x00}, out), CodecError::kTruncated);
  EXPECT_EQ(out.static_pressure, 1.0F);
}

// ---------------------------------------------------------------- air_data.StaticTemperature

TEST(StaticTemperatureCodec, EncodesTheHandComputedLayout) {
  // 288.15 K: float16 steps are 0.25 K between 256 and 512, so it rounds to 288.25 =
  // 0x5C81 (exponent 8 + 15 = 23, mantissa 129); 0.5 K^2 = 0x3800.
  StaticTemperature m;
  m.static_temperature = 288.15F;
  m.static_temperature_variance = 0.5F;
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload, (Bytes{0x81, 0x5C, 0x00, 0x38}));
  EXPECT_EQ(frame_count_for_payload(payload.size()), 1U);
  StaticTemperature back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back.static_temperature, 288.25F);
  EXPECT_EQ(back.static_temperature_variance, 0.5F);
}

TEST(StaticTemperatureCodec, RoundTripsAndRejectsThreeBytes) {
  StaticTemperature m;
  m.static_temperature = 250.75F;  // exact in float16
  m.static_temperature_variance = 0.0625F;
  StaticTemperature back;
  ASSERT_EQ(decoded(encoded(m), back), CodecError::kNone);
  EXPECT_EQ(back, m);
  EXPECT_EQ(decoded(Bytes{0x81, 0x5C, 0x00}, back), CodecError::kTruncated);
}

// ---------------------------------------------------------------- ahrs.MagneticFieldStrength2

TEST(MagneticFieldStrength2Codec, EncodesTheHandComputedLayout) {
  // uint8 sensor_id @0, float16[3] @8, tail covariance @56 (no prefix):
  // 0.25 = 0x3400, -0.5 = 0xB800, 1 = 0x3C00, 0.125 = 0x3000.
  MagneticFieldStrength2 m;
  m.sensor_id = 2;
  m.magnetic_field_ga = {0.25F, -0.5F, 1.0F};
  ASSERT_TRUE(m.magnetic_field_covariance.push_back(0.125F));
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload, (Bytes{0x02, 0x00, 0x34, 0x00, 0xB8, 0x00, 0x3C, 0x00, 0x30}));
  EXPECT_EQ(frame_count_for_payload(payload.size()), 2U);
  MagneticFieldStrength2 back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
}

TEST(MagneticFieldStrength2Codec, PayloadLengthsAndFrames) {
  MagneticFieldStrength2 m;
  m.sensor_id = 255;
  m.magnetic_field_ga = {0.21875F, -0.046875F, 0.4375F};
  Bytes payload = encoded(m);
  EXPECT_EQ(payload.size(), 7U);  // without covariance: one frame
  EXPECT_EQ(frame_count_for_payload(payload.size()), 1U);
  for (std::size_t i = 0; i < MagneticFieldStrength2::kMaxCovarianceLength; ++i) {
    ASSERT_TRUE(m.magnetic_field_covariance.push_back(static_cast<float>(i + 1U) * 0.001953125F));
  }
  EXPECT_FALSE(m.magnetic_field_covariance.push_back(1.0F));  // [<=9]
  payload = encoded(m);
  EXPECT_EQ(payload.size(), 25U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 4U);
  MagneticFieldStrength2 back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
}

TEST(MagneticFieldStrength2Codec, CovarianceLengthFromPayloadTruncationAndOverflow) {
  MagneticFieldStrength2 out;
  for (std::size_t count = 0; count <= 9U; ++count) {
    ASSERT_EQ(decoded(Bytes(7U + 2U * count, 0), out), CodecError::kNone);
    EXPECT_EQ(out.magnetic_field_covariance.size(), count);
  }
  EXPECT_EQ(decoded(Bytes(7U + 2U * 10U, 0), out), CodecError::kArrayTooLong);
  EXPECT_EQ(decoded(Bytes(6, 0), out), CodecError::kTruncated);
}

// ---------------------------------------------------------------- gnss.Fix2

GnssFix2 sample_fix2() {
  GnssFix2 m;
  m.timestamp_usec = 1000;
  m.gnss_timestamp_usec = 0x0123456789ABCDULL;
  m.gnss_time_standard = GnssFix2::kGnssTimeStandardGps;
  m.num_leap_seconds = 18;
  m.longitude_deg_1e8 = -12241940000LL;  // -122.4194 deg
  m.latitude_deg_1e8 = 3777490000LL;     // 37.7749 deg
  m.height_ellipsoid_mm = -25000;
  m.height_msl_mm = 7000;
  m.ned_velocity = {1.0F, -0.5F, 0.25F};
  m.sats_used = 14;
  m.status = GnssFix2::kStatus3dFix;
  m.mode = GnssFix2::kModeRtk;
  m.sub_mode = GnssFix2::kSubModeRtkFixed;
  m.pdop = 1.5F;
  return m;
}

// No covariance, no ECEF: 400 bits = 50 bytes.
//   bytes 0-6 timestamp 1000, 7-13 gnss_timestamp 0x0123456789ABCD.
//   byte 14: gnss_time_standard 3 in the top 3 bits (011), then void13 -> 0x60 0x00.
//   byte 16: num_leap_seconds 18.
//   longitude int37 @136 = -12241940000 mod 2^37 = 0x1D_2652D1E0: bytes 17-20 E0 D1 52 26, the top
//     5 bits 11101 at the top of byte 21.
//   latitude int37 @173 = 0x00_E127EC50, pieces 50 EC 27 E1 00 written from bit 5 of byte 21:
//     byte 21 = 11101|010 = EA, 22 = 10000|111 = 87, 23 = 01100|001 = 61, 24 = 00111|111 = 3F,
//     25 = 00001|000 = 08, and 2 zero bits at the top of byte 26.
//   height_ellipsoid_mm int27 @210 = -25000 -> 0x7FF9E58, pieces 58 9E FF 111:
//     byte 26 = 00|010110 = 16, 27 = 00|100111 = 27, 28 = 10|111111 = BF, byte 29 top 3 = 111.
//   height_msl_mm int27 @237 = 7000 = 0x0001B58, pieces 58 1B 00 000:
//     byte 29 = 11111|010 = FA, 30 = 11000|000 = C0, 31 = 11011|000 = D8, 32 = 00.
//   ned_velocity float32[3] @264 (byte 33): 1, -0.5, 0.25.
//   byte 45: sats_used 14 (001110) | status 3 (11) = 3B.
//   byte 46: mode 2 (0010) | top 4 bits of sub_mode 1 (0000) = 20.
//   byte 47: low 2 bits of sub_mode (01) | covariance length prefix 0 (000000) = 40.
//   bytes 48-49: pdop 1.5 = 0x3E00. ecef_position_velocity: empty, no prefix.
const Bytes kFix2Payload{0xE8, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23,
                         0x01, 0x60, 0x00, 0x12, 0xE0, 0xD1, 0x52, 0x26, 0xEA, 0x87, 0x61, 0x3F, 0x08,
                         0x16, 0x27, 0xBF, 0xFA, 0xC0, 0xD8, 0x00, 0x00, 0x00, 0x80, 0x3F, 0x00, 0x00,
                         0x00, 0xBF, 0x00, 0x00, 0x80, 0x3E, 0x3B, 0x20, 0x40, 0x00, 0x3E};

// ECEFPositionVelocity of velocity (1, 2, -0.5), position (-1, 1, 0x123456789) mm, covariance [1]:
//   bytes 0-11 velocity float32[3].
//   position_xyz_mm int36[3] @96: x = -1: bytes 12-15 FF, top 4 bits 1111 of byte 16;
//   y = 1 @132: pieces 01 00 00 00 0000 from bit 4 of byte 16: byte 16 = 1111|0000 = F0,
//     17 = 0001|0000 = 10, 18-20 = 00;
//   z = 0x123456789 @168 (byte 21): 89 67 45 23, top 4 bits 0001 of byte 25.
//   void6 @204: low 4 bits of byte 25 (byte 25 = 10), top 2 bits of byte 26.
//   covariance length prefix @210 (kept: nothing inside an element is tail-optimised): 1 ->
//     byte 26 = 00|000001 = 01. Then 1.0 = 0x3C00. 29 bytes.
const Bytes kEcefPayload{0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0xBF, 0xFF, 0xFF, 0xFF,
                         0xFF, 0xF0, 0x10, 0x00, 0x00, 0x00, 0x89, 0x67, 0x45, 0x23, 0x10, 0x01, 0x00, 0x3C};

EcefPositionVelocity sample_ecef() {
  EcefPositionVelocity e;
  e.velocity_xyz = {1.0F, 2.0F, -0.5F};
  e.position_xyz_mm = {-1, 1, 0x123456789LL};
  EXPECT_TRUE(e.covariance.push_back(1.0F));
  return e;
}

TEST(GnssFix2Codec, EncodesTheHandComputedLayoutIn50BytesAnd8Frames) {
  const Bytes payload = encoded(sample_fix2());
  EXPECT_EQ(payload, kFix2Payload);
  EXPECT_EQ(payload.size(), 50U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 8U);
  GnssFix2 back;
  ASSERT_EQ(decoded(kFix2Payload, back), CodecError::kNone);
  EXPECT_EQ(back, sample_fix2());
  EXPECT_TRUE(back.ecef_position_velocity.empty());
}

TEST(GnssFix2Codec, EncodesCovarianceAndTheTailEcefElement) {
  // covariance [0.5, -0.25]: prefix 2 in byte 47 (01|000010 = 42), the halves at 48-51, pdop at
  // 52-53, then the ECEF element at 54 without a length prefix of its own. 83 bytes, 13 frames.
  GnssFix2 m = sample_fix2();
  ASSERT_TRUE(m.covariance.push_back(0.5F));
  ASSERT_TRUE(m.covariance.push_back(-0.25F));
  ASSERT_TRUE(m.ecef_position_velocity.push_back(sample_ecef()));
  Bytes expected(kFix2Payload.begin(), kFix2Payload.begin() + 47);
  expected.insert(expected.end(), {0x42, 0x00, 0x38, 0x00, 0xB4, 0x00, 0x3E});
  expected = concat(expected, kEcefPayload);
  const Bytes payload = encoded(m);
  EXPECT_EQ(payload, expected);
  EXPECT_EQ(payload.size(), 83U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 13U);
  GnssFix2 back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
  ASSERT_EQ(back.ecef_position_velocity.size(), 1U);
  EXPECT_EQ(back.ecef_position_velocity[0].position_xyz_mm[0], -1);
  EXPECT_EQ(back.ecef_position_velocity[0].position_xyz_mm[2], 0x123456789LL);
}

TEST(GnssFix2Codec, FullyPopulatedRoundTripsIn221BytesAnd32Frames) {
  GnssFix2 m = sample_fix2();
  m.timestamp_usec = (1ULL << 56U) - 1U;
  m.longitude_deg_1e8 = -(1LL << 36);  // int37 extremes
  m.latitude_deg_1e8 = (1LL << 36) - 1;
  m.height_ellipsoid_mm = -(1 << 26);  // int27 extremes
  m.height_msl_mm = (1 << 26) - 1;
  m.sats_used = 63;
  m.mode = 15;
  m.sub_mode = 63;
  m.ned_velocity = {-12.345F, 0.001F, 3.5F};
  EcefPositionVelocity e;
  e.velocity_xyz = {-1.25F, 7.5F, 0.0625F};
  e.position_xyz_mm = {-2706181000LL, (1LL << 35) - 1, -(1LL << 35)};  // int36 extremes
  for (std::size_t i = 0; i < GnssFix2::kMaxCovarianceLength; ++i) {
    ASSERT_TRUE(m.covariance.push_back(static_cast<float>(i) * 0.5F));
    ASSERT_TRUE(e.covariance.push_back(-static_cast<float>(i) * 0.125F));
  }
  ASSERT_TRUE(m.ecef_position_velocity.push_back(e));
  EXPECT_FALSE(m.ecef_position_velocity.push_back(e));  // [<=1]
  const Bytes payload = encoded(m);
  // 1769 max bits less the 1-bit ecef_position_velocity prefix TAO drops.
  EXPECT_EQ(payload.size(), 221U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 32U);
  GnssFix2 back;
  ASSERT_EQ(decoded(payload, back), CodecError::kNone);
  EXPECT_EQ(back, m);
}

TEST(GnssFix2Codec, SaturatesOutOfRangeIntegers) {
  GnssFix2 m = sample_fix2();
  m.height_msl_mm = 1'000'000'000;     // int27: 2^26 - 1
  m.longitude_deg_1e8 = -(1LL << 40);  // int37: -2^36
  m.sats_used = 200;                   // uint6: 63
  m.gnss_time_standard = 9;            // uint3: 7
  GnssFix2 back;
  ASSERT_EQ(decoded(encoded(m), back), CodecError::kNone);
  EXPECT_EQ(back.height_msl_mm, (1 << 26) - 1);
  EXPECT_EQ(back.longitude_deg_1e8, -(1LL << 36));
  EXPECT_EQ(back.sats_used, 63);
  EXPECT_EQ(back.gnss_time_standard, 7);
  EXPECT_EQ(back.latitude_deg_1e8, 3777490000LL);  // the neighbours are unharmed
  EXPECT_EQ(back.status, GnssFix2::kStatus3dFix);
}

TEST(GnssFix2Codec, TheEcefArrayIsPresentExactlyWhenThePayloadGoesOn) {
  GnssFix2 out;
  ASSERT_EQ(decoded(kFix2Payload, out), CodecError::kNone);
  EXPECT_TRUE(out.ecef_position_velocity.empty());
  // One element without covariance: 27 bytes (the 6-bit covariance prefix 0 included).
  const Bytes bare_ecef(kEcefPayload.begin(), kEcefPayload.begin() + 27);
  const Bytes with_ecef = with_byte(concat(kFix2Payload, bare_ecef), 50U + 26U, 0x00);  // covariance prefix 0
  ASSERT_EQ(decoded(with_ecef, out), CodecError::kNone);
  ASSERT_EQ(out.ecef_position_velocity.size(), 1U);
  EXPECT_TRUE(out.ecef_position_velocity[0].covariance.empty());
  EXPECT_EQ(out.ecef_position_velocity[0].velocity_xyz[1], 2.0F);
  // The ECEF covariance length comes from its prefix, not from the payload length.
  const Bytes full = concat(kFix2Payload, kEcefPayload);
  ASSERT_EQ(decoded(full, out), CodecError::kNone);
  ASSERT_EQ(out.ecef_position_velocity.size(), 1U);
  EXPECT_EQ(out.ecef_position_velocity[0].covariance.size(), 1U);
}

TEST(GnssFix2Codec, RejectsTruncatedPayloads) {
  GnssFix2 out;
  out.sats_used = 9;
  EXPECT_EQ(decoded(Bytes(kFix2Payload.begin(), kFix2Payload.end() - 1), out), CodecError::kTruncated);
  // A covariance prefix of 2 with the entries missing.
  const Bytes short_covariance = with_byte(kFix2Payload, 47, 0x42);
  EXPECT_EQ(decoded(short_covariance, out), CodecError::kTruncated);
  // An ECEF element cut short: 10 of its 29 bytes, then one byte short of its covariance entry.
  EXPECT_EQ(decoded(concat(kFix2Payload, Bytes(kEcefPayload.begin(), kEcefPayload.begin() + 10)), out),
            CodecError::kTruncated);
  EXPECT_EQ(decoded(concat(kFix2Payload, Bytes(kEcefPayload.begin(), kEcefPayload.end() - 1)), out),
            CodecError::kTruncated);
  // A byte after pdop is the start of an ECEF element (8 bits or more left), and too short for one.
  EXPECT_EQ(decoded(concat(kFix2Payload, Bytes{0x00}), out), CodecError::kTruncated);
  EXPECT_EQ(out.sats_used, 9);  // all or nothing
}

TEST(GnssFix2Codec, RejectsArraysOverTheirMaximum) {
  GnssFix2 out;
  // Fix2 covariance prefix 37 (low 6 bits of byte 47: 100101), with enough bytes behind it.
  const Bytes long_covariance = with_byte(concat(kFix2Payload, Bytes(37U * 2U, 0)), 47, 0x40U | 37U);
  EXPECT_EQ(decoded(long_covariance, out), CodecError::kArrayTooLong);
  // 36 is still fine: 36 entries then pdop (the 2 bytes that followed as pdop become the first entry).
  const Bytes max_covariance = with_byte(concat(kFix2Payload, Bytes(36U * 2U, 0)), 47, 0x40U | 36U);
  ASSERT_EQ(decoded(max_covariance, out), CodecError::kNone);
  EXPECT_EQ(out.covariance.size(), 36U);
  EXPECT_TRUE(out.ecef_position_velocity.empty());
  // ECEF covariance prefix 37 (low 6 bits of the element's byte 26).
  const Bytes long_ecef = with_byte(
      concat(concat(kFix2Payload, Bytes(kEcefPayload.begin(), kEcefPayload.begin() + 27)), Bytes(37U * 2U, 0)),
      50U + 26U, 37U);
  EXPECT_EQ(decoded(long_ecef, out), CodecError::kArrayTooLong);
  // Two ECEF elements where the DSDL allows one.
  EXPECT_EQ(decoded(concat(concat(kFix2Payload, kEcefPayload), kEcefPayload), out), CodecError::kArrayTooLong);
}

// ---------------------------------------------------------------- windhover.sil.ExternalPose

// timestamp @0 (7 B), position_m float32[3] @7, position_std_m float16[3] @19, yaw_rad float32
// @25, yaw_std_rad float16 @29, yaw_valid: the top bit of byte 31, then 7 zero padding bits.
const Bytes kExternalPosePayload{0x45, 0x23, 0x01, 0xEF, 0xCD, 0xAB, 0x00,  // timestamp 0xABCDEF012345
                                 0x00, 0x00, 0xC0, 0x3F,                    // 1.5
                                 0x00, 0x00, 0x10, 0xC0,                    // -2.25
                                 0x00, 0x00, 0x40, 0x3F,                    // 0.75
                                 0x00, 0x2C, 0x00, 0x2C, 0x00, 0x30,        // 0.0625, 0.0625, 0.125
                                 0x00, 0x00, 0xC0, 0xBF,                    // yaw -1.5
                                 0x00, 0x34,                                // yaw_std 0.25
                                 0x80};                                     // yaw_valid

ExternalPose sample_pose() {
  ExternalPose m;
  m.timestamp_usec = 0xABCDEF012345ULL;
  m.position_m = {1.5F, -2.25F, 0.75F};
  m.position_std_m = {0.0625F, 0.0625F, 0.125F};
  m.yaw_rad = -1.5F;
  m.yaw_std_rad = 0.25F;
  m.yaw_valid = true;
  return m;
}

TEST(ExternalPoseCodec, EncodesTheHandComputedLayoutIn32BytesAnd5Frames) {
  const Bytes payload = encoded(sample_pose());
  EXPECT_EQ(payload, kExternalPosePayload);
  EXPECT_EQ(payload.size(), 32U);
  EXPECT_EQ(frame_count_for_payload(payload.size()), 5U);
  ExternalPose back;
  ASSERT_EQ(decoded(kExternalPosePayload, back), CodecError::kNone);
  EXPECT_EQ(back, sample_pose());
}

TEST(ExternalPoseCodec, RoundTripsAndReadsOnlyTheFlagBit) {
  ExternalPose m = sample_pose();
  m.timestamp_usec = 1'700'000'000'123'456ULL;
  m.position_m = {123.456F, -0.001F, 2.5e3F};
  m.yaw_rad = 3.14159F;
  m.yaw_valid = false;
  ExternalPose back;
  ASSERT_EQ(decoded(encoded(m), back), CodecError::kNone);
  EXPECT_EQ(back, m);
  const Bytes padding_set = with_byte(kExternalPosePayload, 31, 0x7F);  // yaw_valid 0, non-zero padding
  ASSERT_EQ(decoded(padding_set, back), CodecError::kNone);
  EXPECT_FALSE(back.yaw_valid);
}

TEST(ExternalPoseCodec, RejectsThirtyOneBytes) {
  ExternalPose out;
  out.yaw_rad = 9.0F;
  EXPECT_EQ(decoded(Bytes(kExternalPosePayload.begin(), kExternalPosePayload.end() - 1), out), CodecError::kTruncated);
  EXPECT_EQ(out.yaw_rad, 9.0F);
}

}  // namespace
}  // namespace windhover::dronecan
