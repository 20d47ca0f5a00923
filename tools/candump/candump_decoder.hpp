// The logic of windhover-candump as a library (so tests can drive it with text lines): feed it
// `candump -L` lines, get back report lines; at the end, a summary. Host only.
//
// Report lines (one per decoded transfer, per rejected frame, per malformed input line), each
// stamped (seconds.microseconds) with the frame's time, a transfer with its first frame's time:
//   (1700000000.123456) vcan0 prio=7 src=101 RawCommand tid=5 cmd=[8191,-8192,4096,-1]
//   (1700000000.200000) vcan0 prio=30 src=10 dst=101 GetNodeInfo.Response tid=3 status={...} ...
//   (1700000000.300000) vcan0 10040A2A#EA8C49 REJECTED bad_crc: esc.Status prio=16 src=42 tid=9
//       end toggle=0                                                  (one line in the output)
//   (1700000000.400000) vcan0 1004D20A#010203C0 REJECTED unaccepted_type: unknown dtid=1234
//       message prio=16 src=10 tid=0 start end toggle=0 raw=010203   (one line in the output)
//   (1700000000.500000) vcan0 ABANDONED missing_frame: 1 unfinished transfer(s) dropped
//   line 7: malformed input: bad timestamp '(abc)'
// Frames that continue a multi-frame transfer print nothing until the transfer completes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/protocol/receiver.hpp"
#include "tools/candump/message_table.hpp"

namespace windhover::tools::candump {

/// Session slots and per-session buffer of the decoder's receiver: enough for a busy bus and
/// for every standard type (GetNodeInfo.Response is the largest, 377 bytes).
inline constexpr std::size_t kDecoderSessionCapacity = 64U;
inline constexpr std::size_t kDecoderPayloadCapacityBytes = 512U;

struct DecoderOptions {
  std::uint64_t transfer_timeout_us{dronecan::ReceiverConfig::kDefaultTransferTimeoutUs};
};

class CandumpDecoder {
 public:
  explicit CandumpDecoder(std::span<const MessageCodec> codecs = standard_codecs(), DecoderOptions options = {});

  /// Processes one input line; `line_number` (1-based) appears in reports about the line.
  [[nodiscard]] std::vector<std::string> process_line(std::string_view line, std::size_t line_number);
  /// Counts per message type and per rejection kind, for the end of input.
  [[nodiscard]] std::vector<std::string> summary() const;

  [[nodiscard]] const dronecan::RxCounters& counters() const { return receiver_->counters(); }
  [[nodiscard]] std::size_t malformed_lines() const { return malformed_lines_; }
  [[nodiscard]] std::size_t decoded_count(std::string_view display_name) const;
  [[nodiscard]] std::size_t decode_error_count() const { return decode_errors_; }

 private:
  using Receiver = dronecan::Receiver<kDecoderSessionCapacity, kDecoderPayloadCapacityBytes>;

  std::string describe_transfer(const dronecan::RxTransfer& transfer);
  std::string describe_rejection(const hal::CanFrame& frame, dronecan::RxError error);

  std::vector<MessageCodec> codecs_;
  std::vector<dronecan::AcceptedType> accepted_;  // referenced by receiver_: declared before it
  std::unique_ptr<Receiver> receiver_;
  std::map<std::string, std::size_t, std::less<>> decoded_per_type_;
  std::map<std::pair<std::uint16_t, dronecan::TransferKind>, std::size_t> unknown_type_frames_;
  std::size_t lines_{0};
  std::size_t frames_{0};
  std::size_t malformed_lines_{0};
  std::size_t not_classic_lines_{0};
  std::size_t decode_errors_{0};
};

}  // namespace windhover::tools::candump
