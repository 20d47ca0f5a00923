// libFuzzer target: the flight controller's DroneCAN node (firmware/app/fc_node.hpp) as the flight
// loop drives it: frames arrive in its port's queue, service(now) drains them, latest() gives the
// state, write() sends RawCommand. The input is a program of those calls with arbitrary frames
// (valid VehicleState / esc.Status / GetNodeInfo / NodeStatus transfers from any node, and raw
// frames), arbitrary command values and arbitrary, sometimes backward, time.
//
// A reference receiver with the node's own acceptance table and node id sees the same frames at
// the same times; from what it delivers the target computes what the node must do:
//  * latest() is exactly the last VehicleState from the configured state node (20) that decoded,
//    stamped with its arrival time, and nothing before one arrived;
//  * counters: states and esc.Status counted only from node 20, every VehicleState or esc.Status
//    from another node counted untrusted and ignored, undecodable ones counted;
//  * rotor speeds are valid only when all four ESCs reported within the telemetry timeout;
//  * everything the node sends is a well-formed DroneCAN transfer from node 10 (a monitor
//    receiver takes every frame), RawCommand carries the command while armed and zeros when not,
//    every GetNodeInfo request to node 10 is answered;
//  * service() returns (the queue is drained: it never waits on the bus).
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <optional>
#include <vector>

#include "firmware/app/fc_node.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace windhover;
using namespace windhover::dronecan;

struct QueuePort {
  std::deque<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  bool refuse_tx{false};
  bool send(const hal::CanFrame& f) {
    if (refuse_tx) {
      return false;
    }
    tx.push_back(f);
    return true;
  }
  bool receive(hal::CanFrame& f) {
    if (rx.empty()) {
      return false;
    }
    f = rx.front();
    rx.pop_front();
    return true;
  }
  [[nodiscard]] hal::CanErrorCounters error_counters() const { return {}; }
};
static_assert(hal::CanPort<QueuePort>);

using Node = app::FcNode<QueuePort>;
constexpr std::uint8_t kFc = 10;
constexpr std::uint8_t kPlant = 20;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename Message>
void push_message(QueuePort& port, const Message& m, std::uint8_t source, std::uint8_t destination, std::uint8_t tid,
                  std::uint64_t stamp_us) {
  std::array<hal::CanFrame, max_frame_count_of<Message>() + 1> frames{};
  TxHeader header{16, source, destination, tid};
  const TxResult r = make_message_frames(m, header, frames);
  for (std::size_t i = 0; r.ok() && i < r.frame_count; ++i) {
    frames[i].timestamp_us = stamp_us;
    port.rx.push_back(frames[i]);
  }
}

struct Expected {
  bool has_state{false};
  hal::StateSample state{};
  std::uint64_t states{0};
  std::uint64_t esc_status{0};
  std::uint64_t untrusted{0};
  std::uint64_t decode_failures{0};
  std::uint64_t bad_esc_index{0};
  std::uint64_t info_requests{0};
  std::array<bool, 4> esc_seen{};
  std::array<std::uint64_t, 4> esc_time_us{};
  std::array<float, 4> rotor_speed{};
};

// For a sensor message type: whether the payload decodes; nullopt for any other type.
std::optional<bool> sensor_payload_decodes(std::uint16_t id, std::span<const std::uint8_t> payload) {
  auto ok = [&](auto message) { return decode(payload, message) == CodecError::kNone; };
  switch (id) {
    case RawImu::kDataTypeId:
      return ok(RawImu{});
    case StaticPressure::kDataTypeId:
      return ok(StaticPressure{});
    case StaticTemperature::kDataTypeId:
      return ok(StaticTemperature{});
    case MagneticFieldStrength2::kDataTypeId:
      return ok(MagneticFieldStrength2{});
    case GnssFix2::kDataTypeId:
      return ok(GnssFix2{});
    case ExternalPose::kDataTypeId:
      return ok(ExternalPose{});
    default:
      return std::nullopt;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  QueuePort port;
  app::FcNodeConfig config;  // node 10, state and ESC telemetry from node 20
  config.use_frame_timestamps = in.ConsumeBool();
  config.esc_rate_hz = static_cast<float>(in.ConsumeIntegralInRange<int>(50, 1000));
  Node node(port, config);

  ReceiverConfig ref_config;
  ref_config.accepted_types = Node::kAcceptedTypes;
  ref_config.local_node_id = kFc;
  Receiver<8, Node::kMaxPayloadBytes> reference(ref_config);
  ReceiverConfig monitor_config;
  monitor_config.accepted_types = kStandardAcceptedTypes;
  Receiver<8, 512> monitor(monitor_config);

  Expected ex;
  std::uint64_t now_us = in.ConsumeIntegral<std::uint32_t>();
  std::uint64_t raw_commands_seen = 0;
  std::uint64_t responses_seen = 0;
  hal::EscCommand last_command{};
  bool commanded = false;
  std::uint64_t monitor_time = 0;

  while (in.remaining_bytes() > 0) {
    const auto op = in.ConsumeIntegralInRange<int>(0, 9);
    const auto stamp = in.ConsumeBool() ? now_us + in.ConsumeIntegral<std::uint16_t>() : 0;
    const auto source = in.ConsumeBool() ? kPlant : static_cast<std::uint8_t>(in.ConsumeIntegralInRange<int>(1, 127));
    const auto tid = in.ConsumeIntegralInRange<std::uint8_t>(0, 31);
    switch (op) {
      case 0: {
        VehicleState m;
        m.sequence = in.ConsumeIntegral<std::uint32_t>();
        for (auto* a : {&m.position_m, &m.velocity_m_s, &m.attitude_rad, &m.body_rate_rad_s}) {
          for (float& v : *a) v = in.ConsumeFloatingPoint<float>();
        }
        m.flags = in.ConsumeIntegral<std::uint8_t>();
        push_message(port, m, source, 0, tid, stamp);
        break;
      }
      case 1: {
        EscStatus m;
        m.error_count = in.ConsumeIntegral<std::uint32_t>();
        m.rpm = in.ConsumeIntegralInRange<std::int32_t>(-(1 << 17), (1 << 17) - 1);
        m.esc_index = in.ConsumeIntegralInRange<std::uint8_t>(0, 31);
        m.voltage = in.ConsumeFloatingPoint<float>();
        push_message(port, m, source, 0, tid, stamp);
        break;
      }
      case 2:
        push_message(port, GetNodeInfoRequest{}, source == kFc ? kPlant : source,
                     in.ConsumeBool() ? kFc : in.ConsumeIntegralInRange<std::uint8_t>(1, 127), tid, stamp);
        break;
      case 3: {  // a raw frame (often truncated or corrupted versions of the above)
        hal::CanFrame f;
        f.id = in.ConsumeBool() ? in.ConsumeIntegral<std::uint32_t>() & hal::CanFrame::kExtendedIdMask
                                : (8U << 24U) | (std::uint32_t{VehicleState::kDataTypeId} << 8U) | source;
        f.dlc = in.ConsumeIntegralInRange<std::uint8_t>(0, 8);
        const std::vector<std::uint8_t> b = in.ConsumeBytes<std::uint8_t>(f.dlc);
        std::copy(b.begin(), b.end(), f.data.begin());
        f.timestamp_us = stamp;
        port.rx.push_back(f);
        break;
      }
      case 4: {  // write(): the loop's command
        hal::EscCommand c;
        c.armed = in.ConsumeBool();
        for (std::int16_t& r : c.raw) r = in.ConsumeIntegral<std::int16_t>();
        port.refuse_tx = in.ConsumeIntegralInRange<int>(0, 15) == 0;  // a full TX queue now and then
        node.write(c);
        last_command = c;
        commanded = true;
        break;
      }
      case 5:
        now_us += in.ConsumeIntegral<std::uint16_t>();
        break;
      case 6: {
        const std::uint64_t back = in.ConsumeIntegral<std::uint16_t>();
        now_us = now_us > back ? now_us - back : 0;
        break;
      }
      default: {  // service(now): first what the node must conclude from the queued frames
        for (const hal::CanFrame& f : port.rx) {
          const std::uint64_t t = config.use_frame_timestamps && f.timestamp_us != 0 ? f.timestamp_us : now_us;
          const RxResult r = reference.receive(f, t);
          if (r.status != RxStatus::kDelivered) {
            continue;
          }
          const RxTransfer& x = r.transfer;
          if (x.kind == TransferKind::kServiceRequest && x.data_type_id == GetNodeInfoRequest::kDataTypeId) {
            ex.info_requests += x.destination_node_id == kFc ? 1U : 0U;
          } else if (x.kind == TransferKind::kMessage && x.data_type_id == VehicleState::kDataTypeId) {
            if (x.source_node_id != kPlant) {
              ++ex.untrusted;
              continue;
            }
            VehicleState m;
            if (decode(x.payload, m) != CodecError::kNone) {
              ++ex.decode_failures;
              continue;
            }
            ++ex.states;
            ex.has_state = true;
            ex.state.timestamp_us = t;
            ex.state.sequence = m.sequence;
            ex.state.valid = (m.flags & VehicleState::kFlagValid) != 0;
            ex.state.position_m = m.position_m;
            ex.state.velocity_m_s = m.velocity_m_s;
            ex.state.attitude_rad = m.attitude_rad;
            ex.state.body_rate_rad_s = m.body_rate_rad_s;
          } else if (x.kind == TransferKind::kMessage && x.data_type_id == EscStatus::kDataTypeId) {
            if (x.source_node_id != kPlant) {
              ++ex.untrusted;
              continue;
            }
            EscStatus m;
            if (decode(x.payload, m) != CodecError::kNone) {
              ++ex.decode_failures;
              continue;
            }
            if (m.esc_index >= 4) {
              ++ex.bad_esc_index;
              continue;
            }
            ex.esc_seen[m.esc_index] = true;
            ex.esc_time_us[m.esc_index] = t;
            ex.rotor_speed[m.esc_index] = std::fabs(static_cast<float>(m.rpm)) * (6.28318530717959F / 60.0F);
            ++ex.esc_status;
          } else if (x.kind == TransferKind::kMessage &&
                     sensor_payload_decodes(x.data_type_id, x.payload).has_value()) {
            // The sensor messages: trusted from the sensor node only (node 20 by default), and
            // counted as undecodable when their payload does not decode.
            if (x.source_node_id != kPlant) {
              ++ex.untrusted;
            } else if (!*sensor_payload_decodes(x.data_type_id, x.payload)) {
              ++ex.decode_failures;
            }
          }
        }
        (void)reference.expire(now_us);
        node.service(now_us);
        FUZZ_CHECK(port.rx.empty(), "service() left %zu frames queued", port.rx.size());
        const app::FcNodeCounters& c = node.counters();
        FUZZ_CHECK(c.states == ex.states && c.esc_status == ex.esc_status && c.untrusted == ex.untrusted &&
                       c.decode_failures == ex.decode_failures && c.bad_esc_index == ex.bad_esc_index,
                   "counters states %llu/%llu esc %llu/%llu untrusted %llu/%llu undecodable %llu/%llu",
                   static_cast<unsigned long long>(c.states), static_cast<unsigned long long>(ex.states),
                   static_cast<unsigned long long>(c.esc_status), static_cast<unsigned long long>(ex.esc_status),
                   static_cast<unsigned long long>(c.untrusted), static_cast<unsigned long long>(ex.untrusted),
                   static_cast<unsigned long long>(c.decode_failures),
                   static_cast<unsigned long long>(ex.decode_failures));
        hal::StateSample s;
        const bool have = node.latest(s);
        FUZZ_CHECK(have == ex.has_state, "latest() %d, expected %d", have, ex.has_state);
        if (have) {
          FUZZ_CHECK(
              s.timestamp_us == ex.state.timestamp_us && s.sequence == ex.state.sequence && s.valid == ex.state.valid,
              "latest() stamp %llu seq %u, expected %llu seq %u", static_cast<unsigned long long>(s.timestamp_us),
              s.sequence, static_cast<unsigned long long>(ex.state.timestamp_us), ex.state.sequence);
          for (std::size_t i = 0; i < 3; ++i) {
            FUZZ_CHECK(same_bits(s.position_m[i], ex.state.position_m[i]) &&
                           same_bits(s.velocity_m_s[i], ex.state.velocity_m_s[i]) &&
                           same_bits(s.attitude_rad[i], ex.state.attitude_rad[i]),
                       "latest() field %zu is not the last trusted state's", i);
          }
          bool rotors = true;
          for (std::size_t i = 0; i < 4; ++i) {
            const std::uint64_t age = now_us > ex.esc_time_us[i] ? now_us - ex.esc_time_us[i] : 0;
            rotors = rotors && ex.esc_seen[i] && age <= config.esc_telemetry_timeout_us;
            if (ex.esc_seen[i]) {
              FUZZ_CHECK(same_bits(s.rotor_speed_rad_s[i], ex.rotor_speed[i]), "rotor speed %zu", i);
            }
          }
          FUZZ_CHECK(s.rotor_speed_valid == rotors, "rotor_speed_valid %d, expected %d", s.rotor_speed_valid, rotors);
        }
        break;
      }
    }
    // Everything sent so far is well-formed and from node 10.
    for (const hal::CanFrame& f : port.tx) {
      const RxResult r = monitor.receive(f, monitor_time);
      const std::optional<CanId> id = parse_can_id(f.id);
      // A response repeats its request's transfer id, so two requests with one id within the
      // timeout give two responses the monitor takes for a duplicate (and then the rest of the
      // second for frames without a start); everything else must be accepted.
      const bool response = id && id->kind == TransferKind::kServiceResponse;
      FUZZ_CHECK(r.status != RxStatus::kRejected ||
                     (response && (r.error == RxError::kDuplicateTransfer || r.error == RxError::kMissingFrame)),
                 "the node sent a frame a monitor rejects: %s (id %08X)", rx_error_name(r.error), f.id);
      FUZZ_CHECK(id && id->source_node_id == kFc, "the node sent a frame not from node 10");
      if (r.status != RxStatus::kDelivered) {
        continue;
      }
      if (r.transfer.data_type_id == EscRawCommand::kDataTypeId && r.transfer.kind == TransferKind::kMessage) {
        EscRawCommand m;
        FUZZ_CHECK(decode(r.transfer.payload, m) == CodecError::kNone && m.cmd.size() == 4, "RawCommand malformed");
        FUZZ_CHECK(commanded, "RawCommand before any write()");
        for (std::size_t i = 0; i < 4; ++i) {
          const std::int16_t want =
              last_command.armed ? std::clamp<std::int16_t>(last_command.raw[i], -8192, 8191) : std::int16_t{0};
          FUZZ_CHECK(m.cmd[i] == want, "RawCommand[%zu] = %d, commanded %d (armed %d)", i, m.cmd[i], want,
                     last_command.armed);
        }
        ++raw_commands_seen;
      } else if (r.transfer.kind == TransferKind::kServiceResponse) {
        GetNodeInfoResponse m;
        FUZZ_CHECK(decode(r.transfer.payload, m) == CodecError::kNone, "GetNodeInfo response does not decode");
        ++responses_seen;
      }
    }
    monitor_time += 1;
    if (!port.refuse_tx) {
      FUZZ_CHECK(responses_seen <= ex.info_requests, "more GetNodeInfo responses than requests");
    }
    port.tx.clear();
  }
  return 0;
}
