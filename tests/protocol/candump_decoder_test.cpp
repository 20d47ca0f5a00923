// windhover-candump's library: candump -L parsing, decoded output lines, rejection reports and
// the summary, on hand-written lines and on data/example.candump.
#include "tools/candump/candump_decoder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "tools/candump/candump_line.hpp"

namespace windhover::tools::candump {
namespace {

using Lines = std::vector<std::string>;

Lines run(CandumpDecoder& decoder, const Lines& input) {
  Lines output;
  std::size_t line_number = 0;
  for (const std::string& line : input) {
    const Lines report = decoder.process_line(line, ++line_number);
    output.insert(output.end(), report.begin(), report.end());
  }
  return output;
}

bool contains(const Lines& lines, const std::string& needle) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& line) { return line.find(needle) != std::string::npos; });
}

// ---------------------------------------------------------------- line parsing

TEST(CandumpLine, ParsesAnExtendedDataFrame) {
  const ParsedLine parsed = parse_candump_line("(1700000000.123456) vcan0 07040665#FF7C0200043FFFC5\r");
  ASSERT_EQ(parsed.kind, LineKind::kDataFrame) << parsed.error;
  EXPECT_EQ(parsed.frame.timestamp_us, 1700000000123456ULL);
  EXPECT_EQ(parsed.frame.timestamp_text, "1700000000.123456");
  EXPECT_EQ(parsed.frame.interface, "vcan0");
  EXPECT_TRUE(parsed.frame.frame.extended);
  EXPECT_EQ(parsed.frame.frame.id, 0x07040665U);
  EXPECT_EQ(parsed.frame.frame.dlc, 8);
  EXPECT_EQ(parsed.frame.frame.data[0], 0xFF);
  EXPECT_EQ(parsed.frame.frame.data[7], 0xC5);
  EXPECT_EQ(parsed.frame.frame.timestamp_us, 1700000000123456ULL);
}

TEST(CandumpLine, ParsesStandardFramesShortFractionsAndEmptyData) {
  const ParsedLine standard = parse_candump_line("(12.5) can1 123#");
  ASSERT_EQ(standard.kind, LineKind::kDataFrame) << standard.error;
  EXPECT_FALSE(standard.frame.frame.extended);
  EXPECT_EQ(standard.frame.frame.id, 0x123U);
  EXPECT_EQ(standard.frame.frame.dlc, 0);
  EXPECT_EQ(standard.frame.timestamp_us, 12'500'000U);
}

TEST(CandumpLine, RecognisesRemoteFrames) {
  EXPECT_EQ(parse_candump_line("(1.0) vcan0 07040665#R").kind, LineKind::kNotClassicData);
  EXPECT_EQ(parse_candump_line("   ").kind, LineKind::kBlank);
}

TEST(CandumpLine, ParsesCanFdFrames) {
  // RawCommand [8191, -8192, 4096, -1] on FD (tests/protocol/transfer_fd_test.cpp), flags BRS.
  const ParsedLine parsed = parse_candump_line("(1.0) vcan0 07040665##127FBE0100021FFF8000000C5");
  ASSERT_EQ(parsed.kind, LineKind::kDataFrame) << parsed.error;
  EXPECT_TRUE(parsed.frame.frame.fd);
  EXPECT_EQ(parsed.frame.frame.dlc, 12U);
  EXPECT_EQ(parsed.frame.frame.data[11], 0xC5);
  for (const char* line : {
           "(1.0) vcan0 07040665##",                             // no flags digit
           "(1.0) vcan0 07040665##G00",                          // bad flags digit
           "(1.0) vcan0 07040665##0001122334455667788",          // 9 bytes: not an FD length
           "(1.0) vcan0 07040665##027FBE0100021FFF8000000C500",  // 13 bytes
       }) {
    const ParsedLine bad = parse_candump_line(line);
    EXPECT_EQ(bad.kind, LineKind::kMalformed) << line;
    EXPECT_FALSE(bad.error.empty()) << line;
  }
}

TEST(CandumpDecoder, DecodesCanFdTransfersWithoutTao) {
  CandumpDecoder decoder;
  const std::vector<std::string> out = decoder.process_line("(1.0) vcan0 07040665##127FBE0100021FFF8000000C5", 1);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_NE(out[0].find("cmd=[8191,-8192,4096,-1]"), std::string::npos) << out[0];
}

TEST(CandumpLine, RejectsMalformedLinesWithAReason) {
  for (const char* line : {
           "hello",
           "1700000000.1 vcan0 07040665#00",           // no parentheses
           "(17x.1) vcan0 07040665#00",                // bad timestamp
           "(1.0) vcan0 0704066#00",                   // 7-digit id
           "(1.0) vcan0 0704066G#00",                  // bad hex in id
           "(1.0) vcan0 07040665#0",                   // odd data digits
           "(1.0) vcan0 07040665#0011223344556677C0",  // 9 bytes
           "(1.0) vcan0 07040665#ZZ",                  // bad hex in data
           "(1.0) vcan0 800#00",                       // standard id above 0x7FF
           "(1.0) vcan0 07040665-00",                  // no '#'
           "(1.0) vcan0 07040665#00 extra",            // trailing text
       }) {
    const ParsedLine parsed = parse_candump_line(line);
    EXPECT_EQ(parsed.kind, LineKind::kMalformed) << line;
    EXPECT_FALSE(parsed.error.empty()) << line;
  }
}

// ---------------------------------------------------------------- decoding

TEST(CandumpDecoder, PrintsTheFactsRawCommandExample) {
  CandumpDecoder decoder;
  const Lines out = run(decoder, {"(1700000000.000100) vcan0 07040665#FF7C0200043FFFC5"});
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0], "(1700000000.000100) vcan0 prio=7 src=101 RawCommand tid=5 cmd=[8191,-8192,4096,-1]");
}

TEST(CandumpDecoder, ReassemblesAMultiFrameEscStatus) {
  // The three frames of transfer_tx_test.cpp (computed independently with python3).
  CandumpDecoder decoder;
  const Lines out = run(decoder, {"(1.000001) vcan0 10040A2A#69F5010203043389",
                                  "(1.000002) vcan0 10040A2A#4C003CE55CFEFF29", "(1.000003) vcan0 10040A2A#EA8C49"});
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0],
            "(1.000001) vcan0 prio=16 src=42 esc.Status tid=9 error_count=67305985 "
            "voltage=16.796875 current=1 temperature=313.25 rpm=-2 power_rating_pct=85 "
            "esc_index=3");
  EXPECT_EQ(decoder.decoded_count("esc.Status"), 1U);
}

// The two transfers below were made with pack() and frames() of data/make_example_candump.py (an
// implementation of the wire rules independent of the C++ encoder; python3):
//   imu = pack([(0x02030405060708, 56), (f32(0.5), 32)] + halves(1, -2, 0.5) + f32s(0.25, 0, -1)
//              + halves(0, 0, -9.8125) + f32s(0.125, 0, -2) + halves(0.5, 0.25, 0.125))
//   frames(message_id(16, 1003, 30), imu, 0x8280632C40E574B5, 4)
//   fix2 = pack(the fields of sensor_messages_test.cpp's sample_fix2() with covariance [0.5, -0.25]
//               and one ECEFPositionVelocity: velocity [1, 2, -0.5], position [-1, 1, 0x123456789],
//               covariance [1])
//   frames(message_id(20, 1063, 31), fix2, 0xCA41E7000F37435F, 11)
// where f32(x) is the IEEE bit pattern of x and halves(...) are (half(x), 16) fields.

TEST(CandumpDecoder, ReassemblesAnEightFrameRawImu) {
  // 53-byte payload (47 + 3 covariance entries): 8 frames.
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000001.000100) vcan0 1003EB1E#F7A2080706050484",
                                     "(1700000001.000200) vcan0 1003EB1E#03020000003F0024",
                                     "(1700000001.000300) vcan0 1003EB1E#3C00C00038000004",
                                     "(1700000001.000400) vcan0 1003EB1E#803E000000000024",
                                     "(1700000001.000500) vcan0 1003EB1E#0080BF0000000004",
                                     "(1700000001.000600) vcan0 1003EB1E#E8C80000003E0024",
                                     "(1700000001.000700) vcan0 1003EB1E#000000000000C004",
                                     "(1700000001.000800) vcan0 1003EB1E#00380034003064",
                                 });
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0],
            "(1700000001.000100) vcan0 prio=16 src=30 ahrs.RawIMU tid=4 timestamp_usec=566265752454920 "
            "integration_interval=0.5 rate_gyro_latest=[1,-2,0.5] rate_gyro_integral=[0.25,0,-1] "
            "accelerometer_latest=[0,0,-9.8125] accelerometer_integral=[0.125,0,-2] covariance=[0.5,0.25,0.125]");
  EXPECT_EQ(decoder.decoded_count("ahrs.RawIMU"), 1U);
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

TEST(CandumpDecoder, ReassemblesAThirteenFrameFix2WithItsEcefSolution) {
  // 83-byte payload (50 + 2 covariance entries + a 29-byte ECEFPositionVelocity): 13 frames.
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000001.000900) vcan0 1404271F#2B4FE8030000008B",
                                     "(1700000001.001000) vcan0 1404271F#0000CDAB8967452B",
                                     "(1700000001.001100) vcan0 1404271F#2301600012E0D10B",
                                     "(1700000001.001200) vcan0 1404271F#5226EA87613F082B",
                                     "(1700000001.001300) vcan0 1404271F#1627BFFAC0D8000B",
                                     "(1700000001.001400) vcan0 1404271F#0000803F0000002B",
                                     "(1700000001.001500) vcan0 1404271F#BF0000803E3B200B",
                                     "(1700000001.001600) vcan0 1404271F#42003800B4003E2B",
                                     "(1700000001.001700) vcan0 1404271F#0000803F0000000B",
                                     "(1700000001.001800) vcan0 1404271F#40000000BFFFFF2B",
                                     "(1700000001.001900) vcan0 1404271F#FFFFF0100000000B",
                                     "(1700000001.002000) vcan0 1404271F#896745231001002B",
                                     "(1700000001.002100) vcan0 1404271F#3C4B",
                                 });
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0],
            "(1700000001.000900) vcan0 prio=20 src=31 gnss.Fix2 tid=11 timestamp_usec=1000 "
            "gnss_timestamp_usec=320255973501901 gnss_time_standard=3(GPS) num_leap_seconds=18 "
            "longitude_deg_1e8=-12241940000 latitude_deg_1e8=3777490000 height_ellipsoid_mm=-25000 "
            "height_msl_mm=7000 ned_velocity=[1,-0.5,0.25] sats_used=14 status=3(3D_FIX) mode=2(RTK) sub_mode=1 "
            "covariance=[0.5,-0.25] pdop=1.5 ecef_position_velocity=[{velocity_xyz=[1,2,-0.5] "
            "position_xyz_mm=[-1,1,4886718345] covariance=[1]}]");
  EXPECT_EQ(decoder.decoded_count("gnss.Fix2"), 1U);
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

TEST(CandumpDecoder, PrintsTheSingleFrameSensorTypesAndExternalPose) {
  // Made like the transfers above: StaticPressure (101325 Pa, 4 Pa^2), StaticTemperature
  // (288.15 K -> 288.25, 0.5 K^2), MagneticFieldStrength2 without covariance, and a 5-frame
  // ExternalPose (sensor_messages_test.cpp's kExternalPosePayload) on vendor ID 20918.
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000002.000100) vcan0 10040428#80E6C5470044C0",
                                     "(1700000002.000200) vcan0 10040528#815C0038C1",
                                     "(1700000002.000300) vcan0 1003EA29#02003400B8003CC2",
                                     "(1700000002.000400) vcan0 0851B614#CA60452301EFCD83",
                                     "(1700000002.000500) vcan0 0851B614#AB000000C03F0023",
                                     "(1700000002.000600) vcan0 0851B614#0010C00000403F03",
                                     "(1700000002.000700) vcan0 0851B614#002C002C00300023",
                                     "(1700000002.000800) vcan0 0851B614#00C0BF00348043",
                                 });
  ASSERT_EQ(out.size(), 4U);
  EXPECT_EQ(out[0],
            "(1700000002.000100) vcan0 prio=16 src=40 air_data.StaticPressure tid=0 static_pressure=101325 "
            "static_pressure_variance=4");
  EXPECT_EQ(out[1],
            "(1700000002.000200) vcan0 prio=16 src=40 air_data.StaticTemperature tid=1 static_temperature=288.25 "
            "static_temperature_variance=0.5");
  EXPECT_EQ(out[2],
            "(1700000002.000300) vcan0 prio=16 src=41 ahrs.MagneticFieldStrength2 tid=2 sensor_id=2 "
            "magnetic_field_ga=[0.25,-0.5,1] magnetic_field_covariance=[]");
  EXPECT_EQ(out[3],
            "(1700000002.000400) vcan0 prio=8 src=20 windhover.ExternalPose tid=3 timestamp_usec=188900966474565 "
            "position_m=[1.5,-2.25,0.75] position_std_m=[0.0625,0.0625,0.125] yaw_rad=-1.5 yaw_std_rad=0.25 "
            "yaw_valid=true");
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

// The operator-facing transfers below were made with pack() and frames() of
// data/make_example_candump.py (python3, independent of the C++ encoder), e.g.
//   resp = pack([(0, 5), (2, 3), (f32(0.5), 32), (0, 5), (2, 3), (f32(0.25), 32), (0, 6), (2, 2),
//                (f32(10.0), 32), (0, 6), (2, 2), (f32(0.0), 32)]) + b"rate_roll_p"
//   frames(service_id(30, 11, False, 10, 101), resp, 0xA7B622F939D1A4D5, 2)
// and the anonymous Allocation with the identifier 30 << 24 | 0x2AAA << 10 | (1 & 3) << 8.

TEST(CandumpDecoder, ReassemblesAParamGetSetExchange) {
  // Node 10 asks node 101 for "rate_roll_p" (13-byte request, 3 frames); the 31-byte response comes
  // back in 5 frames: value 0.5, default 0.25, max 10, min 0 (floats in both unions). Then a set
  // of a string value (10 bytes, 2 frames).
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000003.000100) vcan0 1E0BE58A#39A0000072617482",
                                     "(1700000003.000200) vcan0 1E0BE58A#655F726F6C6C5F22",
                                     "(1700000003.000300) vcan0 1E0BE58A#7042",
                                     "(1700000003.000400) vcan0 1E0B0AE5#F2FC020000003F82",
                                     "(1700000003.000500) vcan0 1E0B0AE5#020000803E020022",
                                     "(1700000003.000600) vcan0 1E0B0AE5#0020410200000002",
                                     "(1700000003.000700) vcan0 1E0B0AE5#00726174655F7222",
                                     "(1700000003.000800) vcan0 1E0B0AE5#6F6C6C5F7042",
                                     "(1700000003.000900) vcan0 1E0BE58A#9BC3000403616283",
                                     "(1700000003.001000) vcan0 1E0BE58A#636D6F646563",
                                 });
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0],
            "(1700000003.000100) vcan0 prio=30 src=10 dst=101 param.GetSet.Request tid=2 index=0 value={empty} "
            "name=\"rate_roll_p\"");
  EXPECT_EQ(out[1],
            "(1700000003.000400) vcan0 prio=30 src=101 dst=10 param.GetSet.Response tid=2 value={real_value=0.5} "
            "default_value={real_value=0.25} max_value={real_value=10} min_value={real_value=0} "
            "name=\"rate_roll_p\"");
  EXPECT_EQ(out[2],
            "(1700000003.000900) vcan0 prio=30 src=10 dst=101 param.GetSet.Request tid=3 index=0 "
            "value={string_value=\"abc\"} name=\"mode\"");
  EXPECT_EQ(decoder.decoded_count("param.GetSet.Request"), 2U);
  EXPECT_EQ(decoder.decoded_count("param.GetSet.Response"), 1U);
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

TEST(CandumpDecoder, PrintsTheOtherOperatorServices) {
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000003.001100) vcan0 1E0AE58A#00000000000000C4",
                                     "(1700000003.001200) vcan0 1E0A0AE5#00000000000080C4",
                                     "(1700000003.001300) vcan0 1E05E58A#1E1B55CEACC5",
                                     "(1700000003.001400) vcan0 1E050AE5#80C5",
                                     "(1700000003.001500) vcan0 1E04E58A#C6",
                                     "(1700000003.001600) vcan0 1E040AE5#3788E80300000086",
                                     "(1700000003.001700) vcan0 1E040AE5#00E6030000000026",
                                     "(1700000003.001800) vcan0 1E040AE5#020000000000DC06",
                                     "(1700000003.001900) vcan0 1E040AE5#0500000000D20526",
                                     "(1700000003.002000) vcan0 1E040AE5#0000000001000006",
                                     "(1700000003.002100) vcan0 1E040AE5#00000066",
                                 });
  ASSERT_EQ(out.size(), 6U);
  EXPECT_EQ(out[0],
            "(1700000003.001100) vcan0 prio=30 src=10 dst=101 param.ExecuteOpcode.Request tid=4 opcode=0(SAVE) "
            "argument=0");
  EXPECT_EQ(out[1],
            "(1700000003.001200) vcan0 prio=30 src=101 dst=10 param.ExecuteOpcode.Response tid=4 argument=0 ok=true");
  EXPECT_EQ(out[2],
            "(1700000003.001300) vcan0 prio=30 src=10 dst=101 RestartNode.Request tid=5 "
            "magic_number=0xACCE551B1E(MAGIC_NUMBER)");
  EXPECT_EQ(out[3], "(1700000003.001400) vcan0 prio=30 src=101 dst=10 RestartNode.Response tid=5 ok=true");
  EXPECT_EQ(out[4], "(1700000003.001500) vcan0 prio=30 src=10 dst=101 GetTransportStats.Request tid=6 (no fields)");
  EXPECT_EQ(out[5],
            "(1700000003.001600) vcan0 prio=30 src=101 dst=10 GetTransportStats.Response tid=6 transfers_tx=1000 "
            "transfers_rx=998 transfer_errors=2 can_iface_stats=[{frames_tx=1500 frames_rx=1490 errors=1}]");
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

TEST(CandumpDecoder, PrintsRcInputAndAnonymousAllocation) {
  // RCInput with 8 channels (16 bytes, 3 frames, docs/dronecan.md) from node 50; a first-stage Allocation
  // request sent anonymously (discriminator 0x2AAA, dtid & 3 = 1) and the allocator's reply.
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(1700000003.002200) vcan0 10047432#8D1D020032F64087",
                                     "(1700000003.002300) vcan0 10047432#C802C1901F415827",
                                     "(1700000003.002400) vcan0 10047432#2BC2203047",
                                     "(1700000003.002500) vcan0 1EAAA900#01A0A1A2A3A4A5C0",
                                     "(1700000003.002600) vcan0 1E000101#FAA0A1A2A3A4A5C1",
                                 });
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0],
            "(1700000003.002200) vcan0 prio=16 src=50 rc.RCInput tid=7 status=2(FAILSAFE|QUALITY_TYPE_RSSI) "
            "quality=50 id=15 rcin=[100,200,300,400,500,600,700,800]");
  EXPECT_EQ(out[1],
            "(1700000003.002500) vcan0 prio=30 src=anon dynamic_node_id.Allocation tid=0 node_id=0 "
            "first_part_of_unique_id=true unique_id=A0A1A2A3A4A5");
  EXPECT_EQ(out[2],
            "(1700000003.002600) vcan0 prio=30 src=1 dynamic_node_id.Allocation tid=1 node_id=125 "
            "first_part_of_unique_id=false unique_id=A0A1A2A3A4A5");
  EXPECT_EQ(decoder.decode_error_count(), 0U);
}

TEST(CandumpDecoder, ReportsAnInvalidUnionTagAsADecodeError) {
  // A 2-byte GetSet request whose Value tag is 5 (no such field): the transfer arrives, the codec
  // refuses it.
  CandumpDecoder decoder;
  const Lines out = run(decoder, {"(6.0) vcan0 1E0BE58A#0005C0"});
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0],
            "(6.000000) vcan0 prio=30 src=10 dst=101 param.GetSet.Request tid=0 DECODE ERROR invalid_union_tag "
            "raw=0005");
  EXPECT_EQ(decoder.decode_error_count(), 1U);
}

TEST(CandumpDecoder, ReportsRejectedFramesWithTheirCounter) {
  CandumpDecoder decoder;
  const Lines out = run(decoder, {
                                     "(2.0) vcan0 10040A2A#69F5010203043389",
                                     "(2.1) vcan0 10040A2A#4C003CE55CFEFE29",  // one bit flipped
                                     "(2.2) vcan0 10040A2A#EA8C49",
                                     "(2.3) vcan0 1004D20A#010203C0",          // dtid 1234
                                     "(2.4) vcan0 07040665#FF7C0200043FFFE5",  // toggle set
                                     "(2.5) vcan0 07040665#",                  // dlc 0
                                 });
  ASSERT_EQ(out.size(), 4U);
  EXPECT_EQ(out[0],
            "(2.200000) vcan0 10040A2A#EA8C49 REJECTED bad_crc: esc.Status prio=16 src=42 tid=9 end "
            "toggle=0");
  EXPECT_EQ(out[1],
            "(2.300000) vcan0 1004D20A#010203C0 REJECTED unaccepted_type: unknown dtid=1234 message "
            "prio=16 src=10 tid=0 start end toggle=0 raw=010203");
  EXPECT_NE(out[2].find("REJECTED bad_toggle: RawCommand"), std::string::npos) << out[2];
  EXPECT_EQ(out[3], "(2.500000) vcan0 07040665# REJECTED malformed_frame");
  EXPECT_EQ(decoder.counters().count(dronecan::RxError::kBadCrc), 1U);
  EXPECT_EQ(decoder.counters().count(dronecan::RxError::kUnacceptedType), 1U);
}

TEST(CandumpDecoder, ReportsMalformedLinesByNumberAndCarriesOn) {
  CandumpDecoder decoder;
  const Lines out = run(decoder, {"garbage", "", "(3.0) vcan0 07040665#FF7C0200043FFFC5"});
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].rfind("line 1: malformed input: ", 0), 0U) << out[0];
  EXPECT_NE(out[1].find("RawCommand tid=5"), std::string::npos);
  EXPECT_EQ(decoder.malformed_lines(), 1U);
}

TEST(CandumpDecoder, ReportsAbandonedTransfers) {
  CandumpDecoder decoder;
  // Start of an esc.Status, then a new start from the same node: the first never ended.
  const Lines out = run(decoder, {"(4.0) vcan0 10040A2A#69F5010203043389", "(4.1) vcan0 10040A2A#69F501020304338A"});
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0], "(4.100000) vcan0 ABANDONED missing_frame: 1 unfinished transfer(s) dropped");
}

TEST(CandumpDecoder, SummaryCountsTypesAndRejectionKinds) {
  CandumpDecoder decoder;
  static_cast<void>(run(decoder, {"(5.0) vcan0 07040665#FF7C0200043FFFC5", "(5.1) vcan0 07040665#FF7C0200043FFFC6",
                                  "nonsense", "(5.2) vcan0 1004D20A#010203C0"}));
  const Lines summary = decoder.summary();
  EXPECT_TRUE(contains(summary, "input lines: 4 (frames 3, malformed 1"));
  EXPECT_TRUE(contains(summary, "transfers decoded: 2"));
  EXPECT_TRUE(contains(summary, "    RawCommand: 2"));
  EXPECT_TRUE(contains(summary, "    NodeStatus: 0"));
  EXPECT_TRUE(contains(summary, "    unaccepted_type: 1"));
  EXPECT_TRUE(contains(summary, "    bad_crc: 0"));
  EXPECT_TRUE(contains(summary, "    dtid=1234 message: 1 frame(s)"));
}

TEST(CandumpDecoder, DecodesTheExampleLog) {
  std::ifstream file(std::string(WINDHOVER_PROTOCOL_TEST_DATA_DIR) + "/example.candump");
  ASSERT_TRUE(file);
  Lines input;
  for (std::string line; std::getline(file, line);) {
    input.push_back(line);
  }
  CandumpDecoder decoder;
  const Lines out = run(decoder, input);
  // What make_example_candump.py puts in (see data/README.md).
  EXPECT_EQ(decoder.decoded_count("NodeStatus"), 3U);
  EXPECT_EQ(decoder.decoded_count("GetNodeInfo.Request"), 1U);
  EXPECT_EQ(decoder.decoded_count("GetNodeInfo.Response"), 1U);
  EXPECT_EQ(decoder.decoded_count("ArmingStatus"), 1U);
  EXPECT_EQ(decoder.decoded_count("RawCommand"), 3U);
  EXPECT_EQ(decoder.decoded_count("esc.Status"), 2U);
  EXPECT_EQ(decoder.decode_error_count(), 0U);
  EXPECT_EQ(decoder.malformed_lines(), 1U);
  using dronecan::RxError;
  EXPECT_EQ(decoder.counters().count(RxError::kBadCrc), 1U);
  EXPECT_EQ(decoder.counters().count(RxError::kBadToggle), 1U);
  EXPECT_EQ(decoder.counters().count(RxError::kUnacceptedType), 1U);
  EXPECT_EQ(decoder.counters().count(RxError::kMalformedFrame), 1U);
  EXPECT_EQ(decoder.counters().total_rejections(), 4U);
  EXPECT_TRUE(contains(out, "prio=7 src=10 RawCommand tid=5 cmd=[8191,-8192,4096,-1]"));
  EXPECT_TRUE(contains(out, "RawCommand tid=6 cmd=[1000,1000,1000,1000,1000]"));
  EXPECT_TRUE(contains(out, "src=101 dst=10 GetNodeInfo.Response tid=0 status={uptime_sec=12 "));
  EXPECT_TRUE(contains(out, "name=\"org.windhover.esc4\""));
  EXPECT_TRUE(contains(out, "src=102 esc.Status tid=1 error_count=2 voltage=16.703125"));
  EXPECT_TRUE(contains(out,
                       "src=101 esc.Status tid=1 error_count=0 voltage=16.796875 current=1 "
                       "temperature=313.25 rpm=4500"));
  EXPECT_TRUE(contains(out, "ArmingStatus tid=0 status=255(FULLY_ARMED)"));
  EXPECT_TRUE(contains(out, "ignored: remote frame"));
}

}  // namespace
}  // namespace windhover::tools::candump
