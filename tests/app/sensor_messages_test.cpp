// The sensor samples through their DroneCAN messages and back (firmware/app/sensor_messages.hpp):
// frames (FLU <-> FRD, NWU <-> NED), the IMU's integrals, the GNSS tangent plane, the delays; and
// the flight controller's node taking them off the bus into its sensor queues, from its sensor
// node only (firmware/app/fc_node.hpp).
#include "firmware/app/sensor_messages.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include "firmware/app/fc_node.hpp"
#include "firmware/protocol/messages/message_tx.hpp"
#include "hal/memory/memory_hal.hpp"
#include "tests/app/inject_message.hpp"

namespace windhover::app {
namespace {

TEST(SensorMessages, ImuRoundTripFlipsYAndZAndUsesTheIntegrals) {
  hal::ImuSample s;
  s.timestamp_us = 123456;
  s.dt_s = 0.0025F;
  s.gyro_rad_s = {0.1F, -0.2F, 0.3F};
  s.accel_m_s2 = {0.5F, -0.25F, 9.80665F};
  const dronecan::RawImu m = to_raw_imu(s);
  EXPECT_FLOAT_EQ(m.rate_gyro_latest[1], 0.2F);           // left -> right
  EXPECT_FLOAT_EQ(m.accelerometer_latest[2], -9.80665F);  // up -> down: -g at rest
  EXPECT_FLOAT_EQ(m.accelerometer_integral[2], -9.80665F * 0.0025F);
  // Through the wire (the float16 "latest" fields lose precision, the float32 integrals do not).
  std::array<std::uint8_t, dronecan::RawImu::kMaxPayloadBytes> buf{};
  const dronecan::EncodeResult e = encode(m, buf);
  ASSERT_TRUE(e.ok());
  dronecan::RawImu back;
  ASSERT_EQ(decode(std::span<const std::uint8_t>(buf.data(), e.payload_bytes), back), dronecan::CodecError::kNone);
  hal::ImuSample out;
  ASSERT_TRUE(from_raw_imu(back, 999, 7, out));
  EXPECT_EQ(out.timestamp_us, 999U);
  EXPECT_EQ(out.sequence, 7U);
  EXPECT_TRUE(out.valid);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.gyro_rad_s[i], s.gyro_rad_s[i], 1e-6F * std::fabs(s.gyro_rad_s[i]) + 1e-9F) << i;
    EXPECT_NEAR(out.accel_m_s2[i], s.accel_m_s2[i], 1e-6F * std::fabs(s.accel_m_s2[i])) << i;
  }
  back.integration_interval = 0.0F;
  EXPECT_FALSE(from_raw_imu(back, 999, 8, out));
}

TEST(SensorMessages, GnssThroughTheTangentPlaneKeepsMillimetres) {
  const LocalTangentPlane plane(GeodeticOrigin{47.397742, 8.545594, 488.0});
  hal::GnssSample s;
  s.fix_time_us = 5'000'000;
  s.fix_type = hal::GnssFixType::k3D;
  s.satellites = 16;
  s.position_m = {123.456F, -654.321F, 12.5F};  // north, west, up
  s.velocity_m_s = {1.0F, 2.0F, -0.5F};
  s.horizontal_accuracy_m = 1.27F;
  s.vertical_accuracy_m = 2.5F;
  s.speed_accuracy_m_s = 0.05F;
  const dronecan::GnssFix2 m = to_fix2(s, plane);
  EXPECT_EQ(m.status, dronecan::GnssFix2::kStatus3dFix);
  EXPECT_GT(m.latitude_deg_1e8, 4739774200LL);  // north of the origin
  EXPECT_GT(m.longitude_deg_1e8, 854559400LL);  // west is negative y: y < 0 is east
  EXPECT_FLOAT_EQ(m.ned_velocity[1], -2.0F);    // west -> east
  EXPECT_FLOAT_EQ(m.ned_velocity[2], 0.5F);     // up -> down
  std::array<std::uint8_t, dronecan::GnssFix2::kMaxPayloadBytes> buf{};
  const dronecan::EncodeResult e = encode(m, buf);
  ASSERT_TRUE(e.ok());
  dronecan::GnssFix2 back;
  ASSERT_EQ(decode(std::span<const std::uint8_t>(buf.data(), e.payload_bytes), back), dronecan::CodecError::kNone);
  hal::GnssSample out;
  ASSERT_TRUE(from_fix2(back, plane, 5'200'000, 110'000, 3, out));
  EXPECT_EQ(out.fix_time_us, 5'090'000U);  // arrival minus the configured delay
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.position_m[i], s.position_m[i], 0.002F) << i;  // 1e-8 deg and 1 mm steps
    EXPECT_FLOAT_EQ(out.velocity_m_s[i], s.velocity_m_s[i]) << i;
  }
  // The covariance is float16 on the wire (11 significant bits): sigma within 2.5e-4 relative.
  EXPECT_NEAR(out.horizontal_accuracy_m, 1.27F, 2.5e-4F * 1.27F);
  EXPECT_NEAR(out.vertical_accuracy_m, 2.5F, 2.5e-4F * 2.5F);
  EXPECT_NEAR(out.speed_accuracy_m_s, 0.05F, 2.5e-4F * 0.05F);
  back.status = dronecan::GnssFix2::kStatus2dFix;
  EXPECT_FALSE(from_fix2(back, plane, 5'200'000, 110'000, 4, out));
}

// The tangent plane against the exact geodetic arc lengths: 1 km north and east of 47.4 N.
TEST(SensorMessages, TangentPlaneScaleIsWgs84AtTheOrigin) {
  const LocalTangentPlane plane(GeodeticOrigin{47.4, 8.5, 0.0});
  const std::array<double, 3> north = plane.to_local(47.4 + 1000.0 / 111'204.0, 8.5, 0.0);
  EXPECT_NEAR(north[0], 1000.0, 0.5);  // WGS-84 meridian degree at 47.4 N: 111.20 km
  const std::array<double, 3> back = plane.to_geodetic({250.0, -300.0, 5.0});
  const std::array<double, 3> again = plane.to_local(back[0], back[1], back[2]);
  EXPECT_NEAR(again[0], 250.0, 1e-6);
  EXPECT_NEAR(again[1], -300.0, 1e-6);
  EXPECT_NEAR(again[2], 5.0, 1e-9);
}

TEST(SensorMessages, MagBaroAndPoseRoundTrip) {
  hal::MagSample mag;
  mag.field_gauss = {0.2F, 0.05F, -0.45F};
  const hal::MagSample mag_back = from_magnetic_field(to_magnetic_field(mag), 10, 1);
  EXPECT_EQ(mag_back.field_gauss, mag.field_gauss);
  EXPECT_FLOAT_EQ(to_magnetic_field(mag).magnetic_field_ga[2], 0.45F);  // down is positive in FRD
  hal::BaroSample baro;
  baro.pressure_Pa = 100129.5F;
  baro.temperature_K = 308.15F;
  const hal::BaroSample baro_back = from_static_pressure(to_static_pressure(baro, 1.2F), 308.15F, 20, 2);
  EXPECT_EQ(baro_back.pressure_Pa, baro.pressure_Pa);
  EXPECT_TRUE(baro_back.valid);
  hal::ExtPositionSample pose;
  pose.position_m = {1.0F, 2.0F, 3.0F};
  pose.yaw_rad = 0.5F;
  pose.yaw_valid = true;
  const hal::ExtPositionSample pose_back = from_external_pose(to_external_pose(pose), 30'000, 10'000, 3);
  EXPECT_EQ(pose_back.measurement_time_us, 20'000U);
  EXPECT_EQ(pose_back.position_m, pose.position_m);
  EXPECT_TRUE(pose_back.yaw_valid);
}

using Port = hal::memory::MemoryCanPort<>;

using test::inject;

TEST(FcNodeSensors, SensorMessagesFromTheSensorNodeFillTheQueues) {
  Port port;
  FcNodeConfig c;
  c.gnss_origin = GeodeticOrigin{47.4, 8.5, 400.0};
  c.gnss_origin_set = true;
  auto node = std::make_unique<FcNode<Port>>(port, c);
  hal::ImuSample imu;
  imu.dt_s = 0.0025F;
  imu.accel_m_s2 = {0.0F, 0.0F, 9.8F};
  inject(port, to_raw_imu(imu), 20, 0, 1000);
  hal::BaroSample baro;
  baro.pressure_Pa = 96000.0F;
  baro.temperature_K = 300.0F;
  inject(port, to_static_temperature(baro), 20, 0, 1100);
  inject(port, to_static_pressure(baro, 1.0F), 20, 0, 1200);
  hal::GnssSample fix;
  fix.fix_type = hal::GnssFixType::k3D;
  fix.position_m = {10.0F, -5.0F, 2.0F};
  fix.horizontal_accuracy_m = 1.0F;
  fix.vertical_accuracy_m = 2.0F;
  fix.speed_accuracy_m_s = 0.1F;
  inject(port, to_fix2(fix, LocalTangentPlane(c.gnss_origin)), 20, 0, 200'000);
  inject(port, to_raw_imu(imu), 33, 1, 1300);  // not the sensor node: untrusted
  node->service(250'000);
  FcSensorQueues& q = node->sensors();
  hal::ImuSample imu_out;
  ASSERT_TRUE(q.imu.next(imu_out));
  EXPECT_NEAR(imu_out.accel_m_s2[2], 9.8F, 1e-5F);
  EXPECT_EQ(imu_out.timestamp_us, 1000U);
  EXPECT_FALSE(q.imu.next(imu_out));  // the untrusted one was dropped
  hal::BaroSample baro_out;
  ASSERT_TRUE(q.baro.next(baro_out));
  EXPECT_EQ(baro_out.pressure_Pa, 96000.0F);
  EXPECT_EQ(baro_out.temperature_K, 300.0F);  // the temperature that came before it
  hal::GnssSample fix_out;
  ASSERT_TRUE(q.gnss.next(fix_out));
  EXPECT_EQ(fix_out.fix_time_us, 200'000U - 110'000U);
  EXPECT_NEAR(fix_out.position_m[0], 10.0F, 0.002F);
  EXPECT_NEAR(fix_out.position_m[1], -5.0F, 0.002F);
  EXPECT_EQ(node->counters().untrusted, 1U);
  EXPECT_EQ(node->counters().imu_samples, 1U);
  EXPECT_EQ(node->sensor_samples(), 3U);
}

// Without a configured origin the first 3-D fix becomes the origin: it is at (0, 0, 0).
TEST(FcNodeSensors, FirstFixIsTheOriginWhenNoneIsConfigured) {
  Port port;
  auto node = std::make_unique<FcNode<Port>>(port, FcNodeConfig{});
  hal::GnssSample fix;
  fix.fix_type = hal::GnssFixType::k3D;
  fix.position_m = {10.0F, -5.0F, 2.0F};
  fix.horizontal_accuracy_m = fix.vertical_accuracy_m = fix.speed_accuracy_m_s = 1.0F;
  const LocalTangentPlane somewhere(GeodeticOrigin{-33.9, 151.2, 30.0});
  inject(port, to_fix2(fix, somewhere), 20, 0, 1000);
  fix.position_m = {11.0F, -5.0F, 2.0F};
  inject(port, to_fix2(fix, somewhere), 20, 1, 2000);
  node->service(3000);
  hal::GnssSample a;
  hal::GnssSample b;
  ASSERT_TRUE(node->sensors().gnss.next(a));
  ASSERT_TRUE(node->sensors().gnss.next(b));
  EXPECT_NEAR(a.position_m[0], 0.0F, 1e-3F);
  EXPECT_NEAR(b.position_m[0], 1.0F, 2e-3F);
}

}  // namespace
}  // namespace windhover::app
