// Signals exchanged by the control library: what it reads and what it commands.
// Units are SI and in the names. Frames: world is x north-ish, y left, z up (the paper's
// convention: z up, gravity along -z); body is x forward, y left, z up.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace windhover::control {

using Vec3f = Eigen::Matrix<float, 3, 1>;
using Vec4f = Eigen::Matrix<float, 4, 1>;
using Mat4f = Eigen::Matrix<float, 4, 4>;

inline constexpr int kRotorCount = 4;

// The estimate the controller flies on: attitude, body rates, position and velocity, and
// (when ESC telemetry provides it) the measured rotor speeds.
struct VehicleState {
  Vec3f attitude_rad{Vec3f::Zero()};                   // roll phi, pitch theta, yaw psi (Z-Y-X Euler angles)
  Vec3f body_rate_rad_s{Vec3f::Zero()};                // p, q, r
  Vec3f position_m{Vec3f::Zero()};                     // world frame
  Vec3f velocity_m_s{Vec3f::Zero()};                   // world frame
  std::array<float, kRotorCount> rotor_speed_rad_s{};  // measured, valid only if the flag says so
  bool rotor_speed_valid{false};
};

// One reference coordinate with its first two time derivatives (units of pos per s, per s^2).
struct AxisReference {
  float pos{0.0F};
  float vel{0.0F};
  float acc{0.0F};
};

// What the vehicle is asked to do: position x, y, z (m) and yaw psi (rad), each with derivatives.
struct Setpoint {
  AxisReference x;
  AxisReference y;
  AxisReference z;
  AxisReference yaw;
};

// The paper's control input U (eq. 4): torques U1, U2, U3 about body x, y, z and total thrust U4.
struct Wrench {
  float roll_Nm{0.0F};
  float pitch_Nm{0.0F};
  float yaw_Nm{0.0F};
  float thrust_N{0.0F};

  [[nodiscard]] Vec4f as_vector() const { return {roll_Nm, pitch_Nm, yaw_Nm, thrust_N}; }
  [[nodiscard]] static Wrench from_vector(const Vec4f& u) { return {u(0), u(1), u(2), u(3)}; }
};

}  // namespace windhover::control
