// Encode and decode a message to and from a byte vector, for the codec tests
// (messages_test.cpp, sensor_messages_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "firmware/protocol/bit_codec.hpp"

namespace windhover::dronecan::test {

using Bytes = std::vector<std::uint8_t>;

// The payload of `message` (a buffer one byte larger than its maximum, so that an encoder writing
// past it fails the size check rather than the stack).
template <typename Message>
Bytes encoded(const Message& message) {
  std::array<std::uint8_t, Message::kMaxPayloadBytes + 1U> buffer{};
  const EncodeResult result = encode(message, std::span<std::uint8_t>(buffer));
  EXPECT_TRUE(result.ok()) << codec_error_name(result.error);
  return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(result.payload_bytes));
}

template <typename Message>
CodecError decoded(const Bytes& payload, Message& out) {
  return decode(std::span<const std::uint8_t>(payload.data(), payload.size()), out);
}

}  // namespace windhover::dronecan::test
