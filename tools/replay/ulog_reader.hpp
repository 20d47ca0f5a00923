// A ULog reader for what firmware/log/ulog.hpp writes (docs/ulog.md): the header, flag bits,
// formats of primitive fields ("type name;" and "type[n] name;"), information, parameters,
// subscriptions, data, logged text, dropouts and sync messages. Message types it does not use
// (multi information, default parameters, tagged text, unsubscription) are skipped, as the
// specification asks of a reader; nested types and appended data, which the writer never produces,
// are refused with a message that says so. A host tool: the file is read whole into memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace windhover::replay {

struct UlogField {
  std::string type;  // the primitive type ("float", "uint64_t", ...)
  std::string name;
  std::size_t count{1};   // > 1 for "type[n] name"
  std::size_t offset{0};  // in the data message's payload (the fields after msg_id)
  std::size_t bytes{0};   // of one element
};

struct UlogFormat {
  std::string name;
  std::vector<UlogField> fields;
  std::size_t bytes{0};  // the packed size of all fields
  [[nodiscard]] const UlogField* find(const std::string& field) const;
};

// One data message: where it is in the file (for tests that alter one) and its payload.
struct UlogData {
  std::size_t file_offset{0};  // of the payload's first byte (after msg_id)
  std::vector<std::uint8_t> payload;
};

// A parameter or an information value of a number type.
struct UlogValue {
  std::string type;  // "int32_t", "float", "char[12]", ...
  std::vector<std::uint8_t> bytes;
  std::size_t file_offset{0};                          // of the value's first byte
  [[nodiscard]] std::optional<double> number() const;  // int32_t, uint32_t or float
  [[nodiscard]] std::string text() const;              // the bytes as characters
};

struct UlogFile {
  std::uint64_t start_us{0};
  std::map<std::string, UlogValue> info;
  std::vector<std::pair<std::string, UlogValue>> parameters;  // in file order
  std::map<std::string, UlogFormat> formats;
  std::map<std::string, std::vector<UlogData>> data;  // by topic name, in file order
  std::size_t dropouts{0};
  std::uint64_t dropout_ms{0};
  std::size_t messages{0};

  [[nodiscard]] const UlogFormat* format(const std::string& topic) const;
  [[nodiscard]] const std::vector<UlogData>* topic(const std::string& name) const;
};

// Reads path; on failure nullopt and `error` names the file and what is wrong with it (not a
// ULog file, truncated at which byte, a message that does not parse).
[[nodiscard]] std::optional<UlogFile> read_ulog(const std::string& path, std::string& error);
[[nodiscard]] std::optional<UlogFile> parse_ulog(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                                 std::string& error);

// Reads field `f` (element `index`) of a payload as T, whose size must be the field's.
template <typename T>
[[nodiscard]] T field_value(const std::vector<std::uint8_t>& payload, const UlogField& f, std::size_t index = 0) {
  T v{};
  std::memcpy(&v, payload.data() + f.offset + index * f.bytes, sizeof(T));
  return v;
}

}  // namespace windhover::replay
