// The on-board error-state extended Kalman filter (docs/estimator.md). Float, fixed size, no heap.
//
// Nominal state x: position p and velocity v (world), attitude q (body to world), gyro bias b_g,
// accelerometer bias b_a and the barometer's height offset b_h. Error state dx (16): dp, dv,
// dtheta (local: q_true = q * Exp(dtheta)), db_g, db_a, db_h; Sola 2017 (arXiv:1711.02508),
// section 5 with the local angular error, plus the scalar b_h (docs/estimator.md, section 2).
//
// Driving it: add_imu() for every IMU sample (prediction, or alignment until aligned), and
// add_baro/mag/gnss/ext_position() for every other sample as it arrives; each measurement is
// fused against the state at its measurement time (docs/estimator.md, section 5). health() and
// state_sample() give the flight loop what it needs.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/estimation/alignment.hpp"
#include "firmware/estimation/delayed_buffer.hpp"
#include "firmware/estimation/eskf_config.hpp"
#include "firmware/estimation/gating.hpp"
#include "firmware/estimation/quaternion.hpp"
#include "hal/sensor_input.hpp"
#include "hal/state_input.hpp"

namespace windhover::estimation {

inline constexpr int kErrorStateCount = 16;
using Mat16f = Eigen::Matrix<float, kErrorStateCount, kErrorStateCount>;
using Vec16f = Eigen::Matrix<float, kErrorStateCount, 1>;

// Offsets of the error-state blocks.
namespace err {
inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kTheta = 6;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
inline constexpr int kBaro = 15;
}  // namespace err

// 64 snapshots 5 ms apart reach back 315 ms: GNSS latency of u-blox M8/M9 receivers is 100 to
// 200 ms (docs/estimator.md, section 5); 64 * 48 B = 3 KiB of RAM.
inline constexpr std::size_t kHistoryCapacity = 64;

struct NominalState {
  Vec3f position_m{Vec3f::Zero()};
  Vec3f velocity_m_s{Vec3f::Zero()};
  Quatf attitude{Quatf::Identity()};
  Vec3f gyro_bias_rad_s{Vec3f::Zero()};
  Vec3f accel_bias_m_s2{Vec3f::Zero()};
  float baro_offset_m{0.0F};  // ISA height of the baro minus the local z
};

enum class Mode : std::uint8_t { kUnconfigured = 0, kAligning = 1, kRunning = 2 };

// What the flight loop reads (docs/estimator.md, section 7).
struct Health {
  Mode mode{Mode::kUnconfigured};
  bool aligned{false};
  bool healthy{false};         // aligned, IMU fresh and not stuck, state finite
  bool attitude_valid{false};  // = healthy
  bool velocity_valid{false};  // healthy and GNSS velocity or a position fused recently
  bool position_valid{false};  // healthy and GNSS or external position fused recently
  bool height_valid{false};    // healthy and baro or a position fused recently
  bool imu_timed_out{false};
  bool imu_stuck{false};
  Sensor last_rejected{Sensor::kNone};
  std::array<float, kSensorCount> test_ratio{};        // last NIS / threshold per sensor
  std::array<std::uint32_t, kSensorCount> accepted{};  // per sensor
  std::array<std::uint32_t, kSensorCount> rejected{};  // per sensor, by the gate
  std::array<std::uint32_t, kSensorCount> resets{};    // position or heading resets to a sensor
  std::uint32_t too_old{0};                            // measurements older than the state history (not fused)
  std::uint32_t imu_gaps{0};                           // IMU intervals longer than imu_dt_max_s
  std::uint32_t align_restarts{0};                     // motion seen during alignment
};

class Eskf {
 public:
  // Checks and takes a configuration; the filter starts aligning. On a bad configuration it keeps
  // the previous one (or stays unconfigured) and returns the issue.
  ConfigIssue configure(const EskfConfig& config);
  // Forgets everything and starts aligning again with the current configuration.
  void restart();

  void add_imu(const hal::ImuSample& sample);
  void add_baro(const hal::BaroSample& sample);
  void add_mag(const hal::MagSample& sample);
  void add_gnss(const hal::GnssSample& sample);
  void add_ext_position(const hal::ExtPositionSample& sample);

  [[nodiscard]] Health health(std::uint64_t now_us) const;
  // The estimate as the flight loop takes it; valid = health(now_us).healthy.
  [[nodiscard]] hal::StateSample state_sample(std::uint64_t now_us) const;

  [[nodiscard]] const NominalState& state() const { return x_; }
  [[nodiscard]] const Mat16f& covariance() const { return P_; }
  [[nodiscard]] bool aligned() const { return mode_ == Mode::kRunning; }
  [[nodiscard]] std::uint64_t time_us() const { return imu_time_us_; }
  [[nodiscard]] const EskfConfig& config() const { return config_; }

 private:
  void predict(const Vec3f& gyro_rad_s, const Vec3f& accel_m_s2, float dt_s);
  void finish_alignment();
  // The nominal state at a measurement time: from the history, or the present if the time is
  // not in the past. False if the time is older than the history.
  bool state_at(std::uint64_t time_us, StateSnapshot& out);
  // Gate, update (Joseph form), inject, reset; true if accepted (docs/estimator.md, 4 and 6).
  template <int M>
  bool fuse(Sensor sensor, const Eigen::Matrix<float, M, kErrorStateCount>& H,
            const Eigen::Matrix<float, M, 1>& innovation, const Eigen::Matrix<float, M, 1>& noise_var,
            std::uint64_t arrival_us, const Mat3f* heading_only_attitude = nullptr);
  void inject(const Vec16f& dx);
  void reset_position(const Vec3f& dp_m, const Vec3f& position_var_m2);
  void reset_velocity(const Vec3f& dv_m_s, const Vec3f& velocity_var);
  void reset_yaw(float dyaw_rad, float yaw_var_rad2);
  void condition_covariance();
  void record_present();
  [[nodiscard]] StateSnapshot present() const;

  EskfConfig config_{};
  Mode mode_{Mode::kUnconfigured};
  NominalState x_{};
  Mat16f P_{Mat16f::Zero()};
  StateHistory<kHistoryCapacity> history_{};
  Alignment alignment_{};

  std::uint64_t imu_time_us_{0};
  std::uint64_t last_imu_change_us_{0};
  std::uint32_t imu_count_{0};
  bool have_imu_{false};
  hal::ImuSample last_imu_{};
  Vec3f last_gyro_rad_s_{Vec3f::Zero()};

  bool position_initialized_{false};
  bool baro_initialized_{false};
  std::uint64_t position_reset_us_{0};
  std::array<SensorGateStats, kSensorCount> stats_{};
  Sensor last_rejected_{Sensor::kNone};
  std::uint32_t too_old_{0};
  std::uint32_t imu_gaps_{0};
};

}  // namespace windhover::estimation
