// Initial alignment at rest (docs/estimator.md, section 3): average the accelerometer for
// roll and pitch (at rest it measures f = R^T [0 0 g], so f = g [-sin(pitch),
// sin(roll)cos(pitch), cos(roll)cos(pitch)]) and the magnetometer for heading. Any motion
// (rate or specific force away from g) starts the average again. Motion is judged on the
// low-passed rate and specific force (time constant motion_filter_tau_s), not on each sample:
// rotor vibration on a running vehicle swings single accelerometer samples by more than the
// limit while the vehicle stands still (EKF2 likewise levels from a filtered accelerometer).
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/estimation/mag_heading.hpp"
#include "firmware/estimation/quaternion.hpp"

namespace windhover::estimation {

class Alignment {
 public:
  struct Limits {
    float duration_s{1.0F};
    float max_rate_rad_s{0.05F};
    float max_accel_error_m_s2{0.5F};
    float gravity_m_s2{9.80665F};
    float motion_filter_tau_s{0.05F};  // vibration (tens of Hz and up) is attenuated 10x and more
  };

  void reset(const Limits& limits) {
    limits_ = limits;
    filter_started_ = false;
    restart();
  }

  // One IMU sample; false if it showed motion (the average started again).
  bool add_imu(const Vec3f& gyro_rad_s, const Vec3f& accel_m_s2, float dt_s) {
    if (!filter_started_) {
      gyro_lpf_ = gyro_rad_s;
      accel_lpf_ = accel_m_s2;
      filter_started_ = true;
    } else {
      const float a = dt_s / (limits_.motion_filter_tau_s + dt_s);
      gyro_lpf_ += a * (gyro_rad_s - gyro_lpf_);
      accel_lpf_ += a * (accel_m_s2 - accel_lpf_);
    }
    const bool still = gyro_lpf_.norm() <= limits_.max_rate_rad_s &&
                       std::fabs(accel_lpf_.norm() - limits_.gravity_m_s2) <= limits_.max_accel_error_m_s2;
    if (!still) {
      ++restarts_;
      restart();
      return false;
    }
    accel_sum_ += accel_m_s2;
    ++accel_count_;
    elapsed_s_ += dt_s;
    return true;
  }

  void add_mag(const Vec3f& field_gauss) {
    mag_sum_ += field_gauss;
    ++mag_count_;
  }

  // Enough still time with at least one magnetometer sample.
  [[nodiscard]] bool ready() const { return elapsed_s_ >= limits_.duration_s && accel_count_ > 0 && mag_count_ > 0; }

  [[nodiscard]] float roll_rad() const { return std::atan2(mean_accel().y(), mean_accel().z()); }
  [[nodiscard]] float pitch_rad() const {
    const Vec3f f = mean_accel();
    return std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  }
  [[nodiscard]] float yaw_rad(float declination_rad) const {
    return mag_heading_rad(mag_sum_ / static_cast<float>(mag_count_), roll_rad(), pitch_rad(), declination_rad);
  }
  [[nodiscard]] std::uint32_t restarts() const { return restarts_; }
  // The averages the alignment levelled with (valid once ready()).
  [[nodiscard]] Vec3f mean_accel() const { return accel_sum_ / static_cast<float>(accel_count_); }
  [[nodiscard]] Vec3f mean_mag() const { return mag_sum_ / static_cast<float>(mag_count_); }

 private:
  void restart() {
    accel_sum_.setZero();
    mag_sum_.setZero();
    accel_count_ = 0;
    mag_count_ = 0;
    elapsed_s_ = 0.0F;
  }

  Limits limits_{};
  Vec3f gyro_lpf_{Vec3f::Zero()};
  Vec3f accel_lpf_{Vec3f::Zero()};
  bool filter_started_{false};
  Vec3f accel_sum_{Vec3f::Zero()};
  Vec3f mag_sum_{Vec3f::Zero()};
  std::uint32_t accel_count_{0};
  std::uint32_t mag_count_{0};
  std::uint32_t restarts_{0};
  float elapsed_s_{0.0F};
};

}  // namespace windhover::estimation
