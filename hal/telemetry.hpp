// HAL contract: a non-blocking sink for telemetry records and log lines. publish() and log()
// return at once; a record that does not fit is dropped and counted by the sink, never waited for.
#pragma once

#include <concepts>
#include <cstdint>

namespace windhover::hal {

enum class LogLevel : std::uint8_t { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

template <typename T, typename Record>
concept TelemetrySink = requires(T& sink, const Record& record, LogLevel level, const char* text) {
  { sink.publish(record) } -> std::same_as<bool>;  // false: dropped
  { sink.log(level, text) } -> std::same_as<bool>;
};

}  // namespace windhover::hal
