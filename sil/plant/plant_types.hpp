// Types shared by the simulated plant, its disturbance models and its sensor model.
//
// Frames and angles are the controller's (firmware/control/types.hpp): world z up with gravity
// along -z; body x forward, y left, z up; Z-Y-X Euler angles phi (roll), theta (pitch), psi (yaw).
// Rotor numbering and layouts are those of firmware/control/vehicle_params.hpp.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace windhover::sil {

inline constexpr int kRotors = 4;

// How much of the vehicle the plant simulates.
//   kNominal: exactly the controller's nominal model (docs/equations.md section 1, paper eq. 5 and 7) in
//             Euler-rate form with the wrench U applied directly: ideal actuators, no saturation.
//   kFull:    body-rate rigid body with Euler kinematics (eq. 1), DC-motor rotor dynamics driven by
//             throttle, forces and torques from the rotor speeds (eq. 2 or the X geometry),
//             gyroscopic and rotor-reaction torques, thrust along body z, quadratic drag on the
//             air-relative velocity, gravity.
enum class Fidelity : std::uint8_t { kNominal = 0, kFull = 1 };

// The plant's true state (double precision; the sensor model turns it into what the controller reads).
struct PlantState {
  double time_s{0.0};
  Eigen::Vector3d attitude_rad{Eigen::Vector3d::Zero()};      // phi, theta, psi
  Eigen::Vector3d euler_rate_rad_s{Eigen::Vector3d::Zero()};  // dphi, dtheta, dpsi
  Eigen::Vector3d body_rate_rad_s{Eigen::Vector3d::Zero()};   // p, q, r
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};        // world
  Eigen::Vector3d velocity_m_s{Eigen::Vector3d::Zero()};      // world
  // kFull: integrated rotor speeds. kNominal: the speeds that would produce the applied wrench
  // (rotor_speeds_for_wrench(), no dynamics), which also give the gyroscopic term there.
  std::array<double, kRotors> rotor_speed_rad_s{};
};

// What the plant is driven with; held constant over one step (zero-order hold).
struct ActuatorInput {
  std::array<double, kRotors> wrench{};    // kNominal: U1, U2, U3 (N m about body x, y, z), U4 (N)
  std::array<double, kRotors> throttle{};  // kFull: ESC throttle per rotor, clamped to [0, 1]
};

// The generalized forces of eq. 5 in the paper's order: F1 roll, F2 pitch, F3 yaw (N m),
// F4 z, F5 x, F6 y (N).
struct GeneralizedForces {
  double roll_Nm{0.0};
  double pitch_Nm{0.0};
  double yaw_Nm{0.0};
  double z_N{0.0};
  double x_N{0.0};
  double y_N{0.0};

  [[nodiscard]] Eigen::Vector3d torque_Nm() const { return {roll_Nm, pitch_Nm, yaw_Nm}; }
  [[nodiscard]] Eigen::Vector3d force_world_N() const { return {x_N, y_N, z_N}; }

  GeneralizedForces& operator+=(const GeneralizedForces& o) {
    roll_Nm += o.roll_Nm;
    pitch_Nm += o.pitch_Nm;
    yaw_Nm += o.yaw_Nm;
    z_N += o.z_N;
    x_N += o.x_N;
    y_N += o.y_N;
    return *this;
  }
};

}  // namespace windhover::sil
