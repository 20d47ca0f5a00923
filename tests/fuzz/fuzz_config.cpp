// libFuzzer target: the strict JSON config loaders, fed arbitrary text (one target per loader,
// chosen at compile time):
//   WINDHOVER_FUZZ_CONFIG_AIRFRAME  sil/config: parse_json_text + parse_airframe (json_fields.cpp)
//   WINDHOVER_FUZZ_CONFIG_GAINS     sil/sim/gain_file: parse_gains
//   WINDHOVER_FUZZ_CONFIG_PID       sil/compare/pid_gains: parse_pid_gains
//
// Invariants:
//  * bad input of any kind ends in a ConfigError whose message starts with the context; any other
//    exception, a crash or a sanitizer report is a bug;
//  * what loads passes the type's validate() (the loader's promise);
//  * what loads, written back as JSON with the same field list, loads again to the same values
//    (nothing is lost, rounded or mixed up between keys on the way in).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include <nlohmann/json.hpp>

#include "sil/config/json_fields.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#if defined(WINDHOVER_FUZZ_CONFIG_AIRFRAME)
#include "firmware/control/vehicle_params_check.hpp"
#include "sil/config/airframe.hpp"
#elif defined(WINDHOVER_FUZZ_CONFIG_GAINS)
#include "sil/sim/gain_file.hpp"
#elif defined(WINDHOVER_FUZZ_CONFIG_PID)
#include "sil/compare/pid_gains.hpp"
#else
#error "define one of WINDHOVER_FUZZ_CONFIG_AIRFRAME, _GAINS, _PID"
#endif

namespace {

using namespace windhover;
using namespace windhover::sil;
using nlohmann::json;

const std::string kContext = "fuzz input";

// The field visitors' callbacks, writing every field into a JSON document at its dotted key.
struct JsonWriter {
  json document = json::object();

  json& at(const char* dotted) {
    json* node = &document;
    std::string key(dotted);
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
      node = &(*node)[key.substr(start, dot - start)];
      start = dot + 1;
    }
    return (*node)[key.substr(start)];
  }
  void text(const char* key, const std::string& value) { at(key) = value; }
  template <typename Enum, std::size_t N>
  void enumeration(const char* key, const Enum& value, const std::array<EnumName<Enum>, N>& names) {
    for (const EnumName<Enum>& n : names) {
      if (n.value == value) {
        at(key) = n.name;
      }
    }
  }
  template <typename Field>
  void operator()(const char* key, const Field& value, double /*min*/, double /*max*/) {
    at(key) = value;
  }
  void operator()(const char* key, const bool& value) { at(key) = value; }
  template <typename Enum, std::size_t N>
  void operator()(const char* key, const Enum& value, const std::array<const char*, N>& names) {
    at(key) = names[static_cast<std::size_t>(value)];
  }
};

#if defined(WINDHOVER_FUZZ_CONFIG_AIRFRAME)
json write_back(Airframe a) {
  JsonWriter w;
  visit_airframe(w, a);
  return w.document;
}
json load(const json& document) {
  const Airframe a = parse_airframe(document, kContext);
  FUZZ_CHECK(control::validate(a.params).ok(), "a loaded airframe fails validate()");
  return write_back(a);
}
#elif defined(WINDHOVER_FUZZ_CONFIG_GAINS)
json load(const json& document) {
  GainSet g = parse_gains(document, kContext);
  FUZZ_CHECK(control::validate(g.config).ok(), "a loaded gain set fails validate()");
  JsonWriter w;
  w.text("name", g.name);
  w.text("notes", g.notes);
  control::for_each_controller_field(g.config, w);
  return w.document;
}
#else
json load(const json& document) {
  PidGainSet g = parse_pid_gains(document, kContext);
  FUZZ_CHECK(control::validate(g.config).ok(), "a loaded PID gain set fails validate()");
  JsonWriter w;
  w.text("name", g.name);
  w.text("notes", g.notes);
  control::for_each_pid_field(g.config, w);
  return w.document;
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  json loaded;
  try {
    loaded = load(parse_json_text(text, kContext));
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind(kContext + ": ", 0) == 0, "ConfigError without its context: '%s'", what.c_str());
    return 0;
  } catch (const std::exception& e) {
    FUZZ_CHECK(false, "%s escaped the loader instead of ConfigError: %s", typeid(e).name(), e.what());
  } catch (...) {
    FUZZ_CHECK(false, "a non-std exception escaped the loader");
  }
  // What loaded, written back, loads to the same values.
  json again;
  try {
    again = load(loaded);
  } catch (const std::exception& e) {
    FUZZ_CHECK(false, "the written-back document does not load: %s\n%s", e.what(), loaded.dump().c_str());
  }
  FUZZ_CHECK(again == loaded, "written back and loaded again, the values differ:\n%s\n%s", loaded.dump().c_str(),
             again.dump().c_str());
  return 0;
}
