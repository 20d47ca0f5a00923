#include "tools/candump/message_table.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "firmware/protocol/messages/standard_types.hpp"
#include "tools/candump/candump_line.hpp"

namespace windhover::tools::candump {
namespace {

using namespace windhover::dronecan;

template <typename Range, typename Format>
std::string join(const Range& range, Format&& format) {
  std::string text = "[";
  bool first = true;
  for (const auto& element : range) {
    text += first ? "" : ",";
    text += format(element);
    first = false;
  }
  return text + "]";
}

std::string floats(std::span<const float> values) { return join(values, format_float); }

std::string hex64(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llX", static_cast<unsigned long long>(value));
  return text;
}

std::string hex32(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", value);
  return text;
}

const char* health_name(std::uint8_t health) {
  static constexpr std::array<const char*, 4> kNames{"OK", "WARNING", "ERROR", "CRITICAL"};
  return health < kNames.size() ? kNames[health] : "?";
}

const char* mode_name(std::uint8_t mode) {
  switch (mode) {
    case NodeStatus::kModeOperational:
      return "OPERATIONAL";
    case NodeStatus::kModeInitialization:
      return "INITIALIZATION";
    case NodeStatus::kModeMaintenance:
      return "MAINTENANCE";
    case NodeStatus::kModeSoftwareUpdate:
      return "SOFTWARE_UPDATE";
    case NodeStatus::kModeOffline:
      return "OFFLINE";
    default:
      return "RESERVED";
  }
}

// ---- one format_fields() per type: every field, DSDL names, in DSDL order.

std::string format_fields(const NodeStatus& m) {
  return "uptime_sec=" + std::to_string(m.uptime_sec) + " health=" + std::to_string(m.health) + "(" +
         health_name(m.health) + ") mode=" + std::to_string(m.mode) + "(" + mode_name(m.mode) +
         ") sub_mode=" + std::to_string(m.sub_mode) +
         " vendor_specific_status_code=" + std::to_string(m.vendor_specific_status_code);
}

std::string format_fields(const GetNodeInfoRequest& /*m*/) { return "(no fields)"; }

std::string format_fields(const GetNodeInfoResponse& m) {
  const SoftwareVersion& sw = m.software_version;
  const HardwareVersion& hw = m.hardware_version;
  return "status={" + format_fields(m.status) + "} software_version={major=" + std::to_string(sw.major) +
         " minor=" + std::to_string(sw.minor) + " optional_field_flags=" + std::to_string(sw.optional_field_flags) +
         " vcs_commit=" + hex32(sw.vcs_commit) + " image_crc=" + hex64(sw.image_crc) +
         "} hardware_version={major=" + std::to_string(hw.major) + " minor=" + std::to_string(hw.minor) +
         " unique_id=" + to_hex(hw.unique_id.data(), hw.unique_id.size()) + " certificate_of_authenticity=" +
         (hw.certificate_of_authenticity.empty()
              ? std::string("(empty)")
              : to_hex(hw.certificate_of_authenticity.begin(), hw.certificate_of_authenticity.size())) +
         "} name=\"" + std::string(m.name.view()) + "\"";
}

std::string format_fields(const EscRawCommand& m) {
  return "cmd=" + join(m.cmd, [](std::int16_t c) { return std::to_string(c); });
}

std::string format_fields(const EscStatus& m) {
  return "error_count=" + std::to_string(m.error_count) + " voltage=" + format_float(m.voltage) +
         " current=" + format_float(m.current) + " temperature=" + format_float(m.temperature) +
         " rpm=" + std::to_string(m.rpm) + " power_rating_pct=" + std::to_string(m.power_rating_pct) +
         " esc_index=" + std::to_string(m.esc_index);
}

std::string format_fields(const ArmingStatus& m) {
  const char* meaning = m.status == ArmingStatus::kStatusDisarmed     ? "DISARMED"
                        : m.status == ArmingStatus::kStatusFullyArmed ? "FULLY_ARMED"
                                                                      : "PARTIALLY_ARMED";
  return "status=" + std::to_string(m.status) + "(" + meaning + ")";
}

std::string format_fields(const AhrsSolution& m) {
  return "timestamp_usec=" + std::to_string(m.timestamp_usec) + " orientation_xyzw=" + floats(m.orientation_xyzw) +
         " orientation_covariance=" + floats(m.orientation_covariance.span()) +
         " angular_velocity=" + floats(m.angular_velocity) +
         " angular_velocity_covariance=" + floats(m.angular_velocity_covariance.span()) +
         " linear_acceleration=" + floats(m.linear_acceleration) +
         " linear_acceleration_covariance=" + floats(m.linear_acceleration_covariance.span());
}

std::string format_fields(const VehicleState& m) {
  return "sequence=" + std::to_string(m.sequence) + " position_m=" + floats(m.position_m) + " velocity_m_s=" + floats(m.velocity_m_s) +
         " attitude_rad=" + floats(m.attitude_rad) + " body_rate_rad_s=" + floats(m.body_rate_rad_s) +
         " flags=" + std::to_string(m.flags) + ((m.flags & VehicleState::kFlagValid) != 0 ? "(VALID)" : "(INVALID)");
}

template <typename Message>
MessageCodec codec_for(std::string_view display_name) {
  return MessageCodec{accepted_type_of<Message>(), Message::kName, display_name,
                      [](std::span<const std::uint8_t> payload, CodecError& error) {
                        Message message{};
                        error = decode(payload, message);
                        return error == CodecError::kNone ? format_fields(message) : std::string{};
                      }};
}

}  // namespace

std::string format_float(float value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0F ? "inf" : "-inf";
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

std::span<const MessageCodec> standard_codecs() {
  static const std::array kCodecs{
      codec_for<NodeStatus>("NodeStatus"),
      codec_for<GetNodeInfoRequest>("GetNodeInfo.Request"),
      codec_for<GetNodeInfoResponse>("GetNodeInfo.Response"),
      codec_for<EscRawCommand>("RawCommand"),
      codec_for<EscStatus>("esc.Status"),
      codec_for<ArmingStatus>("ArmingStatus"),
      codec_for<AhrsSolution>("ahrs.Solution"),
      codec_for<VehicleState>("windhover.VehicleState"),
  };
  return kCodecs;
}

const MessageCodec* find_codec(std::span<const MessageCodec> codecs, std::uint16_t data_type_id, TransferKind kind) {
  for (const MessageCodec& codec : codecs) {
    if (codec.accepted.data_type_id == data_type_id && codec.accepted.kind == kind) {
      return &codec;
    }
  }
  return nullptr;
}

}  // namespace windhover::tools::candump
