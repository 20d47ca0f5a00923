// The simulated ESCs of the plant node (sil/can/esc_emulator.hpp): a controller that keeps
// sending RawCommand frames that fail to decode must not keep a motor on its last good command.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "sil/can/esc_emulator.hpp"
#include "test_vehicles.hpp"

namespace windhover::sil {
namespace {

std::vector<std::uint8_t> encoded(const dronecan::EscRawCommand& c) {
  std::array<std::uint8_t, dronecan::EscRawCommand::kMaxPayloadBytes> buf{};
  const dronecan::EncodeResult r = encode(c, buf);
  EXPECT_TRUE(r.ok());
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.payload_bytes)};
}

dronecan::EscRawCommand command(std::int16_t v) {
  dronecan::EscRawCommand c;
  for (int i = 0; i < 4; ++i) {
    c.cmd.push_back(v);
  }
  return c;
}

class EscEmulatorTest : public ::testing::Test {
 protected:
  EscEmulatorConfig config_{};  // 100 ms command timeout
  EscEmulator escs_{test::os4_params(), config_};
  // 22 elements of 14 bits: more than the 20 a RawCommand may carry (kArrayTooLong).
  std::vector<std::uint8_t> undecodable_ = std::vector<std::uint8_t>(40, 0xFF);
};

TEST_F(EscEmulatorTest, UndecodableCommandsStopTheMotorAfterTheTimeoutAndKeepItStopped) {
  escs_.on_arming_status(true, 0);
  ASSERT_TRUE(escs_.on_raw_command_payload(encoded(command(4000)), 0));
  EXPECT_NEAR(escs_.throttle(1000)[0], 4000.0 / 8191.0, 1e-12);
  // From now on every frame fails to decode, 1 kHz, for 2 s (arming kept alive).
  std::uint64_t first_zero_us = 0;
  for (std::uint64_t t = 1000; t <= 2'000'000; t += 1000) {
    EXPECT_FALSE(escs_.on_raw_command_payload(undecodable_, t));
    if (t % 100'000 == 0) {
      escs_.on_arming_status(true, t);
    }
    const double throttle = escs_.throttle(t)[0];
    if (throttle == 0.0 && first_zero_us == 0) {
      first_zero_us = t;
    }
    if (first_zero_us != 0) {
      ASSERT_EQ(throttle, 0.0) << "motor came back at " << t << " us on undecodable frames";
    }
  }
  EXPECT_EQ(first_zero_us, config_.command_timeout_us + 1000U);  // the first 1 ms tick past it
  EXPECT_EQ(escs_.counters().timeouts, 1U);
  EXPECT_EQ(escs_.counters().undecodable_commands, 2000U);
  EXPECT_EQ(escs_.counters().commands, 1U);
  // A good command brings it back: the timeout stops the motor, it does not latch.
  ASSERT_TRUE(escs_.on_raw_command_payload(encoded(command(3000)), 2'001'000));
  EXPECT_NEAR(escs_.throttle(2'001'000)[0], 3000.0 / 8191.0, 1e-12);
}

TEST_F(EscEmulatorTest, ShortCommandsDecodeAndStopTheMissingChannelsRatherThanHoldThem) {
  escs_.on_arming_status(true, 0);
  ASSERT_TRUE(escs_.on_raw_command_payload(encoded(command(4000)), 0));
  ASSERT_TRUE(escs_.on_raw_command_payload({}, 1000));  // an empty RawCommand: 0 channels
  const std::array<double, 4> t = escs_.throttle(1000);
  EXPECT_EQ(t, (std::array<double, 4>{0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(escs_.counters().short_commands, 1U);
}

}  // namespace
}  // namespace windhover::sil
