#include "firmware/protocol/messages/get_transport_stats.hpp"

#include "firmware/protocol/messages/message_codec.hpp"

namespace windhover::dronecan {

void write_fields(BitWriter& writer, const CanIfaceStats& stats) noexcept {
  writer.write_unsigned(stats.frames_tx, GetTransportStatsResponse::kCounterBits);
  writer.write_unsigned(stats.frames_rx, GetTransportStatsResponse::kCounterBits);
  writer.write_unsigned(stats.errors, GetTransportStatsResponse::kCounterBits);
}

void read_fields(BitReader& reader, CanIfaceStats& stats) noexcept {
  stats.frames_tx = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
  stats.frames_rx = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
  stats.errors = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
}

EncodeResult encode(const GetTransportStatsRequest& /*request*/, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [](BitWriter& /*writer*/) {});
}

CodecError decode(std::span<const std::uint8_t> payload, GetTransportStatsRequest& out,
                  TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& /*reader*/, GetTransportStatsRequest&) {});
}

EncodeResult encode(const GetTransportStatsResponse& response, std::span<std::uint8_t> payload,
                    TailArrays tail_arrays) noexcept {
  return detail::encode_payload(payload, tail_arrays, [&](BitWriter& writer) {
    writer.write_unsigned(response.transfers_tx, GetTransportStatsResponse::kCounterBits);
    writer.write_unsigned(response.transfers_rx, GetTransportStatsResponse::kCounterBits);
    writer.write_unsigned(response.transfer_errors, GetTransportStatsResponse::kCounterBits);
    detail::write_dynamic_array(writer, response.can_iface_stats, detail::ArrayLayout::kTailOptimized,
                                [](BitWriter& w, const CanIfaceStats& stats) { write_fields(w, stats); });
  });
}

CodecError decode(std::span<const std::uint8_t> payload, GetTransportStatsResponse& out,
                  TailArrays tail_arrays) noexcept {
  return detail::decode_payload(payload, tail_arrays, out, [](BitReader& reader, GetTransportStatsResponse& response) {
    response.transfers_tx = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
    response.transfers_rx = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
    response.transfer_errors = reader.read_unsigned(GetTransportStatsResponse::kCounterBits);
    detail::read_tail_array_of_composites(reader, response.can_iface_stats,
                                          [](BitReader& r, CanIfaceStats& stats) { read_fields(r, stats); });
  });
}

}  // namespace windhover::dronecan
