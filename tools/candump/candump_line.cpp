#include "tools/candump/candump_line.hpp"

#include <cctype>
#include <string>

namespace windhover::tools::candump {
namespace {

constexpr std::size_t kStandardIdDigits = 3U;
constexpr std::size_t kExtendedIdDigits = 8U;
constexpr std::size_t kMaxFractionDigits = 9U;

int hex_digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool all_digits(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

ParsedLine malformed(std::string message) {
  ParsedLine parsed;
  parsed.kind = LineKind::kMalformed;
  parsed.error = std::move(message);
  return parsed;
}

// "(1700000000.123456)" -> microseconds; the fraction may have 1..9 digits.
std::optional<std::uint64_t> parse_timestamp_us(std::string_view text) {
  const std::size_t dot = text.find('.');
  const std::string_view seconds = text.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? std::string_view{} : text.substr(dot + 1U);
  if (!all_digits(seconds) || seconds.size() > 12U ||
      (dot != std::string_view::npos && (!all_digits(fraction) || fraction.size() > kMaxFractionDigits))) {
    return std::nullopt;
  }
  std::uint64_t value_us = 0U;
  for (const char c : seconds) value_us = value_us * 10U + static_cast<std::uint64_t>(c - '0');
  value_us *= 1'000'000U;
  std::uint64_t fraction_us = 0U;
  for (std::size_t i = 0; i < 6U; ++i) {  // first six fraction digits are microseconds
    fraction_us = fraction_us * 10U + (i < fraction.size() ? static_cast<std::uint64_t>(fraction[i] - '0') : 0U);
  }
  return value_us + fraction_us;
}

}  // namespace

std::string to_hex(const std::uint8_t* data, std::size_t size) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string text;
  text.reserve(size * 2U);
  for (std::size_t i = 0; i < size; ++i) {
    text += kDigits[data[i] >> 4U];
    text += kDigits[data[i] & 0x0FU];
  }
  return text;
}

ParsedLine parse_candump_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) {
    line.remove_suffix(1);
  }
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) {
    line.remove_prefix(1);
  }
  if (line.empty()) {
    ParsedLine parsed;
    parsed.kind = LineKind::kBlank;
    return parsed;
  }

  // Three whitespace-separated fields.
  std::string_view fields[3];
  std::size_t count = 0U;
  std::size_t position = 0U;
  while (position < line.size()) {
    while (position < line.size() && (line[position] == ' ' || line[position] == '\t')) ++position;
    if (position >= line.size()) break;
    const std::size_t end = line.find_first_of(" \t", position);
    if (count < 3U) {
      fields[count] = line.substr(position, end == std::string_view::npos ? std::string_view::npos : end - position);
    }
    ++count;
    position = end == std::string_view::npos ? line.size() : end;
  }
  if (count != 3U) {
    return malformed("expected '(timestamp) interface ID#DATA', found " + std::to_string(count) + " field(s)");
  }

  const std::string_view stamp = fields[0];
  if (stamp.size() < 3U || stamp.front() != '(' || stamp.back() != ')') {
    return malformed("timestamp must look like (1700000000.123456)");
  }
  const std::string_view stamp_text = stamp.substr(1, stamp.size() - 2U);
  const std::optional<std::uint64_t> timestamp_us = parse_timestamp_us(stamp_text);
  if (!timestamp_us) {
    return malformed("bad timestamp '" + std::string(stamp) + "'");
  }

  const std::string_view frame_text = fields[2];
  const std::size_t hash = frame_text.find('#');
  if (hash == std::string_view::npos) {
    return malformed("frame must look like ID#DATA");
  }
  const std::string_view id_text = frame_text.substr(0, hash);
  std::string_view data_text = frame_text.substr(hash + 1U);
  if (id_text.size() != kStandardIdDigits && id_text.size() != kExtendedIdDigits) {
    return malformed("CAN ID must have 3 (standard) or 8 (extended) hex digits: '" + std::string(id_text) + "'");
  }
  std::uint32_t id = 0U;
  for (const char c : id_text) {
    const int digit = hex_digit_value(c);
    if (digit < 0) return malformed("bad hex digit in CAN ID '" + std::string(id_text) + "'");
    id = (id << 4U) | static_cast<std::uint32_t>(digit);
  }
  const bool extended = id_text.size() == kExtendedIdDigits;
  if (!extended && id > 0x7FFU) {
    return malformed("standard CAN ID above 0x7FF: '" + std::string(id_text) + "'");
  }
  // Eight digits hold 32 bits; an extended identifier has 29 (found by tests/fuzz/fuzz_candump:
  // such a line used to pass as a frame that the receiver then called malformed).
  if (extended && id > hal::CanFrame::kExtendedIdMask) {
    return malformed("extended CAN ID above 0x1FFFFFFF: '" + std::string(id_text) + "'");
  }

  ParsedLine parsed;
  parsed.frame.timestamp_us = *timestamp_us;
  parsed.frame.timestamp_text = std::string(stamp_text);
  parsed.frame.interface = std::string(fields[1]);
  // CAN FD: ID##<flags>DATA, one hex digit of flags (BRS 1, ESI 2) before the data.
  const bool fd = !data_text.empty() && data_text.front() == '#';
  if (fd) {
    if (data_text.size() < 2U || hex_digit_value(data_text[1]) < 0) {
      return malformed("CAN FD frame must look like ID##<flags hex digit>DATA: '" + std::string(frame_text) + "'");
    }
    data_text = data_text.substr(2U);
  }
  if (!data_text.empty() && (data_text.front() == 'R' || data_text.front() == 'r')) {
    parsed.kind = LineKind::kNotClassicData;
    parsed.error = "remote frame (carries no data)";
    return parsed;
  }
  if (data_text.size() % 2U != 0U) {
    return malformed("odd number of hex digits in data '" + std::string(data_text) + "'");
  }
  if (!fd && data_text.size() / 2U > hal::kClassicMaxDataBytes) {
    return malformed("more than 8 data bytes in '" + std::string(data_text) + "'");
  }
  if (fd && !hal::is_valid_fd_length(data_text.size() / 2U)) {
    return malformed("a CAN FD frame has 0..8, 12, 16, 20, 24, 32, 48 or 64 data bytes, not " +
                     std::to_string(data_text.size() / 2U) + " in '" + std::string(data_text) + "'");
  }
  hal::CanFrame& frame = parsed.frame.frame;
  frame.id = id;
  frame.extended = extended;
  frame.fd = fd;
  frame.dlc = static_cast<std::uint8_t>(data_text.size() / 2U);
  frame.timestamp_us = *timestamp_us;
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    const int high = hex_digit_value(data_text[2U * i]);
    const int low = hex_digit_value(data_text[2U * i + 1U]);
    if (high < 0 || low < 0) {
      return malformed("bad hex digit in data '" + std::string(data_text) + "'");
    }
    frame.data[i] = static_cast<std::uint8_t>((high << 4) | low);
  }
  parsed.kind = LineKind::kDataFrame;
  return parsed;
}

}  // namespace windhover::tools::candump
