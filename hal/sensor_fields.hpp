// The fields of the sensor contract's samples (hal/sensor_input.hpp), in one order, as named and
// typed columns: windhover-fc logs the samples its estimator took (boards/linux/fc_ulog.hpp) and
// windhover-replay reads them back with these lists, and windhover-plant logs the samples it sends
// with them (sil/can/plant_ulog.hpp), so the two files' sensor topics have the same fields
// (docs/ulog.md). for_each_*_field(sample, v) calls v(name, field&) per field; field types:
// std::uint64_t, std::uint32_t, std::uint8_t, bool, float. S is the sample or a const one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hal/sensor_input.hpp"

namespace windhover::hal {

template <typename E>
auto& as_byte(E& e) {  // an enum of one byte, as its underlying uint8_t (a byte may alias anything)
  if constexpr (std::is_const_v<E>) {
    return reinterpret_cast<const std::uint8_t&>(e);
  } else {
    return reinterpret_cast<std::uint8_t&>(e);
  }
}
template <typename S, typename Visitor>
void for_each_imu_field(S& s, Visitor&& v) {
  static constexpr std::array<const char*, 3> kGyro{"gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s"};
  static constexpr std::array<const char*, 3> kAccel{"accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2"};
  v("sample_timestamp_us", s.timestamp_us);
  v("sequence", s.sequence);
  v("valid", s.valid);
  for (std::size_t i = 0; i < 3; ++i) v(kGyro[i], s.gyro_rad_s[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kAccel[i], s.accel_m_s2[i]);
  v("dt_s", s.dt_s);
}
template <typename S, typename Visitor>
void for_each_baro_field(S& s, Visitor&& v) {
  v("sample_timestamp_us", s.timestamp_us);
  v("sequence", s.sequence);
  v("valid", s.valid);
  v("pressure_Pa", s.pressure_Pa);
  v("temperature_K", s.temperature_K);
}
template <typename S, typename Visitor>
void for_each_mag_field(S& s, Visitor&& v) {
  static constexpr std::array<const char*, 3> kField{"field_x_gauss", "field_y_gauss", "field_z_gauss"};
  v("sample_timestamp_us", s.timestamp_us);
  v("sequence", s.sequence);
  v("valid", s.valid);
  for (std::size_t i = 0; i < 3; ++i) v(kField[i], s.field_gauss[i]);
}
template <typename S, typename Visitor>
void for_each_gnss_field(S& s, Visitor&& v) {
  static constexpr std::array<const char*, 3> kPos{"x_m", "y_m", "z_m"};
  static constexpr std::array<const char*, 3> kVel{"vx_m_s", "vy_m_s", "vz_m_s"};
  v("sample_timestamp_us", s.timestamp_us);
  v("fix_time_us", s.fix_time_us);
  v("sequence", s.sequence);
  v("valid", s.valid);
  v("fix_type", as_byte(s.fix_type));
  v("satellites", s.satellites);
  for (std::size_t i = 0; i < 3; ++i) v(kPos[i], s.position_m[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kVel[i], s.velocity_m_s[i]);
  v("horizontal_accuracy_m", s.horizontal_accuracy_m);
  v("vertical_accuracy_m", s.vertical_accuracy_m);
  v("speed_accuracy_m_s", s.speed_accuracy_m_s);
}
template <typename S, typename Visitor>
void for_each_ext_field(S& s, Visitor&& v) {
  static constexpr std::array<const char*, 3> kPos{"x_m", "y_m", "z_m"};
  static constexpr std::array<const char*, 3> kStd{"x_std_m", "y_std_m", "z_std_m"};
  v("sample_timestamp_us", s.timestamp_us);
  v("measurement_time_us", s.measurement_time_us);
  v("sequence", s.sequence);
  v("valid", s.valid);
  for (std::size_t i = 0; i < 3; ++i) v(kPos[i], s.position_m[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kStd[i], s.position_std_m[i]);
  v("yaw_rad", s.yaw_rad);
  v("yaw_std_rad", s.yaw_std_rad);
  v("yaw_valid", s.yaw_valid);
}

}  // namespace windhover::hal
