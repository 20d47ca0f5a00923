#include "tools/candump/candump_decoder.hpp"

#include <cstdio>
#include <stdexcept>

#include "firmware/protocol/can_id.hpp"
#include "firmware/protocol/transfer.hpp"
#include "tools/candump/candump_line.hpp"

namespace windhover::tools::candump {
namespace {

using dronecan::RxError;
using dronecan::TransferKind;

const char* kind_name(TransferKind kind) {
  switch (kind) {
    case TransferKind::kMessage:
      return "message";
    case TransferKind::kServiceRequest:
      return "request";
    case TransferKind::kServiceResponse:
      return "response";
  }
  return "?";
}

std::string frame_text(const hal::CanFrame& frame) {
  char id[16];
  if (frame.extended) {
    std::snprintf(id, sizeof id, "%08X", static_cast<unsigned>(frame.id));
  } else {
    std::snprintf(id, sizeof id, "%03X", static_cast<unsigned>(frame.id));
  }
  // candump's own notation: ID#DATA for classic frames, ID##<flags>DATA for CAN FD.
  return std::string(id) + (frame.fd ? "##0" : "#") + to_hex(frame.data.data(), frame.dlc);
}

// "(seconds.microseconds) interface " at the start of every report line.
std::string line_prefix(std::uint64_t timestamp_us, const std::string& interface) {
  char stamp[48];
  std::snprintf(stamp, sizeof stamp, "(%llu.%06llu) ", static_cast<unsigned long long>(timestamp_us / 1'000'000U),
                static_cast<unsigned long long>(timestamp_us % 1'000'000U));
  return std::string(stamp) + interface + " ";
}

std::string addressing(const dronecan::CanId& id) {
  std::string text = "prio=" + std::to_string(id.priority) +
                     " src=" + (id.anonymous() ? std::string("anon") : std::to_string(id.source_node_id));
  if (id.kind != TransferKind::kMessage) {
    text += " dst=" + std::to_string(id.destination_node_id);
  }
  return text;
}

}  // namespace

CandumpDecoder::CandumpDecoder(std::span<const MessageCodec> codecs, DecoderOptions options)
    : codecs_(codecs.begin(), codecs.end()) {
  for (const MessageCodec& codec : codecs_) {
    if (codec.accepted.max_payload_bytes > kDecoderPayloadCapacityBytes) {
      throw std::invalid_argument(std::string(codec.full_name) + " does not fit the decoder's payload buffer");
    }
    accepted_.push_back(codec.accepted);
  }
  dronecan::ReceiverConfig config;
  config.accepted_types = accepted_;
  config.transfer_timeout_us = options.transfer_timeout_us;
  receiver_ = std::make_unique<Receiver>(config);
}

std::size_t CandumpDecoder::decoded_count(std::string_view display_name) const {
  const auto found = decoded_per_type_.find(display_name);
  return found == decoded_per_type_.end() ? 0U : found->second;
}

std::vector<std::string> CandumpDecoder::process_line(std::string_view line, std::size_t line_number) {
  ++lines_;
  ParsedLine parsed = parse_candump_line(line);
  switch (parsed.kind) {
    case LineKind::kBlank:
      return {};
    case LineKind::kMalformed:
      ++malformed_lines_;
      return {"line " + std::to_string(line_number) + ": malformed input: " + parsed.error};
    case LineKind::kNotClassicData:
      ++not_classic_lines_;
      return {line_prefix(parsed.frame.timestamp_us, parsed.frame.interface) + "line " + std::to_string(line_number) +
              ": ignored: " + parsed.error};
    case LineKind::kDataFrame:
      break;
  }
  ++frames_;
  const std::uint64_t now_us = parsed.frame.timestamp_us;
  const std::string prefix = line_prefix(now_us, parsed.frame.interface);
  const dronecan::RxCounters before = receiver_->counters();
  receiver_->expire(now_us);  // partial transfers the log has left behind time out now
  const dronecan::RxResult result = receiver_->receive(parsed.frame.frame, now_us);

  std::vector<std::string> report;
  // Counter increments this frame's own verdict does not explain: unfinished transfers that
  // were abandoned (superseded by a new start, or timed out).
  for (const RxError error : dronecan::kAllRxErrors) {
    std::uint32_t added = receiver_->counters().count(error) - before.count(error);
    if (result.status == dronecan::RxStatus::kRejected && result.error == error) {
      --added;
    }
    if (added > 0U) {
      report.push_back(prefix + "ABANDONED " + dronecan::rx_error_name(error) + ": " + std::to_string(added) +
                       " unfinished transfer(s) dropped");
    }
  }
  switch (result.status) {
    case dronecan::RxStatus::kDelivered:
      // Stamped with the transfer's first frame, as the receiver reports it.
      report.push_back(line_prefix(result.transfer.timestamp_us, parsed.frame.interface) +
                       describe_transfer(result.transfer));
      break;
    case dronecan::RxStatus::kInProgress:
      break;
    case dronecan::RxStatus::kRejected:
      report.push_back(prefix + describe_rejection(parsed.frame.frame, result.error));
      break;
  }
  return report;
}

std::string CandumpDecoder::describe_transfer(const dronecan::RxTransfer& transfer) {
  const MessageCodec* codec = find_codec(codecs_, transfer.data_type_id, transfer.kind);
  dronecan::CanId id;
  id.priority = transfer.priority;
  id.kind = transfer.kind;
  id.source_node_id = transfer.source_node_id;
  id.destination_node_id = transfer.destination_node_id;
  std::string text =
      addressing(id) + " " +
      (codec != nullptr ? std::string(codec->display_name) : "dtid=" + std::to_string(transfer.data_type_id)) +
      " tid=" + std::to_string(transfer.transfer_id);
  const std::string raw = to_hex(transfer.payload.data(), transfer.payload.size());
  if (codec == nullptr) {  // cannot happen: the receiver only accepts types from the table
    return text + " raw=" + raw;
  }
  dronecan::CodecError error = dronecan::CodecError::kNone;
  const std::string fields = codec->describe(transfer.payload, dronecan::tail_arrays_for(transfer.format), error);
  if (error != dronecan::CodecError::kNone) {
    ++decode_errors_;
    return text + " DECODE ERROR " + dronecan::codec_error_name(error) + " raw=" + raw;
  }
  ++decoded_per_type_[std::string(codec->display_name)];
  return text + " " + fields;
}

std::string CandumpDecoder::describe_rejection(const hal::CanFrame& frame, RxError error) {
  std::string text = frame_text(frame) + " REJECTED " + dronecan::rx_error_name(error);
  const std::optional<dronecan::CanId> id = frame.extended ? dronecan::parse_can_id(frame.id) : std::nullopt;
  if (!id || frame.dlc == 0U || frame.dlc > (frame.fd ? hal::kFdMaxDataBytes : hal::kClassicMaxDataBytes)) {
    return text;
  }
  const MessageCodec* codec = find_codec(codecs_, id->data_type_id, id->kind);
  const dronecan::TailByte tail = dronecan::TailByte::decode(frame.data[frame.dlc - 1U]);
  text.append(": ");
  if (codec != nullptr) {
    text.append(codec->display_name);
  } else {
    text.append("unknown dtid=").append(std::to_string(id->data_type_id)).append(" ");
    text.append(kind_name(id->kind));
  }
  text.append(" ").append(addressing(*id));
  text.append(" tid=").append(std::to_string(tail.transfer_id));
  text.append(tail.start_of_transfer ? " start" : "");
  text.append(tail.end_of_transfer ? " end" : "");
  text.append(tail.toggle ? " toggle=1" : " toggle=0");
  if (error == RxError::kUnacceptedType) {
    ++unknown_type_frames_[{id->data_type_id, id->kind}];
    text += " raw=" + to_hex(frame.data.data(), frame.dlc - 1U);
  }
  return text;
}

std::vector<std::string> CandumpDecoder::summary() const {
  std::vector<std::string> lines;
  const dronecan::RxCounters& counters = receiver_->counters();
  lines.push_back("summary:");
  lines.push_back("  input lines: " + std::to_string(lines_) + " (frames " + std::to_string(frames_) + ", malformed " +
                  std::to_string(malformed_lines_) + ", remote ignored " + std::to_string(not_classic_lines_) + ")");
  std::size_t decoded = 0U;
  for (const auto& [name, count] : decoded_per_type_) {
    decoded += count;
  }
  lines.push_back("  transfers decoded: " + std::to_string(decoded));
  for (const MessageCodec& codec : codecs_) {
    lines.push_back("    " + std::string(codec.display_name) + ": " +
                    std::to_string(decoded_count(codec.display_name)));
  }
  lines.push_back("  transfers that failed to decode: " + std::to_string(decode_errors_));
  lines.push_back("  rejections: " + std::to_string(counters.total_rejections()));
  for (const RxError error : dronecan::kAllRxErrors) {
    lines.push_back("    " + std::string(dronecan::rx_error_name(error)) + ": " +
                    std::to_string(counters.count(error)));
  }
  lines.push_back("  unknown data types: " + std::to_string(unknown_type_frames_.size()));
  for (const auto& [key, count] : unknown_type_frames_) {
    lines.push_back("    dtid=" + std::to_string(key.first) + " " + kind_name(key.second) + ": " +
                    std::to_string(count) + " frame(s)");
  }
  lines.push_back("  transfers incomplete at end of input: " + std::to_string(receiver_->transfers_in_progress()));
  return lines;
}

}  // namespace windhover::tools::candump
