// The HAL's sensor samples (hal/sensor_input.hpp) to and from the DroneCAN messages that sensor
// nodes send (a DroneCAN GNSS/compass/baro module, an IMU node, a motion-capture bridge):
//   uavcan.equipment.ahrs.RawIMU (1003)                 <-> ImuSample
//   uavcan.equipment.air_data.StaticPressure (1028) and StaticTemperature (1029) <-> BaroSample
//   uavcan.equipment.ahrs.MagneticFieldStrength2 (1002) <-> MagSample
//   uavcan.equipment.gnss.Fix2 (1063)                   <-> GnssSample
//   windhover.sil.ExternalPose (20918)                  <-> ExtPositionSample
// The flight controller's node decodes with the from_* functions; the SIL plant encodes with the
// to_* ones, so that a round trip is tested in one place (tests/app/sensor_messages_test.cpp).
//
// Frames. DroneCAN's body frame is forward-right-down and its velocities north-east-down (the
// DSDL comments of RawIMU, MagneticFieldStrength2 and Fix2); the project's are forward-left-up and
// north-west-up (firmware/control/types.hpp), so y and z change sign both ways. ExternalPose is
// the project's own type, already in the world frame.
//
// Time. A sensor node's timestamps are on the bus's time base, not this board's clock, so a
// sample is stamped with the time its transfer arrived. The IMU sample is then at most one loop
// period late; GNSS and motion capture are late by their processing and transport delay, which
// a flight stack configures rather than reads (EKF2_GPS_DELAY, EKF2_EV_DELAY): the measurement
// time is the arrival minus that delay.
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/app/gnss_local.hpp"
#include "firmware/protocol/messages/external_pose.hpp"
#include "firmware/protocol/messages/gnss_fix2.hpp"
#include "firmware/protocol/messages/magnetic_field_strength2.hpp"
#include "firmware/protocol/messages/raw_imu.hpp"
#include "firmware/protocol/messages/static_pressure.hpp"
#include "firmware/protocol/messages/static_temperature.hpp"
#include "hal/sensor_input.hpp"

namespace windhover::app {

// ---- IMU. The integrals (float32 delta angle and delta velocity over integration_interval) are
// what the estimator wants: their mean over the interval is exactly the sample's content; the
// float16 "latest" fields would quantize specific force to 8 mm/s^2 near 1 g.

[[nodiscard]] inline dronecan::RawImu to_raw_imu(const hal::ImuSample& s) {
  dronecan::RawImu m;
  m.timestamp_usec = s.timestamp_us;
  m.integration_interval = s.dt_s;
  const float sign[3] = {1.0F, -1.0F, -1.0F};  // FLU -> FRD
  for (std::size_t i = 0; i < 3; ++i) {
    m.rate_gyro_latest[i] = sign[i] * s.gyro_rad_s[i];
    m.rate_gyro_integral[i] = sign[i] * s.gyro_rad_s[i] * s.dt_s;
    m.accelerometer_latest[i] = sign[i] * s.accel_m_s2[i];
    m.accelerometer_integral[i] = sign[i] * s.accel_m_s2[i] * s.dt_s;
  }
  return m;
}

// False if the message carries no usable interval (integration_interval <= 0 or not finite).
[[nodiscard]] inline bool from_raw_imu(const dronecan::RawImu& m, std::uint64_t arrival_us, std::uint32_t sequence,
                                       hal::ImuSample& out) {
  if (!(m.integration_interval > 0.0F) || !std::isfinite(m.integration_interval)) {
    return false;
  }
  const float sign[3] = {1.0F, -1.0F, -1.0F};  // FRD -> FLU
  out = hal::ImuSample{};
  out.timestamp_us = arrival_us;
  out.sequence = sequence;
  out.dt_s = m.integration_interval;
  out.valid = true;
  for (std::size_t i = 0; i < 3; ++i) {
    out.gyro_rad_s[i] = sign[i] * m.rate_gyro_integral[i] / m.integration_interval;
    out.accel_m_s2[i] = sign[i] * m.accelerometer_integral[i] / m.integration_interval;
  }
  return true;
}

// ---- Barometer.

[[nodiscard]] inline dronecan::StaticPressure to_static_pressure(const hal::BaroSample& s, float noise_Pa) {
  dronecan::StaticPressure m;
  m.static_pressure = s.pressure_Pa;
  m.static_pressure_variance = noise_Pa * noise_Pa;
  return m;
}
[[nodiscard]] inline dronecan::StaticTemperature to_static_temperature(const hal::BaroSample& s) {
  dronecan::StaticTemperature m;
  m.static_temperature = s.temperature_K;
  m.static_temperature_variance = 1.0F;
  return m;
}
[[nodiscard]] inline hal::BaroSample from_static_pressure(const dronecan::StaticPressure& m, float temperature_K,
                                                          std::uint64_t arrival_us, std::uint32_t sequence) {
  hal::BaroSample s;
  s.timestamp_us = arrival_us;
  s.sequence = sequence;
  s.valid = std::isfinite(m.static_pressure) && m.static_pressure > 0.0F;
  s.pressure_Pa = m.static_pressure;
  s.temperature_K = temperature_K;
  return s;
}

// ---- Magnetometer (calibrated field in the body frame).

[[nodiscard]] inline dronecan::MagneticFieldStrength2 to_magnetic_field(const hal::MagSample& s) {
  dronecan::MagneticFieldStrength2 m;
  m.magnetic_field_ga = {s.field_gauss[0], -s.field_gauss[1], -s.field_gauss[2]};
  return m;
}
[[nodiscard]] inline hal::MagSample from_magnetic_field(const dronecan::MagneticFieldStrength2& m,
                                                        std::uint64_t arrival_us, std::uint32_t sequence) {
  hal::MagSample s;
  s.timestamp_us = arrival_us;
  s.sequence = sequence;
  s.field_gauss = {m.magnetic_field_ga[0], -m.magnetic_field_ga[1], -m.magnetic_field_ga[2]};
  s.valid = std::isfinite(s.field_gauss[0]) && std::isfinite(s.field_gauss[1]) && std::isfinite(s.field_gauss[2]);
  return s;
}

// ---- GNSS. Position through the tangent plane about the configured origin; the covariance's
// diagonal (six entries: position north, east, down in m^2, then velocity in (m/s)^2) carries
// the accuracies.

[[nodiscard]] inline dronecan::GnssFix2 to_fix2(const hal::GnssSample& s, const LocalTangentPlane& plane) {
  dronecan::GnssFix2 m;
  m.timestamp_usec = s.fix_time_us;
  const std::array<double, 3> geo =
      plane.to_geodetic({static_cast<double>(s.position_m[0]), static_cast<double>(s.position_m[1]),
                         static_cast<double>(s.position_m[2])});
  m.latitude_deg_1e8 = std::llround(geo[0] * 1e8);
  m.longitude_deg_1e8 = std::llround(geo[1] * 1e8);
  m.height_msl_mm = static_cast<std::int32_t>(std::lround(geo[2] * 1000.0));
  m.height_ellipsoid_mm = m.height_msl_mm;  // no geoid model here: the two are reported equal
  m.ned_velocity = {s.velocity_m_s[0], -s.velocity_m_s[1], -s.velocity_m_s[2]};
  m.sats_used = s.satellites;
  m.status = s.fix_type == hal::GnssFixType::kNone ? dronecan::GnssFix2::kStatusNoFix
             : s.fix_type == hal::GnssFixType::k2D ? dronecan::GnssFix2::kStatus2dFix
                                                   : dronecan::GnssFix2::kStatus3dFix;
  const float h2 = s.horizontal_accuracy_m * s.horizontal_accuracy_m;
  const float v2 = s.vertical_accuracy_m * s.vertical_accuracy_m;
  const float s2 = s.speed_accuracy_m_s * s.speed_accuracy_m_s;
  for (const float c : {h2, h2, v2, s2, s2, s2}) {
    (void)m.covariance.push_back(c);
  }
  m.pdop = 1.0F;
  return m;
}

// False if the fix is not 3-D or its covariance lacks the six diagonal entries.
[[nodiscard]] inline bool from_fix2(const dronecan::GnssFix2& m, const LocalTangentPlane& plane,
                                    std::uint64_t arrival_us, std::uint64_t delay_us, std::uint32_t sequence,
                                    hal::GnssSample& out) {
  if (m.status != dronecan::GnssFix2::kStatus3dFix || m.covariance.size() < 6U) {
    return false;
  }
  const std::array<double, 3> local =
      plane.to_local(static_cast<double>(m.latitude_deg_1e8) * 1e-8, static_cast<double>(m.longitude_deg_1e8) * 1e-8,
                     static_cast<double>(m.height_msl_mm) * 1e-3);
  out = hal::GnssSample{};
  out.timestamp_us = arrival_us;
  out.fix_time_us = arrival_us > delay_us ? arrival_us - delay_us : 0;
  out.sequence = sequence;
  out.valid = true;
  out.fix_type = hal::GnssFixType::k3D;
  out.satellites = m.sats_used;
  out.position_m = {static_cast<float>(local[0]), static_cast<float>(local[1]), static_cast<float>(local[2])};
  out.velocity_m_s = {m.ned_velocity[0], -m.ned_velocity[1], -m.ned_velocity[2]};
  out.horizontal_accuracy_m = std::sqrt(std::fmax(m.covariance[0], m.covariance[1]));
  out.vertical_accuracy_m = std::sqrt(m.covariance[2]);
  out.speed_accuracy_m_s = std::sqrt(std::fmax(m.covariance[3], std::fmax(m.covariance[4], m.covariance[5])));
  return true;
}

// ---- External pose (motion capture).

[[nodiscard]] inline dronecan::ExternalPose to_external_pose(const hal::ExtPositionSample& s) {
  dronecan::ExternalPose m;
  m.timestamp_usec = s.measurement_time_us;
  m.position_m = s.position_m;
  m.position_std_m = s.position_std_m;
  m.yaw_rad = s.yaw_rad;
  m.yaw_std_rad = s.yaw_std_rad;
  m.yaw_valid = s.yaw_valid;
  return m;
}
[[nodiscard]] inline hal::ExtPositionSample from_external_pose(const dronecan::ExternalPose& m,
                                                               std::uint64_t arrival_us, std::uint64_t delay_us,
                                                               std::uint32_t sequence) {
  hal::ExtPositionSample s;
  s.timestamp_us = arrival_us;
  s.measurement_time_us = arrival_us > delay_us ? arrival_us - delay_us : 0;
  s.sequence = sequence;
  s.valid = std::isfinite(m.position_m[0]) && std::isfinite(m.position_m[1]) && std::isfinite(m.position_m[2]);
  s.position_m = m.position_m;
  s.position_std_m = m.position_std_m;
  s.yaw_rad = m.yaw_rad;
  s.yaw_std_rad = m.yaw_std_rad;
  s.yaw_valid = m.yaw_valid;
  return s;
}

}  // namespace windhover::app
