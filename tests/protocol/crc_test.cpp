// CRC-16-CCITT-FALSE, CRC-64-WE and the per-type CRC seeds.
#include "firmware/protocol/crc.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>

namespace windhover::dronecan {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

// Check values of the catalogue of parametrised CRC algorithms (Greg Cook's "CRC RevEng"):
// CRC-16/IBM-3740 (a.k.a. CCITT-FALSE) "123456789" -> 0x29B1 (also python3
// binascii.crc_hqx(b"123456789", 0xFFFF)); CRC-64/WE "123456789" -> 0x62EC59E3F1A4F00A.
TEST(Crc16, MatchesCatalogueCheckValue) { EXPECT_EQ(crc16_add(kCrc16Initial, bytes_of("123456789")), 0x29B1U); }

TEST(Crc64We, MatchesCatalogueCheckValue) {
  Crc64We crc;
  crc.add(bytes_of("123456789"));
  EXPECT_EQ(crc.value(), 0x62EC59E3F1A4F00AULL);
}

TEST(Crc64We, ExtendingAFinishedValueContinuesTheSameCrc) {
  Crc64We first;
  first.add(bytes_of("1234"));
  Crc64We continued = Crc64We::extending(first.value());
  continued.add(bytes_of("56789"));
  EXPECT_EQ(continued.value(), 0x62EC59E3F1A4F00AULL);
}

struct SeedCase {
  const char* type;
  std::uint64_t signature;
  std::uint16_t seed;
};

// Every (signature, CRC seed) pair of the first table of docs/dronecan.md.
constexpr std::array kFactsSeeds{
    SeedCase{"uavcan.protocol.NodeStatus", 0x0F0868D0C1A7C6F1ULL, 0xBE5FU},
    SeedCase{"uavcan.protocol.GetNodeInfo", 0xEE468A8121C46A9EULL, 0xD9A7U},
    SeedCase{"uavcan.equipment.esc.RawCommand", 0x217F5C87D7EC951DULL, 0xE4B8U},
    SeedCase{"uavcan.equipment.esc.Status", 0xA9AF28AEA2FBB254ULL, 0x1591U},
    SeedCase{"uavcan.equipment.ahrs.Solution", 0x72A63A3C6F41FA9BULL, 0x2055U},
    SeedCase{"uavcan.equipment.ahrs.RawIMU", 0x8280632C40E574B5ULL, 0x4E3EU},
    SeedCase{"uavcan.equipment.gnss.Fix2", 0xCA41E7000F37435FULL, 0xC798U},
    SeedCase{"uavcan.equipment.safety.ArmingStatus", 0x8700F375556A8003ULL, 0x1890U},
    SeedCase{"uavcan.equipment.actuator.ArrayCommand", 0xD8A7486238EC3AF3ULL, 0x5E37U},
    SeedCase{"uavcan.protocol.param.GetSet", 0xA7B622F939D1A4D5ULL, 0xFB10U},
    SeedCase{"uavcan.equipment.air_data.StaticPressure", 0xCDC7C43412BDC89AULL, 0xEBF4U},
    SeedCase{"uavcan.equipment.range_sensor.Measurement", 0x68FFFE70FC771952ULL, 0x049CU},
    SeedCase{"uavcan.protocol.debug.LogMessage", 0xD654A48E0C049D75ULL, 0x4570U},
    SeedCase{"uavcan.protocol.dynamic_node_id.Allocation", 0x0B2A812620A11D40ULL, 0xF258U},
};

TEST(TransferCrcSeed, MatchesFactsForEveryType) {
  for (const SeedCase& c : kFactsSeeds) {
    EXPECT_EQ(transfer_crc_seed(c.signature), c.seed) << c.type;
  }
}

// Seeds are compile-time constants.
static_assert(transfer_crc_seed(0x217F5C87D7EC951DULL) == 0xE4B8U);
static_assert(transfer_crc_seed(0xA9AF28AEA2FBB254ULL) == 0x1591U);

TEST(TransferCrc, IsTheSeedCarriedOnOverThePayload) {
  // esc.Status payload of messages_test.cpp; CRC 0xF569 computed independently with
  // python3 binascii.crc_hqx(struct.pack('<Q', 0xA9AF28AEA2FBB254) + payload, 0xFFFF).
  const std::array<std::uint8_t, 14> payload{0x01, 0x02, 0x03, 0x04, 0x33, 0x4C, 0x00,
                                             0x3C, 0xE5, 0x5C, 0xFE, 0xFF, 0xEA, 0x8C};
  EXPECT_EQ(transfer_crc(0xA9AF28AEA2FBB254ULL, payload), 0xF569U);
}

}  // namespace
}  // namespace windhover::dronecan
