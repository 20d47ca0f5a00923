// DroneCAN transfer layer, receive side (UAVCAN v0 spec section 4.2 "Transfer layer";
// docs/dronecan.md "Tail byte", "Transfer CRC", "Receivers differ").
//
// A Receiver turns CAN frames into transfers. It owns a compile-time number of session slots,
// each with a compile-time payload buffer; a session is keyed by (data type id, transfer kind,
// source node, destination node for services) as in spec 4.2.3. Nothing is allocated, no clock is
// read: every call gets `now_us` (monotonic microseconds; the frame's receive time).
//
// Rules (each rejection increments exactly one counter, see RxError):
//  * Only extended 29-bit frames with 1..8 data bytes (CAN FD: a valid FD length of 1..64) are
//    DroneCAN frames (kMalformedFrame). Classic and FD frames are both accepted, but one transfer
//    is all classic or all FD (a continuation of the other kind is kMalformedFrame).
//  * CAN FD (docs/canfd.md "Wire rules"): every frame of a multi-frame transfer but the last is
//    64 bytes (a shorter one is kMalformedFrame). A frame longer than 8 bytes may end in zero
//    padding before its tail byte; the padding a frame can carry is what lies above the valid FD
//    length below its own. A frame that would exceed the type's maximum even without that
//    padding is kPayloadTooLong; bytes beyond the type's maximum that are not zero are
//    kBadPadding. The delivered payload stops at the type's maximum (it may still end in padding
//    below it: with tail array optimisation off on FD the codecs ignore it).
//  * The first frame of every transfer, single-frame ones included, must have toggle = 0
//    (spec 4.2.2). This is pydronecan's rule; libcanard delivers a single frame before it looks
//    at the toggle. Conformant senders (libcanard, pydronecan, this library) always send 0, so
//    being strict costs nothing and rejects frames that are not what they claim (kBadToggle).
//  * A continuation frame with the same toggle as the previous frame is a duplicated CAN frame
//    (a frame can arrive twice when its ACK slot is corrupted); it is dropped (kBadToggle) and the
//    transfer goes on. A continuation whose transfer id differs from the transfer in progress is
//    dropped likewise (kWrongTransferId). A continuation with no transfer in progress is
//    kMissingFrame.
//  * A new start (or a single-frame transfer) for a session whose multi-frame transfer is still
//    unfinished abandons that transfer, which is counted as kMissingFrame (its end never came) or
//    kTimedOut (it was older than the timeout anyway). The new transfer is processed normally.
//  * Duplicates (libcanard's rule): a multi-frame start that repeats the transfer id of the last
//    transfer delivered on its session, within the transfer timeout of that transfer's start, is
//    rejected (kDuplicateTransfer). Single-frame transfers are never de-duplicated: that would need
//    a session per sender for every single-frame type, and the single-frame commands we act on
//    (RawCommand, ArmingStatus) are idempotent.
//  * A multi-frame transfer must complete within `transfer_timeout_us` of its first frame
//    (default 2 s, libcanard's CANARD_TRANSFER_TIMEOUT_USEC). A late frame finds it timed out
//    (kTimedOut), and expire() times out partial transfers nobody completes.
//  * The transfer CRC is checked at the end frame (kBadCrc); the payload must fit the type's
//    maximum and the session buffer (kPayloadTooLong) and reach the type's minimum
//    (kPayloadTooShort).
//  * Each type is checked against the acceptance table (kUnacceptedType); when the caller sets a
//    source allow list, other sources are rejected (kSourceNotAllowed); when the caller sets a
//    local node id, service transfers for other nodes are rejected (kNotForThisNode). Local node
//    id 0 accepts services for everybody (a bus monitor).
//  * No free session slot for a new multi-frame transfer: kNoFreeSession. Slots are reclaimed
//    from idle sessions (least recently active first) and timed-out ones; only when every slot
//    holds a live partial transfer is a new one refused. Single-frame transfers need no slot.
// After any rejection the next good start frame of the session starts a fresh transfer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>

#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/transfer.hpp"
#include "hal/can_frame.hpp"

namespace windhover::dronecan {

/// One entry of the acceptance table: a data type the receiver reassembles.
struct AcceptedType {
  std::uint16_t data_type_id{0};
  TransferKind kind{TransferKind::kMessage};
  std::uint64_t signature{0};  // data type signature: seeds the transfer CRC
  std::uint16_t min_payload_bytes{0};
  std::uint16_t max_payload_bytes{0};
};

/// The acceptance-table entry of a message type (any type with the constants every message in
/// firmware/protocol/messages exposes).
template <typename Message>
[[nodiscard]] constexpr AcceptedType accepted_type_of() noexcept {
  static_assert(Message::kMaxPayloadBytes <= 0xFFFFU);
  return AcceptedType{Message::kDataTypeId, Message::kKind, Message::kSignature,
                      static_cast<std::uint16_t>(Message::kMinPayloadBytes),
                      static_cast<std::uint16_t>(Message::kMaxPayloadBytes)};
}

/// Why a frame was rejected. kNone: it was not.
enum class RxError : std::uint8_t {
  kNone = 0,
  kBadCrc,             // multi-frame transfer CRC mismatch
  kBadToggle,          // toggle bit not 0 in a first frame, or repeated in a continuation
  kMissingFrame,       // continuation without a start, or a transfer abandoned before its end
  kWrongTransferId,    // continuation whose transfer id is not the one in progress
  kDuplicateTransfer,  // multi-frame start repeating the last delivered transfer id in time
  kPayloadTooLong,     // more payload than the type's maximum or the session buffer
  kPayloadTooShort,    // less payload than the type's minimum (a truncated transfer)
  kTimedOut,           // a partial transfer older than the transfer timeout
  kUnacceptedType,     // data type (and kind) not in the acceptance table
  kMalformedFrame,     // not extended, DLC 0 or > 8, bad identifier, short first frame,
                       // multi-frame anonymous transfer
  kNoFreeSession,      // every session slot holds a live partial transfer
  kSourceNotAllowed,   // source node not in the caller's allow list
  kNotForThisNode,     // service transfer addressed to another node
  kBadPadding          // CAN FD: non-zero bytes where only padding can be
};

inline constexpr std::size_t kRxErrorKindCount = 14U;  // all RxError values except kNone

/// Every rejection kind, in counter order (for reports).
inline constexpr std::array<RxError, kRxErrorKindCount> kAllRxErrors{
    RxError::kBadCrc,          RxError::kBadToggle,         RxError::kMissingFrame,
    RxError::kWrongTransferId, RxError::kDuplicateTransfer, RxError::kPayloadTooLong,
    RxError::kPayloadTooShort, RxError::kTimedOut,          RxError::kUnacceptedType,
    RxError::kMalformedFrame,  RxError::kNoFreeSession,     RxError::kSourceNotAllowed,
    RxError::kNotForThisNode,  RxError::kBadPadding};

/// Stable snake_case name of a rejection kind (the candump tool prints these).
[[nodiscard]] constexpr const char* rx_error_name(RxError error) noexcept {
  switch (error) {
    case RxError::kNone:
      return "none";
    case RxError::kBadCrc:
      return "bad_crc";
    case RxError::kBadToggle:
      return "bad_toggle";
    case RxError::kMissingFrame:
      return "missing_frame";
    case RxError::kWrongTransferId:
      return "wrong_transfer_id";
    case RxError::kDuplicateTransfer:
      return "duplicate_transfer";
    case RxError::kPayloadTooLong:
      return "payload_too_long";
    case RxError::kPayloadTooShort:
      return "payload_too_short";
    case RxError::kTimedOut:
      return "timed_out";
    case RxError::kUnacceptedType:
      return "unaccepted_type";
    case RxError::kMalformedFrame:
      return "malformed_frame";
    case RxError::kNoFreeSession:
      return "no_free_session";
    case RxError::kSourceNotAllowed:
      return "source_not_allowed";
    case RxError::kNotForThisNode:
      return "not_for_this_node";
    case RxError::kBadPadding:
      return "bad_padding";
  }
  return "unknown";
}

/// Counts of delivered transfers and of each rejection kind since construction or reset().
class RxCounters {
 public:
  [[nodiscard]] std::uint32_t count(RxError error) const noexcept {
    return error == RxError::kNone ? 0U : by_error_[static_cast<std::size_t>(error) - 1U];
  }
  [[nodiscard]] std::uint32_t delivered() const noexcept { return delivered_; }
  /// Sum over all rejection kinds.
  [[nodiscard]] std::uint32_t total_rejections() const noexcept;

  void add(RxError error) noexcept {
    if (error != RxError::kNone) {
      ++by_error_[static_cast<std::size_t>(error) - 1U];
    }
  }
  void add_delivered() noexcept { ++delivered_; }
  void reset() noexcept { *this = RxCounters{}; }

 private:
  std::array<std::uint32_t, kRxErrorKindCount> by_error_{};
  std::uint32_t delivered_{0U};
};

/// Which source node ids frames are accepted from. Default: all. `none()` starts an allow list.
/// Node id 0 stands for anonymous frames.
class NodeIdFilter {
 public:
  constexpr NodeIdFilter() noexcept = default;
  [[nodiscard]] static constexpr NodeIdFilter none() noexcept {
    NodeIdFilter filter;
    filter.restricted_ = true;
    return filter;
  }
  [[nodiscard]] static constexpr NodeIdFilter only(std::initializer_list<std::uint8_t> nodes) noexcept {
    NodeIdFilter filter = none();
    for (const std::uint8_t node : nodes) {
      filter.allow(node);
    }
    return filter;
  }
  /// Adds `node` (0..127) to the allow list (no effect on an allow-all filter).
  constexpr void allow(std::uint8_t node) noexcept {
    if (node <= kMaxNodeId) {
      mask_[node / 64U] |= std::uint64_t{1} << (node % 64U);
    }
  }
  [[nodiscard]] constexpr bool allows(std::uint8_t node) const noexcept {
    return !restricted_ || (node <= kMaxNodeId && ((mask_[node / 64U] >> (node % 64U)) & 1U) != 0U);
  }
  [[nodiscard]] constexpr bool restricted() const noexcept { return restricted_; }

 private:
  bool restricted_{false};
  std::array<std::uint64_t, 2> mask_{};
};

/// How a receiver behaves. `accepted_types` is referenced, not copied: it must outlive the
/// receiver (normally a `static constexpr std::array`).
struct ReceiverConfig {
  static constexpr std::uint64_t kDefaultTransferTimeoutUs = 2'000'000U;  // libcanard's 2 s

  std::span<const AcceptedType> accepted_types{};
  std::uint8_t local_node_id{0};  // 0: accept service transfers to any node (bus monitor)
  std::uint64_t transfer_timeout_us{kDefaultTransferTimeoutUs};
  NodeIdFilter source_filter{};
};

/// A transfer handed to the application. `payload` points into the receiver and stays valid
/// until the next call to receive() on it.
struct RxTransfer {
  std::uint16_t data_type_id{0};
  TransferKind kind{TransferKind::kMessage};
  std::uint8_t priority{0};
  std::uint8_t source_node_id{0};       // 0 for anonymous messages
  std::uint8_t destination_node_id{0};  // 0 for messages
  std::uint8_t transfer_id{0};
  std::uint64_t timestamp_us{0};  // now_us of the transfer's first frame
  std::span<const std::uint8_t> payload{};
  FrameFormat format{FrameFormat::kClassic};  // decode with tail_arrays_for(format)

  [[nodiscard]] constexpr bool anonymous() const noexcept {
    return kind == TransferKind::kMessage && source_node_id == kAnonymousNodeId;
  }
};

enum class RxStatus : std::uint8_t {
  kDelivered,   // `transfer` is complete and valid
  kInProgress,  // the frame was accepted into a multi-frame transfer that is not complete yet
  kRejected     // the frame was dropped; `error` says why
};

struct RxResult {
  RxStatus status{RxStatus::kRejected};
  RxError error{RxError::kNone};
  RxTransfer transfer{};
};

namespace detail {

/// State of one session slot (internal; public only so Receiver can hold an array of them).
struct RxSession {
  bool used{false};
  bool in_progress{false};
  bool has_previous{false};  // previous_* describe the last transfer delivered on this session
  bool next_toggle{false};
  FrameFormat format{FrameFormat::kClassic};
  TransferKind kind{TransferKind::kMessage};
  std::uint16_t data_type_id{0};
  std::uint8_t source_node_id{0};
  std::uint8_t destination_node_id{0};
  std::uint8_t priority{0};
  std::uint8_t transfer_id{0};
  std::uint8_t previous_transfer_id{0};
  std::uint16_t expected_crc{0};
  std::uint16_t running_crc{0};
  std::uint16_t payload_bytes{0};
  std::uint16_t min_payload_bytes{0};
  std::uint16_t max_payload_bytes{0};  // min(type maximum, buffer capacity)
  std::uint64_t start_us{0};
  std::uint64_t previous_start_us{0};
  std::uint64_t last_activity_us{0};
};

}  // namespace detail

/// The receiver's logic over storage it does not own; use Receiver<>, which provides the storage.
class ReceiverCore {
 public:
  ReceiverCore(const ReceiverConfig& config, std::span<detail::RxSession> sessions, std::span<std::uint8_t> buffers,
               std::size_t session_capacity_bytes) noexcept;

  /// Processes one frame received at `now_us` (monotonic; pass frame.timestamp_us when the CAN
  /// driver stamps frames, the time of reading otherwise). frame.timestamp_us itself is ignored.
  [[nodiscard]] RxResult receive(const hal::CanFrame& frame, std::uint64_t now_us) noexcept;
  /// Times out partial transfers older than the timeout (each counts kTimedOut) and frees idle
  /// sessions. Call it now and then (e.g. once a second); returns the number timed out.
  std::size_t expire(std::uint64_t now_us) noexcept;

  [[nodiscard]] const RxCounters& counters() const noexcept { return counters_; }
  void reset_counters() noexcept { counters_.reset(); }
  [[nodiscard]] std::size_t transfers_in_progress() const noexcept;
  [[nodiscard]] const ReceiverConfig& config() const noexcept { return config_; }

 private:
  struct SessionKey {
    TransferKind kind;
    std::uint16_t data_type_id;
    std::uint8_t source_node_id;
    std::uint8_t destination_node_id;
  };

  RxResult reject(RxError error) noexcept;
  RxResult deliver(const detail::RxSession& header, std::uint64_t timestamp_us,
                   std::span<const std::uint8_t> payload) noexcept;
  [[nodiscard]] const AcceptedType* find_type(const CanId& id) const noexcept;
  [[nodiscard]] detail::RxSession* find_session(const SessionKey& key) noexcept;
  detail::RxSession* allocate_session(const SessionKey& key, std::uint64_t now_us) noexcept;
  [[nodiscard]] bool timed_out(std::uint64_t since_us, std::uint64_t now_us) const noexcept;
  void abandon_partial(detail::RxSession& session, std::uint64_t now_us) noexcept;
  [[nodiscard]] std::span<std::uint8_t> buffer_of(const detail::RxSession& session) noexcept;

  // What a received frame carries besides its identifier: the bytes before the tail byte, how
  // many of them are at least payload (the rest may be FD padding), and its format.
  struct FrameData {
    std::span<const std::uint8_t> bytes;
    std::size_t min_payload_bytes;
    FrameFormat format;
  };
  // Of a frame's `data` that may end in padding, how much to keep when `room` payload bytes are
  // left: kNone and the count, or the rejection (too long even unpadded; non-zero padding).
  struct Kept {
    RxError error;
    std::size_t bytes;
  };
  [[nodiscard]] static Kept keep_unpadded(const FrameData& data, std::size_t room) noexcept;

  RxResult receive_single_frame(const CanId& id, const TailByte& tail, const AcceptedType& type, const FrameData& data,
                                std::uint64_t now_us) noexcept;
  RxResult receive_start(const CanId& id, const TailByte& tail, const AcceptedType& type, const FrameData& data,
                         std::uint64_t now_us) noexcept;
  RxResult receive_continuation(const CanId& id, const TailByte& tail, const FrameData& data,
                                std::uint64_t now_us) noexcept;

  ReceiverConfig config_;
  std::span<detail::RxSession> sessions_;
  std::span<std::uint8_t> buffers_;
  std::size_t session_capacity_bytes_;
  std::array<std::uint8_t, hal::CanFrame::kMaxDataBytes - 1U> single_frame_payload_{};
  RxCounters counters_{};
};

/// A receiver with `kSessionCapacity` session slots of `kPayloadCapacityBytes` each (choose the
/// largest kMaxPayloadBytes among the accepted types; `holds()` checks that at compile time).
template <std::size_t kSessionCapacity, std::size_t kPayloadCapacityBytes>
class Receiver {
 public:
  static_assert(kSessionCapacity >= 1U, "at least one session slot");
  static_assert(kPayloadCapacityBytes >= kFramePayloadBytes, "a buffer holds at least one frame");
  static_assert(kPayloadCapacityBytes <= 0xFFFFU, "payload lengths are 16-bit");

  explicit Receiver(const ReceiverConfig& config) noexcept
      : core_(config, sessions_, buffers_, kPayloadCapacityBytes) {}
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;
  Receiver(Receiver&&) = delete;
  Receiver& operator=(Receiver&&) = delete;
  ~Receiver() = default;

  /// True if every type's maximum payload fits a session buffer.
  [[nodiscard]] static constexpr bool holds(std::span<const AcceptedType> types) noexcept {
    for (const AcceptedType& type : types) {
      if (type.max_payload_bytes > kPayloadCapacityBytes) {
        return false;
      }
    }
    return true;
  }

  [[nodiscard]] RxResult receive(const hal::CanFrame& frame, std::uint64_t now_us) noexcept {
    return core_.receive(frame, now_us);
  }
  std::size_t expire(std::uint64_t now_us) noexcept { return core_.expire(now_us); }
  [[nodiscard]] const RxCounters& counters() const noexcept { return core_.counters(); }
  void reset_counters() noexcept { core_.reset_counters(); }
  [[nodiscard]] std::size_t transfers_in_progress() const noexcept { return core_.transfers_in_progress(); }
  [[nodiscard]] static constexpr std::size_t session_capacity() noexcept { return kSessionCapacity; }
  [[nodiscard]] static constexpr std::size_t payload_capacity_bytes() noexcept { return kPayloadCapacityBytes; }

 private:
  // Declared before core_, so they exist when core_ is given spans over them.
  std::array<detail::RxSession, kSessionCapacity> sessions_{};
  std::array<std::uint8_t, kSessionCapacity * kPayloadCapacityBytes> buffers_{};
  ReceiverCore core_;
};

}  // namespace windhover::dronecan
