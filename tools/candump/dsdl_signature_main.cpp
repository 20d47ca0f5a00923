// windhover-dsdl-signature: prints the data type signature, CRC seed and sizes of DSDL types, so a
// vendor message's constants (kSignature, kMaxPayloadBytes, kMinPayloadBytes) come from its
// .uavcan text rather than by hand. See dsdl_signature.hpp for the algorithm.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "firmware/protocol/crc.hpp"
#include "tools/candump/dsdl_signature.hpp"

namespace {

constexpr const char* kUsage =
    "usage: windhover-dsdl-signature [--dsdl-dir DIR] [--root DIR]... [--normalized] TYPE...\n"
    "\n"
    "TYPE is a full type name (uavcan.equipment.esc.Status) or a path to a .uavcan file.\n"
    "  --dsdl-dir DIR  every subdirectory of DIR is a root namespace\n"
    "                  (default: " WINDHOVER_DEFAULT_DSDL_DIR
    ")\n"
    "  --root DIR      add one root namespace directory (its name is the namespace)\n"
    "  --normalized    also print the normalised definition the signature is computed over\n"
    "Prints, per type: default data type id, kind, data type signature, CRC seed, max/min bits\n"
    "(pydronecan's definition) and payload bytes (max = ceil(max_bits / 8) as dronecan_dsdlc's\n"
    "*_MAX_SIZE; min = shortest valid classic-CAN encoding).\n";

std::string hex(std::uint64_t value, int digits) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%0*llX", digits, static_cast<unsigned long long>(value));
  return text;
}

void print_layout(const char* label, const windhover::tools::dsdl::StructLayout& layout) {
  std::cout << "  " << label << ": max_bits=" << layout.max_bits << " min_bits=" << layout.min_bits
            << " max_payload_bytes=" << layout.max_payload_bytes() << " min_payload_bytes=" << layout.min_payload_bytes
            << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  namespace dsdl = windhover::tools::dsdl;
  std::filesystem::path dsdl_dir = WINDHOVER_DEFAULT_DSDL_DIR;
  std::vector<std::filesystem::path> roots;
  std::vector<std::string> types;
  bool print_normalized = false;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if ((argument == "--dsdl-dir" || argument == "--root") && i + 1 >= argc) {
      std::cerr << "windhover-dsdl-signature: " << argument << " needs a directory\n" << kUsage;
      return 2;
    }
    if (argument == "--dsdl-dir" || argument == "--root") {
      if (argument == "--root") {
        roots.emplace_back(argv[i + 1]);
      } else {
        dsdl_dir = argv[i + 1];
      }
      ++i;
    } else if (argument == "--normalized") {
      print_normalized = true;
    } else if (!argument.empty() && argument[0] == '-') {
      std::cerr << "windhover-dsdl-signature: unknown option '" << argument << "'\n" << kUsage;
      return 2;
    } else {
      types.push_back(argument);
    }
  }
  if (types.empty()) {
    std::cerr << "windhover-dsdl-signature: no TYPE given (e.g. uavcan.equipment.esc.Status)\n" << kUsage;
    return 2;
  }
  try {
    dsdl::NamespaceSet namespaces =
        roots.empty() ? dsdl::NamespaceSet::from_dsdl_dir(dsdl_dir) : dsdl::NamespaceSet(roots);
    for (const std::string& name : types) {
      const bool is_file = name.size() > 7U && name.ends_with(".uavcan");
      const dsdl::TypeInfo& info = is_file ? namespaces.type_of_file(name) : namespaces.type(name);
      std::cout << info.full_name << "\n";
      std::cout << "  default_data_type_id: "
                << (info.default_data_type_id ? std::to_string(*info.default_data_type_id) : std::string("none"))
                << "\n";
      std::cout << "  kind: " << (info.service ? "service" : "message") << "\n";
      std::cout << "  data_type_signature: " << hex(info.data_type_signature, 16) << "\n";
      std::cout << "  crc_seed: " << hex(windhover::dronecan::transfer_crc_seed(info.data_type_signature), 4) << "\n";
      if (info.service) {
        print_layout("request", info.message_or_request);
        print_layout("response", info.response);
      } else {
        print_layout("message", info.message_or_request);
      }
      if (print_normalized) {
        std::cout << "  normalized_definition:\n    " << [&] {
          std::string indented;
          for (const char c : info.normalized_definition) {
            indented += c == '\n' ? std::string("\n    ") : std::string(1, c);
          }
          return indented;
        }() << "\n";
      }
    }
  } catch (const std::exception& error) {
    // Every failure here comes from the input: an unknown type, a missing file or folder, a
    // .uavcan file that does not parse.
    std::cerr << "windhover-dsdl-signature: " << error.what()
              << " (TYPE is a full name under the DSDL folder, e.g. uavcan.equipment.esc.Status, or the path of a "
                 ".uavcan file; --dsdl-dir and --root say where to look)\n";
    return 2;
  }
  return 0;
}
