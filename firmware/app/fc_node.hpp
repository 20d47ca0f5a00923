// The flight controller's DroneCAN node: the HAL state input, ESC output and arming status of a
// flight loop whose vehicle lives on a CAN bus (SIL on vcan0, or a Linux flight computer on can0).
//
//   receives  windhover.sil.VehicleState  -> the state input (latest())
//             uavcan.equipment.esc.Status -> rotor speeds from ESC rpm telemetry
//             the sensor messages of firmware/app/sensor_messages.hpp (RawIMU, StaticPressure,
//             StaticTemperature, MagneticFieldStrength2, Fix2, ExternalPose) -> the sensor
//             queues (sensors()), which the on-board estimator drains
//             dronecan.sensors.rc.RCInput -> the pilot input (latest_pilot()), from the configured
//             RC receiver node only, through the channel mapping (rc_mapping.hpp, docs/pilot.md)
//             uavcan.protocol.GetNodeInfo -> answered
//             uavcan.protocol.dynamic_node_id.Allocation -> the allocator, when the board has one
//             (dna_server.hpp, docs/dna.md), whose replies the node broadcasts; NodeStatus tells
//             it which node IDs are in use
//             uavcan.protocol.param.GetSet, param.ExecuteOpcode, RestartNode, GetTransportStats ->
//             answered (the parameter services, docs/parameters.md; handle_param_service())
//   sends     uavcan.equipment.esc.RawCommand at esc_rate_hz (<= the loop rate)
//             uavcan.equipment.safety.ArmingStatus at 5 Hz and on every change
//             uavcan.protocol.NodeStatus at 1 Hz
// State, ESC telemetry and sensor data are accepted only from their configured source nodes;
// transfers of those types from any other node are counted (untrusted) and dropped.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>
#include <type_traits>

#include "firmware/app/dronecan_node.hpp"
#include "firmware/app/gnss_local.hpp"
#include "firmware/app/params.hpp"
#include "firmware/app/rc_mapping.hpp"
#include "firmware/app/sample_queue.hpp"
#include "firmware/app/sensor_messages.hpp"
#include "firmware/protocol/messages/dynamic_node_id_allocation.hpp"
#include "firmware/protocol/messages/get_transport_stats.hpp"
#include "firmware/protocol/messages/param_execute_opcode.hpp"
#include "firmware/protocol/messages/param_get_set.hpp"
#include "firmware/protocol/messages/restart_node.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/can.hpp"
#include "hal/esc_output.hpp"
#include "hal/pilot_input.hpp"
#include "hal/state_input.hpp"

namespace windhover::app {

struct FcNodeConfig {
  NodeIdentity identity{10, "org.windhover.fc", 0, 1};
  std::uint8_t state_source_node_id{20};  // the node whose VehicleState is flown on
  std::uint8_t esc_node_id{20};           // the node whose esc.Status is believed
  float esc_rate_hz{400.0F};              // RawCommand rate; every write() when >= the loop rate
  dronecan::FrameFormat frame_format{dronecan::FrameFormat::kClassic};  // what it sends (docs/canfd.md)
  std::uint64_t esc_telemetry_timeout_us{100'000};                      // older rpm is not used
  bool use_frame_timestamps{true};       // state time = reception of its first frame (real time);
                                         // false: the time service() was given (lockstep)
  std::uint8_t sensor_node_id{20};       // the node whose sensor messages are taken
  std::uint64_t gnss_delay_us{110'000};  // fix time = arrival - this (EKF2_GPS_DELAY's role)
  std::uint64_t ext_delay_us{10'000};    // pose time = arrival - this (EKF2_EV_DELAY's role)
  GeodeticOrigin gnss_origin{};          // the local frame's origin ...
  bool gnss_origin_set{false};           // ... or, when not set, the first 3-D fix
  std::uint8_t rc_node_id{0};            // the RC receiver whose RCInput is flown on (0: none)
  RcMapping rc_mapping{};                // which channel is which, and their ranges
};

struct FcNodeCounters {
  std::uint64_t states{0};
  std::uint64_t esc_status{0};
  std::uint64_t raw_commands{0};
  std::uint64_t untrusted{0};        // state or ESC telemetry from a node not configured for it
  std::uint64_t decode_failures{0};  // a delivered transfer whose payload did not decode
  std::uint64_t bad_esc_index{0};
  std::uint64_t imu_samples{0};
  std::uint64_t baro_samples{0};
  std::uint64_t mag_samples{0};
  std::uint64_t gnss_fixes{0};
  std::uint64_t ext_poses{0};
  std::uint64_t unusable_sensor_data{0};  // decoded, but not a usable sample (no interval, no 3-D fix)
  std::uint64_t param_requests{0};        // parameter service requests answered or taken
  std::uint64_t param_refusals{0};        // sets, opcodes and restarts refused
  std::uint64_t rc_inputs{0};             // RCInput taken from the RC node
  std::uint64_t rc_other_id{0};           // RCInput of another RC input device (id) of that node
};

// The sensor queues the node fills and the estimator drains (hal/sensor_input.hpp's next()).
// Sizes: what arrives between two loop steps with room to spare (one IMU sample per plant step
// in SIL; the others at 10 to 200 Hz).
struct FcSensorQueues {
  SampleQueue<hal::ImuSample, 8> imu;
  SampleQueue<hal::BaroSample, 4> baro;
  SampleQueue<hal::MagSample, 4> mag;
  SampleQueue<hal::GnssSample, 4> gnss;
  SampleQueue<hal::ExtPositionSample, 8> ext;
};

// The allocator of a node without one (FcNode's default): Allocation transfers are dropped.
struct NoAllocator {};

// Allocator: NoAllocator, or a DnaServer (dna_server.hpp) attached with attach_allocator().
template <hal::CanPort Can, typename Allocator = NoAllocator>
class FcNode {
 public:
  static constexpr std::array kAcceptedTypes{dronecan::accepted_type_of<dronecan::VehicleState>(),
                                             dronecan::accepted_type_of<dronecan::EscStatus>(),
                                             dronecan::accepted_type_of<dronecan::GetNodeInfoRequest>(),
                                             dronecan::accepted_type_of<dronecan::NodeStatus>(),
                                             dronecan::accepted_type_of<dronecan::RawImu>(),
                                             dronecan::accepted_type_of<dronecan::StaticPressure>(),
                                             dronecan::accepted_type_of<dronecan::StaticTemperature>(),
                                             dronecan::accepted_type_of<dronecan::MagneticFieldStrength2>(),
                                             dronecan::accepted_type_of<dronecan::GnssFix2>(),
                                             dronecan::accepted_type_of<dronecan::ExternalPose>(),
                                             dronecan::accepted_type_of<dronecan::ParamGetSetRequest>(),
                                             dronecan::accepted_type_of<dronecan::ParamExecuteOpcodeRequest>(),
                                             dronecan::accepted_type_of<dronecan::RestartNodeRequest>(),
                                             dronecan::accepted_type_of<dronecan::GetTransportStatsRequest>(),
                                             dronecan::accepted_type_of<dronecan::RcInput>(),
                                             dronecan::accepted_type_of<dronecan::DynamicNodeIdAllocation>()};
  // The largest accepted payload (a GetSet request with a 128-byte string and a 92-byte name; Fix2
  // with both covariances and its ECEF solution is 2 bytes less).
  static constexpr std::size_t kMaxPayloadBytes =
      std::max(dronecan::GnssFix2::kMaxPayloadBytes, dronecan::ParamGetSetRequest::kMaxPayloadBytes);

  // ExecuteOpcode's error codes (its int48 argument when ok is false).
  static constexpr std::int64_t kOpcodeErrorNotDisarmed = 1;
  static constexpr std::int64_t kOpcodeErrorUnknownOpcode = 2;
  static constexpr std::int64_t kOpcodeErrorBusy = 3;
  static constexpr std::int64_t kOpcodeErrorStorage = 4;    // the storage refused (the board logs why)
  static constexpr std::int64_t kOpcodeErrorNoStorage = 5;  // nothing is persisted (no --param-file)

  FcNode(Can& can, const FcNodeConfig& config)
      : can_(can), config_(config), core_(can, config.identity), receiver_(receiver_config(config)) {
    core_.set_frame_format(config.frame_format);
    esc_period_us_ = static_cast<std::uint64_t>(1.0e6F / config.esc_rate_hz + 0.5F);
    if (config.gnss_origin_set) {
      plane_.set_origin(config.gnss_origin);
    }
  }

  // Takes what the receive queue holds (up to kMaxFramesPerService frames, dronecan_node.hpp),
  // then sends what is due. Call once per loop step, before the step.
  void service(std::uint64_t now_us) {
    now_us_ = now_us;
    hal::CanFrame frame;
    std::size_t taken = 0;
    while (taken < kMaxFramesPerService && can_.receive(frame)) {
      ++taken;
      const std::uint64_t t = config_.use_frame_timestamps && frame.timestamp_us != 0 ? frame.timestamp_us : now_us;
      const dronecan::RxResult r = receiver_.receive(frame, t);
      if (r.status == dronecan::RxStatus::kDelivered) {
        // The allocation's timing is the allocatee's wall clock, also in lockstep: the frame's
        // reception time when the driver stamps it (docs/dna.md, "Timing").
        if (!take_allocation(r.transfer, frame.timestamp_us != 0 ? frame.timestamp_us : now_us)) {
          dispatch(r.transfer, t);
        }
      }
    }
    (void)receiver_.expire(now_us);
    core_.maybe_publish_node_status(now_us, dronecan::NodeStatus::kHealthOk,
                                    static_cast<std::uint16_t>(armed_ ? 1 : 0));
    if (now_us >= next_arming_us_) {
      publish_arming_status();
    }
  }

  // hal::StateInput: the newest VehicleState, with the ESC rpm when fresh.
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    if (!has_state_) {
      return false;
    }
    out = sample_;
    add_rotor_speeds(out);
    return true;
  }

  // The rotor speeds of ESC telemetry into a sample (valid when every ESC's is fresh): for a
  // state that comes from elsewhere, the on-board estimator's.
  void add_rotor_speeds(hal::StateSample& out) const {
    bool rotors = true;
    for (std::size_t i = 0; i < hal::kEscCount; ++i) {
      const std::uint64_t age_us = now_us_ > esc_time_us_[i] ? now_us_ - esc_time_us_[i] : 0;
      rotors = rotors && esc_seen_[i] && age_us <= config_.esc_telemetry_timeout_us;
    }
    out.rotor_speed_valid = rotors;
    out.rotor_speed_rad_s = rotor_speed_rad_s_;
  }

  // hal::EscOutput: keeps the command; RawCommand goes out when due and at once when the armed
  // state changes (so the ESCs stop without waiting for the next slot).
  void write(const hal::EscCommand& command) {
    const bool change = command.armed != armed_;
    armed_ = command.armed;
    if (change) {
      publish_arming_status();
    }
    if (!change && has_sent_raw_ && now_us_ < next_raw_us_) {
      return;
    }
    dronecan::EscRawCommand raw;
    for (std::int16_t c : command.raw) {
      (void)raw.cmd.push_back(command.armed ? c : std::int16_t{0});
    }
    (void)core_.publish(raw, kPriorityEscCommand);
    ++counters_.raw_commands;
    next_raw_us_ = has_sent_raw_ ? next_raw_us_ + esc_period_us_ : now_us_ + esc_period_us_;
    if (next_raw_us_ <= now_us_) {
      next_raw_us_ = now_us_ + esc_period_us_;
    }
    has_sent_raw_ = true;
  }

  [[nodiscard]] const FcNodeCounters& counters() const { return counters_; }
  [[nodiscard]] const dronecan::RxCounters& rx_counters() const { return receiver_.counters(); }
  [[nodiscard]] const NodeTxCounters& tx_counters() const { return core_.tx_counters(); }
  [[nodiscard]] const NodeIdentity& identity() const { return core_.identity(); }
  [[nodiscard]] FcSensorQueues& sensors() { return sensors_; }
  [[nodiscard]] const LocalTangentPlane& gnss_plane() const { return plane_; }
  // Sensor samples taken so far (every kind): the lockstep clock's "new data" signal when the
  // controller flies on its estimate.
  [[nodiscard]] std::uint64_t sensor_samples() const {
    return counters_.imu_samples + counters_.baro_samples + counters_.mag_samples + counters_.gnss_fixes +
           counters_.ext_poses;
  }
  // hal::PilotInput: the newest RCInput of the RC node, mapped (false before the first one).
  [[nodiscard]] bool latest_pilot(hal::PilotSample& out) const {
    if (!has_pilot_) {
      return false;
    }
    out = pilot_;
    return true;
  }
  [[nodiscard]] std::uint32_t last_state_sequence() const { return sample_.sequence; }
  [[nodiscard]] bool has_state() const { return has_state_; }

  // ---- The parameter services' board side (docs/parameters.md). GetSet is answered from the
  // table in service(); SAVE/ERASE and the restart are taken here and carried out by the board
  // between steps (storage is slow), which then calls finish_opcode() for the answer.
  void attach_params(ParamTable& table) { params_ = &table; }
  [[nodiscard]] std::optional<std::uint8_t> pending_opcode() const {
    return opcode_pending_ ? std::optional<std::uint8_t>(opcode_) : std::nullopt;
  }
  void finish_opcode(bool ok, std::int64_t error_code) {
    if (!opcode_pending_) {
      return;
    }
    opcode_pending_ = false;
    answer_opcode(opcode_from_, ok, error_code);
  }
  // A RestartNode request was accepted and answered: the board restarts between steps.
  [[nodiscard]] bool restart_requested() const { return restart_requested_; }

  // ---- Dynamic node ID allocation (docs/dna.md): the board's allocator, if it runs one.
  void attach_allocator(Allocator& allocator) { allocator_ = &allocator; }

 private:
  static constexpr bool kHasAllocator = !std::is_same_v<Allocator, NoAllocator>;

  // An Allocation message to the allocator, and its reply to the bus; true if `t` was one
  // (without an allocator they are dropped, not counted: a node asking for an ID is no error).
  bool take_allocation(const dronecan::RxTransfer& t, std::uint64_t wall_us) {
    if (t.kind != dronecan::TransferKind::kMessage ||
        t.data_type_id != dronecan::DynamicNodeIdAllocation::kDataTypeId) {
      return false;
    }
    if constexpr (kHasAllocator) {
      dronecan::DynamicNodeIdAllocation m;
      if (allocator_ != nullptr && decode_or_count(t, m)) {
        if (const auto reply = allocator_->on_allocation(t.source_node_id, m, wall_us)) {
          (void)core_.publish(*reply, kPriorityStatus);
        }
      }
    }
    return true;
  }

  static dronecan::ReceiverConfig receiver_config(const FcNodeConfig& c) {
    dronecan::ReceiverConfig r;
    r.accepted_types = kAcceptedTypes;
    r.local_node_id = c.identity.node_id;
    return r;
  }

  void dispatch(const dronecan::RxTransfer& t, std::uint64_t time_us) {
    if (core_.handle_get_node_info(t) || handle_param_service(t)) {
      return;
    }
    if (t.data_type_id == dronecan::VehicleState::kDataTypeId && t.kind == dronecan::TransferKind::kMessage) {
      if (t.source_node_id != config_.state_source_node_id) {
        ++counters_.untrusted;
        return;
      }
      dronecan::VehicleState m;
      if (decode(t.payload, m, dronecan::tail_arrays_for(t.format)) != dronecan::CodecError::kNone) {
        ++counters_.decode_failures;
        return;
      }
      sample_.timestamp_us = time_us;
      sample_.sequence = m.sequence;
      sample_.valid = (m.flags & dronecan::VehicleState::kFlagValid) != 0;
      sample_.position_m = m.position_m;
      sample_.velocity_m_s = m.velocity_m_s;
      sample_.attitude_rad = m.attitude_rad;
      sample_.body_rate_rad_s = m.body_rate_rad_s;
      has_state_ = true;
      ++counters_.states;
    } else if (t.data_type_id == dronecan::EscStatus::kDataTypeId && t.kind == dronecan::TransferKind::kMessage) {
      if (t.source_node_id != config_.esc_node_id) {
        ++counters_.untrusted;
        return;
      }
      dronecan::EscStatus m;
      if (decode(t.payload, m, dronecan::tail_arrays_for(t.format)) != dronecan::CodecError::kNone) {
        ++counters_.decode_failures;
        return;
      }
      if (m.esc_index >= hal::kEscCount) {
        ++counters_.bad_esc_index;
        return;
      }
      constexpr float kRpmToRadS = 2.0F * std::numbers::pi_v<float> / 60.0F;
      rotor_speed_rad_s_[m.esc_index] = std::fabs(static_cast<float>(m.rpm)) * kRpmToRadS;
      esc_time_us_[m.esc_index] = time_us;
      esc_seen_[m.esc_index] = true;
      ++counters_.esc_status;
    } else if (t.data_type_id == dronecan::RcInput::kDataTypeId && t.kind == dronecan::TransferKind::kMessage) {
      take_rc_input(t, time_us);
    } else if (t.kind == dronecan::TransferKind::kMessage && is_sensor_type(t.data_type_id)) {
      if (t.source_node_id != config_.sensor_node_id) {
        ++counters_.untrusted;
        return;
      }
      take_sensor(t, time_us);
    }
    // NodeStatus of other nodes: accepted (no error counted); the allocator keeps their IDs.
    if constexpr (kHasAllocator) {
      if (allocator_ != nullptr && t.data_type_id == dronecan::NodeStatus::kDataTypeId &&
          t.kind == dronecan::TransferKind::kMessage) {
        allocator_->on_node_status(t.source_node_id);
      }
    }
  }

  static constexpr bool is_sensor_type(std::uint16_t id) {
    return id == dronecan::RawImu::kDataTypeId || id == dronecan::StaticPressure::kDataTypeId ||
           id == dronecan::StaticTemperature::kDataTypeId || id == dronecan::MagneticFieldStrength2::kDataTypeId ||
           id == dronecan::GnssFix2::kDataTypeId || id == dronecan::ExternalPose::kDataTypeId;
  }

  template <typename Message>
  bool decode_or_count(const dronecan::RxTransfer& t, Message& m) {
    if (decode(t.payload, m, dronecan::tail_arrays_for(t.format)) != dronecan::CodecError::kNone) {
      ++counters_.decode_failures;
      return false;
    }
    return true;
  }

  // One sensor transfer into its queue (firmware/app/sensor_messages.hpp does the conversion).
  void take_sensor(const dronecan::RxTransfer& t, std::uint64_t time_us) {
    switch (t.data_type_id) {
      case dronecan::RawImu::kDataTypeId: {
        dronecan::RawImu m;
        hal::ImuSample s;
        if (!decode_or_count(t, m)) {
          return;
        }
        if (!from_raw_imu(m, time_us, static_cast<std::uint32_t>(counters_.imu_samples), s)) {
          ++counters_.unusable_sensor_data;
          return;
        }
        sensors_.imu.push(s);
        ++counters_.imu_samples;
        return;
      }
      case dronecan::StaticTemperature::kDataTypeId: {
        dronecan::StaticTemperature m;
        if (decode_or_count(t, m)) {
          baro_temperature_K_ = m.static_temperature;
        }
        return;
      }
      case dronecan::StaticPressure::kDataTypeId: {
        dronecan::StaticPressure m;
        if (decode_or_count(t, m)) {
          sensors_.baro.push(from_static_pressure(m, baro_temperature_K_, time_us,
                                                  static_cast<std::uint32_t>(counters_.baro_samples)));
          ++counters_.baro_samples;
        }
        return;
      }
      case dronecan::MagneticFieldStrength2::kDataTypeId: {
        dronecan::MagneticFieldStrength2 m;
        if (decode_or_count(t, m)) {
          sensors_.mag.push(from_magnetic_field(m, time_us, static_cast<std::uint32_t>(counters_.mag_samples)));
          ++counters_.mag_samples;
        }
        return;
      }
      case dronecan::GnssFix2::kDataTypeId: {
        dronecan::GnssFix2 m;
        if (!decode_or_count(t, m)) {
          return;
        }
        if (!plane_.has_origin() && m.status == dronecan::GnssFix2::kStatus3dFix) {
          plane_.set_origin(GeodeticOrigin{static_cast<double>(m.latitude_deg_1e8) * 1e-8,
                                           static_cast<double>(m.longitude_deg_1e8) * 1e-8,
                                           static_cast<double>(m.height_msl_mm) * 1e-3});
        }
        hal::GnssSample s;
        if (!from_fix2(m, plane_, time_us, config_.gnss_delay_us, static_cast<std::uint32_t>(counters_.gnss_fixes),
                       s)) {
          ++counters_.unusable_sensor_data;
          return;
        }
        sensors_.gnss.push(s);
        ++counters_.gnss_fixes;
        return;
      }
      case dronecan::ExternalPose::kDataTypeId: {
        dronecan::ExternalPose m;
        if (decode_or_count(t, m)) {
          sensors_.ext.push(
              from_external_pose(m, time_us, config_.ext_delay_us, static_cast<std::uint32_t>(counters_.ext_poses)));
          ++counters_.ext_poses;
        }
        return;
      }
      default:
        return;
    }
  }

  // ---- Parameter services (docs/parameters.md, "Services"). True if `t` was one of them.
  [[nodiscard]] bool services_disarmed() const { return !armed_ && (params_ == nullptr || params_->disarmed()); }

  bool handle_param_service(const dronecan::RxTransfer& t) {
    if (t.kind != dronecan::TransferKind::kServiceRequest || t.destination_node_id != core_.identity().node_id) {
      return false;
    }
    const ServiceRequestHeader from = ServiceRequestHeader::of(t);
    switch (t.data_type_id) {
      case dronecan::ParamGetSetRequest::kDataTypeId: {
        dronecan::ParamGetSetRequest m;
        if (decode_or_count(t, m)) {
          ++counters_.param_requests;
          (void)core_.respond(from, get_set(m));
        }
        return true;
      }
      case dronecan::ParamExecuteOpcodeRequest::kDataTypeId: {
        dronecan::ParamExecuteOpcodeRequest m;
        if (!decode_or_count(t, m)) {
          return true;
        }
        ++counters_.param_requests;
        const bool known = m.opcode == dronecan::ParamExecuteOpcodeRequest::kOpcodeSave ||
                           m.opcode == dronecan::ParamExecuteOpcodeRequest::kOpcodeErase;
        if (!known || !services_disarmed() || opcode_pending_ || params_ == nullptr) {
          answer_opcode(from, false,
                        !known ? kOpcodeErrorUnknownOpcode
                               : (params_ == nullptr ? kOpcodeErrorNoStorage
                                                     : (opcode_pending_ ? kOpcodeErrorBusy : kOpcodeErrorNotDisarmed)));
          return true;
        }
        opcode_pending_ = true;
        opcode_ = m.opcode;
        opcode_from_ = from;
        return true;
      }
      case dronecan::RestartNodeRequest::kDataTypeId: {
        dronecan::RestartNodeRequest m;
        if (!decode_or_count(t, m)) {
          return true;
        }
        ++counters_.param_requests;
        dronecan::RestartNodeResponse r;
        r.ok = m.magic_number_valid() && services_disarmed();
        counters_.param_refusals += r.ok ? 0U : 1U;
        (void)core_.respond(from, r);
        restart_requested_ = restart_requested_ || r.ok;
        return true;
      }
      case dronecan::GetTransportStatsRequest::kDataTypeId: {
        ++counters_.param_requests;
        dronecan::GetTransportStatsResponse r;
        const NodeTxCounters& tx = core_.tx_counters();
        r.transfers_tx = tx.transfers;
        r.transfers_rx = receiver_.counters().delivered();
        r.transfer_errors = receiver_.counters().total_rejections() + tx.encode_failures;
        const hal::CanErrorCounters c = can_.error_counters();
        (void)r.can_iface_stats.push_back(
            dronecan::CanIfaceStats{c.tx_ok, c.rx_ok, c.tx_dropped + c.tx_errors + c.rx_overflow + c.rx_errors});
        (void)core_.respond(from, r);
        return true;
      }
      default:
        return false;
    }
  }

  void answer_opcode(const ServiceRequestHeader& to, bool ok, std::int64_t error_code) {
    dronecan::ParamExecuteOpcodeResponse r;
    r.ok = ok;
    r.argument = ok ? 0 : error_code;
    counters_.param_refusals += ok ? 0U : 1U;
    (void)core_.respond(to, r);
  }

  // GetSet: by name when one is given, else by index; a set when the value is not empty. An index
  // past the end or an unknown name answers the empty response (DroneCAN: no such parameter).
  dronecan::ParamGetSetResponse get_set(const dronecan::ParamGetSetRequest& m) {
    dronecan::ParamGetSetResponse r;
    if (params_ == nullptr) {
      return r;
    }
    std::optional<std::size_t> index;
    if (!m.name.empty()) {
      index = params_->find(m.name.view());
    } else if (m.index < params_->size()) {
      index = m.index;
    }
    if (!index) {
      return r;
    }
    if (!m.value.is_empty()) {
      ParamNumber n{ParamKind::kReal, 0.0};
      bool typed = true;
      switch (m.value.tag) {
        case dronecan::ParamValue::Tag::kIntegerValue:
          n = {ParamKind::kInteger, static_cast<double>(m.value.integer_value)};
          break;
        case dronecan::ParamValue::Tag::kRealValue:
          n = {ParamKind::kReal, real_from_wire(m.value.real_value, params_->info(*index), params_->value(*index))};
          break;
        case dronecan::ParamValue::Tag::kBooleanValue:
          n = {ParamKind::kBoolean, m.value.boolean_value != 0 ? 1.0 : 0.0};
          break;
        default:
          typed = false;
      }
      // A refused value leaves the old one, which the answer carries.
      if (!typed || !params_->set(*index, n).ok()) {
        ++counters_.param_refusals;
      }
    }
    const ParamInfo& p = params_->info(*index);
    r.value = to_param_value(p.kind, params_->value(*index));
    r.default_value = to_param_value(p.kind, p.default_value);
    if (p.kind == ParamKind::kReal) {
      r.min_value = dronecan::ParamNumericValue::of_real(static_cast<float>(p.min));
      r.max_value = dronecan::ParamNumericValue::of_real(static_cast<float>(p.max));
    } else if (p.kind != ParamKind::kBoolean) {
      r.min_value = dronecan::ParamNumericValue::of_integer(static_cast<std::int64_t>(p.min));
      r.max_value = dronecan::ParamNumericValue::of_integer(static_cast<std::int64_t>(p.max));
    }
    (void)r.name.assign(p.name_view());
    return r;
  }

  static dronecan::ParamValue to_param_value(ParamKind kind, double v) {
    switch (kind) {
      case ParamKind::kReal:
        return dronecan::ParamValue::of_real(static_cast<float>(v));
      case ParamKind::kBoolean:
        return dronecan::ParamValue::of_boolean(v != 0.0);
      case ParamKind::kInteger:
      case ParamKind::kChoice:
        return dronecan::ParamValue::of_integer(static_cast<std::int64_t>(v));
    }
    return dronecan::ParamValue::empty();
  }

  // RCInput of the configured receiver into the pilot input; from any other node (or with no RC
  // node configured) counted untrusted and dropped. A receiver with several input devices: the
  // first id seen is flown on, the others counted (docs/pilot.md, "Intake").
  void take_rc_input(const dronecan::RxTransfer& t, std::uint64_t time_us) {
    if (config_.rc_node_id == 0 || t.source_node_id != config_.rc_node_id) {
      ++counters_.untrusted;
      return;
    }
    dronecan::RcInput m;
    if (!decode_or_count(t, m)) {
      return;
    }
    if (!has_pilot_) {
      rc_device_id_ = m.id;
    } else if (m.id != rc_device_id_) {
      ++counters_.rc_other_id;
      return;
    }
    pilot_ = pilot_sample_from(m, config_.rc_mapping, time_us, static_cast<std::uint32_t>(counters_.rc_inputs + 1U));
    has_pilot_ = true;
    ++counters_.rc_inputs;
  }

  void publish_arming_status() {
    dronecan::ArmingStatus status;
    status.status = armed_ ? dronecan::ArmingStatus::kStatusFullyArmed : dronecan::ArmingStatus::kStatusDisarmed;
    (void)core_.publish(status, kPriorityStatus);
    next_arming_us_ = now_us_ + 200'000U;  // 5 Hz
  }

  Can& can_;
  FcNodeConfig config_;
  NodeCore<Can> core_;
  dronecan::Receiver<8, kMaxPayloadBytes> receiver_;
  FcSensorQueues sensors_{};
  LocalTangentPlane plane_{};
  float baro_temperature_K_{0.0F};
  hal::StateSample sample_{};
  bool has_state_{false};
  hal::PilotSample pilot_{};
  bool has_pilot_{false};
  std::uint8_t rc_device_id_{0};
  std::array<float, hal::kEscCount> rotor_speed_rad_s_{};
  std::array<std::uint64_t, hal::kEscCount> esc_time_us_{};
  std::array<bool, hal::kEscCount> esc_seen_{};
  std::uint64_t now_us_{0};
  bool armed_{false};
  bool has_sent_raw_{false};
  std::uint64_t esc_period_us_{2500};
  std::uint64_t next_raw_us_{0};
  std::uint64_t next_arming_us_{0};
  FcNodeCounters counters_{};
  ParamTable* params_{nullptr};
  bool opcode_pending_{false};
  std::uint8_t opcode_{0};
  ServiceRequestHeader opcode_from_{};
  bool restart_requested_{false};
  Allocator* allocator_{nullptr};
};

// A board's pilot input (hal::PilotInput) when the pilot is the RC node: its newest RCInput as the
// node mapped it (latest_pilot(); docs/pilot.md). The Linux board, the STM32 image and its board
// tests all take it from here.
template <typename Node>
struct NodePilotInput {
  Node* node{nullptr};
  [[nodiscard]] bool latest(hal::PilotSample& out) const { return node->latest_pilot(out); }
};

}  // namespace windhover::app
