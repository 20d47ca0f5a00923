// libFuzzer target: windhover-candump's input side, the `candump -L` line parser
// (tools/candump/candump_line.hpp) and the decoder that reassembles and prints transfers from the
// lines (tools/candump/candump_decoder.hpp), fed arbitrary text split at newlines.
//
// Invariants:
//  * parse_candump_line() never throws and never reads out of bounds; a data frame has 0..8 bytes,
//    an 8-digit identifier within 29 bits or a 3-digit one within 11;
//  * a parsed data frame printed back as "(time) iface ID#DATA" parses to the same frame;
//  * the decoder never throws, counts exactly the malformed lines the parser reports, and its
//    summary is produced at the end of any input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/candump/candump_decoder.hpp"
#include "tools/candump/candump_line.hpp"

namespace {

using namespace windhover::tools::candump;

void check_round_trip(const ParsedLine& parsed) {
  const windhover::hal::CanFrame& f = parsed.frame.frame;
  // Classic: 0..8 bytes; CAN FD (ID##<flags>DATA): a valid FD length (docs/canfd.md).
  FUZZ_CHECK(f.fd ? windhover::hal::is_valid_fd_length(f.dlc) && f.dlc <= 64 : f.dlc <= 8, "dlc %u fd %d", f.dlc, f.fd);
  FUZZ_CHECK(f.extended ? f.id <= 0x1FFFFFFFU : f.id <= 0x7FFU, "id %08X extended %d", f.id, f.extended);
  FUZZ_CHECK(f.timestamp_us == parsed.frame.timestamp_us, "frame and line timestamps differ");
  char id[16];
  std::snprintf(id, sizeof id, f.extended ? "%08X" : "%03X", static_cast<unsigned>(f.id));
  const std::string line = "(" + parsed.frame.timestamp_text + ") " + parsed.frame.interface + " " + id +
                           (f.fd ? "##0" : "#") + to_hex(f.data.data(), f.dlc);
  const ParsedLine again = parse_candump_line(line);
  FUZZ_CHECK(again.kind == LineKind::kDataFrame, "'%s' does not parse back: %s", line.c_str(), again.error.c_str());
  const windhover::hal::CanFrame& g = again.frame.frame;
  FUZZ_CHECK(g.id == f.id && g.extended == f.extended && g.fd == f.fd && g.dlc == f.dlc && g.data == f.data &&
                 g.timestamp_us == f.timestamp_us && again.frame.interface == parsed.frame.interface,
             "'%s' parses back to another frame", line.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  CandumpDecoder decoder;
  std::size_t malformed = 0;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::string_view line =
        text.substr(start, newline == std::string_view::npos ? std::string_view::npos : newline - start);
    ++line_number;
    const ParsedLine parsed = parse_candump_line(line);
    if (parsed.kind == LineKind::kDataFrame) {
      check_round_trip(parsed);
    }
    malformed += parsed.kind == LineKind::kMalformed ? 1U : 0U;
    (void)decoder.process_line(line, line_number);
    if (newline == std::string_view::npos) {
      break;
    }
    start = newline + 1;
  }
  FUZZ_CHECK(decoder.malformed_lines() == malformed, "decoder counted %zu malformed lines, parser %zu",
             decoder.malformed_lines(), malformed);
  FUZZ_CHECK(!decoder.summary().empty(), "no summary");
  return 0;
}
