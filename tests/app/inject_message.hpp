// Puts one message's frames into a memory CAN port's receive queue, as if node `source` had sent
// it at t_us: for the tests of the flight controller's node (fc_node_test.cpp,
// sensor_messages_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/messages/message_tx.hpp"
#include "hal/memory/memory_hal.hpp"

namespace windhover::app::test {

template <typename Port, typename Message>
void inject(Port& port, const Message& m, std::uint8_t source, std::uint8_t transfer_id, std::uint64_t t_us) {
  std::array<hal::CanFrame, dronecan::max_frame_count_of<Message>()> frames{};
  dronecan::TxHeader h;
  h.priority = 8;
  h.source_node_id = source;
  h.transfer_id = transfer_id;
  const dronecan::TxResult r = dronecan::make_message_frames(m, h, frames);
  ASSERT_TRUE(r.ok());
  for (std::size_t i = 0; i < r.frame_count; ++i) {
    frames[i].timestamp_us = t_us;
    ASSERT_TRUE(port.inject(frames[i]));
  }
}

}  // namespace windhover::app::test
