#include "firmware/protocol/receiver.hpp"

#include <algorithm>

#include "firmware/protocol/crc.hpp"

namespace windhover::dronecan {

std::uint32_t RxCounters::total_rejections() const noexcept {
  std::uint32_t total = 0U;
  for (const std::uint32_t count : by_error_) {
    total += count;
  }
  return total;
}

ReceiverCore::ReceiverCore(const ReceiverConfig& config, std::span<detail::RxSession> sessions,
                           std::span<std::uint8_t> buffers, std::size_t session_capacity_bytes) noexcept
    : config_(config), sessions_(sessions), buffers_(buffers), session_capacity_bytes_(session_capacity_bytes) {}

RxResult ReceiverCore::reject(RxError error) noexcept {
  counters_.add(error);
  return RxResult{RxStatus::kRejected, error, RxTransfer{}};
}

RxResult ReceiverCore::deliver(const detail::RxSession& header, std::uint64_t timestamp_us,
                               std::span<const std::uint8_t> payload) noexcept {
  counters_.add_delivered();
  RxTransfer transfer;
  transfer.data_type_id = header.data_type_id;
  transfer.kind = header.kind;
  transfer.priority = header.priority;
  transfer.source_node_id = header.source_node_id;
  transfer.destination_node_id = header.destination_node_id;
  transfer.transfer_id = header.transfer_id;
  transfer.timestamp_us = timestamp_us;
  transfer.payload = payload;
  transfer.format = header.format;
  return RxResult{RxStatus::kDelivered, RxError::kNone, transfer};
}

bool ReceiverCore::timed_out(std::uint64_t since_us, std::uint64_t now_us) const noexcept {
  // A clock that steps back gives elapsed 0 rather than a huge unsigned difference.
  const std::uint64_t elapsed_us = now_us >= since_us ? now_us - since_us : 0U;
  return elapsed_us > config_.transfer_timeout_us;
}

const AcceptedType* ReceiverCore::find_type(const CanId& id) const noexcept {
  for (const AcceptedType& type : config_.accepted_types) {
    // Anonymous frames carry only the low 2 bits of the data type id (spec 4.2.1), so they match
    // the message types with ids 0..3 whose id equals those bits (e.g. dynamic_node_id.Allocation).
    if (type.kind == id.kind && type.data_type_id == id.data_type_id) {
      return &type;
    }
  }
  return nullptr;
}

detail::RxSession* ReceiverCore::find_session(const SessionKey& key) noexcept {
  for (detail::RxSession& session : sessions_) {
    if (session.used && session.kind == key.kind && session.data_type_id == key.data_type_id &&
        session.source_node_id == key.source_node_id && session.destination_node_id == key.destination_node_id) {
      return &session;
    }
  }
  return nullptr;
}

detail::RxSession* ReceiverCore::allocate_session(const SessionKey& key, std::uint64_t now_us) noexcept {
  // Preference: an unused slot, then one whose partial transfer is dead (timed out), then the
  // idle slot that was active least recently (it only holds de-duplication history).
  detail::RxSession* chosen = nullptr;
  int chosen_rank = 0;  // 3 unused, 2 stale partial, 1 idle
  for (detail::RxSession& session : sessions_) {
    int rank = 0;
    if (!session.used) {
      rank = 3;
    } else if (session.in_progress) {
      rank = timed_out(session.start_us, now_us) ? 2 : 0;
    } else {
      rank = 1;
    }
    if (rank > chosen_rank || (rank == 1 && chosen_rank == 1 && session.last_activity_us < chosen->last_activity_us)) {
      chosen = &session;
      chosen_rank = rank;
    }
    if (rank == 3) {
      break;
    }
  }
  if (chosen == nullptr) {
    return nullptr;
  }
  if (chosen->used && chosen->in_progress) {
    abandon_partial(*chosen, now_us);  // counts kTimedOut
  }
  *chosen = detail::RxSession{};
  chosen->used = true;
  chosen->kind = key.kind;
  chosen->data_type_id = key.data_type_id;
  chosen->source_node_id = key.source_node_id;
  chosen->destination_node_id = key.destination_node_id;
  chosen->last_activity_us = now_us;
  return chosen;
}

void ReceiverCore::abandon_partial(detail::RxSession& session, std::uint64_t now_us) noexcept {
  counters_.add(timed_out(session.start_us, now_us) ? RxError::kTimedOut : RxError::kMissingFrame);
  session.in_progress = false;
}

std::span<std::uint8_t> ReceiverCore::buffer_of(const detail::RxSession& session) noexcept {
  const auto index = static_cast<std::size_t>(&session - sessions_.data());
  return buffers_.subspan(index * session_capacity_bytes_, session_capacity_bytes_);
}

std::size_t ReceiverCore::transfers_in_progress() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(sessions_.begin(), sessions_.end(),
                    [](const detail::RxSession& session) { return session.used && session.in_progress; }));
}

std::size_t ReceiverCore::expire(std::uint64_t now_us) noexcept {
  std::size_t expired = 0U;
  for (detail::RxSession& session : sessions_) {
    if (!session.used) {
      continue;
    }
    if (session.in_progress && timed_out(session.start_us, now_us)) {
      abandon_partial(session, now_us);
      ++expired;
    }
    if (!session.in_progress && timed_out(session.last_activity_us, now_us)) {
      session = detail::RxSession{};  // history older than the timeout de-duplicates nothing
    }
  }
  return expired;
}

namespace {

// A DroneCAN frame's length: 1..8 bytes classic, a valid FD length up to the build's frame size
// on FD (hal/can_frame.hpp).
bool valid_length(const hal::CanFrame& frame) noexcept {
  if (frame.dlc == 0U) {
    return false;
  }
  if (!frame.fd) {
    return frame.dlc <= hal::kClassicMaxDataBytes;
  }
  return frame.dlc <= hal::CanFrame::kMaxDataBytes && hal::is_valid_fd_length(frame.dlc);
}

}  // namespace

ReceiverCore::Kept ReceiverCore::keep_unpadded(const FrameData& data, std::size_t room) noexcept {
  if (data.min_payload_bytes > room) {
    return {RxError::kPayloadTooLong, 0U};
  }
  const std::size_t kept = std::min(data.bytes.size(), room);
  const std::span<const std::uint8_t> padding = data.bytes.subspan(kept);
  if (std::any_of(padding.begin(), padding.end(), [](std::uint8_t byte) { return byte != 0U; })) {
    return {RxError::kBadPadding, 0U};
  }
  return {RxError::kNone, kept};
}

RxResult ReceiverCore::receive(const hal::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (!frame.extended || !valid_length(frame)) {
    return reject(RxError::kMalformedFrame);
  }
  const std::optional<CanId> id = parse_can_id(frame.id);
  if (!id) {
    return reject(RxError::kMalformedFrame);
  }
  const TailByte tail = TailByte::decode(frame.data[frame.dlc - 1U]);
  const std::size_t content_bytes = frame.dlc - 1U;
  // An FD end frame above 8 bytes was padded from more than the valid length below its own; the
  // other frames of a transfer are not padded.
  const bool padded = frame.fd && tail.end_of_transfer && frame.dlc > hal::kClassicMaxDataBytes;
  const std::size_t min_payload_bytes = padded ? hal::fd_length_below(frame.dlc) : content_bytes;
  const FrameData data{std::span<const std::uint8_t>(frame.data.data(), content_bytes), min_payload_bytes,
                       frame.fd ? FrameFormat::kFd : FrameFormat::kClassic};
  if (id->anonymous() && !(tail.start_of_transfer && tail.end_of_transfer)) {
    return reject(RxError::kMalformedFrame);  // anonymous transfers are single-frame (4.2.1)
  }
  if (frame.fd && !tail.end_of_transfer && frame.dlc != hal::kFdMaxDataBytes) {
    return reject(RxError::kMalformedFrame);  // FD senders pad only the last frame of a transfer
  }
  if (!config_.source_filter.allows(id->source_node_id)) {
    return reject(RxError::kSourceNotAllowed);
  }
  if (id->kind != TransferKind::kMessage && config_.local_node_id != kAnonymousNodeId &&
      id->destination_node_id != config_.local_node_id) {
    return reject(RxError::kNotForThisNode);
  }
  const AcceptedType* type = find_type(*id);
  if (type == nullptr) {
    return reject(RxError::kUnacceptedType);
  }
  if (tail.start_of_transfer && tail.end_of_transfer) {
    return receive_single_frame(*id, tail, *type, data, now_us);
  }
  if (tail.start_of_transfer) {
    return receive_start(*id, tail, *type, data, now_us);
  }
  return receive_continuation(*id, tail, data, now_us);
}

RxResult ReceiverCore::receive_single_frame(const CanId& id, const TailByte& tail, const AcceptedType& type,
                                            const FrameData& data, std::uint64_t now_us) noexcept {
  if (tail.toggle) {
    return reject(RxError::kBadToggle);
  }
  const Kept kept = keep_unpadded(data, type.max_payload_bytes);
  if (kept.error != RxError::kNone) {
    return reject(kept.error);
  }
  if (data.bytes.size() < type.min_payload_bytes) {
    return reject(RxError::kPayloadTooShort);
  }
  const SessionKey key{id.kind, id.data_type_id, id.source_node_id, id.destination_node_id};
  if (detail::RxSession* session = find_session(key); session != nullptr && session->in_progress) {
    abandon_partial(*session, now_us);  // the sender has moved on to a new transfer
  }
  std::copy_n(data.bytes.begin(), kept.bytes, single_frame_payload_.begin());
  detail::RxSession header;
  header.kind = id.kind;
  header.data_type_id = id.data_type_id;
  header.source_node_id = id.source_node_id;
  header.destination_node_id = id.destination_node_id;
  header.priority = id.priority;
  header.transfer_id = tail.transfer_id;
  header.format = data.format;
  return deliver(header, now_us, std::span<const std::uint8_t>(single_frame_payload_.data(), kept.bytes));
}

RxResult ReceiverCore::receive_start(const CanId& id, const TailByte& tail, const AcceptedType& type,
                                     const FrameData& data, std::uint64_t now_us) noexcept {
  if (tail.toggle) {
    return reject(RxError::kBadToggle);
  }
  if (data.bytes.size() < kTransferCrcBytes) {
    return reject(RxError::kMalformedFrame);  // a multi-frame start carries the CRC
  }
  const SessionKey key{id.kind, id.data_type_id, id.source_node_id, id.destination_node_id};
  detail::RxSession* session = find_session(key);
  if (session == nullptr) {
    session = allocate_session(key, now_us);
    if (session == nullptr) {
      return reject(RxError::kNoFreeSession);
    }
  } else if (session->in_progress) {
    abandon_partial(*session, now_us);
  }
  session->last_activity_us = now_us;
  if (session->has_previous && session->previous_transfer_id == tail.transfer_id &&
      !timed_out(session->previous_start_us, now_us)) {
    return reject(RxError::kDuplicateTransfer);
  }
  const std::span<const std::uint8_t> payload = data.bytes.subspan(kTransferCrcBytes);
  const auto max_bytes =
      static_cast<std::uint16_t>(std::min<std::size_t>(type.max_payload_bytes, session_capacity_bytes_));
  if (payload.size() > max_bytes) {
    return reject(RxError::kPayloadTooLong);
  }
  session->in_progress = true;
  session->next_toggle = true;
  session->format = data.format;
  session->priority = id.priority;
  session->transfer_id = tail.transfer_id;
  session->start_us = now_us;
  session->min_payload_bytes = type.min_payload_bytes;
  session->max_payload_bytes = max_bytes;
  session->expected_crc = static_cast<std::uint16_t>(data.bytes[0] | (data.bytes[1] << 8U));  // little-endian
  session->running_crc = crc16_add(transfer_crc_seed(type.signature), payload);
  session->payload_bytes = static_cast<std::uint16_t>(payload.size());
  std::copy(payload.begin(), payload.end(), buffer_of(*session).begin());
  return RxResult{RxStatus::kInProgress, RxError::kNone, RxTransfer{}};
}

RxResult ReceiverCore::receive_continuation(const CanId& id, const TailByte& tail, const FrameData& data,
                                            std::uint64_t now_us) noexcept {
  const SessionKey key{id.kind, id.data_type_id, id.source_node_id, id.destination_node_id};
  detail::RxSession* session = find_session(key);
  if (session == nullptr || !session->in_progress) {
    return reject(RxError::kMissingFrame);
  }
  if (timed_out(session->start_us, now_us)) {
    session->in_progress = false;
    return reject(RxError::kTimedOut);
  }
  if (tail.transfer_id != session->transfer_id) {
    return reject(RxError::kWrongTransferId);  // a stray frame; the transfer goes on
  }
  if (data.format != session->format) {
    return reject(RxError::kMalformedFrame);  // a classic frame in an FD transfer or back; it goes on
  }
  if (tail.toggle != session->next_toggle) {
    return reject(RxError::kBadToggle);  // a duplicated frame; the transfer goes on
  }
  // Only an FD end frame can carry padding beyond the type's maximum; elsewhere every byte counts.
  const Kept kept = keep_unpadded(data, session->max_payload_bytes - session->payload_bytes);
  if (kept.error != RxError::kNone) {
    session->in_progress = false;
    return reject(kept.error);
  }
  std::copy_n(data.bytes.begin(), kept.bytes, buffer_of(*session).begin() + session->payload_bytes);
  session->payload_bytes = static_cast<std::uint16_t>(session->payload_bytes + kept.bytes);
  session->running_crc = crc16_add(session->running_crc, data.bytes);  // padding included (docs/canfd.md)
  session->next_toggle = !session->next_toggle;
  session->last_activity_us = now_us;
  if (!tail.end_of_transfer) {
    return RxResult{RxStatus::kInProgress, RxError::kNone, RxTransfer{}};
  }
  session->in_progress = false;
  if (session->running_crc != session->expected_crc) {
    return reject(RxError::kBadCrc);
  }
  if (session->payload_bytes < session->min_payload_bytes) {
    return reject(RxError::kPayloadTooShort);
  }
  session->has_previous = true;
  session->previous_transfer_id = session->transfer_id;
  session->previous_start_us = session->start_us;
  return deliver(*session, session->start_us, buffer_of(*session).first(session->payload_bytes));
}

}  // namespace windhover::dronecan
