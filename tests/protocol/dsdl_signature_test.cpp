// windhover-dsdl-signature's library: reproduces every signature and bit length of docs/dronecan.md from
// the DSDL text, and pins the constants of the C++ message types to the DSDL they implement.
#include "tools/candump/dsdl_signature.hpp"

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "firmware/protocol/crc.hpp"
#include "firmware/protocol/messages/standard_types.hpp"

namespace windhover::tools::dsdl {
namespace {

namespace fs = std::filesystem;

struct FactsRow {
  const char* full_name;
  std::optional<std::uint16_t> data_type_id;
  std::uint64_t signature;
  std::size_t max_bits;  // message, or service response
  std::size_t min_bits;
  std::size_t request_max_bits;  // services only
  std::size_t request_min_bits;
};

// Both tables of docs/dronecan.md, verbatim, for the types whose .uavcan file is in firmware/protocol/dsdl/.
const std::array kFacts{
    FactsRow{"uavcan.protocol.NodeStatus", 341, 0x0F0868D0C1A7C6F1ULL, 56, 56, 0, 0},
    FactsRow{"uavcan.protocol.GetNodeInfo", 1, 0xEE468A8121C46A9EULL, 3015, 320, 0, 0},
    FactsRow{"uavcan.equipment.esc.RawCommand", 1030, 0x217F5C87D7EC951DULL, 285, 0, 0, 0},
    FactsRow{"uavcan.equipment.esc.Status", 1034, 0xA9AF28AEA2FBB254ULL, 110, 110, 0, 0},
    FactsRow{"uavcan.equipment.ahrs.Solution", 1000, 0x72A63A3C6F41FA9BULL, 668, 224, 0, 0},
    FactsRow{"uavcan.equipment.ahrs.RawIMU", 1003, 0x8280632C40E574B5ULL, 958, 376, 0, 0},
    FactsRow{"uavcan.equipment.gnss.Fix2", 1063, 0xCA41E7000F37435FULL, 1769, 394, 0, 0},
    FactsRow{"uavcan.equipment.safety.ArmingStatus", 1100, 0x8700F375556A8003ULL, 8, 8, 0, 0},
    FactsRow{"uavcan.equipment.actuator.ArrayCommand", 1010, 0xD8A7486238EC3AF3ULL, 484, 0, 0, 0},
    FactsRow{"uavcan.protocol.param.GetSet", 11, 0xA7B622F939D1A4D5ULL, 2967, 32, 1791, 16},
    FactsRow{"uavcan.equipment.air_data.StaticPressure", 1028, 0xCDC7C43412BDC89AULL, 48, 48, 0, 0},
    FactsRow{"uavcan.equipment.range_sensor.Measurement", 1050, 0x68FFFE70FC771952ULL, 120, 120, 0, 0},
    FactsRow{"uavcan.protocol.debug.LogMessage", 16383, 0xD654A48E0C049D75ULL, 983, 3, 0, 0},
    FactsRow{"uavcan.protocol.dynamic_node_id.Allocation", 1, 0x0B2A812620A11D40ULL, 141, 8, 0, 0},
    FactsRow{"uavcan.equipment.ahrs.MagneticFieldStrength2", 1002, 0xB6AC0C442430297EULL, 204, 56, 0, 0},
    FactsRow{"uavcan.equipment.air_data.StaticTemperature", 1029, 0x49272A6477D96271ULL, 32, 32, 0, 0},
    FactsRow{"uavcan.protocol.HardwareVersion", std::nullopt, 0x0AD5C4C933F4A0C4ULL, 2192, 144, 0, 0},
    FactsRow{"uavcan.protocol.SoftwareVersion", std::nullopt, 0xDD46FD376527FEA1ULL, 120, 120, 0, 0},
    FactsRow{"uavcan.equipment.gnss.ECEFPositionVelocity", std::nullopt, 0x24A5DA4ABEE3A248ULL, 792, 210, 0, 0},
    FactsRow{"uavcan.Timestamp", std::nullopt, 0x05BD0B5C81087E0DULL, 56, 56, 0, 0},
    FactsRow{"uavcan.CoarseOrientation", std::nullopt, 0x271BA10B0DAC9E52ULL, 16, 16, 0, 0},
    FactsRow{"uavcan.equipment.actuator.Command", std::nullopt, 0x8D9A6A920C1D616CULL, 32, 32, 0, 0},
    FactsRow{"uavcan.protocol.param.Value", std::nullopt, 0x29F14BF484727267ULL, 1035, 3, 0, 0},
    FactsRow{"uavcan.protocol.param.NumericValue", std::nullopt, 0x0DA6D6FEA22E3587ULL, 66, 2, 0, 0},
    FactsRow{"uavcan.protocol.param.Empty", std::nullopt, 0x6C4D0E8EF37361DFULL, 0, 0, 0, 0},
    FactsRow{"uavcan.protocol.debug.LogLevel", std::nullopt, 0x711BF141AF572346ULL, 3, 3, 0, 0},
    FactsRow{"dronecan.sensors.rc.RCInput", 1140, 0x771555E596AAB4CFULL, 418, 28, 0, 0},
    FactsRow{"uavcan.protocol.param.ExecuteOpcode", 10, 0x3B131AC5EB69D2CDULL, 49, 49, 56, 56},
    FactsRow{"uavcan.protocol.RestartNode", 5, 0x569E05394A3017F0ULL, 1, 1, 40, 40},
    FactsRow{"uavcan.protocol.GetTransportStats", 4, 0xBE6F76A7EC312B04ULL, 578, 144, 0, 0},
    FactsRow{"uavcan.protocol.CANIfaceStats", std::nullopt, 0x13B106F0C44CA350ULL, 144, 144, 0, 0},
};

NamespaceSet standard_namespaces() { return NamespaceSet::from_dsdl_dir(WINDHOVER_DSDL_DIR); }

TEST(DsdlSignature, ReproducesEveryTypeInFacts) {
  NamespaceSet namespaces = standard_namespaces();
  for (const FactsRow& row : kFacts) {
    SCOPED_TRACE(row.full_name);
    const TypeInfo& info = namespaces.type(row.full_name);
    EXPECT_EQ(info.data_type_signature, row.signature);
    EXPECT_EQ(info.default_data_type_id, row.data_type_id);
    const StructLayout& main = info.service ? info.response : info.message_or_request;
    EXPECT_EQ(main.max_bits, row.max_bits);
    EXPECT_EQ(main.min_bits, row.min_bits);
    if (info.service) {
      EXPECT_EQ(info.message_or_request.max_bits, row.request_max_bits);
      EXPECT_EQ(info.message_or_request.min_bits, row.request_min_bits);
    }
  }
}

TEST(DsdlSignature, ReproducesFactsSeedsThroughTheFirmwareCrc) {
  NamespaceSet namespaces = standard_namespaces();
  EXPECT_EQ(dronecan::transfer_crc_seed(namespaces.type("uavcan.equipment.esc.RawCommand").data_type_signature),
            0xE4B8U);
  EXPECT_EQ(dronecan::transfer_crc_seed(namespaces.type("uavcan.protocol.GetNodeInfo").data_type_signature), 0xD9A7U);
}

template <typename Message>
void expect_constants_match(const TypeInfo& info, const StructLayout& layout) {
  SCOPED_TRACE(std::string(Message::kName));
  EXPECT_EQ(Message::kSignature, info.data_type_signature);
  ASSERT_TRUE(info.default_data_type_id);
  EXPECT_EQ(Message::kDataTypeId, *info.default_data_type_id);
  EXPECT_EQ(Message::kMaxPayloadBytes, layout.max_payload_bytes());
  EXPECT_EQ(Message::kMinPayloadBytes, layout.min_payload_bytes);
}

TEST(DsdlSignature, PinsTheConstantsOfTheCppMessageTypes) {
  using namespace windhover::dronecan;
  NamespaceSet namespaces = standard_namespaces();
  const TypeInfo& node_status = namespaces.type("uavcan.protocol.NodeStatus");
  expect_constants_match<NodeStatus>(node_status, node_status.message_or_request);
  const TypeInfo& node_info = namespaces.type("uavcan.protocol.GetNodeInfo");
  expect_constants_match<GetNodeInfoRequest>(node_info, node_info.message_or_request);
  expect_constants_match<GetNodeInfoResponse>(node_info, node_info.response);
  const TypeInfo& raw = namespaces.type("uavcan.equipment.esc.RawCommand");
  expect_constants_match<EscRawCommand>(raw, raw.message_or_request);
  const TypeInfo& status = namespaces.type("uavcan.equipment.esc.Status");
  expect_constants_match<EscStatus>(status, status.message_or_request);
  const TypeInfo& arming = namespaces.type("uavcan.equipment.safety.ArmingStatus");
  expect_constants_match<ArmingStatus>(arming, arming.message_or_request);
  const TypeInfo& solution = namespaces.type("uavcan.equipment.ahrs.Solution");
  expect_constants_match<AhrsSolution>(solution, solution.message_or_request);
  const TypeInfo& state = namespaces.type("windhover.sil.VehicleState");
  expect_constants_match<VehicleState>(state, state.message_or_request);
  EXPECT_EQ(VehicleState::kSignature, 0xEA1BC4ED7EFAB876ULL);
  EXPECT_EQ(state.data_type_signature, VehicleState::kSignature);
  const TypeInfo& raw_imu = namespaces.type("uavcan.equipment.ahrs.RawIMU");
  expect_constants_match<RawImu>(raw_imu, raw_imu.message_or_request);
  const TypeInfo& pressure = namespaces.type("uavcan.equipment.air_data.StaticPressure");
  expect_constants_match<StaticPressure>(pressure, pressure.message_or_request);
  const TypeInfo& temperature = namespaces.type("uavcan.equipment.air_data.StaticTemperature");
  expect_constants_match<StaticTemperature>(temperature, temperature.message_or_request);
  const TypeInfo& magnetic = namespaces.type("uavcan.equipment.ahrs.MagneticFieldStrength2");
  expect_constants_match<MagneticFieldStrength2>(magnetic, magnetic.message_or_request);
  const TypeInfo& fix2 = namespaces.type("uavcan.equipment.gnss.Fix2");
  expect_constants_match<GnssFix2>(fix2, fix2.message_or_request);
  EXPECT_EQ(EcefPositionVelocity::kSignature,
            namespaces.type("uavcan.equipment.gnss.ECEFPositionVelocity").data_type_signature);
  const TypeInfo& pose = namespaces.type("windhover.sil.ExternalPose");
  expect_constants_match<ExternalPose>(pose, pose.message_or_request);
  // The vendor signature as windhover-dsdl-signature printed it when the type was added (and as an
  // independent python3 implementation of the algorithm gives): a change of the .uavcan file's
  // fields fails here, not only on the bus.
  EXPECT_EQ(ExternalPose::kSignature, 0x2FDA981EA118B8FBULL);
  EXPECT_EQ(pose.message_or_request.max_bits, 256U);
  EXPECT_EQ(SoftwareVersion::kSignature, namespaces.type("uavcan.protocol.SoftwareVersion").data_type_signature);
  EXPECT_EQ(HardwareVersion::kSignature, namespaces.type("uavcan.protocol.HardwareVersion").data_type_signature);
}

TEST(DsdlSignature, PinsTheConstantsOfTheOperatorTypes) {
  using namespace windhover::dronecan;
  NamespaceSet namespaces = standard_namespaces();
  const TypeInfo& get_set = namespaces.type("uavcan.protocol.param.GetSet");
  expect_constants_match<ParamGetSetRequest>(get_set, get_set.message_or_request);
  expect_constants_match<ParamGetSetResponse>(get_set, get_set.response);
  EXPECT_EQ(ParamValue::kSignature, namespaces.type("uavcan.protocol.param.Value").data_type_signature);
  EXPECT_EQ(ParamNumericValue::kSignature, namespaces.type("uavcan.protocol.param.NumericValue").data_type_signature);
  const TypeInfo& opcode = namespaces.type("uavcan.protocol.param.ExecuteOpcode");
  expect_constants_match<ParamExecuteOpcodeRequest>(opcode, opcode.message_or_request);
  expect_constants_match<ParamExecuteOpcodeResponse>(opcode, opcode.response);
  const TypeInfo& restart = namespaces.type("uavcan.protocol.RestartNode");
  expect_constants_match<RestartNodeRequest>(restart, restart.message_or_request);
  expect_constants_match<RestartNodeResponse>(restart, restart.response);
  const TypeInfo& stats = namespaces.type("uavcan.protocol.GetTransportStats");
  expect_constants_match<GetTransportStatsRequest>(stats, stats.message_or_request);
  expect_constants_match<GetTransportStatsResponse>(stats, stats.response);
  EXPECT_EQ(CanIfaceStats::kSignature, namespaces.type("uavcan.protocol.CANIfaceStats").data_type_signature);
  EXPECT_EQ(CanIfaceStats::kBits, namespaces.type("uavcan.protocol.CANIfaceStats").message_or_request.max_bits);
  const TypeInfo& rc = namespaces.type("dronecan.sensors.rc.RCInput");
  expect_constants_match<RcInput>(rc, rc.message_or_request);
  const TypeInfo& allocation = namespaces.type("uavcan.protocol.dynamic_node_id.Allocation");
  expect_constants_match<DynamicNodeIdAllocation>(allocation, allocation.message_or_request);
  // The union tags: a 3-bit tag and 5 fields (Value), a 2-bit tag and 3 fields (NumericValue).
  EXPECT_EQ(namespaces.type("uavcan.protocol.param.Value").message_or_request.min_bits, ParamValue::kTagBits);
  EXPECT_EQ(namespaces.type("uavcan.protocol.param.NumericValue").message_or_request.min_bits,
            ParamNumericValue::kTagBits);
}

TEST(DsdlSignature, ReadsTheDronecanRootNamespaceAndUnions) {
  NamespaceSet namespaces = standard_namespaces();
  EXPECT_EQ(namespaces.type("dronecan.sensors.rc.RCInput").normalized_definition,
            "dronecan.sensors.rc.RCInput\n"
            "saturated uint16 status\n"
            "saturated uint8 quality\n"
            "saturated uint4 id\n"
            "saturated uint12[<=32] rcin");
  EXPECT_EQ(namespaces.type("uavcan.protocol.param.NumericValue").normalized_definition,
            "uavcan.protocol.param.NumericValue\n"
            "@union\n"
            "uavcan.protocol.param.Empty empty\n"
            "saturated int64 integer_value\n"
            "saturated float32 real_value");
}

TEST(DsdlSignature, NormalisesTheDefinitionText) {
  // UAVCAN v0 spec 3.4: full name, then fields with explicit cast modes; comments, constants
  // and blank lines gone.
  NamespaceSet namespaces = standard_namespaces();
  EXPECT_EQ(namespaces.type("uavcan.protocol.NodeStatus").normalized_definition,
            "uavcan.protocol.NodeStatus\n"
            "saturated uint32 uptime_sec\n"
            "saturated uint2 health\n"
            "saturated uint3 mode\n"
            "saturated uint3 sub_mode\n"
            "saturated uint16 vendor_specific_status_code");
  EXPECT_EQ(namespaces.type("uavcan.protocol.GetNodeInfo").normalized_definition,
            "uavcan.protocol.GetNodeInfo\n"
            "---\n"
            "uavcan.protocol.NodeStatus status\n"
            "uavcan.protocol.SoftwareVersion software_version\n"
            "uavcan.protocol.HardwareVersion hardware_version\n"
            "saturated uint8[<=80] name");
  EXPECT_EQ(namespaces.type("uavcan.Timestamp").normalized_definition, "uavcan.Timestamp\ntruncated uint56 usec");
}

// A scratch vendor namespace, the way the Windhover state message will be added.
class VendorNamespace : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("windhover_dsdl_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()) /
            "windhover";
    fs::remove_all(root_.parent_path());
    fs::create_directories(root_ / "sub");
  }
  void TearDown() override { fs::remove_all(root_.parent_path()); }

  fs::path write(const std::string& relative, const std::string& text) {
    const fs::path path = root_ / relative;
    std::ofstream(path) << text;
    return path;
  }

  std::uint64_t signature_of(const std::string& text) {
    const fs::path file = write("20000.Probe.uavcan", text);
    NamespaceSet namespaces({fs::path(WINDHOVER_DSDL_DIR) / "uavcan", root_});
    return namespaces.type_of_file(file).data_type_signature;
  }

  fs::path root_;
};

TEST_F(VendorNamespace, FoldsNestedStandardTypesAndReadsTheIdFromTheFileName) {
  const fs::path file = write("20000.State.uavcan",
                              "# vendor state\n"
                              "uavcan.protocol.NodeStatus node\n"
                              "float16[3] rate_rad_s\n");
  NamespaceSet namespaces({fs::path(WINDHOVER_DSDL_DIR) / "uavcan", root_});
  const TypeInfo& info = namespaces.type_of_file(file);
  EXPECT_EQ(info.full_name, "windhover.State");
  EXPECT_EQ(info.default_data_type_id, 20000);
  EXPECT_EQ(info.message_or_request.max_bits, 56U + 48U);
  // Folding: not the plain CRC of the text once a nested type is present.
  EXPECT_NE(info.data_type_signature, info.dsdl_signature);
}

TEST_F(VendorNamespace, CommentsConstantsAndBlankLinesDoNotChangeTheSignature) {
  const std::uint64_t plain = signature_of("uint8 a\nint14[<=4] b\n");
  EXPECT_EQ(signature_of("# header\n\nuint8 a   # comment\nuint8 K = 3\n\nint14[<=4] b\n"), plain);
  EXPECT_EQ(signature_of("saturated uint8 a\nint14[<5] b\n"), plain);   // [<5] is [<=4]
  EXPECT_NE(signature_of("truncated uint8 a\nint14[<=4] b\n"), plain);  // cast mode counts
  EXPECT_NE(signature_of("uint8 a\nint14[<=4] c\n"), plain);            // names count
}

TEST_F(VendorNamespace, ResolvesRelativeNamesInTheSameNamespace) {
  write("sub/Inner.uavcan", "uint8 x\n");
  const fs::path outer = write("sub/Outer.uavcan", "Inner inner\nvoid3\nbool flag\n");
  NamespaceSet namespaces({root_});
  const TypeInfo& info = namespaces.type_of_file(outer);
  EXPECT_EQ(info.normalized_definition, "windhover.sub.Outer\nwindhover.sub.Inner inner\nvoid3\nsaturated bool flag");
  EXPECT_EQ(info.message_or_request.max_bits, 12U);
}

TEST_F(VendorNamespace, ReportsErrorsWithFileAndLine) {
  const fs::path bad = write("Bad.uavcan", "uint8 a\nuint65 b\n");
  const fs::path missing = write("Missing.uavcan", "NoSuchType x\n");
  NamespaceSet namespaces({root_});
  try {
    static_cast<void>(namespaces.type_of_file(bad));
    FAIL() << "expected a DsdlError";
  } catch (const DsdlError& error) {
    EXPECT_NE(std::string(error.what()).find("Bad.uavcan:2"), std::string::npos) << error.what();
  }
  EXPECT_THROW(static_cast<void>(namespaces.type_of_file(missing)), DsdlError);
  EXPECT_THROW(static_cast<void>(namespaces.type("windhover.Absent")), DsdlError);
}

}  // namespace
}  // namespace windhover::tools::dsdl
