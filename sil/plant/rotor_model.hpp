// Rotor geometry, force/torque allocation and the motor model of vehicle_params.hpp, in double
// precision for the plant, its tests and anyone who wants to cross-check the firmware's mixer and
// ESC map against the plant.
//
// Rotor positions (body frame, x forward, y left; l = arm_length_m; vehicle_params.hpp):
//   Plus: 1 (0, +l), 2 (-l, 0), 3 (0, -l), 4 (+l, 0)
//   X:    1 front-left (+a, +a), 2 back-left (-a, +a), 3 back-right (-a, -a), 4 front-right (+a, -a),
//         a = l/sqrt(2)
// Thrust T_i = Ct*W_i^2 along body +z at (x_i, y_i) gives the torque r_i x T_i e_z = (y_i T_i, -x_i T_i, 0).
// Yaw: the air drags rotor i with Co*W_i^2; the reaction on the body is s_i*Co*W_i^2 about +z with
// s = (+1, -1, +1, -1): rotors 1 and 3 spin clockwise seen from above (angular momentum along -z),
// 2 and 4 counter-clockwise. For Plus this is exactly the paper's eq. 2.
#pragma once

#include "firmware/control/vehicle_params.hpp"
#include "sil/plant/plant_types.hpp"

#include <Eigen/Core>
#include <array>

namespace windhover::sil {

// s_i: sign of rotor i's yaw reaction torque on the body; its spin axis is -s_i * body z.
inline constexpr std::array<double, kRotors> kRotorYawSign{+1.0, -1.0, +1.0, -1.0};

struct RotorPositions {
  std::array<double, kRotors> x_m{};
  std::array<double, kRotors> y_m{};
};

[[nodiscard]] RotorPositions rotor_positions(const control::VehicleParams<double>& p);

// A with U = A * (W1^2, W2^2, W3^2, W4^2): rows roll, pitch, yaw torque (N m), thrust (N).
// Plus: eq. 2. X: roll = sum y_i Ct W_i^2, pitch = sum -x_i Ct W_i^2, yaw = sum s_i Co W_i^2.
[[nodiscard]] Eigen::Matrix4d allocation_matrix(const control::VehicleParams<double>& p);

// U = A * W^2 (the wrench the rotors actually produce).
[[nodiscard]] std::array<double, kRotors> wrench_from_rotor_speeds(
    const Eigen::Matrix4d& allocation, const std::array<double, kRotors>& rotor_speed_rad_s);

// W_i = sqrt(max(0, (A^-1 U)_i)): the speeds that produce U (docs/equations.md section 1's mixer
// inversion, without the rotor-range clamp; a negative square, i.e. an infeasible U, gives 0).
[[nodiscard]] std::array<double, kRotors> rotor_speeds_for_wrench(const Eigen::Matrix4d& allocation_inverse,
                                                                  const std::array<double, kRotors>& wrench);

// Omega_r = W1 - W2 + W3 - W4 (docs/equations.md section 1); the rotors' total angular momentum is
// -Jr*Omega_r along body z.
[[nodiscard]] inline double gyro_speed_rad_s(const std::array<double, kRotors>& w) { return w[0] - w[1] + w[2] - w[3]; }

// Steady-state helpers (motor model of vehicle_params.hpp: Jr*dW = k_e*(u - k_e*W)/R - Co*W^2,
// u = throttle*V_batt).

// Rotor speed at which four equal rotors carry the weight: Ct*4*W^2 = m*g.
[[nodiscard]] double hover_rotor_speed_rad_s(const control::VehicleParams<double>& p);

// Throttle that holds `rotor_speed_rad_s` in steady state: u = k_e*W + R*Co*W^2/k_e, divided by
// V_batt. Not clamped: a value above 1 means the battery cannot hold that speed.
[[nodiscard]] double throttle_for_rotor_speed(const control::VehicleParams<double>& p, double rotor_speed_rad_s);

// Steady-state rotor speed for a throttle (the positive root of the steady-state equation),
// limited to [0, rotor_speed_max_rad_s] like the plant.
[[nodiscard]] double rotor_speed_for_throttle(const control::VehicleParams<double>& p, double throttle);

// Small-signal time constant of the rotor speed about W: linearizing the motor model,
// Jr*d(dW) = -(k_e^2/R + 2*Co*W)*dW, so tau = Jr*R/(k_e^2 + 2*R*Co*W).
[[nodiscard]] double motor_time_constant_s(const control::VehicleParams<double>& p, double rotor_speed_rad_s);

}  // namespace windhover::sil
