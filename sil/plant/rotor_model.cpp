#include "sil/plant/rotor_model.hpp"

#include "firmware/control/vehicle_params_check.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace windhover::sil {

RotorPositions rotor_positions(const control::VehicleParams<double>& p) {
  const double l = p.arm_length_m;
  if (p.frame == control::FrameType::kX) {
    const double a = l / std::numbers::sqrt2;
    return RotorPositions{{a, -a, -a, a}, {a, a, -a, -a}};  // FL, BL, BR, FR
  }
  return RotorPositions{{0.0, -l, 0.0, l}, {l, 0.0, -l, 0.0}};  // +y, -x, -y, +x
}

Eigen::Matrix4d allocation_matrix(const control::VehicleParams<double>& p) {
  const RotorPositions r = rotor_positions(p);
  Eigen::Matrix4d a;
  for (int i = 0; i < kRotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a(0, i) = r.y_m[k] * p.thrust_coeff_N_s2;           // roll: (r_i x T_i e_z)_x = y_i*T_i
    a(1, i) = -r.x_m[k] * p.thrust_coeff_N_s2;          // pitch: (r_i x T_i e_z)_y = -x_i*T_i
    a(2, i) = kRotorYawSign[k] * p.torque_coeff_Nm_s2;  // yaw: reaction to the rotor's air drag
    a(3, i) = p.thrust_coeff_N_s2;                      // total thrust
  }
  return a;
}

std::array<double, kRotors> wrench_from_rotor_speeds(const Eigen::Matrix4d& allocation,
                                                     const std::array<double, kRotors>& w) {
  const Eigen::Vector4d w2(w[0] * w[0], w[1] * w[1], w[2] * w[2], w[3] * w[3]);
  const Eigen::Vector4d u = allocation * w2;
  return {u(0), u(1), u(2), u(3)};
}

std::array<double, kRotors> rotor_speeds_for_wrench(const Eigen::Matrix4d& allocation_inverse,
                                                    const std::array<double, kRotors>& wrench) {
  const Eigen::Vector4d w2 = allocation_inverse * Eigen::Vector4d(wrench[0], wrench[1], wrench[2], wrench[3]);
  std::array<double, kRotors> w{};
  for (int i = 0; i < kRotors; ++i) {
    w[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, w2(i)));
  }
  return w;
}

double hover_rotor_speed_rad_s(const control::VehicleParams<double>& p) {
  return std::sqrt(p.mass_kg * p.gravity_m_s2 / (4.0 * p.thrust_coeff_N_s2));
}

double throttle_for_rotor_speed(const control::VehicleParams<double>& p, double rotor_speed_rad_s) {
  return control::motor_voltage_for_speed_V(p, rotor_speed_rad_s) / p.battery_voltage_V;
}

double rotor_speed_for_throttle(const control::VehicleParams<double>& p, double throttle) {
  const double u = std::clamp(throttle, 0.0, 1.0) * p.battery_voltage_V;
  // a*W^2 + k_e*W - u = 0 with a = R*Co/k_e; the root is written in the cancellation-free form
  // W = 2u / (k_e + sqrt(k_e^2 + 4*a*u)).
  const double a = p.motor_resistance_ohm * p.torque_coeff_Nm_s2 / p.motor_ke_V_s_rad;
  const double w = 2.0 * u / (p.motor_ke_V_s_rad + std::sqrt(p.motor_ke_V_s_rad * p.motor_ke_V_s_rad + 4.0 * a * u));
  return std::clamp(w, 0.0, p.rotor_speed_max_rad_s);
}

double motor_time_constant_s(const control::VehicleParams<double>& p, double rotor_speed_rad_s) {
  const double r = p.motor_resistance_ohm;
  return p.rotor_inertia_kg_m2 * r /
         (p.motor_ke_V_s_rad * p.motor_ke_V_s_rad + 2.0 * r * p.torque_coeff_Nm_s2 * rotor_speed_rad_s);
}

}  // namespace windhover::sil
