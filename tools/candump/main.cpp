// windhover-candump: decodes a `candump -L` log of a DroneCAN bus. Host only.
//   candump -L vcan0 | windhover-candump
//   windhover-candump flight.log
// One line per decoded transfer, per rejected frame (with the receiver counter that rejected it)
// and per malformed input line; a summary of counts at the end of input.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "tools/candump/candump_decoder.hpp"

namespace {

constexpr const char* kUsage =
    "usage: windhover-candump [FILE]\n"
    "Reads `candump -L` lines, e.g. (1700000000.123456) vcan0 07040665#FF7C0200043FFFC5,\n"
    "from FILE or from standard input (no FILE or '-'), reassembles DroneCAN transfers and\n"
    "prints one line per decoded transfer (timestamp, interface, priority, source, destination\n"
    "for services, type, transfer id and all fields), one line per rejected frame naming the\n"
    "receiver counter that rejected it, one line per malformed input line, and a summary of\n"
    "counts per type and per rejection kind at the end of input.\n"
    "Decoded types: NodeStatus, GetNodeInfo, esc.RawCommand, esc.Status, safety.ArmingStatus,\n"
    "ahrs.Solution, ahrs.RawIMU, ahrs.MagneticFieldStrength2, air_data.StaticPressure,\n"
    "air_data.StaticTemperature, gnss.Fix2, param.GetSet, param.ExecuteOpcode, RestartNode,\n"
    "GetTransportStats, rc.RCInput, dynamic_node_id.Allocation and the vendor types\n"
    "windhover.sil.VehicleState and windhover.sil.ExternalPose. Other data types are reported with\n"
    "their id and raw bytes.\n";

int run(std::istream& input) {
  windhover::tools::candump::CandumpDecoder decoder;
  std::string line;
  std::size_t line_number = 0U;
  while (std::getline(input, line)) {
    ++line_number;
    for (const std::string& report : decoder.process_line(line, line_number)) {
      std::cout << report << '\n';
    }
  }
  for (const std::string& report : decoder.summary()) {
    std::cout << report << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::cerr << "windhover-candump: expected at most one FILE, got " << argc - 1
              << " arguments (decode several logs one after the other, or cat them into standard input)\n"
              << kUsage;
    return 2;
  }
  const std::string argument = argc == 2 ? argv[1] : "-";
  if (argument == "--help" || argument == "-h") {
    std::cout << kUsage;
    return 0;
  }
  if (argument == "-") {
    return run(std::cin);
  }
  if (!argument.empty() && argument[0] == '-') {
    std::cerr << "windhover-candump: unknown option '" << argument << "'\n" << kUsage;
    return 2;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(argument, ec)) {
    std::cerr << "windhover-candump: " << argument << " is a folder; give a candump -L log file\n";
    return 2;
  }
  std::ifstream file(argument);
  if (!file) {
    std::cerr << "windhover-candump: cannot open " << argument << ": " << std::strerror(errno)
              << " (record one with: candump -L vcan0 > " << argument << ")\n";
    return 2;
  }
  return run(file);
}
