#include "boards/stm32h743/drivers/icm42688.hpp"

#include <cstdlib>
#include <numbers>

namespace windhover::boards::stm32h743 {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kStandardGravity = 9.80665F;  // m/s^2 per g
constexpr float kRadPerSPerLsb = kPi / (180.0F * icm42688::kGyroLsbPerDps);
constexpr float kMPerS2PerLsb = kStandardGravity / icm42688::kAccelLsbPerG;

std::int16_t be16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((static_cast<std::uint32_t>(p[0]) << 8U) | p[1]));
}

std::array<std::int32_t, 3> rotate(const AxisRotation& r, const std::array<std::int32_t, 3>& v) {
  std::array<std::int32_t, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
  }
  return out;
}

}  // namespace

bool valid_rotation(const AxisRotation& r) {
  std::array<int, 3> column_hits{};
  for (std::size_t i = 0; i < 3; ++i) {
    int row_hits = 0;
    for (std::size_t j = 0; j < 3; ++j) {
      const int e = r[i][j];
      if (e != 0 && e != 1 && e != -1) {
        return false;
      }
      if (e != 0) {
        ++row_hits;
        ++column_hits[j];
      }
    }
    if (row_hits != 1) {
      return false;
    }
  }
  return column_hits[0] == 1 && column_hits[1] == 1 && column_hits[2] == 1;
}

const char* icm42688_register_name(std::uint8_t address) {
  using namespace icm42688;
  switch (address) {
    case kDeviceConfig:
      return "DEVICE_CONFIG";
    case kIntConfig:
      return "INT_CONFIG";
    case kFifoConfig:
      return "FIFO_CONFIG";
    case kIntStatus:
      return "INT_STATUS";
    case kFifoCountH:
      return "FIFO_COUNTH";
    case kFifoCountL:
      return "FIFO_COUNTL";
    case kFifoData:
      return "FIFO_DATA";
    case kSignalPathReset:
      return "SIGNAL_PATH_RESET";
    case kIntfConfig0:
      return "INTF_CONFIG0";
    case kPwrMgmt0:
      return "PWR_MGMT0";
    case kGyroConfig0:
      return "GYRO_CONFIG0";
    case kAccelConfig0:
      return "ACCEL_CONFIG0";
    case kGyroAccelConfig0:
      return "GYRO_ACCEL_CONFIG0";
    case kFifoConfig1:
      return "FIFO_CONFIG1";
    case kFifoConfig2:
      return "FIFO_CONFIG2";
    case kFifoConfig3:
      return "FIFO_CONFIG3";
    case kIntConfig0:
      return "INT_CONFIG0";
    case kIntConfig1:
      return "INT_CONFIG1";
    case kIntSource0:
      return "INT_SOURCE0";
    case kWhoAmI:
      return "WHO_AM_I";
    case kRegBankSel:
      return "REG_BANK_SEL";
    default:
      return "?";
  }
}

std::array<Icm42688Write, kIcm42688ConfigWrites> icm42688_config_writes(const Icm42688Config& c) {
  using namespace icm42688;
  const auto u8 = [](unsigned v) { return static_cast<std::uint8_t>(v); };
  const std::uint8_t odr = odr_code(c.odr);
  const unsigned wm = c.records_per_interrupt;
  return {{
      // SPI only, FIFO count in records, big-endian count and data (as the parser reads them).
      {kIntfConfig0, u8(kFifoCountRecords | kFifoCountBigEndian | kSensorDataBigEndian | kUiSifsI2cDisabled)},
      {kGyroConfig0, u8((kGyroFs2000Dps << kFsSelShift) | odr)},
      {kAccelConfig0, u8((kAccelFs16G << kFsSelShift) | odr)},
      {kGyroAccelConfig0,
       u8((static_cast<unsigned>(c.accel_filter) << kAccelFiltShift) | static_cast<unsigned>(c.gyro_filter))},
      // Packet 3: accel + gyro + temperature (+ the timestamp the packet always carries).
      {kFifoConfig1, u8(kFifoWmGtTh | kFifoTempEn | kFifoGyroEn | kFifoAccelEn)},
      {kFifoConfig2, u8(wm & 0xFFU)},
      {kFifoConfig3, u8((wm >> 8U) & 0x0FU)},
      {kFifoConfig, kFifoModeStream},
      {kIntConfig, u8(kInt1ActiveHigh | kInt1PushPull)},  // pulsed (INT1_MODE 0)
      {kIntConfig0, kFifoThsClearOnFifoRead},
      {kIntConfig1, u8(kIntTpulse8us | kIntTdeassertDisable)},  // INT_ASYNC_RESET cleared
      {kIntSource0, kFifoThsInt1},
  }};
}

PacketStatus decode_packet3(std::span<const std::uint8_t, icm42688::kPacket3Bytes> packet, const AxisRotation& rotation,
                            hal::ImuSample& out) {
  using namespace icm42688;
  const std::uint8_t header = packet[0];
  if ((header & kHeaderMsg) != 0U) {
    return PacketStatus::kEmpty;
  }
  if ((header & (kHeaderAccel | kHeaderGyro | kHeader20)) != (kHeaderAccel | kHeaderGyro)) {
    return PacketStatus::kBadHeader;
  }
  std::array<std::int32_t, 3> accel{};
  std::array<std::int32_t, 3> gyro{};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::int16_t a = be16(&packet[1U + 2U * i]);
    const std::int16_t g = be16(&packet[7U + 2U * i]);
    if (a == kInvalidSample || g == kInvalidSample) {
      return PacketStatus::kInvalidSample;
    }
    accel[i] = a;
    gyro[i] = g;
  }
  // Signed permutation on the integers (exact), one scale per sensor.
  const auto body_accel = rotate(rotation, accel);
  const auto body_gyro = rotate(rotation, gyro);
  for (std::size_t i = 0; i < 3; ++i) {
    out.gyro_rad_s[i] = static_cast<float>(body_gyro[i]) * kRadPerSPerLsb;
    out.accel_m_s2[i] = static_cast<float>(body_accel[i]) * kMPerS2PerLsb;
  }
  return PacketStatus::kOk;
}

// The template compiled with the firmware flags and emitted (the image does not use it yet, so
// the linker leaves it out; its size and stack depth are in this object's .su file).
namespace compile_check {
struct NullSpi {  // reads a volatile "bus" so that no path folds away
  volatile std::uint8_t bus{0};
  bool transfer(std::span<const std::uint8_t> /*tx*/, std::span<std::uint8_t> rx) {
    for (auto& b : rx) {
      b = bus;
    }
    return bus != 0U;
  }
};
struct NullDelay {
  void delay_us(std::uint32_t /*us*/) {}
};
static_assert(hal::ImuInput<Icm42688<NullSpi, NullDelay>>);
}  // namespace compile_check
template class Icm42688<compile_check::NullSpi, compile_check::NullDelay>;

}  // namespace windhover::boards::stm32h743
