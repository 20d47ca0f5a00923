// Parsing of `candump -L` log lines (can-utils' log format), host only:
//   (1700000000.123456) vcan0 07040665#FF7C0200043FFFC5
//   (timestamp seconds.fraction) interface ID#DATA
// ID: 3 hex digits = standard 11-bit frame, 8 hex digits = extended 29-bit frame.
// DATA: 0..8 bytes as hex pairs without separators. `ID#R...` (remote frames) are recognised
// but carry no DroneCAN data. CAN FD frames: `ID##<flags>DATA`, one hex digit of flags, then a
// valid FD length of data (0..8, 12, 16, 20, 24, 32, 48, 64 bytes; docs/canfd.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hal/can_frame.hpp"

namespace windhover::tools::candump {

/// One data frame from the log.
struct LogFrame {
  std::uint64_t timestamp_us{0};
  std::string timestamp_text;  // as written in the log, e.g. "1700000000.123456"
  std::string interface;       // e.g. "vcan0"
  hal::CanFrame frame{};       // frame.timestamp_us == timestamp_us
};

enum class LineKind {
  kDataFrame,       // `frame` is valid
  kBlank,           // empty or whitespace-only line: nothing to do
  kNotClassicData,  // a valid line that is a remote frame; `error` says so
  kMalformed        // not a candump -L line; `error` says why
};

struct ParsedLine {
  LineKind kind{LineKind::kMalformed};
  LogFrame frame{};
  std::string error;
};

/// Parses one line (a trailing '\r' is ignored). Never throws on bad input.
[[nodiscard]] ParsedLine parse_candump_line(std::string_view line);

/// Formats bytes as upper-case hex without separators ("FF7C02").
[[nodiscard]] std::string to_hex(const std::uint8_t* data, std::size_t size);

}  // namespace windhover::tools::candump
