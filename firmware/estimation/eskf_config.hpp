// Parameters of the error-state Kalman filter, SI units in the names, with their defaults and
// sources (docs/estimator.md, section 8), and the start-up check that names a bad key and its
// allowed range (the style of firmware/control/config_check.hpp).
#pragma once

#include <cstddef>

#include "firmware/control/config_check.hpp"

namespace windhover::estimation {

using control::ConfigIssue;

struct EskfConfig {
  // IMU noise. White-noise densities from the TDK ICM-42688-P datasheet DS-000347: gyro rate
  // noise 2.8 mdps/sqrt(Hz) = 4.887e-5 rad/s/sqrt(Hz); accel noise 70 ug/sqrt(Hz) =
  // 6.865e-4 m/s^2/sqrt(Hz). The datasheet gives no bias random walk: the defaults are chosen so
  // that a bias can follow temperature drift over tens of seconds (docs/estimator.md, 8).
  float gyro_noise_density_rad_s_sqrt_hz{4.887e-5F};
  float accel_noise_density_m_s2_sqrt_hz{6.865e-4F};
  float gyro_bias_random_walk_rad_s2_sqrt_hz{2.0e-5F};
  float accel_bias_random_walk_m_s3_sqrt_hz{2.0e-4F};
  float baro_offset_random_walk_m_s_sqrt_hz{0.02F};
  float gravity_m_s2{9.80665F};
  float imu_dt_max_s{0.02F};  // longer intervals (a gap) are integrated as this long

  // Initial 1-sigma uncertainties. Bias: ICM-42688-P zero-rate offset +-0.5 dps (8.7e-3 rad/s)
  // and accelerometer zero-g offset +-20 mg (0.196 m/s^2), DS-000347 tables 1 and 2.
  // The alignment's tilt error from the accelerometer bias, and its leak into the heading, come
  // from init_accel_bias_std_m_s2 with their correlations (docs/estimator.md, section 3); these two
  // are the parts independent of it: tilt (averaging noise, vibration, residual motion) and heading
  // (magnetometer calibration, local disturbance).
  float init_tilt_std_rad{0.002F};
  float init_yaw_std_rad{0.05F};
  float init_velocity_std_m_s{0.5F};
  float init_position_std_m{10.0F};
  float init_gyro_bias_std_rad_s{8.7e-3F};
  float init_accel_bias_std_m_s2{0.2F};

  // Alignment at rest: average the accelerometer (tilt) and the magnetometer (heading).
  float align_duration_s{1.0F};
  float align_max_rate_rad_s{0.05F};       // more than this: moving, start the average again
  float align_max_accel_error_m_s2{0.5F};  // | |f| - g | above this: moving

  // Magnetometer: heading from the tilt-compensated field (docs/estimator.md, 4.4).
  float mag_declination_rad{0.0F};  // magnetic north east of true north, positive east
  float mag_heading_noise_rad{0.05F};
  float mag_gate_chi2{9.0F};  // 1 dof: 3 sigma

  // Barometer: ISA height, offset state absorbs the difference to the local frame.
  float baro_height_noise_m{0.1F};
  float baro_gate_chi2{9.0F};  // 1 dof: 3 sigma

  // GNSS: the receiver's accuracies, floored by these (u-blox M9 class: 1.5 m CEP, 0.05 m/s).
  float gnss_position_noise_min_m{0.3F};
  float gnss_velocity_noise_min_m_s{0.02F};
  float gnss_position_gate_chi2{14.16F};  // 3 dof: P = 0.9973, the 3-sigma equivalent
  float gnss_velocity_gate_chi2{14.16F};
  float gnss_reset_after_s{5.0F};  // consistent rejection this long: reset to GNSS (section 6)

  // External position (motion capture).
  float ext_position_noise_min_m{0.002F};
  float ext_yaw_noise_min_rad{0.005F};
  float ext_position_gate_chi2{14.16F};
  float ext_yaw_gate_chi2{9.0F};
  float ext_reset_after_s{1.0F};

  // Health (docs/estimator.md, section 7).
  float imu_timeout_s{0.05F};       // no IMU sample this long: not healthy
  float imu_stuck_timeout_s{0.1F};  // bit-identical samples this long: not healthy
  float position_timeout_s{1.0F};   // no accepted GNSS or ext position: position not valid

  // State history for latency compensation: one entry every history_spacing_s, so the buffer
  // (kHistoryCapacity entries) reaches back history_spacing_s * (kHistoryCapacity - 1).
  float history_spacing_s{0.005F};
};

// Every numeric field with its key and allowed range, once; validate() walks it.
template <typename Config, typename F>
constexpr void for_each_eskf_field(Config& c, F&& f) {
  f("gyro_noise_density_rad_s_sqrt_hz", c.gyro_noise_density_rad_s_sqrt_hz, 1e-7, 1e-1);
  f("accel_noise_density_m_s2_sqrt_hz", c.accel_noise_density_m_s2_sqrt_hz, 1e-6, 1.0);
  f("gyro_bias_random_walk_rad_s2_sqrt_hz", c.gyro_bias_random_walk_rad_s2_sqrt_hz, 1e-8, 1e-1);
  f("accel_bias_random_walk_m_s3_sqrt_hz", c.accel_bias_random_walk_m_s3_sqrt_hz, 1e-7, 1.0);
  f("baro_offset_random_walk_m_s_sqrt_hz", c.baro_offset_random_walk_m_s_sqrt_hz, 1e-5, 10.0);
  f("gravity_m_s2", c.gravity_m_s2, 9.7, 9.9);
  f("imu_dt_max_s", c.imu_dt_max_s, 1e-4, 0.1);
  f("init_tilt_std_rad", c.init_tilt_std_rad, 1e-4, 0.5);
  f("init_yaw_std_rad", c.init_yaw_std_rad, 1e-4, 3.2);
  f("init_velocity_std_m_s", c.init_velocity_std_m_s, 1e-3, 100.0);
  f("init_position_std_m", c.init_position_std_m, 1e-3, 1000.0);
  f("init_gyro_bias_std_rad_s", c.init_gyro_bias_std_rad_s, 1e-6, 0.5);
  f("init_accel_bias_std_m_s2", c.init_accel_bias_std_m_s2, 1e-5, 5.0);
  f("align_duration_s", c.align_duration_s, 0.05, 30.0);
  f("align_max_rate_rad_s", c.align_max_rate_rad_s, 1e-3, 1.0);
  f("align_max_accel_error_m_s2", c.align_max_accel_error_m_s2, 1e-3, 5.0);
  f("mag_declination_rad", c.mag_declination_rad, -3.1416, 3.1416);
  f("mag_heading_noise_rad", c.mag_heading_noise_rad, 1e-4, 1.0);
  f("mag_gate_chi2", c.mag_gate_chi2, 1.0, 1000.0);
  f("baro_height_noise_m", c.baro_height_noise_m, 1e-3, 50.0);
  f("baro_gate_chi2", c.baro_gate_chi2, 1.0, 1000.0);
  f("gnss_position_noise_min_m", c.gnss_position_noise_min_m, 1e-3, 100.0);
  f("gnss_velocity_noise_min_m_s", c.gnss_velocity_noise_min_m_s, 1e-3, 10.0);
  f("gnss_position_gate_chi2", c.gnss_position_gate_chi2, 1.0, 1000.0);
  f("gnss_velocity_gate_chi2", c.gnss_velocity_gate_chi2, 1.0, 1000.0);
  f("gnss_reset_after_s", c.gnss_reset_after_s, 0.5, 120.0);
  f("ext_position_noise_min_m", c.ext_position_noise_min_m, 1e-4, 10.0);
  f("ext_yaw_noise_min_rad", c.ext_yaw_noise_min_rad, 1e-4, 1.0);
  f("ext_position_gate_chi2", c.ext_position_gate_chi2, 1.0, 1000.0);
  f("ext_yaw_gate_chi2", c.ext_yaw_gate_chi2, 1.0, 1000.0);
  f("ext_reset_after_s", c.ext_reset_after_s, 0.1, 120.0);
  f("imu_timeout_s", c.imu_timeout_s, 1e-3, 1.0);
  f("imu_stuck_timeout_s", c.imu_stuck_timeout_s, 1e-3, 5.0);
  f("position_timeout_s", c.position_timeout_s, 0.05, 60.0);
  f("history_spacing_s", c.history_spacing_s, 5e-4, 0.05);
}

// The first field outside its range, then the relations between fields.
[[nodiscard]] inline ConfigIssue validate(const EskfConfig& c) {
  ConfigIssue issue = control::check_fields(c, [](auto& config, auto&& f) { for_each_eskf_field(config, f); });
  if (!issue.ok()) {
    return issue;
  }
  if (c.imu_stuck_timeout_s < c.imu_dt_max_s) {
    return ConfigIssue::make("imu_stuck_timeout_s", static_cast<double>(c.imu_stuck_timeout_s),
                             static_cast<double>(c.imu_dt_max_s), 5.0,
                             "must be at least imu_dt_max_s (one sample is never stuck)");
  }
  if (c.gnss_reset_after_s <= c.position_timeout_s) {
    return ConfigIssue::make("gnss_reset_after_s", static_cast<double>(c.gnss_reset_after_s),
                             static_cast<double>(c.position_timeout_s), 120.0,
                             "must be longer than position_timeout_s (position goes invalid before a reset)");
  }
  return ConfigIssue{};
}

}  // namespace windhover::estimation
