// The raw sensors of the simulated vehicle: what an IMU, a barometer, a magnetometer, a GNSS
// receiver and a motion-capture system would report, made from the plant's true state, with
// noise, biases, drift, vibration and latency of real parts (docs/estimator.md, section 12, where
// every default is traced to its datasheet or marked as chosen). These are the samples of the
// HAL's sensor contracts (hal/sensor_input.hpp), so the firmware's estimator reads them as it
// would read a board's drivers.
//
// Frames as everywhere (firmware/control/types.hpp): world x north, y west, z up; body x forward,
// y left, z up; Z-Y-X Euler angles. Times are the board's clock in microseconds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/app/sample_queue.hpp"
#include "hal/sensor_input.hpp"
#include "sil/plant/plant_types.hpp"
#include "sil/plant/random.hpp"

namespace windhover::sil {

using app::SampleQueue;

// TDK InvenSense ICM-42688-P class IMU (datasheet DS-000347).
struct ImuModelParams {
  double gyro_noise_density_rad_s_sqrt_hz{4.887e-5};  // DS-000347: 2.8 mdps/sqrt(Hz)
  double accel_noise_density_m_s2_sqrt_hz{6.865e-4};  // DS-000347: 70 ug/sqrt(Hz)
  double gyro_turn_on_bias_max_rad_s{8.727e-3};       // DS-000347: zero-rate offset +-0.5 dps
  double accel_turn_on_bias_max_m_s2{0.196};          // DS-000347: zero-g offset +-20 mg
  // The flight controller's accelerometer calibration (the six-position calibration of PX4 and
  // ArduPilot) removes the zero-g offset down to this residual (chosen: 2 mg); 0 turns it off, so
  // that the whole turn-on offset stays. Gyro offsets are left to the estimator, as they are in
  // flight stacks that calibrate the gyro at boot.
  double accel_calibration_residual_max_m_s2{0.0196};
  double gyro_bias_random_walk_rad_s2_sqrt_hz{2e-5};  // chosen: not in DS-000347
  double accel_bias_random_walk_m_s3_sqrt_hz{2e-4};   // chosen: not in DS-000347
  // Rotor vibration on the IMU: each rotor's imbalance is a force rotating with it (once per
  // revolution, in the rotor plane) that grows with the square of its speed; the amplitudes are
  // those at 1000 rad/s (chosen: a soft-mounted flight controller).
  double vibration_accel_m_s2_at_1000_rad_s{0.5};
  double vibration_gyro_rad_s_at_1000_rad_s{0.005};
};

// Barometer: TE MS5611-01BA03 class at OSR 4096.
struct BaroModelParams {
  double rate_hz{50.0};
  double noise_Pa{1.2};              // MS5611 datasheet: resolution RMS 0.012 mbar at OSR 4096
  double drift_Pa_sqrt_s{0.25};      // chosen: weather and warm-up drift, a few Pa per minute
  double origin_altitude_m{100.0};   // height of the world origin above mean sea level
  double die_temperature_K{308.15};  // reported as the sensor's temperature
};

// Magnetometer: PNI RM3100 class (200 cycle counts), calibrated by the flight controller except
// for a residual hard-iron offset.
struct MagModelParams {
  double rate_hz{50.0};
  double noise_gauss{1.5e-4};                                            // PNI: 15 nT RMS at 200 cycle counts
  std::array<double, 3> hard_iron_residual_gauss{0.003, -0.002, 0.002};  // chosen: after calibration
  double field_strength_gauss{0.50};                                     // chosen site: central Europe
  double inclination_rad{1.117};                                         // 64 deg, field pointing down
  double declination_rad{0.05235987755982988};                           // 3 deg east
};

// GNSS receiver: u-blox M9 class (NEO-M9N) at 10 Hz.
struct GnssModelParams {
  double rate_hz{10.0};
  double latency_s{0.11};                 // chosen: the order of EKF2's default GNSS delay (EKF2_GPS_DELAY)
  double horizontal_sigma_m{1.27};        // u-blox NEO-M9N: 1.5 m CEP = 1.1774 sigma per axis
  double vertical_sigma_m{2.5};           // chosen: about twice the horizontal, as receivers are
  double error_correlation_time_s{30.0};  // chosen: the slow (random-walk-like) part of the error
  double white_position_noise_m{0.05};    // chosen: fix-to-fix jitter
  double velocity_sigma_m_s{0.05};        // u-blox NEO-M9N: velocity accuracy 0.05 m/s
  std::uint8_t satellites{16};
};

// Motion capture (indoor): Vicon/OptiTrack class.
struct ExtPoseModelParams {
  double rate_hz{100.0};
  double latency_s{0.01};
  double position_sigma_m{0.001};
  double yaw_sigma_rad{0.0035};  // 0.2 deg
};

enum class SensorProfile : std::uint8_t {
  kOutdoor = 0,  // IMU, barometer, magnetometer, GNSS
  kIndoor = 1,   // IMU, barometer, magnetometer, motion capture (no GNSS)
};

// An injected sensor failure (the fault flights, as PX4's simulator offers them), active from
// start_s of board time for duration_s (0: to the end of the flight):
//   kStuck  the last good reading again, with fresh timestamps (a frozen register or driver)
//   kLost   no samples at all
//   kOffset magnitude added: IMU gyro x (rad/s), barometer pressure (Pa), magnetometer field x
//           (gauss), GNSS or motion-capture position north (m: a jump)
//   kNoise  the sensor's white noise multiplied by magnitude
enum class FaultSensor : std::uint8_t { kImu = 0, kBaro, kMag, kGnss, kExt };
enum class FaultKind : std::uint8_t { kNone = 0, kStuck, kLost, kOffset, kNoise };

struct SensorFault {
  FaultSensor sensor{FaultSensor::kImu};
  FaultKind kind{FaultKind::kNone};
  double start_s{0.0};
  double duration_s{0.0};
  double magnitude{0.0};
};
inline constexpr std::size_t kMaxSensorFaults = 4;

// "imu", "baro", "mag", "gnss", "ext"; "stuck", "lost", "offset", "noise".
[[nodiscard]] const char* fault_sensor_name(FaultSensor sensor);
[[nodiscard]] const char* fault_kind_name(FaultKind kind);

struct RawSensorParams {
  SensorProfile profile{SensorProfile::kOutdoor};
  std::array<SensorFault, kMaxSensorFaults> faults{};  // kind kNone: unused
  ImuModelParams imu{};
  BaroModelParams baro{};
  MagModelParams mag{};
  GnssModelParams gnss{};
  ExtPoseModelParams ext{};
};

// Every numeric parameter with its range: f(key, field, min, max), as the other config lists.
template <typename Params, typename F>
constexpr void for_each_raw_sensor_field(Params& p, F&& f) {
  f("imu.gyro_noise_density_rad_s_sqrt_hz", p.imu.gyro_noise_density_rad_s_sqrt_hz, 0.0, 0.1);
  f("imu.accel_noise_density_m_s2_sqrt_hz", p.imu.accel_noise_density_m_s2_sqrt_hz, 0.0, 1.0);
  f("imu.gyro_turn_on_bias_max_rad_s", p.imu.gyro_turn_on_bias_max_rad_s, 0.0, 0.5);
  f("imu.accel_turn_on_bias_max_m_s2", p.imu.accel_turn_on_bias_max_m_s2, 0.0, 5.0);
  f("imu.accel_calibration_residual_max_m_s2", p.imu.accel_calibration_residual_max_m_s2, 0.0, 5.0);
  f("imu.gyro_bias_random_walk_rad_s2_sqrt_hz", p.imu.gyro_bias_random_walk_rad_s2_sqrt_hz, 0.0, 0.01);
  f("imu.accel_bias_random_walk_m_s3_sqrt_hz", p.imu.accel_bias_random_walk_m_s3_sqrt_hz, 0.0, 0.1);
  f("imu.vibration_accel_m_s2_at_1000_rad_s", p.imu.vibration_accel_m_s2_at_1000_rad_s, 0.0, 50.0);
  f("imu.vibration_gyro_rad_s_at_1000_rad_s", p.imu.vibration_gyro_rad_s_at_1000_rad_s, 0.0, 1.0);
  f("baro.rate_hz", p.baro.rate_hz, 1.0, 200.0);
  f("baro.noise_Pa", p.baro.noise_Pa, 0.0, 100.0);
  f("baro.drift_Pa_sqrt_s", p.baro.drift_Pa_sqrt_s, 0.0, 10.0);
  f("baro.origin_altitude_m", p.baro.origin_altitude_m, -400.0, 8000.0);
  f("baro.die_temperature_K", p.baro.die_temperature_K, 200.0, 400.0);
  f("mag.rate_hz", p.mag.rate_hz, 1.0, 200.0);
  f("mag.noise_gauss", p.mag.noise_gauss, 0.0, 0.1);
  f("mag.field_strength_gauss", p.mag.field_strength_gauss, 0.2, 0.7);
  f("mag.inclination_rad", p.mag.inclination_rad, -1.5, 1.5);
  f("mag.declination_rad", p.mag.declination_rad, -3.1416, 3.1416);
  f("gnss.rate_hz", p.gnss.rate_hz, 1.0, 25.0);
  f("gnss.latency_s", p.gnss.latency_s, 0.0, 0.3);
  f("gnss.horizontal_sigma_m", p.gnss.horizontal_sigma_m, 0.0, 50.0);
  f("gnss.vertical_sigma_m", p.gnss.vertical_sigma_m, 0.0, 100.0);
  f("gnss.error_correlation_time_s", p.gnss.error_correlation_time_s, 0.1, 3600.0);
  f("gnss.white_position_noise_m", p.gnss.white_position_noise_m, 0.0, 10.0);
  f("gnss.velocity_sigma_m_s", p.gnss.velocity_sigma_m_s, 0.0, 5.0);
  f("ext.rate_hz", p.ext.rate_hz, 1.0, 500.0);
  f("ext.latency_s", p.ext.latency_s, 0.0, 0.3);
  f("ext.position_sigma_m", p.ext.position_sigma_m, 0.0, 1.0);
  f("ext.yaw_sigma_rad", p.ext.yaw_sigma_rad, 0.0, 1.0);
}

// One interval of the truth: the plant's state at its start and end (one plant step).
struct TruthInterval {
  const PlantState& start;
  const PlantState& end;
  std::uint64_t start_us;
  std::uint64_t end_us;
};

class RawSensorModel {
 public:
  // Throws std::invalid_argument for a parameter outside its range (the message names the key).
  RawSensorModel(const RawSensorParams& params, double gravity_m_s2, std::uint64_t seed);

  // Back to the turn-on state: new turn-on biases from the seed, empty queues, no pending fixes.
  void reset();

  // Samples one interval: one IMU sample (the interval's means) at its end, and every barometer,
  // magnetometer, GNSS and motion-capture sample whose time falls in (start_us, end_us]. Samples
  // with latency (GNSS, motion capture) are queued when they arrive, later than they were taken.
  void sample(const TruthInterval& interval);

  SampleQueue<hal::ImuSample, 8> imu;
  SampleQueue<hal::BaroSample, 8> baro;
  SampleQueue<hal::MagSample, 8> mag;
  SampleQueue<hal::GnssSample, 8> gnss;
  SampleQueue<hal::ExtPositionSample, 16> ext;

  // The true GNSS position error of the last fix (receiver minus truth at its measurement time),
  // for scoring against the estimate.
  [[nodiscard]] const Eigen::Vector3d& gnss_error_m() const { return gnss_error_m_; }
  [[nodiscard]] std::uint32_t gnss_fixes_taken() const { return gnss_seq_; }
  [[nodiscard]] const Eigen::Vector3d& gyro_bias_rad_s() const { return gyro_bias_; }
  [[nodiscard]] const Eigen::Vector3d& accel_bias_m_s2() const { return accel_bias_; }
  [[nodiscard]] const RawSensorParams& params() const { return params_; }
  // New parameters between two samples (the plant node's parameters, docs/parameters.md). Only
  // those read afresh at every sample take effect: noise, drift, random walks, vibration, the GNSS
  // error model, the barometer's origin altitude and die temperature. The turn-on biases and the
  // world field were drawn at construction, and the rates and latencies set the schedule and the
  // pending queues' order; the plant's table changes those only on a restart and passes them as
  // they were.
  void retune(const RawSensorParams& params) { params_ = params; }
  // The world magnetic field (gauss) the magnetometer reads.
  [[nodiscard]] const Eigen::Vector3d& world_field_gauss() const { return field_world_; }

 private:
  void sample_imu(const TruthInterval& in);
  void sample_baro(const PlantState& x, std::uint64_t t_us);
  void sample_mag(const PlantState& x, std::uint64_t t_us);
  void sample_gnss(const PlantState& x, std::uint64_t t_us);
  void sample_ext(const PlantState& x, std::uint64_t t_us);
  void deliver_pending(std::uint64_t up_to_us);
  [[nodiscard]] static Eigen::Vector3d normal3(Rng& rng, double sigma);

  RawSensorParams params_;
  double gravity_m_s2_;
  std::uint64_t seed_;
  // One stream per sensor (random.hpp): changing one sensor's rate or turning it off leaves the
  // others' noise as it was, and the GNSS error does not depend on the control rate.
  Rng imu_rng_;
  Rng baro_rng_;
  Rng mag_rng_;
  Rng gnss_rng_;
  Rng ext_rng_;
  Eigen::Vector3d field_world_{Eigen::Vector3d::Zero()};

  Eigen::Vector3d gyro_bias_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d accel_bias_{Eigen::Vector3d::Zero()};
  std::array<double, kRotors> rotor_phase_rad_{};
  double baro_drift_Pa_{0.0};
  Eigen::Vector3d gnss_slow_error_m_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d gnss_error_m_{Eigen::Vector3d::Zero()};
  std::uint64_t next_baro_us_{0};
  std::uint64_t next_mag_us_{0};
  std::uint64_t next_gnss_us_{0};
  std::uint64_t next_ext_us_{0};
  std::uint64_t last_gnss_us_{0};
  // The fault active for `sensor` at board time t_us (null if none), and the last good sample
  // of each sensor for kStuck.
  [[nodiscard]] const SensorFault* fault_at(FaultSensor sensor, std::uint64_t t_us) const;
  [[nodiscard]] static double noise_scale(const SensorFault* fault);  // kNoise's factor, else 1
  // Applies a stuck, lost or offset fault to a sample about to be queued; false: do not queue it.
  template <typename Sample>
  static bool apply_fault(const SensorFault* fault, Sample& sample, Sample& last_good, bool& have_good);

  hal::ImuSample last_imu_{};
  hal::BaroSample last_baro_{};
  hal::MagSample last_mag_{};
  hal::GnssSample last_gnss_{};
  hal::ExtPositionSample last_ext_{};
  bool have_imu_{false};
  bool have_baro_{false};
  bool have_mag_{false};
  bool have_gnss_{false};
  bool have_ext_{false};
  std::uint32_t imu_seq_{0};
  std::uint32_t baro_seq_{0};
  std::uint32_t mag_seq_{0};
  std::uint32_t gnss_seq_{0};
  std::uint32_t ext_seq_{0};
  // Taken but not yet arrived (latency): at most latency * rate + 1 of each.
  SampleQueue<hal::GnssSample, 8> gnss_pending_;
  SampleQueue<hal::ExtPositionSample, 64> ext_pending_;
};

// "outdoor" / "indoor".
[[nodiscard]] const char* profile_name(SensorProfile profile);

// The body-to-world rotation of Z-Y-X Euler angles (firmware/control/types.hpp convention).
[[nodiscard]] Eigen::Quaterniond attitude_quaternion(const Eigen::Vector3d& euler_rad);

}  // namespace windhover::sil
