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
  return "sequence=" + std::to_string(m.sequence) + " position_m=" + floats(m.position_m) +
         " velocity_m_s=" + floats(m.velocity_m_s) + " attitude_rad=" + floats(m.attitude_rad) +
         " body_rate_rad_s=" + floats(m.body_rate_rad_s) + " flags=" + std::to_string(m.flags) +
         ((m.flags & VehicleState::kFlagValid) != 0 ? "(VALID)" : "(INVALID)");
}

std::string format_fields(const RawImu& m) {
  return "timestamp_usec=" + std::to_string(m.timestamp_usec) +
         " integration_interval=" + format_float(m.integration_interval) +
         " rate_gyro_latest=" + floats(m.rate_gyro_latest) + " rate_gyro_integral=" + floats(m.rate_gyro_integral) +
         " accelerometer_latest=" + floats(m.accelerometer_latest) +
         " accelerometer_integral=" + floats(m.accelerometer_integral) + " covariance=" + floats(m.covariance.span());
}

std::string format_fields(const StaticPressure& m) {
  return "static_pressure=" + format_float(m.static_pressure) +
         " static_pressure_variance=" + format_float(m.static_pressure_variance);
}

std::string format_fields(const StaticTemperature& m) {
  return "static_temperature=" + format_float(m.static_temperature) +
         " static_temperature_variance=" + format_float(m.static_temperature_variance);
}

std::string format_fields(const MagneticFieldStrength2& m) {
  return "sensor_id=" + std::to_string(m.sensor_id) + " magnetic_field_ga=" + floats(m.magnetic_field_ga) +
         " magnetic_field_covariance=" + floats(m.magnetic_field_covariance.span());
}

const char* gnss_time_standard_name(std::uint8_t standard) {
  static constexpr std::array<const char*, 4> kNames{"NONE", "TAI", "UTC", "GPS"};
  return standard < kNames.size() ? kNames[standard] : "?";
}

const char* gnss_status_name(std::uint8_t status) {
  static constexpr std::array<const char*, 4> kNames{"NO_FIX", "TIME_ONLY", "2D_FIX", "3D_FIX"};
  return status < kNames.size() ? kNames[status] : "?";
}

const char* gnss_mode_name(std::uint8_t mode) {
  static constexpr std::array<const char*, 4> kNames{"SINGLE", "DGPS", "RTK", "PPP"};
  return mode < kNames.size() ? kNames[mode] : "?";
}

std::string format_fields(const EcefPositionVelocity& m) {
  return "{velocity_xyz=" + floats(m.velocity_xyz) +
         " position_xyz_mm=" + join(m.position_xyz_mm, [](std::int64_t p) { return std::to_string(p); }) +
         " covariance=" + floats(m.covariance.span()) + "}";
}

std::string format_fields(const GnssFix2& m) {
  return "timestamp_usec=" + std::to_string(m.timestamp_usec) +
         " gnss_timestamp_usec=" + std::to_string(m.gnss_timestamp_usec) +
         " gnss_time_standard=" + std::to_string(m.gnss_time_standard) + "(" +
         gnss_time_standard_name(m.gnss_time_standard) + ") num_leap_seconds=" + std::to_string(m.num_leap_seconds) +
         " longitude_deg_1e8=" + std::to_string(m.longitude_deg_1e8) +
         " latitude_deg_1e8=" + std::to_string(m.latitude_deg_1e8) +
         " height_ellipsoid_mm=" + std::to_string(m.height_ellipsoid_mm) +
         " height_msl_mm=" + std::to_string(m.height_msl_mm) + " ned_velocity=" + floats(m.ned_velocity) +
         " sats_used=" + std::to_string(m.sats_used) + " status=" + std::to_string(m.status) + "(" +
         gnss_status_name(m.status) + ") mode=" + std::to_string(m.mode) + "(" + gnss_mode_name(m.mode) +
         ") sub_mode=" + std::to_string(m.sub_mode) + " covariance=" + floats(m.covariance.span()) +
         " pdop=" + format_float(m.pdop) + " ecef_position_velocity=" +
         join(m.ecef_position_velocity, [](const EcefPositionVelocity& e) { return format_fields(e); });
}

std::string format_fields(const ExternalPose& m) {
  return "timestamp_usec=" + std::to_string(m.timestamp_usec) + " position_m=" + floats(m.position_m) +
         " position_std_m=" + floats(m.position_std_m) + " yaw_rad=" + format_float(m.yaw_rad) +
         " yaw_std_rad=" + format_float(m.yaw_std_rad) + " yaw_valid=" + (m.yaw_valid ? "true" : "false");
}

// Text of a DSDL uint8[] string between quotes: printable ASCII as is, '"' and '\\' escaped,
// anything else as \xNN (parameter names and values come from other nodes).
std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte >= 0x20U && byte < 0x7FU) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      out += escaped;
    }
  }
  return out + "\"";
}

std::string format_fields(const ParamValue& v) {
  switch (v.tag) {
    case ParamValue::Tag::kEmpty:
      return "{empty}";
    case ParamValue::Tag::kIntegerValue:
      return "{integer_value=" + std::to_string(v.integer_value) + "}";
    case ParamValue::Tag::kRealValue:
      return "{real_value=" + format_float(v.real_value) + "}";
    case ParamValue::Tag::kBooleanValue:
      return "{boolean_value=" + std::to_string(v.boolean_value) + "}";
    case ParamValue::Tag::kStringValue:
      return "{string_value=" + quoted(v.string_value.view()) + "}";
  }
  return "{?}";
}

std::string format_fields(const ParamNumericValue& v) {
  switch (v.tag) {
    case ParamNumericValue::Tag::kEmpty:
      return "{empty}";
    case ParamNumericValue::Tag::kIntegerValue:
      return "{integer_value=" + std::to_string(v.integer_value) + "}";
    case ParamNumericValue::Tag::kRealValue:
      return "{real_value=" + format_float(v.real_value) + "}";
  }
  return "{?}";
}

std::string format_fields(const ParamGetSetRequest& m) {
  return "index=" + std::to_string(m.index) + " value=" + format_fields(m.value) + " name=" + quoted(m.name.view());
}

std::string format_fields(const ParamGetSetResponse& m) {
  return "value=" + format_fields(m.value) + " default_value=" + format_fields(m.default_value) +
         " max_value=" + format_fields(m.max_value) + " min_value=" + format_fields(m.min_value) +
         " name=" + quoted(m.name.view());
}

std::string format_fields(const ParamExecuteOpcodeRequest& m) {
  const char* meaning = m.opcode == ParamExecuteOpcodeRequest::kOpcodeSave    ? "SAVE"
                        : m.opcode == ParamExecuteOpcodeRequest::kOpcodeErase ? "ERASE"
                                                                              : "UNKNOWN";
  return "opcode=" + std::to_string(m.opcode) + "(" + meaning + ") argument=" + std::to_string(m.argument);
}

std::string format_fields(const ParamExecuteOpcodeResponse& m) {
  return "argument=" + std::to_string(m.argument) + " ok=" + (m.ok ? "true" : "false");
}

std::string format_fields(const RestartNodeRequest& m) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%010llX", static_cast<unsigned long long>(m.magic_number));
  return std::string("magic_number=") + text + (m.magic_number_valid() ? "(MAGIC_NUMBER)" : "(WRONG)");
}

std::string format_fields(const RestartNodeResponse& m) { return std::string("ok=") + (m.ok ? "true" : "false"); }

std::string format_fields(const GetTransportStatsRequest& /*m*/) { return "(no fields)"; }

std::string format_fields(const GetTransportStatsResponse& m) {
  return "transfers_tx=" + std::to_string(m.transfers_tx) + " transfers_rx=" + std::to_string(m.transfers_rx) +
         " transfer_errors=" + std::to_string(m.transfer_errors) +
         " can_iface_stats=" + join(m.can_iface_stats, [](const CanIfaceStats& s) {
           return "{frames_tx=" + std::to_string(s.frames_tx) + " frames_rx=" + std::to_string(s.frames_rx) +
                  " errors=" + std::to_string(s.errors) + "}";
         });
}

const char* rc_quality_type_name(std::uint8_t quality_type) {
  switch (quality_type) {
    case RcInput::kQualityTypeRssi:
      return "RSSI";
    case RcInput::kQualityTypeLqActiveAntenna:
      return "LQ_ACTIVE_ANTENNA";
    case RcInput::kQualityTypeRssiDbm:
      return "RSSI_DBM";
    case RcInput::kQualityTypeSnr:
      return "SNR";
    case RcInput::kQualityTypeTxPower:
      return "TX_POWER";
    default:
      return "?";
  }
}

std::string format_fields(const RcInput& m) {
  std::string flags;
  if (m.quality_valid()) flags += "QUALITY_VALID|";
  if (m.failsafe()) flags += "FAILSAFE|";
  flags += std::string("QUALITY_TYPE_") + rc_quality_type_name(m.quality_type());
  return "status=" + std::to_string(m.status) + "(" + flags + ") quality=" + std::to_string(m.quality) +
         " id=" + std::to_string(m.id) + " rcin=" + join(m.rcin, [](std::uint16_t c) { return std::to_string(c); });
}

std::string format_fields(const DynamicNodeIdAllocation& m) {
  return "node_id=" + std::to_string(m.node_id) +
         " first_part_of_unique_id=" + (m.first_part_of_unique_id ? "true" : "false") + " unique_id=" +
         (m.unique_id.empty() ? std::string("(empty)") : to_hex(m.unique_id.begin(), m.unique_id.size()));
}

template <typename Message>
MessageCodec codec_for(std::string_view display_name) {
  return MessageCodec{accepted_type_of<Message>(), Message::kName, display_name,
                      [](std::span<const std::uint8_t> payload, dronecan::TailArrays tail_arrays, CodecError& error) {
                        Message message{};
                        error = decode(payload, message, tail_arrays);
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
      codec_for<RawImu>("ahrs.RawIMU"),
      codec_for<StaticPressure>("air_data.StaticPressure"),
      codec_for<StaticTemperature>("air_data.StaticTemperature"),
      codec_for<MagneticFieldStrength2>("ahrs.MagneticFieldStrength2"),
      codec_for<GnssFix2>("gnss.Fix2"),
      codec_for<ExternalPose>("windhover.ExternalPose"),
      codec_for<ParamGetSetRequest>("param.GetSet.Request"),
      codec_for<ParamGetSetResponse>("param.GetSet.Response"),
      codec_for<ParamExecuteOpcodeRequest>("param.ExecuteOpcode.Request"),
      codec_for<ParamExecuteOpcodeResponse>("param.ExecuteOpcode.Response"),
      codec_for<RestartNodeRequest>("RestartNode.Request"),
      codec_for<RestartNodeResponse>("RestartNode.Response"),
      codec_for<GetTransportStatsRequest>("GetTransportStats.Request"),
      codec_for<GetTransportStatsResponse>("GetTransportStats.Response"),
      codec_for<RcInput>("rc.RCInput"),
      codec_for<DynamicNodeIdAllocation>("dynamic_node_id.Allocation"),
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
