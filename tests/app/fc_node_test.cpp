// The flight controller's DroneCAN node on a memory CAN port: what it accepts, from whom, and what
// it sends when.
#include "firmware/app/fc_node.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>

#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/memory/memory_hal.hpp"
#include "tests/app/inject_message.hpp"

namespace windhover::app {
namespace {

using Port = hal::memory::MemoryCanPort<>;

using test::inject;

dronecan::VehicleState state_message(std::uint32_t seq) {
  dronecan::VehicleState m;
  m.sequence = seq;
  m.position_m = {1.0F, 2.0F, 3.0F};
  m.attitude_rad = {0.1F, -0.1F, 0.5F};
  m.body_rate_rad_s = {0.5F, 0.25F, -0.125F};
  m.flags = dronecan::VehicleState::kFlagValid;
  return m;
}

// Decodes every transfer the node sent, with a receiver like any other node's.
struct Sent {
  int raw_commands{0};
  int arming_status{0};
  int node_status{0};
  int node_info_responses{0};
  dronecan::EscRawCommand last_raw{};
  dronecan::ArmingStatus last_arming{};
};

Sent decode_sent(const Port& port) {
  static constexpr std::array kTypes{
      dronecan::accepted_type_of<dronecan::EscRawCommand>(), dronecan::accepted_type_of<dronecan::ArmingStatus>(),
      dronecan::accepted_type_of<dronecan::NodeStatus>(), dronecan::accepted_type_of<dronecan::GetNodeInfoResponse>()};
  dronecan::ReceiverConfig c;
  c.accepted_types = kTypes;
  auto rx = std::make_unique<dronecan::Receiver<8, 400>>(c);
  Sent s;
  for (std::size_t i = 0; i < port.sent_count(); ++i) {
    const dronecan::RxResult r = rx->receive(port.sent(i), 1000 + i);
    if (r.status != dronecan::RxStatus::kDelivered) {
      EXPECT_NE(r.status, dronecan::RxStatus::kRejected) << dronecan::rx_error_name(r.error);
      continue;
    }
    switch (r.transfer.data_type_id) {
      case dronecan::EscRawCommand::kDataTypeId:
        ++s.raw_commands;
        EXPECT_EQ(decode(r.transfer.payload, s.last_raw), dronecan::CodecError::kNone);
        EXPECT_EQ(r.transfer.priority, kPriorityEscCommand);
        break;
      case dronecan::ArmingStatus::kDataTypeId:
        ++s.arming_status;
        EXPECT_EQ(decode(r.transfer.payload, s.last_arming), dronecan::CodecError::kNone);
        break;
      case dronecan::NodeStatus::kDataTypeId:
        ++s.node_status;
        break;
      default:
        ++s.node_info_responses;
    }
  }
  return s;
}

class FcNodeTest : public ::testing::Test {
 protected:
  FcNodeConfig config() const {
    FcNodeConfig c;
    c.esc_rate_hz = 400.0F;
    return c;
  }
  Port port_;
  std::unique_ptr<FcNode<Port>> node_ = std::make_unique<FcNode<Port>>(port_, config());
};

TEST_F(FcNodeTest, StateFromThePlantBecomesTheSampleWithItsReceptionTime) {
  inject(port_, state_message(42), 20, 0, 5000);
  node_->service(6000);
  hal::StateSample s;
  ASSERT_TRUE(node_->latest(s));
  EXPECT_EQ(s.sequence, 42U);
  EXPECT_EQ(s.timestamp_us, 5000U);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.position_m[2], 3.0F);
  EXPECT_EQ(s.body_rate_rad_s[2], -0.125F);
  EXPECT_FALSE(s.rotor_speed_valid);  // no ESC telemetry yet
}

// A flood ahead of the state: one service() takes at most kMaxFramesPerService frames, so it
// ends however many are queued, and the state behind the flood is delivered by a later call.
TEST_F(FcNodeTest, OneServiceTakesABoundedNumberOfFramesAndTheRestComeNextStep) {
  constexpr std::size_t kFlood = kMaxFramesPerService + 100;
  dronecan::NodeStatus junk;
  for (std::size_t i = 0; i < kFlood; ++i) {
    inject(port_, junk, 33, static_cast<std::uint8_t>(i % 32), 5000);
  }
  inject(port_, state_message(9), 20, 0, 5000);
  hal::StateSample s;
  node_->service(6000);
  EXPECT_EQ(port_.error_counters().rx_ok, kMaxFramesPerService);
  EXPECT_FALSE(node_->latest(s));
  node_->service(8500);
  EXPECT_EQ(port_.error_counters().rx_ok, kFlood + 7);  // a VehicleState is 7 frames
  ASSERT_TRUE(node_->latest(s));
  EXPECT_EQ(s.sequence, 9U);
}

TEST_F(FcNodeTest, StateAndTelemetryFromAnotherNodeAreCountedAndDropped) {
  inject(port_, state_message(7), 33, 0, 5000);
  dronecan::EscStatus esc;
  esc.rpm = 6000;
  inject(port_, esc, 33, 0, 5000);
  node_->service(6000);
  hal::StateSample s;
  EXPECT_FALSE(node_->latest(s));
  EXPECT_EQ(node_->counters().untrusted, 2U);
}

TEST_F(FcNodeTest, RotorSpeedsComeFromEscRpmAndExpire) {
  for (std::uint8_t i = 0; i < 4; ++i) {
    dronecan::EscStatus esc;
    esc.esc_index = i;
    esc.rpm = 6000 + 100 * i;
    inject(port_, esc, 20, i, 10'000);
  }
  inject(port_, state_message(1), 20, 0, 10'000);
  node_->service(10'500);
  hal::StateSample s;
  ASSERT_TRUE(node_->latest(s));
  ASSERT_TRUE(s.rotor_speed_valid);
  EXPECT_NEAR(s.rotor_speed_rad_s[3], 6300.0F * 6.2831853F / 60.0F, 1e-3F);
  node_->service(10'000 + 100'001);  // older than the 100 ms telemetry timeout
  ASSERT_TRUE(node_->latest(s));
  EXPECT_FALSE(s.rotor_speed_valid);
}

TEST_F(FcNodeTest, RawCommandGoesOutAtTheEscRateAndArmingChangesAtOnce) {
  hal::EscCommand armed;
  armed.armed = true;
  armed.raw = {1000, 2000, 3000, 4000};
  // A 1 kHz loop writing every step for 100 ms with RawCommand at 400 Hz.
  for (std::uint64_t t = 0; t < 100'000; t += 1000) {
    node_->service(t);
    node_->write(armed);
  }
  Sent s = decode_sent(port_);
  EXPECT_NEAR(s.raw_commands, 40, 1);
  EXPECT_EQ(s.last_raw.cmd.size(), 4U);
  EXPECT_EQ(s.last_raw.cmd[3], 4000);
  EXPECT_EQ(s.last_arming.status, dronecan::ArmingStatus::kStatusFullyArmed);
  EXPECT_GE(s.node_status, 1);
  // Disarming sends ArmingStatus and a zero RawCommand in the same step, without waiting.
  port_.clear_sent();
  node_->service(100'100);
  node_->write(hal::EscCommand{});
  s = decode_sent(port_);
  EXPECT_EQ(s.raw_commands, 1);
  EXPECT_EQ(s.last_raw.cmd[0], 0);
  EXPECT_EQ(s.arming_status, 1);
  EXPECT_EQ(s.last_arming.status, dronecan::ArmingStatus::kStatusDisarmed);
}

// Sends a GetNodeInfo request from node 100 (transfer id 5) and decodes the one answer.
std::optional<dronecan::GetNodeInfoResponse> ask_node_info(Port& port, FcNode<Port>& node) {
  std::array<hal::CanFrame, 2> frames{};
  dronecan::TxTransfer t;
  t.kind = dronecan::TransferKind::kServiceRequest;
  t.data_type_id = dronecan::GetNodeInfoRequest::kDataTypeId;
  t.data_type_signature = dronecan::GetNodeInfoRequest::kSignature;
  t.source_node_id = 100;
  t.destination_node_id = node.identity().node_id;
  t.transfer_id = 5;
  const dronecan::TxResult r = dronecan::make_frames(t, frames);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(port.inject(frames[0]));
  node.service(1000);
  static constexpr std::array kTypes{dronecan::accepted_type_of<dronecan::GetNodeInfoResponse>(),
                                     dronecan::accepted_type_of<dronecan::NodeStatus>(),
                                     dronecan::accepted_type_of<dronecan::ArmingStatus>()};
  dronecan::ReceiverConfig c;
  c.accepted_types = kTypes;
  c.local_node_id = 100;
  auto rx = std::make_unique<dronecan::Receiver<4, 400>>(c);
  std::optional<dronecan::GetNodeInfoResponse> answer;
  for (std::size_t i = 0; i < port.sent_count(); ++i) {
    const dronecan::RxResult res = rx->receive(port.sent(i), 2000);
    if (res.status == dronecan::RxStatus::kDelivered && res.transfer.kind == dronecan::TransferKind::kServiceResponse) {
      EXPECT_FALSE(answer.has_value()) << "answered twice";
      EXPECT_EQ(res.transfer.transfer_id, 5);
      EXPECT_EQ(res.transfer.source_node_id, node.identity().node_id);
      dronecan::GetNodeInfoResponse info;
      EXPECT_EQ(decode(res.transfer.payload, info), dronecan::CodecError::kNone);
      answer = info;
    }
  }
  return answer;
}

TEST_F(FcNodeTest, AnswersGetNodeInfoWithItsName) {
  const std::optional<dronecan::GetNodeInfoResponse> info = ask_node_info(port_, *node_);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(std::string(info->name.view()), "org.windhover.fc");
  EXPECT_EQ(info->software_version.major, 0);
  EXPECT_EQ(info->software_version.minor, 1);
}

// What a board and the build put in the identity goes out whole: all 16 bytes of unique_id (not
// the node id in byte 0 and zeros), vcs_commit with OPTIONAL_FIELD_FLAG_VCS_COMMIT set and no
// other flag (no image CRC is claimed).
TEST(FcNodeIdentity, GetNodeInfoCarriesTheUniqueIdAndTheVcsCommit) {
  FcNodeConfig c;
  c.identity.node_id = 42;
  c.identity.unique_id = {0xf0, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                          0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x9f};
  c.identity.vcs_commit = 0xcd2084b9U;
  c.state_source_node_id = 20;
  Port port;
  auto node = std::make_unique<FcNode<Port>>(port, c);
  const std::optional<dronecan::GetNodeInfoResponse> info = ask_node_info(port, *node);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->hardware_version.unique_id, c.identity.unique_id);
  EXPECT_EQ(info->software_version.vcs_commit, 0xcd2084b9U);
  EXPECT_EQ(info->software_version.optional_field_flags, dronecan::SoftwareVersion::kOptionalFieldFlagVcsCommit);
  EXPECT_EQ(info->software_version.image_crc, 0U);
}

// Nothing known, nothing claimed: without a commit the flag stays clear (a receiver must ignore
// vcs_commit then), and an identity with no unique_id sends all zeros, "undefined" in the DSDL,
// rather than an id that looks real.
TEST(FcNodeIdentity, WithoutACommitTheFlagIsClearAndWithoutAnIdTheIdIsUndefined) {
  FcNodeConfig c;
  Port port;
  auto node = std::make_unique<FcNode<Port>>(port, c);
  const std::optional<dronecan::GetNodeInfoResponse> info = ask_node_info(port, *node);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->software_version.optional_field_flags, 0U);
  EXPECT_EQ(info->software_version.vcs_commit, 0U);
  EXPECT_FALSE(is_defined(info->hardware_version.unique_id));
}

// Two vehicles, two flight controllers with the same node id and name: their answers differ.
TEST(FcNodeIdentity, TwoVehiclesWithTheSameNodeIdAreToldApart) {
  constexpr std::array<std::uint8_t, 16> kMachineA{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  constexpr std::array<std::uint8_t, 16> kMachineB{16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  std::array<UniqueId, 2> answered{};
  for (std::size_t v = 0; v < 2; ++v) {
    FcNodeConfig c;
    c.identity.unique_id = derive_unique_id(v == 0 ? kMachineA : kMachineB, c.identity.name, c.identity.node_id);
    Port port;
    auto node = std::make_unique<FcNode<Port>>(port, c);
    const std::optional<dronecan::GetNodeInfoResponse> info = ask_node_info(port, *node);
    ASSERT_TRUE(info.has_value());
    answered[v] = info->hardware_version.unique_id;
    EXPECT_TRUE(is_defined(answered[v]));
  }
  EXPECT_NE(answered[0], answered[1]);
}

}  // namespace
}  // namespace windhover::app
