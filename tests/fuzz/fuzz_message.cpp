// libFuzzer target: one DroneCAN message decoder (chosen at compile time with
// -DWINDHOVER_FUZZ_MESSAGE=<type in windhover::dronecan>), fed arbitrary payloads.
//
// Invariants (any violation aborts):
//  * decode() never reads outside the payload (ASan) and never has undefined behaviour (UBSan);
//  * all or nothing: a failed decode leaves the output exactly as it was;
//  * a decoded message encodes into a buffer of the type's kMaxPayloadBytes (what
//    make_message_frames() gives it), no longer than the payload it came from and no shorter than
//    kMinPayloadBytes, and decodes back (round trip);
//  * encode(decode(encode(decode(p)))) == encode(decode(p)): one round trip reaches a fixpoint;
//  * for the byte-aligned types without float16 or padding bits (NodeStatus, ArmingStatus,
//    GetNodeInfo, param.GetSet's request, param.ExecuteOpcode's request, RestartNode's request,
//    GetTransportStats, dynamic_node_id.Allocation) the encoding is the payload's own first bytes:
//    nothing is lost or changed on the way (float32 fields are IEEE bits as is, NaNs included);
//  * the receiver's bounds and the codec agree: every payload of kMinPayloadBytes..kMaxPayloadBytes
//    of a fixed-size type decodes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "firmware/protocol/messages/standard_types.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#ifndef WINDHOVER_FUZZ_MESSAGE
#error "define WINDHOVER_FUZZ_MESSAGE to a message type, e.g. -DWINDHOVER_FUZZ_MESSAGE=EscStatus"
#endif

namespace {

using namespace windhover::dronecan;
using Message = WINDHOVER_FUZZ_MESSAGE;

constexpr std::size_t kBufferBytes = Message::kMaxPayloadBytes > 0 ? Message::kMaxPayloadBytes : 1;

// Types whose every field is a whole number of bytes and has no float16: decode then encode
// must reproduce the payload's first bytes exactly.
constexpr bool kExactBytes =
    std::is_same_v<Message, NodeStatus> || std::is_same_v<Message, ArmingStatus> ||
    std::is_same_v<Message, GetNodeInfoRequest> || std::is_same_v<Message, GetNodeInfoResponse> ||
    std::is_same_v<Message, ParamGetSetRequest> || std::is_same_v<Message, ParamExecuteOpcodeRequest> ||
    std::is_same_v<Message, RestartNodeRequest> || std::is_same_v<Message, GetTransportStatsRequest> ||
    std::is_same_v<Message, GetTransportStatsResponse> || std::is_same_v<Message, DynamicNodeIdAllocation>;
// Fixed layouts: any payload at least kMinPayloadBytes long decodes.
constexpr bool kFixedSize = Message::kMinPayloadBytes == Message::kMaxPayloadBytes;

struct Encoded {
  std::array<std::uint8_t, kBufferBytes> bytes{};
  std::size_t size{0};
};

Encoded encode_checked(const Message& message, const char* what) {
  Encoded out;
  const EncodeResult r = encode(message, std::span<std::uint8_t>(out.bytes.data(), Message::kMaxPayloadBytes));
  FUZZ_CHECK(r.ok(), "%s: encode into kMaxPayloadBytes = %zu failed: %s", what, Message::kMaxPayloadBytes,
             codec_error_name(r.error));
  FUZZ_CHECK(r.payload_bytes <= Message::kMaxPayloadBytes, "%s: %zu bytes", what, r.payload_bytes);
  out.size = r.payload_bytes;
  return out;
}

// A message with every field non-zero where the type allows: the first pattern payload (0x5A
// bytes, from kMinPayloadBytes up) that decodes.
Message non_default_message() {
  std::array<std::uint8_t, kBufferBytes> pattern{};
  pattern.fill(0x5A);
  for (std::size_t n = Message::kMinPayloadBytes; n <= Message::kMaxPayloadBytes; ++n) {
    Message m{};
    if (decode(std::span<const std::uint8_t>(pattern.data(), n), m) == CodecError::kNone) {
      return m;
    }
  }
  return Message{};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> payload(data, size);

  // A failed decode must not touch the output: start from a message that differs from the
  // default and check it survives byte for byte.
  static const Message sentinel = non_default_message();
  static const Encoded sentinel_bytes = encode_checked(sentinel, "sentinel message");
  Message decoded = sentinel;
  const CodecError error = decode(payload, decoded);
  if (error != CodecError::kNone) {
    const Encoded after = encode_checked(decoded, "message after a failed decode");
    FUZZ_CHECK(after.size == sentinel_bytes.size &&
                   std::memcmp(after.bytes.data(), sentinel_bytes.bytes.data(), after.size) == 0,
               "a failed decode (%s) changed the output", codec_error_name(error));
    if constexpr (kFixedSize) {
      FUZZ_CHECK(size < Message::kMinPayloadBytes, "%zu bytes of a fixed %zu-byte type failed to decode: %s", size,
                 Message::kMinPayloadBytes, codec_error_name(error));
    }
    return 0;
  }

  const Encoded first = encode_checked(decoded, "decoded message");
  FUZZ_CHECK(first.size <= size, "the encoding (%zu bytes) is longer than the payload it came from (%zu)", first.size,
             size);
  FUZZ_CHECK(first.size >= Message::kMinPayloadBytes, "the encoding (%zu bytes) is below kMinPayloadBytes (%zu)",
             first.size, Message::kMinPayloadBytes);
  if constexpr (kExactBytes) {
    FUZZ_CHECK(std::memcmp(first.bytes.data(), data, first.size) == 0,
               "decode -> encode changed the payload's first %zu bytes", first.size);
  }

  Message again{};
  const CodecError second_error = decode(std::span<const std::uint8_t>(first.bytes.data(), first.size), again);
  FUZZ_CHECK(second_error == CodecError::kNone, "the encoding of a decoded message does not decode: %s",
             codec_error_name(second_error));
  const Encoded second = encode_checked(again, "message decoded twice");
  FUZZ_CHECK(second.size == first.size && std::memcmp(second.bytes.data(), first.bytes.data(), first.size) == 0,
             "the round trip is not a fixpoint (%zu vs %zu bytes)", second.size, first.size);
  return 0;
}
