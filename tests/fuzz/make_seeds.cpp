// Writes the message seeds of tests/fuzz/corpus/fuzz_msg_*/ : typical payloads of every type, as
// the Windhover nodes send them, encoded by the library itself. Regenerate (fuzz build):
//   build-fuzz/tests/fuzz/windhover_fuzz_make_seeds tests/fuzz/corpus
// The other seed folders: fuzz_candump (tests/protocol/data/example.candump), fuzz_config_* (the
// repository's JSON files), fuzz_receiver and fuzz_fc_node (inputs found by a longer run of the
// fuzzer, minimised with -merge=1; their format is FuzzedDataProvider's, not hand-written).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/protocol/messages/standard_types.hpp"

namespace {

using namespace windhover::dronecan;
namespace fs = std::filesystem;

template <typename Message>
void write(const fs::path& root, const std::string& target, const std::string& name, const Message& m) {
  std::vector<std::uint8_t> bytes(Message::kMaxPayloadBytes > 0 ? Message::kMaxPayloadBytes : 1);
  const EncodeResult r = encode(m, std::span<std::uint8_t>(bytes.data(), Message::kMaxPayloadBytes));
  if (!r.ok()) {
    std::fprintf(stderr, "make_seeds: %s/%s does not encode\n", target.c_str(), name.c_str());
    std::exit(1);
  }
  fs::create_directories(root / target);
  std::ofstream(root / target / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(r.payload_bytes));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: windhover_fuzz_make_seeds CORPUS_DIR (tests/fuzz/corpus)\n");
    return 2;
  }
  const fs::path root = argv[1];

  NodeStatus status;
  status.uptime_sec = 12;
  status.vendor_specific_status_code = 1;
  write(root, "fuzz_msg_nodestatus", "fc_armed", status);
  status.health = NodeStatus::kHealthCritical;
  status.mode = NodeStatus::kModeOffline;
  write(root, "fuzz_msg_nodestatus", "critical_offline", status);

  write(root, "fuzz_msg_getnodeinforequest", "empty", GetNodeInfoRequest{});

  GetNodeInfoResponse info;
  info.status = status;
  info.software_version.major = 0;
  info.software_version.minor = 1;
  info.hardware_version.unique_id[0] = 10;
  (void)info.name.assign(std::string_view("org.windhover.fc"));
  write(root, "fuzz_msg_getnodeinforesponse", "fc", info);
  for (std::uint8_t b = 0; b < 20; ++b) {
    (void)info.hardware_version.certificate_of_authenticity.push_back(b);
  }
  (void)info.name.assign(std::string_view("org.windhover.sil.plant"));
  write(root, "fuzz_msg_getnodeinforesponse", "plant_with_certificate", info);

  EscRawCommand raw;
  for (std::int16_t c : {std::int16_t{8191}, std::int16_t{-8192}, std::int16_t{4096}, std::int16_t{-1}}) {
    (void)raw.cmd.push_back(c);
  }
  write(root, "fuzz_msg_escrawcommand", "facts_example", raw);
  for (std::int16_t c = 0; c < 16; ++c) {
    (void)raw.cmd.push_back(static_cast<std::int16_t>(c * 500));
  }
  write(root, "fuzz_msg_escrawcommand", "twenty_escs", raw);
  write(root, "fuzz_msg_escrawcommand", "empty", EscRawCommand{});

  EscStatus esc;
  esc.error_count = 1;
  esc.voltage = 16.8F;
  esc.current = 3.25F;
  esc.temperature = 313.15F;
  esc.rpm = 5321;
  esc.power_rating_pct = 41;
  esc.esc_index = 2;
  write(root, "fuzz_msg_escstatus", "plant_esc2", esc);

  ArmingStatus arming;
  write(root, "fuzz_msg_armingstatus", "disarmed", arming);
  arming.status = ArmingStatus::kStatusFullyArmed;
  write(root, "fuzz_msg_armingstatus", "armed", arming);

  AhrsSolution ahrs;
  ahrs.timestamp_usec = 1234567;
  ahrs.orientation_xyzw = {0.01F, -0.02F, 0.3F, 0.95F};
  ahrs.angular_velocity = {0.1F, -0.2F, 0.05F};
  ahrs.linear_acceleration = {0.0F, 0.0F, -9.81F};
  write(root, "fuzz_msg_ahrssolution", "no_covariance", ahrs);
  for (int i = 0; i < 9; ++i) {
    (void)ahrs.orientation_covariance.push_back(0.001F * static_cast<float>(i));
    (void)ahrs.linear_acceleration_covariance.push_back(0.5F);
  }
  (void)ahrs.angular_velocity_covariance.push_back(1e-4F);
  write(root, "fuzz_msg_ahrssolution", "covariances", ahrs);

  VehicleState state;
  state.sequence = 4711;
  state.position_m = {0.01F, -0.02F, 1.5F};
  state.velocity_m_s = {0.1F, 0.0F, -0.05F};
  state.attitude_rad = {0.02F, -0.01F, 0.3F};
  state.body_rate_rad_s = {0.5F, -0.25F, 0.125F};
  state.flags = VehicleState::kFlagValid;
  write(root, "fuzz_msg_vehiclestate", "hover", state);

  RawImu imu;
  imu.timestamp_usec = 1234567;
  imu.integration_interval = 0.0025F;
  imu.rate_gyro_latest = {0.1F, -0.2F, 0.05F};
  imu.rate_gyro_integral = {0.00025F, -0.0005F, 0.000125F};
  imu.accelerometer_latest = {0.0F, 0.0F, -9.81F};
  imu.accelerometer_integral = {0.0F, 0.0F, -0.0245F};
  write(root, "fuzz_msg_rawimu", "no_covariance", imu);
  for (int i = 0; i < 6; ++i) {
    (void)imu.covariance.push_back(1e-4F * static_cast<float>(i + 1));
  }
  write(root, "fuzz_msg_rawimu", "diagonal_covariance", imu);

  StaticPressure pressure;
  pressure.static_pressure = 101325.0F;
  pressure.static_pressure_variance = 4.0F;
  write(root, "fuzz_msg_staticpressure", "sea_level", pressure);

  StaticTemperature temperature;
  temperature.static_temperature = 288.15F;
  temperature.static_temperature_variance = 0.5F;
  write(root, "fuzz_msg_statictemperature", "standard_day", temperature);

  MagneticFieldStrength2 magnetic;
  magnetic.sensor_id = 1;
  magnetic.magnetic_field_ga = {0.21F, -0.05F, 0.43F};
  write(root, "fuzz_msg_magneticfieldstrength2", "no_covariance", magnetic);
  for (int i = 0; i < 3; ++i) {
    (void)magnetic.magnetic_field_covariance.push_back(1e-3F);
  }
  write(root, "fuzz_msg_magneticfieldstrength2", "diagonal_covariance", magnetic);

  GnssFix2 fix;
  fix.timestamp_usec = 1234567;
  fix.gnss_timestamp_usec = 1'700'000'000'000'000ULL;
  fix.gnss_time_standard = GnssFix2::kGnssTimeStandardUtc;
  fix.num_leap_seconds = 18;
  fix.longitude_deg_1e8 = 854170000LL;
  fix.latitude_deg_1e8 = 4737690000LL;
  fix.height_ellipsoid_mm = 456000;
  fix.height_msl_mm = 408000;
  fix.ned_velocity = {0.1F, -0.05F, 0.0F};
  fix.sats_used = 17;
  fix.status = GnssFix2::kStatus3dFix;
  fix.pdop = 1.2F;
  write(root, "fuzz_msg_gnssfix2", "no_covariance", fix);
  for (int i = 0; i < 6; ++i) {
    (void)fix.covariance.push_back(0.25F);
  }
  EcefPositionVelocity ecef;
  ecef.velocity_xyz = {0.1F, 0.0F, -0.05F};
  ecef.position_xyz_mm = {4278386000LL, 642556000LL, 4670893000LL};
  (void)ecef.covariance.push_back(0.5F);
  (void)fix.ecef_position_velocity.push_back(ecef);
  write(root, "fuzz_msg_gnssfix2", "covariance_and_ecef", fix);

  ExternalPose pose;
  pose.timestamp_usec = 1234567;
  pose.position_m = {0.5F, -1.25F, 1.0F};
  pose.position_std_m = {0.001F, 0.001F, 0.002F};
  pose.yaw_rad = 0.3F;
  pose.yaw_std_rad = 0.01F;
  pose.yaw_valid = true;
  write(root, "fuzz_msg_externalpose", "mocap", pose);

  // The operator-facing services and messages: every union tag, long names, edge values.
  write(root, "fuzz_msg_paramgetsetrequest", "get_by_index", ParamGetSetRequest::get_by_index(17));
  write(root, "fuzz_msg_paramgetsetrequest", "get_by_name", *ParamGetSetRequest::get_by_name("rate_roll_p"));
  write(root, "fuzz_msg_paramgetsetrequest", "set_integer",
        *ParamGetSetRequest::set_by_name("mot_spin_min", ParamValue::of_integer(-42)));
  write(root, "fuzz_msg_paramgetsetrequest", "set_real",
        *ParamGetSetRequest::set_by_name("rate_roll_p", ParamValue::of_real(0.135F)));
  write(root, "fuzz_msg_paramgetsetrequest", "set_boolean",
        *ParamGetSetRequest::set_by_name("arming_check", ParamValue::of_boolean(true)));
  write(root, "fuzz_msg_paramgetsetrequest", "set_string_longest",
        *ParamGetSetRequest::set_by_name(std::string(ParamGetSetRequest::kMaxNameLength, 'n'),
                                         *ParamValue::of_string(std::string(ParamValue::kMaxStringLength, 's'))));

  ParamGetSetResponse param;
  write(root, "fuzz_msg_paramgetsetresponse", "no_such_parameter", param);
  param.value = ParamValue::of_real(0.135F);
  param.default_value = ParamValue::of_real(0.15F);
  param.max_value = ParamNumericValue::of_real(1.0F);
  param.min_value = ParamNumericValue::of_real(0.0F);
  (void)param.name.assign(std::string_view("rate_roll_p"));
  write(root, "fuzz_msg_paramgetsetresponse", "real_with_bounds", param);
  param.value = ParamValue::of_integer(1200);
  param.default_value = ParamValue::of_integer(1100);
  param.max_value = ParamNumericValue::of_integer(2000);
  param.min_value = ParamNumericValue::of_integer(-5);
  (void)param.name.assign(std::string_view("mot_pwm_min"));
  write(root, "fuzz_msg_paramgetsetresponse", "integer_with_bounds", param);
  param.value = *ParamValue::of_string("x8");
  param.default_value = ParamValue::of_boolean(false);
  param.max_value = ParamNumericValue::empty();
  param.min_value = ParamNumericValue::empty();
  (void)param.name.assign(std::string(ParamGetSetResponse::kMaxNameLength, 'n'));
  write(root, "fuzz_msg_paramgetsetresponse", "string_longest_name", param);

  ParamExecuteOpcodeRequest opcode;
  write(root, "fuzz_msg_paramexecuteopcoderequest", "save", opcode);
  opcode.opcode = ParamExecuteOpcodeRequest::kOpcodeErase;
  opcode.argument = ParamExecuteOpcodeRequest::kMinArgument;
  write(root, "fuzz_msg_paramexecuteopcoderequest", "erase_min_argument", opcode);
  ParamExecuteOpcodeResponse opcode_done;
  opcode_done.ok = true;
  write(root, "fuzz_msg_paramexecuteopcoderesponse", "ok", opcode_done);
  opcode_done.ok = false;
  opcode_done.argument = -3;
  write(root, "fuzz_msg_paramexecuteopcoderesponse", "failed", opcode_done);

  write(root, "fuzz_msg_restartnoderequest", "magic", RestartNodeRequest::restart());
  write(root, "fuzz_msg_restartnoderequest", "wrong_magic", RestartNodeRequest{});
  RestartNodeResponse restarted;
  restarted.ok = true;
  write(root, "fuzz_msg_restartnoderesponse", "ok", restarted);

  write(root, "fuzz_msg_gettransportstatsrequest", "empty", GetTransportStatsRequest{});
  GetTransportStatsResponse transport;
  transport.transfers_tx = 123456;
  transport.transfers_rx = 654321;
  transport.transfer_errors = 3;
  write(root, "fuzz_msg_gettransportstatsresponse", "no_interface", transport);
  (void)transport.can_iface_stats.push_back(CanIfaceStats{200000, 300000, 1});
  (void)transport.can_iface_stats.push_back(CanIfaceStats{0xFFFFFFFFFFFFULL, 0, 0});
  (void)transport.can_iface_stats.push_back(CanIfaceStats{1, 2, 3});
  write(root, "fuzz_msg_gettransportstatsresponse", "three_interfaces", transport);

  RcInput rc;
  rc.status = RcInput::kStatusQualityValid | RcInput::kQualityTypeLqActiveAntenna;
  rc.quality = 100;
  rc.id = 1;
  for (std::uint16_t c = 0; c < 8; ++c) {
    (void)rc.rcin.push_back(static_cast<std::uint16_t>(1000U + 125U * c));
  }
  write(root, "fuzz_msg_rcinput", "eight_channels", rc);
  rc.status = RcInput::kStatusFailsafe;
  while (!rc.rcin.full()) {
    (void)rc.rcin.push_back(RcInput::kMaxChannelValue);
  }
  write(root, "fuzz_msg_rcinput", "failsafe_32_channels", rc);

  DynamicNodeIdAllocation allocation;
  allocation.first_part_of_unique_id = true;
  for (std::uint8_t b = 0; b < DynamicNodeIdAllocation::kMaxLengthOfUniqueIdInRequest; ++b) {
    (void)allocation.unique_id.push_back(static_cast<std::uint8_t>(0xA0U + b));
  }
  write(root, "fuzz_msg_dynamicnodeidallocation", "first_stage", allocation);
  allocation.node_id = 125;
  allocation.first_part_of_unique_id = false;
  while (!allocation.unique_id.full()) {
    (void)allocation.unique_id.push_back(0x5A);
  }
  write(root, "fuzz_msg_dynamicnodeidallocation", "allocator_reply", allocation);
  return 0;
}
