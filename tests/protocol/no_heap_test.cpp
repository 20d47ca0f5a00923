// The library allocates nothing: replace the global operator new with a counting one and run
// encode -> frames -> receive -> decode for every standard type (architecture.md "No heap").
// The static-library symbol check (check_forbidden_symbols.cmake) covers malloc & co.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "receiver_helpers.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<int> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load()) {
    ++g_allocations;
  }
  if (void* memory = std::malloc(size == 0U ? 1U : size)) {
    return memory;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }

namespace windhover::dronecan {
namespace {

template <typename Message, typename Rx>
bool round_trip_without_heap(const Message& message, Rx& receiver, std::uint8_t transfer_id) {
  std::array<hal::CanFrame, max_frame_count_of<Message>()> frames{};
  TxHeader header;
  header.priority = 16;
  header.source_node_id = 12;
  header.destination_node_id = Message::kKind == TransferKind::kMessage ? 0 : 13;
  header.transfer_id = transfer_id;
  const TxResult tx = make_message_frames(message, header, frames);
  bool ok = tx.ok();
  bool delivered = false;
  for (std::size_t i = 0; ok && i < tx.frame_count; ++i) {
    const RxResult rx = receiver.receive(frames[i], 1000U * i);
    if (rx.status == RxStatus::kDelivered) {
      Message decoded{};
      delivered = decode(rx.transfer.payload, decoded) == CodecError::kNone && decoded == message;
    }
    ok = rx.status != RxStatus::kRejected;
  }
  receiver.expire(10'000'000U);
  return ok && delivered;
}

TEST(NoHeap, EncodeTransmitReceiveDecodeAllocateNothing) {
  ReceiverConfig config;
  config.accepted_types = kStandardAcceptedTypes;
  Receiver<4, 400> receiver(config);
  GetNodeInfoResponse info;
  ASSERT_TRUE(info.name.assign("org.windhover.fc01"));
  EscRawCommand command;
  ASSERT_TRUE(command.cmd.push_back(100));
  AhrsSolution solution;
  ASSERT_TRUE(solution.angular_velocity_covariance.push_back(1.0F));
  RawImu imu;
  ASSERT_TRUE(imu.covariance.push_back(0.5F));
  StaticPressure pressure;
  pressure.static_pressure = 101325.0F;
  StaticTemperature temperature;
  temperature.static_temperature = 288.25F;
  MagneticFieldStrength2 magnetic;
  ASSERT_TRUE(magnetic.magnetic_field_covariance.push_back(0.25F));
  GnssFix2 fix;  // the largest new type: covariances full and the ECEF element, 221 bytes
  EcefPositionVelocity ecef;
  for (std::size_t i = 0; i < GnssFix2::kMaxCovarianceLength; ++i) {
    ASSERT_TRUE(fix.covariance.push_back(1.0F));
    ASSERT_TRUE(ecef.covariance.push_back(2.0F));
  }
  ASSERT_TRUE(fix.ecef_position_velocity.push_back(ecef));
  ExternalPose pose;
  pose.yaw_valid = true;

  // Sanity: the counter does count (this test could not fail otherwise).
  g_counting = true;
  int* volatile probe = new int(1);  // volatile: the new/delete pair cannot be elided
  delete probe;
  g_counting = false;
  ASSERT_EQ(g_allocations.load(), 1);
  g_allocations = 0;

  g_counting = true;
  const bool all_ok =
      round_trip_without_heap(NodeStatus{}, receiver, 1) &&
      round_trip_without_heap(GetNodeInfoRequest{}, receiver, 2) && round_trip_without_heap(info, receiver, 3) &&
      round_trip_without_heap(command, receiver, 4) &&
      round_trip_without_heap(test::sample_esc_status(1), receiver, 5) &&
      round_trip_without_heap(ArmingStatus{}, receiver, 6) && round_trip_without_heap(solution, receiver, 7) &&
      round_trip_without_heap(imu, receiver, 8) && round_trip_without_heap(pressure, receiver, 9) &&
      round_trip_without_heap(temperature, receiver, 10) && round_trip_without_heap(magnetic, receiver, 11) &&
      round_trip_without_heap(fix, receiver, 12) && round_trip_without_heap(pose, receiver, 13);
  g_counting = false;
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace windhover::dronecan
