// DSDL (UAVCAN v0) data type signatures and bit lengths, computed from .uavcan files. Host only.
//
// The signature algorithm (UAVCAN v0 spec section 3.4 "Signature"; what pydronecan's
// dsdl.parser computes, docs/dronecan.md):
//  1. Normalised definition: the full type name, then one line per field (constants, comments
//     and blank lines dropped): `<cast> <type> <name>` for primitives (`saturated` unless declared
//     `truncated`), `<elem>[N]` / `<elem>[<=N]` for arrays (`[<N]` becomes `[<=N-1]`), the full
//     name for nested types, `voidN` alone for padding, `@union` before a union's fields, and
//     `---` between a service's request and response. Joined with '\n'; blank lines collapse.
//  2. dsdl_signature = CRC-64-WE of that text.
//  3. data type signature: start a CRC-64-WE extended from dsdl_signature; for each field whose
//     type is a nested type (or an array of one), in order, request fields before response
//     fields: remember the current value v, feed the nested type's data type signature (8 bytes
//     little-endian), then v (8 bytes little-endian).
// Bit lengths follow pydronecan: max counts every length prefix (also of a tail-optimised last
// array), min counts dynamic arrays as 0 bits. `min_payload_bytes` is the shortest valid encoding
// on classic CAN: non-final dynamic arrays keep their length prefix, the final one is
// tail-optimised away if its elements take >= 8 bits (docs/dronecan.md "TAO").
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace windhover::tools::dsdl {

/// A .uavcan file that cannot be parsed or a type that cannot be found; what() names file:line.
class DsdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sizes of one serialised structure (a message, a service request or a service response).
struct StructLayout {
  std::size_t max_bits{0};           // pydronecan's get_max_bitlen()
  std::size_t min_bits{0};           // pydronecan's get_min_bitlen()
  std::size_t min_payload_bytes{0};  // shortest valid classic-CAN payload (see file comment)
  [[nodiscard]] std::size_t max_payload_bytes() const { return (max_bits + 7U) / 8U; }
};

struct TypeInfo {
  std::string full_name;                              // e.g. "uavcan.protocol.NodeStatus"
  std::optional<std::uint16_t> default_data_type_id;  // from "341.NodeStatus.uavcan"
  bool service{false};
  std::uint64_t dsdl_signature{0};       // CRC-64-WE of normalized_definition
  std::uint64_t data_type_signature{0};  // the signature transfers are seeded with
  std::string normalized_definition;
  StructLayout message_or_request{};    // a message, or a service's request
  StructLayout response{};              // services only
  std::size_t nested_min_wire_bits{0};  // shortest encoding as a field of another type (no TAO)
  std::filesystem::path source_file;
};

/// A set of root namespaces (directories whose name is the namespace, e.g. .../dsdl/uavcan).
/// Types are parsed on first use and cached.
class NamespaceSet {
 public:
  explicit NamespaceSet(std::vector<std::filesystem::path> root_namespace_dirs);
  /// Every subdirectory of `dsdl_dir` is a root namespace (firmware/protocol/dsdl/).
  [[nodiscard]] static NamespaceSet from_dsdl_dir(const std::filesystem::path& dsdl_dir);

  /// The type with this full name, e.g. "uavcan.equipment.esc.Status". Throws DsdlError.
  const TypeInfo& type(const std::string& full_name);
  /// The type defined by a .uavcan file inside one of the roots. Throws DsdlError.
  const TypeInfo& type_of_file(const std::filesystem::path& file);

  [[nodiscard]] const std::vector<std::filesystem::path>& roots() const { return roots_; }

 private:
  struct Located {
    std::filesystem::path file;
    std::string full_name;
    std::optional<std::uint16_t> default_data_type_id;
  };
  Located locate(const std::string& full_name) const;
  TypeInfo parse(const Located& located);

  std::vector<std::filesystem::path> roots_;
  std::map<std::string, TypeInfo> cache_;
  std::set<std::string> in_progress_;  // recursion guard
};

}  // namespace windhover::tools::dsdl
