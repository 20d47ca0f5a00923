// The data types windhover-candump decodes, registered in one table. Host only.
// To add a type (e.g. the vendor state message): write its codec in firmware/protocol/messages,
// a `format_fields()` overload in message_table.cpp, and one `codec_for<T>("Name")` line in
// standard_codecs().
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "firmware/protocol/bit_codec.hpp"
#include "firmware/protocol/receiver.hpp"

namespace windhover::tools::candump {

/// How to recognise and print one data type (one half of a service counts as a type).
struct MessageCodec {
  dronecan::AcceptedType accepted{};
  std::string_view full_name;     // DSDL name, e.g. "uavcan.equipment.esc.RawCommand"
  std::string_view display_name;  // printed name, e.g. "RawCommand"
  /// Decodes `payload` and formats all fields ("cmd=[8191,-8192]"); sets `error` on failure.
  /// `tail_arrays`: kPrefixed for a transfer that came over CAN FD (docs/canfd.md).
  std::string (*describe)(std::span<const std::uint8_t> payload, dronecan::TailArrays tail_arrays,
                          dronecan::CodecError& error);
};

/// All types in firmware/protocol/messages.
[[nodiscard]] std::span<const MessageCodec> standard_codecs();

/// The entry for (data type id, kind), or nullptr.
[[nodiscard]] const MessageCodec* find_codec(std::span<const MessageCodec> codecs, std::uint16_t data_type_id,
                                             dronecan::TransferKind kind);

/// Shortest text that reads back as the same float ("16.796875", "nan", "-inf").
[[nodiscard]] std::string format_float(float value);

}  // namespace windhover::tools::candump
