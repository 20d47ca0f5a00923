// HAL contracts: the raw sensors the on-board estimator reads (docs/estimator.md, section 1).
// Each sample carries the board's monotonic time at which it was measured, a sequence that
// increments per sample of that sensor, and the driver's own valid flag. Units are in the names.
// Frames follow firmware/control/types.hpp: world x north, y west (left), z up; body x forward,
// y left, z up. A board implements one input per sensor; next(out) drains a small queue, oldest
// first, and returns false when it is empty, so that the estimator sees every sample once.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

namespace windhover::hal {

// One IMU sample. The rates and the specific force are the means over the integration interval
// (timestamp_us - dt_s, timestamp_us], as a delta-angle/delta-velocity IMU gives them; dt_s = 0
// means "not given" and the estimator takes the difference of successive timestamps.
struct ImuSample {
  std::uint64_t timestamp_us{0};  // end of the integration interval (measurement time)
  std::uint32_t sequence{0};
  bool valid{false};                  // the driver's flag (e.g. no bus error, data ready)
  std::array<float, 3> gyro_rad_s{};  // body rates about x, y, z
  std::array<float, 3> accel_m_s2{};  // specific force (body): +g on z when level at rest
  float dt_s{0.0F};                   // integration interval; 0: not given
};

// One barometer sample: static pressure and the sensor's temperature.
struct BaroSample {
  std::uint64_t timestamp_us{0};  // measurement time
  std::uint32_t sequence{0};
  bool valid{false};
  float pressure_Pa{0.0F};
  float temperature_K{0.0F};  // sensor die temperature (not the air's)
};

// One magnetometer sample, calibrated (hard and soft iron removed by the driver), body frame.
struct MagSample {
  std::uint64_t timestamp_us{0};  // measurement time
  std::uint32_t sequence{0};
  bool valid{false};
  std::array<float, 3> field_gauss{};
};

enum class GnssFixType : std::uint8_t { kNone = 0, k2D = 2, k3D = 3, kRtkFloat = 4, kRtkFixed = 5 };

// One GNSS solution. Position is already local: metres in the project's world frame (x north,
// y west, z up) about an origin the board's driver chose (its first good fix), because the
// geodetic conversion needs double precision and the flight code is float only. The receiver
// reports it late: fix_time_us is when the antenna measured it (earlier than timestamp_us).
struct GnssSample {
  std::uint64_t timestamp_us{0};  // arrival at the board
  std::uint64_t fix_time_us{0};   // measurement time of the fix, same clock, <= timestamp_us
  std::uint32_t sequence{0};
  bool valid{false};
  GnssFixType fix_type{GnssFixType::kNone};
  std::uint8_t satellites{0};
  std::array<float, 3> position_m{};    // world (local x north, y west, z up)
  std::array<float, 3> velocity_m_s{};  // world
  float horizontal_accuracy_m{0.0F};    // 1-sigma per horizontal axis, as the receiver reports it
  float vertical_accuracy_m{0.0F};      // 1-sigma
  float speed_accuracy_m_s{0.0F};       // 1-sigma per axis
};

// One external pose sample (motion capture), already in the world frame.
struct ExtPositionSample {
  std::uint64_t timestamp_us{0};         // arrival at the board
  std::uint64_t measurement_time_us{0};  // when the cameras saw the vehicle, <= timestamp_us
  std::uint32_t sequence{0};
  bool valid{false};
  std::array<float, 3> position_m{};
  std::array<float, 3> position_std_m{};  // 1-sigma per axis
  float yaw_rad{0.0F};                    // Z-Y-X yaw, counter-clockwise from x (north)
  float yaw_std_rad{0.0F};                // 1-sigma
  bool yaw_valid{false};                  // false: position only
};

// next(out): moves the oldest queued sample into out; false when there is none.
template <typename S>
concept ImuInput = requires(S& input, ImuSample& out) {
  { input.next(out) } -> std::same_as<bool>;
};
template <typename S>
concept BaroInput = requires(S& input, BaroSample& out) {
  { input.next(out) } -> std::same_as<bool>;
};
template <typename S>
concept MagInput = requires(S& input, MagSample& out) {
  { input.next(out) } -> std::same_as<bool>;
};
template <typename S>
concept GnssInput = requires(S& input, GnssSample& out) {
  { input.next(out) } -> std::same_as<bool>;
};
template <typename S>
concept ExtPositionInput = requires(S& input, ExtPositionSample& out) {
  { input.next(out) } -> std::same_as<bool>;
};

}  // namespace windhover::hal
