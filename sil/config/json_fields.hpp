// A strict, generic JSON loader for parameter structs described by a field visitor.
//
// A parameter struct lists its fields once, with the callback signature of
// control::for_each_vehicle_field():  f(const char* key, Field& ref, double min, double max).
// JsonFieldReader is such a callback. Nested JSON objects name fields by their dotted path
// ({"roll": {"c1": 15}} is the key "roll.c1"). Enum-like string fields and free text are read with
// enumeration() and text(). Every error is a ConfigError whose what() is the whole user-facing
// message, starting with the context (e.g. "airframe 'sil/config/airframes/os4.json'"):
//   unknown key      <ctx>: unknown key 'mas_kg' (did you mean 'mass_kg'?); known keys: name, ...
//   wrong type       <ctx>: key 'mass_kg' must be a number, got string "heavy"
//   out of range     <ctx>: key 'mass_kg' = 200 is out of range [0.05, 50]
//   missing key      <ctx>: missing key 'mass_kg' (a number in [0.05, 50])
//   missing file     <ctx>: cannot open file: No such file or directory
//   bad JSON         <ctx>: JSON syntax error at line 3, column 14: <parser's detail>
//   duplicate key    <ctx>: duplicate key 'mass_kg'
//
// Usage:
//   read_json_fields(doc, "gains 'paper.json'", KeyPolicy::kKeepDefaults, [&](JsonFieldReader& r) {
//     for_each_gain_field(gains, r);
//     r.enumeration("roll.switching", gains.roll_switching, kSwitchingNames);
//   });
#pragma once

#include "firmware/control/config_check.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace windhover::sil {

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

enum class KeyPolicy : std::uint8_t {
  kAllRequired,   // every visited key must be present (airframes)
  kKeepDefaults,  // a missing key keeps the field's current value (gain files, options)
};

template <typename Enum>
struct EnumName {
  const char* name;
  Enum value;
};

// Reads and parses a JSON file (syntax errors with line and column, duplicate keys rejected).
[[nodiscard]] nlohmann::json parse_json_file(const std::filesystem::path& file, const std::string& context);
[[nodiscard]] nlohmann::json parse_json_text(const std::string& text, const std::string& context);

// "200", "0.05", "1e-06": numbers as they appear in messages.
[[nodiscard]] std::string format_number(double value);

// "<ctx>: key 'k' = v is out of range [min, max]" or, with a reason from a cross-field check,
// "<ctx>: key 'k' = v <reason> (allowed range [min, max])".
[[nodiscard]] std::string format_issue(const std::string& context, const control::ConfigIssue& issue);

class JsonFieldReader {
 public:
  JsonFieldReader(const nlohmann::json& document, std::string context, KeyPolicy policy);

  // A numeric field (floating point, integer or bool; bool ignores min and max).
  template <typename Field>
  void operator()(const char* key, Field& field, double min, double max);

  // An enum-like string field: the JSON string must be one of names[i].name.
  template <typename Enum, std::size_t N>
  void enumeration(const char* key, Enum& field, const std::array<EnumName<Enum>, N>& names);

  // A free-text string field.
  void text(const char* key, std::string& field);

  // Fails on any key of the document that no field visited. Call after all visitors.
  void finish() const;

  [[nodiscard]] const std::string& context() const { return context_; }

 private:
  // Registers `key` as known; returns its value, nullptr if absent under kKeepDefaults; throws if
  // absent under kAllRequired or if the key names an object. `expected` describes the field.
  const nlohmann::json* lookup(const char* key, const std::string& expected);
  [[noreturn]] void type_error(const char* key, const std::string& expected, const nlohmann::json& got) const;
  [[noreturn]] void range_error(const control::ConfigIssue& issue) const;
  void flatten(const nlohmann::json& node, const std::string& prefix);

  std::string context_;
  KeyPolicy policy_;
  std::map<std::string, const nlohmann::json*> leaves_;  // dotted path -> value (not an object)
  std::set<std::string> objects_;                        // dotted paths of non-empty objects
  std::vector<std::string> known_;                       // visited keys, in visiting order
  std::set<std::string> consumed_;
};

// Adapts a JsonFieldReader to the callback shapes of the firmware's config visitors
// (control::for_each_controller_field, control::for_each_pid_field): a float with its range, a
// bool, and an enum with its names in enumerator order.
struct ConfigVisitorReader {
  JsonFieldReader& reader;

  void operator()(const char* key, float& field, double min, double max) const { reader(key, field, min, max); }
  void operator()(const char* key, bool& field) const { reader(key, field, 0.0, 1.0); }
  template <typename Enum, std::size_t N>
  void operator()(const char* key, Enum& field, const std::array<const char*, N>& names) const {
    std::array<EnumName<Enum>, N> table{};
    for (std::size_t i = 0; i < N; ++i) {
      table[i] = EnumName<Enum>{names[i], static_cast<Enum>(i)};
    }
    reader.enumeration(key, field, table);
  }
};

// Runs `visit(reader)` over `document` and then checks for unknown keys.
template <typename Visitor>
void read_json_fields(const nlohmann::json& document, const std::string& context, KeyPolicy policy, Visitor&& visit) {
  JsonFieldReader reader(document, context, policy);
  visit(reader);
  reader.finish();
}

// --- implementation of the templates ---

template <typename Field>
void JsonFieldReader::operator()(const char* key, Field& field, double min, double max) {
  static_assert(std::is_arithmetic_v<Field>, "numeric fields only; use enumeration() or text()");
  if constexpr (std::is_same_v<Field, bool>) {
    const nlohmann::json* v = lookup(key, "a boolean");
    if (v == nullptr) {
      return;
    }
    if (!v->is_boolean()) {
      type_error(key, "a boolean", *v);
    }
    field = v->get<bool>();
  } else {
    constexpr bool kInteger = std::is_integral_v<Field>;
    const std::string expected = std::string(kInteger ? "an integer" : "a number") + " in [" + format_number(min) +
                                 ", " + format_number(max) + "]";
    const nlohmann::json* v = lookup(key, expected);
    if (v == nullptr) {
      return;
    }
    if (kInteger ? !v->is_number_integer() : !v->is_number()) {
      type_error(key, kInteger ? "an integer" : "a number", *v);
    }
    const double value = v->get<double>();
    const control::ConfigIssue issue = control::check_range(key, value, min, max);
    if (!issue.ok()) {
      range_error(issue);
    }
    if constexpr (kInteger) {
      field = static_cast<Field>(v->get<std::int64_t>());
    } else {
      field = static_cast<Field>(value);
    }
  }
}

template <typename Enum, std::size_t N>
void JsonFieldReader::enumeration(const char* key, Enum& field, const std::array<EnumName<Enum>, N>& names) {
  std::string choices;
  for (const EnumName<Enum>& n : names) {
    choices += (choices.empty() ? "\"" : ", \"") + std::string(n.name) + "\"";
  }
  const std::string expected = "a string, one of " + choices;
  const nlohmann::json* v = lookup(key, expected);
  if (v == nullptr) {
    return;
  }
  if (!v->is_string()) {
    type_error(key, expected, *v);
  }
  const auto& s = v->template get_ref<const std::string&>();
  for (const EnumName<Enum>& n : names) {
    if (s == n.name) {
      field = n.value;
      return;
    }
  }
  throw ConfigError(context_ + ": key '" + key + "' = \"" + s + "\" is not one of " + choices);
}

}  // namespace windhover::sil
