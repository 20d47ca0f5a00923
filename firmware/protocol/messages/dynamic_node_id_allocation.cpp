#include "firmware/protocol/messages/dynamic_node_id_allocation.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

EncodeResult encode(const DynamicNodeIdAllocation& message, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(message.node_id, DynamicNodeIdAllocation::kNodeIdBits);
    writer.write_bool(message.first_part_of_unique_id);
    detail::write_dynamic_array(writer, message.unique_id, detail::ArrayLayout::kTailOptimized,
                                [](BitWriter& w, std::uint8_t byte) { w.write_unsigned(byte, 8U); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, DynamicNodeIdAllocation& out,
                  TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, DynamicNodeIdAllocation& message) {
    message.node_id = static_cast<std::uint8_t>(reader.read_unsigned(DynamicNodeIdAllocation::kNodeIdBits));
    message.first_part_of_unique_id = reader.read_bool();
    detail::read_dynamic_array(reader, message.unique_id, detail::ArrayLayout::kTailOptimized, 8U,
                               [](BitReader& r) { return static_cast<std::uint8_t>(r.read_unsigned(8U)); });
  });
}

}  // namespace windhover::dronecan
