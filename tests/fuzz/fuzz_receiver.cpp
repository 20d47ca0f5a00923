// libFuzzer target: the DroneCAN receiver (firmware/protocol/receiver.hpp) fed arbitrary frame
// sequences with arbitrary timestamps, checked against a shadow model built only from what the
// receiver reported frame by frame.
//
// The input is a program of records (FuzzedDataProvider):
//   raw frame        any identifier (29-bit or 11-bit, or one built from an accepted type and
//                    node ids), any DLC 0..15, any data bytes
//   valid transfer   a payload of an accepted type's size range, split by the library's own
//                    transmitter (make_frames), optionally with one fault: a frame dropped,
//                    duplicated, swapped with its neighbour, or one bit flipped
//   expire           receiver.expire(now)
// and time moves forward by arbitrary steps, sometimes backwards (a clock stepped back).
//
// Three receivers see every frame: the flight controller's (FcNode's acceptance table, local node
// 10, 8 sessions of 47 bytes), a bus monitor's (every standard type, services for any node, only
// 3 sessions so that eviction happens) and the plant's (RawCommand, ArmingStatus, GetNodeInfo,
// NodeStatus; 8-byte buffers, as sil/can/plant_main.cpp). The first input byte picks the source
// allow list and the transfer timeout (2 s or 700 us).
//
// Invariants checked per frame:
//  * every frame gets exactly one status; a rejection names its reason and increments that counter;
//    delivered() counts exactly the kDelivered results;
//  * a frame that is not an extended 1..8-byte frame with a DroneCAN identifier is kMalformedFrame;
//  * nothing is delivered or accepted into a transfer unless its type is in the table, its source
//    passes the allow list and (services) it is addressed to this node;
//  * a delivered single-frame transfer is that frame's data before the tail byte, stamped now;
//  * a delivered multi-frame transfer is exactly the data of the start frame (after the CRC) and of
//    the continuations the receiver accepted since, its transfer CRC (seeded with the type's
//    signature) equals the CRC in the start frame, it carries the start frame's transfer id,
//    priority and time, it completed within the timeout, and it was delivered after a start frame
//    the receiver accepted (never out of nothing);
//  * every delivered payload length is within the type's [min, max] and the session buffer, and a
//    fixed-size type decodes;
//  * a valid transfer without a fault is delivered, unless it was refused for want of a session
//    slot or as a repeat of the last transfer id within the timeout (both documented rejections),
//    or its frames were spread over more than the timeout.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "firmware/app/fc_node.hpp"
#include "firmware/protocol/crc.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "firmware/protocol/transfer.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace windhover;
using namespace windhover::dronecan;

// A CanPort that satisfies the concept, only to name FcNode's acceptance table.
struct NullPort {
  bool send(const hal::CanFrame&) { return true; }
  bool receive(hal::CanFrame&) { return false; }
  [[nodiscard]] hal::CanErrorCounters error_counters() const { return {}; }
};

constexpr auto kFcTypes = app::FcNode<NullPort>::kAcceptedTypes;
// As PlantNode::kAccepted in sil/can/plant_main.cpp.
constexpr std::array kPlantTypes{accepted_type_of<EscRawCommand>(), accepted_type_of<ArmingStatus>(),
                                 accepted_type_of<GetNodeInfoRequest>(), accepted_type_of<NodeStatus>()};

using Key = std::tuple<TransferKind, std::uint16_t, std::uint8_t, std::uint8_t>;

// What the receiver must be doing on one session, as far as its reports tell.
struct Shadow {
  enum class State : std::uint8_t { kIdle, kInProgress, kUnknown } state{State::kIdle};
  std::uint16_t crc{0};
  std::uint8_t transfer_id{0};
  std::uint8_t priority{0};
  bool next_toggle{false};
  std::uint64_t start_us{0};
  std::vector<std::uint8_t> payload;
};

bool decodes(std::uint16_t data_type_id, TransferKind kind, std::span<const std::uint8_t> payload) {
  // Fixed-size types must decode once the receiver has checked their length.
  if (kind == TransferKind::kMessage && data_type_id == VehicleState::kDataTypeId) {
    VehicleState m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kMessage && data_type_id == EscStatus::kDataTypeId) {
    EscStatus m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kMessage && data_type_id == NodeStatus::kDataTypeId) {
    NodeStatus m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kMessage && data_type_id == ArmingStatus::kDataTypeId) {
    ArmingStatus m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kServiceRequest && data_type_id == ParamExecuteOpcodeRequest::kDataTypeId) {
    ParamExecuteOpcodeRequest m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kServiceResponse && data_type_id == ParamExecuteOpcodeResponse::kDataTypeId) {
    ParamExecuteOpcodeResponse m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kServiceRequest && data_type_id == RestartNodeRequest::kDataTypeId) {
    RestartNodeRequest m;
    return decode(payload, m) == CodecError::kNone;
  }
  if (kind == TransferKind::kServiceResponse && data_type_id == RestartNodeResponse::kDataTypeId) {
    RestartNodeResponse m;
    return decode(payload, m) == CodecError::kNone;
  }
  // Variable-size types may legitimately fail (e.g. a certificate length beyond the payload);
  // they must only not crash.
  if (kind == TransferKind::kMessage && data_type_id == EscRawCommand::kDataTypeId) {
    EscRawCommand m;
    (void)decode(payload, m);
  } else if (kind == TransferKind::kMessage && data_type_id == AhrsSolution::kDataTypeId) {
    AhrsSolution m;
    (void)decode(payload, m);
  } else if (kind == TransferKind::kServiceResponse && data_type_id == GetNodeInfoResponse::kDataTypeId) {
    GetNodeInfoResponse m;
    (void)decode(payload, m);
  } else if (data_type_id == ParamGetSetRequest::kDataTypeId && kind != TransferKind::kMessage) {
    if (kind == TransferKind::kServiceRequest) {
      ParamGetSetRequest m;
      (void)decode(payload, m);
    } else {
      ParamGetSetResponse m;
      (void)decode(payload, m);
    }
  } else if (kind == TransferKind::kServiceResponse && data_type_id == GetTransportStatsResponse::kDataTypeId) {
    GetTransportStatsResponse m;
    (void)decode(payload, m);
  } else if (kind == TransferKind::kMessage && data_type_id == RcInput::kDataTypeId) {
    RcInput m;
    (void)decode(payload, m);
  } else if (kind == TransferKind::kMessage && data_type_id == DynamicNodeIdAllocation::kDataTypeId) {
    DynamicNodeIdAllocation m;
    (void)decode(payload, m);
  }
  return true;
}

struct FrameReport {
  RxResult result;
  std::vector<std::uint8_t> delivered;  // copy of the payload when delivered
};

template <std::size_t kSessions, std::size_t kBufferBytes>
class Harness {
 public:
  Harness(const char* name, const ReceiverConfig& config)
      : name_(name), types_(config.accepted_types), rx_(config), config_(config) {}
  Harness(const Harness&) = delete;
  Harness& operator=(const Harness&) = delete;

  [[nodiscard]] const AcceptedType* find(TransferKind kind, std::uint16_t data_type_id) const {
    for (const AcceptedType& t : types_) {
      if (t.kind == kind && t.data_type_id == data_type_id) {
        return &t;
      }
    }
    return nullptr;
  }

  // Whether this receiver is meant to take transfers with this identifier at all.
  [[nodiscard]] bool admits(const CanId& id) const {
    if (find(id.kind, id.data_type_id) == nullptr || !config_.source_filter.allows(id.source_node_id)) {
      return false;
    }
    return id.kind == TransferKind::kMessage || config_.local_node_id == kAnonymousNodeId ||
           id.destination_node_id == config_.local_node_id;
  }

  FrameReport feed(const hal::CanFrame& frame, std::uint64_t now_us) {
    const RxCounters before = rx_.counters();
    FrameReport report;
    report.result = rx_.receive(frame, now_us);
    const RxResult& r = report.result;
    const RxCounters& after = rx_.counters();

    switch (r.status) {
      case RxStatus::kRejected:
        FUZZ_CHECK(r.error != RxError::kNone, "%s: rejected without a reason", name_);
        FUZZ_CHECK(after.count(r.error) >= before.count(r.error) + 1, "%s: %s not counted", name_,
                   rx_error_name(r.error));
        FUZZ_CHECK(after.delivered() == before.delivered(), "%s: delivered() moved on a rejection", name_);
        break;
      case RxStatus::kInProgress:
        FUZZ_CHECK(r.error == RxError::kNone && after.delivered() == before.delivered(), "%s: in progress", name_);
        break;
      case RxStatus::kDelivered:
        FUZZ_CHECK(r.error == RxError::kNone, "%s: delivered with an error", name_);
        FUZZ_CHECK(after.delivered() == before.delivered() + 1, "%s: delivered() not incremented", name_);
        report.delivered.assign(r.transfer.payload.begin(), r.transfer.payload.end());
        break;
    }
    FUZZ_CHECK(rx_.transfers_in_progress() <= kSessions, "%s: %zu transfers in progress, %zu slots", name_,
               rx_.transfers_in_progress(), kSessions);

    // The frames made here are classic (fd false): 1..8 bytes. CAN FD frames are covered by
    // tests/protocol/transfer_fd_test.cpp; this oracle models the classic rules only.
    const bool shaped = frame.extended && !frame.fd && frame.dlc >= 1 && frame.dlc <= hal::kClassicMaxDataBytes;
    const std::optional<CanId> id = shaped ? parse_can_id(frame.id) : std::nullopt;
    if (!id) {
      FUZZ_CHECK(r.status == RxStatus::kRejected && r.error == RxError::kMalformedFrame,
                 "%s: a frame without a DroneCAN identifier or length was not kMalformedFrame (%s)", name_,
                 rx_error_name(r.error));
      return report;
    }
    const TailByte tail = TailByte::decode(frame.data[frame.dlc - 1U]);
    const std::span<const std::uint8_t> data(frame.data.data(), frame.dlc - 1U);
    if (r.status != RxStatus::kRejected) {
      FUZZ_CHECK(admits(*id), "%s: took a frame of dtid %u kind %d from node %u to node %u it should not", name_,
                 id->data_type_id, static_cast<int>(id->kind), id->source_node_id, id->destination_node_id);
    }
    const Key key{id->kind, id->data_type_id, id->source_node_id, id->destination_node_id};
    Shadow& s = shadows_[key];
    const bool single = tail.start_of_transfer && tail.end_of_transfer;

    if (r.status == RxStatus::kDelivered) {
      const RxTransfer& t = r.transfer;
      const AcceptedType* type = find(id->kind, id->data_type_id);
      FUZZ_CHECK(type != nullptr, "%s: delivered an unaccepted type", name_);
      FUZZ_CHECK(t.data_type_id == id->data_type_id && t.kind == id->kind && t.source_node_id == id->source_node_id &&
                     t.destination_node_id == id->destination_node_id,
                 "%s: delivered transfer names another session", name_);
      const std::size_t max_bytes = std::min<std::size_t>(type->max_payload_bytes, kBufferBytes);
      FUZZ_CHECK(t.payload.size() >= type->min_payload_bytes && t.payload.size() <= max_bytes,
                 "%s: payload of %zu bytes outside [%u, %zu]", name_, t.payload.size(), type->min_payload_bytes,
                 max_bytes);
      FUZZ_CHECK(t.transfer_id == tail.transfer_id, "%s: transfer id %u, frame says %u", name_, t.transfer_id,
                 tail.transfer_id);
      FUZZ_CHECK(decodes(t.data_type_id, t.kind, t.payload), "%s: a fixed-size type of the right length did not decode",
                 name_);
      if (single) {
        FUZZ_CHECK(!tail.toggle, "%s: single frame with toggle 1 delivered", name_);
        FUZZ_CHECK(std::equal(t.payload.begin(), t.payload.end(), data.begin(), data.end()),
                   "%s: single-frame payload differs from the frame", name_);
        FUZZ_CHECK(t.timestamp_us == now_us && t.priority == id->priority, "%s: single-frame stamp or priority", name_);
      } else {
        FUZZ_CHECK(!tail.start_of_transfer && tail.end_of_transfer, "%s: multi-frame delivered on a non-end frame",
                   name_);
        FUZZ_CHECK(s.state != Shadow::State::kIdle, "%s: a multi-frame transfer delivered without an accepted start",
                   name_);
        if (s.state == Shadow::State::kInProgress) {
          std::vector<std::uint8_t> expected = s.payload;
          expected.insert(expected.end(), data.begin(), data.end());
          FUZZ_CHECK(std::equal(t.payload.begin(), t.payload.end(), expected.begin(), expected.end()),
                     "%s: reassembled payload (%zu bytes) differs from the accepted frames (%zu bytes)", name_,
                     t.payload.size(), expected.size());
          FUZZ_CHECK(crc16_add(transfer_crc_seed(type->signature), t.payload) == s.crc,
                     "%s: delivered with a transfer CRC that does not match", name_);
          FUZZ_CHECK(t.transfer_id == s.transfer_id && t.priority == s.priority && t.timestamp_us == s.start_us,
                     "%s: transfer id, priority or time not the start frame's", name_);
          FUZZ_CHECK(now_us < s.start_us || now_us - s.start_us <= config_.transfer_timeout_us,
                     "%s: delivered %llu us after its start, timeout %llu", name_,
                     static_cast<unsigned long long>(now_us - s.start_us),
                     static_cast<unsigned long long>(config_.transfer_timeout_us));
        }
      }
      s.state = Shadow::State::kIdle;
      return report;
    }

    if (r.status == RxStatus::kInProgress) {
      FUZZ_CHECK(!single, "%s: a single frame left in progress", name_);
      if (tail.start_of_transfer) {
        FUZZ_CHECK(!tail.toggle && data.size() >= kTransferCrcBytes, "%s: bad start accepted", name_);
        s.state = Shadow::State::kInProgress;
        s.crc = static_cast<std::uint16_t>(data[0] | (data[1] << 8U));
        s.transfer_id = tail.transfer_id;
        s.priority = id->priority;
        s.next_toggle = true;
        s.start_us = now_us;
        s.payload.assign(data.begin() + kTransferCrcBytes, data.end());
      } else {
        FUZZ_CHECK(s.state != Shadow::State::kIdle, "%s: continuation accepted with no transfer in progress", name_);
        if (s.state == Shadow::State::kInProgress) {
          FUZZ_CHECK(tail.transfer_id == s.transfer_id && tail.toggle == s.next_toggle,
                     "%s: continuation with tid %u toggle %d accepted, expected tid %u toggle %d", name_,
                     tail.transfer_id, tail.toggle, s.transfer_id, s.next_toggle);
          s.payload.insert(s.payload.end(), data.begin(), data.end());
          s.next_toggle = !s.next_toggle;
        }
      }
      return report;
    }

    // Rejected: what it leaves of the session.
    switch (r.error) {
      case RxError::kBadToggle:
      case RxError::kWrongTransferId:
      case RxError::kUnacceptedType:
      case RxError::kSourceNotAllowed:
      case RxError::kNotForThisNode:
      case RxError::kMalformedFrame:
        break;  // refused before the session was touched
      case RxError::kMissingFrame:
        if (!tail.start_of_transfer) {
          s.state = Shadow::State::kIdle;  // a continuation found nothing in progress
        }
        break;
      case RxError::kNoFreeSession:
        s.state = Shadow::State::kIdle;  // this key has no session at all
        break;
      case RxError::kDuplicateTransfer:
      case RxError::kBadCrc:
      case RxError::kPayloadTooLong:
      case RxError::kPayloadTooShort:
      case RxError::kTimedOut:
        // A start: any transfer in progress was abandoned first. A continuation: the transfer ended.
        // A single frame refused for its length abandons nothing.
        if (!single) {
          s.state = Shadow::State::kIdle;
        }
        break;
      case RxError::kBadPadding:
        FUZZ_CHECK(frame.fd, "%s: bad_padding on a classic frame, which has no padding", name_);
        break;
      case RxError::kNone:
        break;
    }
    return report;
  }

  void expire(std::uint64_t now_us) {
    const std::size_t expired = rx_.expire(now_us);
    FUZZ_CHECK(expired <= kSessions, "%s: expired %zu of %zu sessions", name_, expired, kSessions);
    FUZZ_CHECK(rx_.transfers_in_progress() <= kSessions, "%s: in progress after expire", name_);
    for (auto& [key, s] : shadows_) {
      if (s.state == Shadow::State::kInProgress && now_us > s.start_us &&
          now_us - s.start_us > config_.transfer_timeout_us) {
        s.state = Shadow::State::kIdle;
      }
    }
  }

  void check_delivered_count(std::uint64_t expected) const {
    FUZZ_CHECK(rx_.counters().delivered() == expected, "%s: delivered() = %u, %llu deliveries seen", name_,
               rx_.counters().delivered(), static_cast<unsigned long long>(expected));
  }

  [[nodiscard]] const ReceiverConfig& config() const { return config_; }
  [[nodiscard]] static constexpr std::size_t buffer_bytes() { return kBufferBytes; }

 private:
  const char* name_;
  std::span<const AcceptedType> types_;
  Receiver<kSessions, kBufferBytes> rx_;
  ReceiverConfig config_;
  std::map<Key, Shadow> shadows_;
};

}  // namespace

namespace {

constexpr auto kAllTypes = kStandardAcceptedTypes;  // every type the library has a codec for
constexpr std::size_t kLargestGeneratedPayload = 600;

struct Stations {
  explicit Stations(std::uint8_t setup)
      : fc("fc", make(setup, kFcTypes, 10, (setup & 2U) != 0 ? NodeIdFilter::only({20}) : NodeIdFilter{})),
        monitor("monitor", make(setup, kStandardAcceptedTypes, 0, NodeIdFilter{})),
        plant("plant", make(setup, kPlantTypes, 20, (setup & 4U) != 0 ? NodeIdFilter::only({10}) : NodeIdFilter{})) {}

  static ReceiverConfig make(std::uint8_t setup, std::span<const AcceptedType> types, std::uint8_t local,
                             NodeIdFilter filter) {
    ReceiverConfig c;
    c.accepted_types = types;
    c.local_node_id = local;
    c.source_filter = filter;
    c.transfer_timeout_us = (setup & 1U) != 0 ? 700U : ReceiverConfig::kDefaultTransferTimeoutUs;
    return c;
  }

  Harness<8, app::FcNode<NullPort>::kMaxPayloadBytes> fc;  // as FcNode
  Harness<3, 512> monitor;
  Harness<8, 8> plant;  // as PlantNode
  std::array<std::uint64_t, 3> delivered{};

  std::array<FrameReport, 3> feed(const hal::CanFrame& frame, std::uint64_t now_us) {
    std::array<FrameReport, 3> r{fc.feed(frame, now_us), monitor.feed(frame, now_us), plant.feed(frame, now_us)};
    for (std::size_t i = 0; i < 3; ++i) {
      delivered[i] += r[i].result.status == RxStatus::kDelivered ? 1U : 0U;
    }
    return r;
  }
  void expire(std::uint64_t now_us) {
    fc.expire(now_us);
    monitor.expire(now_us);
    plant.expire(now_us);
  }
};

hal::CanFrame raw_frame(FuzzedDataProvider& in) {
  hal::CanFrame f;
  const auto how = in.ConsumeIntegral<std::uint8_t>();
  if ((how & 0x80U) != 0) {
    f.id = in.ConsumeIntegral<std::uint32_t>();  // bits above 28 included: must be refused
    f.extended = (how & 0x40U) == 0;
  } else {
    // An identifier of a type some receiver accepts, so that frames reach the session logic.
    const AcceptedType& type = kAllTypes[how % kAllTypes.size()];
    CanId id;
    id.kind = type.kind;
    id.data_type_id = type.data_type_id;
    id.priority = static_cast<std::uint8_t>(in.ConsumeIntegral<std::uint8_t>() & 31U);
    id.source_node_id = static_cast<std::uint8_t>(in.ConsumeIntegral<std::uint8_t>() & 0x7FU);
    id.destination_node_id =
        type.kind == TransferKind::kMessage ? 0 : static_cast<std::uint8_t>(in.ConsumeIntegral<std::uint8_t>() & 0x7FU);
    f.id = make_can_id(id).value_or(in.ConsumeIntegral<std::uint32_t>() & hal::CanFrame::kExtendedIdMask);
  }
  f.dlc = in.ConsumeIntegralInRange<std::uint8_t>(0, 15);  // 9..15: not a classic frame
  const std::vector<std::uint8_t> bytes = in.ConsumeBytes<std::uint8_t>(hal::kClassicMaxDataBytes);
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  if ((how & 0x20U) != 0 && f.dlc >= 1 && f.dlc <= 8) {
    // A tail byte built from its fields, so that starts, ends and toggles are common.
    TailByte tail;
    const auto bits = in.ConsumeIntegral<std::uint8_t>();
    tail.start_of_transfer = (bits & 1U) != 0;
    tail.end_of_transfer = (bits & 2U) != 0;
    tail.toggle = (bits & 4U) != 0;
    tail.transfer_id = static_cast<std::uint8_t>(bits >> 3U);
    f.data[f.dlc - 1U] = tail.encode();
  }
  return f;
}

void valid_transfer(FuzzedDataProvider& in, Stations& st, std::uint64_t& now_us) {
  const AcceptedType& type = kAllTypes[in.ConsumeIntegralInRange<std::size_t>(0, kAllTypes.size() - 1)];
  const std::size_t max_len = std::min<std::size_t>(type.max_payload_bytes, kLargestGeneratedPayload);
  const std::size_t len = in.ConsumeIntegralInRange<std::size_t>(type.min_payload_bytes, max_len);
  std::vector<std::uint8_t> payload = in.ConsumeBytes<std::uint8_t>(len);
  payload.resize(len);
  TxTransfer t;
  t.kind = type.kind;
  t.data_type_id = type.data_type_id;
  t.data_type_signature = type.signature;
  t.priority = static_cast<std::uint8_t>(in.ConsumeIntegral<std::uint8_t>() & 31U);
  t.source_node_id = static_cast<std::uint8_t>(in.ConsumeIntegral<std::uint8_t>() & 0x7FU);
  t.destination_node_id = type.kind == TransferKind::kMessage ? 0 : in.ConsumeIntegralInRange<std::uint8_t>(1, 127);
  t.discriminator = in.ConsumeIntegralInRange<std::uint16_t>(0, kMaxDiscriminator);
  t.transfer_id = in.ConsumeIntegralInRange<std::uint8_t>(0, 31);
  t.payload = payload;
  std::vector<hal::CanFrame> frames(frame_count_for_payload(len));
  const TxResult made = make_frames(t, frames);
  if (!made.ok()) {
    return;  // e.g. an anonymous multi-frame transfer, which the transmitter refuses
  }
  frames.resize(made.frame_count);

  // One fault, or none.
  const auto fault = in.ConsumeIntegralInRange<int>(0, 7);  // 0..3: none
  const std::size_t at = in.ConsumeIntegralInRange<std::size_t>(0, frames.size() - 1);
  switch (fault) {
    case 4:
      frames.erase(frames.begin() + static_cast<std::ptrdiff_t>(at));
      break;
    case 5:
      frames.insert(frames.begin() + static_cast<std::ptrdiff_t>(at), frames[at]);
      break;
    case 6:
      if (at + 1 < frames.size()) {
        std::swap(frames[at], frames[at + 1]);
      }
      break;
    case 7: {
      hal::CanFrame& f = frames[at];
      const auto bit = in.ConsumeIntegralInRange<unsigned>(0, f.dlc * 8U - 1U);
      f.data[bit / 8U] = static_cast<std::uint8_t>(f.data[bit / 8U] ^ (1U << (bit % 8U)));
      break;
    }
    default:
      break;
  }
  const auto step_us = in.ConsumeIntegralInRange<std::uint32_t>(0, 400);

  std::vector<std::array<FrameReport, 3>> reports;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    reports.push_back(st.feed(frames[i], now_us + i * step_us));
  }
  const std::uint64_t spread_us = (frames.size() - 1U) * step_us;
  now_us += spread_us;
  if (fault >= 4 || frames.empty()) {
    return;
  }

  // Without a fault the transfer must arrive, except for the documented refusals.
  const std::optional<CanId> id = parse_can_id(frames[0].id);
  FUZZ_CHECK(id.has_value(), "the transmitter made an identifier the parser refuses: %08X", frames[0].id);
  auto expect = [&](auto& harness, std::size_t k, const char* name) {
    if (!harness.admits(*id) || len > harness.buffer_bytes() || spread_us > harness.config().transfer_timeout_us) {
      return;
    }
    const RxResult& first = reports.front()[k].result;
    if (first.status == RxStatus::kRejected &&
        (first.error == RxError::kNoFreeSession || first.error == RxError::kDuplicateTransfer)) {
      return;
    }
    const FrameReport& last = reports.back()[k];
    FUZZ_CHECK(last.result.status == RxStatus::kDelivered,
               "%s: a valid %zu-byte transfer of dtid %u in %zu frames was not delivered (first frame: %s, last: %s)",
               name, len, type.data_type_id, frames.size(), rx_error_name(first.error),
               rx_error_name(last.result.error));
    FUZZ_CHECK(last.delivered == payload, "%s: a valid transfer was delivered with another payload", name);
  };
  expect(st.fc, 0, "fc");
  expect(st.monitor, 1, "monitor");
  expect(st.plant, 2, "plant");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  Stations st(in.ConsumeIntegral<std::uint8_t>());
  std::uint64_t now_us = in.ConsumeIntegral<std::uint32_t>();
  while (in.remaining_bytes() > 0) {
    const auto op = in.ConsumeIntegral<std::uint8_t>();
    switch (op >> 6U) {  // time moves on first
      case 0:
        now_us += op & 0x3FU;
        break;
      case 1:
        now_us += in.ConsumeIntegral<std::uint16_t>();
        break;
      case 2:
        now_us += std::uint64_t{in.ConsumeIntegral<std::uint16_t>()} * 1000U;
        break;
      default: {  // the clock steps back
        const std::uint64_t back = in.ConsumeIntegral<std::uint16_t>();
        now_us = now_us > back ? now_us - back : 0;
        break;
      }
    }
    switch (op & 3U) {
      case 0:
      case 1:
        (void)st.feed(raw_frame(in), now_us);
        break;
      case 2:
        valid_transfer(in, st, now_us);
        break;
      default:
        st.expire(now_us);
        break;
    }
  }
  st.fc.check_delivered_count(st.delivered[0]);
  st.monitor.check_delivered_count(st.delivered[1]);
  st.plant.check_delivered_count(st.delivered[2]);
  return 0;
}
