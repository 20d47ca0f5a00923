// The ULog field list of a column list ("uint64_t timestamp;float x_m;..."): a visitor of the
// column lists (f(name, value)) that writes each column's ULog type and name, after the
// timestamp every data message starts with (docs/ulog.md). Host code: the list is a std::string
// built once, when a file's definitions are written.
#pragma once

#include <cstdint>
#include <string>

namespace windhover::hal::posix {

struct UlogFieldList {
  std::string fields{"uint64_t timestamp;"};
  void operator()(const char* name, std::uint64_t) { add("uint64_t", name); }
  void operator()(const char* name, std::uint32_t) { add("uint32_t", name); }
  void operator()(const char* name, std::int32_t) { add("int32_t", name); }
  void operator()(const char* name, std::int16_t) { add("int16_t", name); }
  void operator()(const char* name, std::uint8_t) { add("uint8_t", name); }
  void operator()(const char* name, bool) { add("bool", name); }
  void operator()(const char* name, float) { add("float", name); }
  void operator()(const char* name, double) { add("double", name); }
  void add(const char* type, const char* name) { fields += std::string(type) + " " + name + ";"; }
};

}  // namespace windhover::hal::posix
