// Physical parameters of a quadrotor, in SI units, as used by the paper's model (eq. 1, 2, 5, 7).
//
// One template serves both sides: the controller's nominal model in float
// (VehicleParams<float>) and the simulated plant's truth in double (VehicleParams<double>).
// for_each_vehicle_field() lists every field once with its key and its allowed range; the
// firmware validator and the SIL config loader both read that single list.
#pragma once

#include <cstdint>

namespace windhover::control {

// Rotor layout. Rotors 1 and 3 spin one way, 2 and 4 the other (docs/equations.md section 1).
// Body axes: x forward, y left, z up (the paper's z is up: m*ddz = -m*g + cos(phi)cos(theta)*U4).
//   Plus: rotor 1 on +y, 2 on -x, 3 on -y, 4 on +x at arm_length_m (exactly the paper's eq. 2).
//   X:    the plus layout turned by -45 degrees about z: rotor 1 front-left (+a, +a), 2 back-left
//         (-a, +a), 3 back-right (-a, -a), 4 front-right (+a, -a), a = arm_length_m/sqrt(2).
enum class FrameType : std::uint8_t { kPlus = 0, kX = 1 };

template <typename Scalar>
struct VehicleParams {
  Scalar mass_kg{};
  Scalar inertia_x_kg_m2{};      // Jx
  Scalar inertia_y_kg_m2{};      // Jy
  Scalar inertia_z_kg_m2{};      // Jz
  Scalar rotor_inertia_kg_m2{};  // Jr: one rotor with its motor, about its spin axis
  Scalar arm_length_m{};         // l of eq. 2: rotor hub to centre of mass
  FrameType frame{FrameType::kPlus};
  Scalar thrust_coeff_N_s2{};   // C_tau of eq. 2: thrust of one rotor = C_tau * Omega^2
  Scalar torque_coeff_Nm_s2{};  // c_o of eq. 2: reaction torque of one rotor = c_o * Omega^2
  Scalar drag_x_N_s2_m2{};      // quadratic body drag, force = -k*|v|*v (docs/equations.md section 1)
  Scalar drag_y_N_s2_m2{};
  Scalar drag_z_N_s2_m2{};
  Scalar rotor_speed_min_rad_s{};  // idle speed while armed
  Scalar rotor_speed_max_rad_s{};
  // Motor: brushed-equivalent DC model driven by a voltage-mode ESC, u = throttle * V_batt.
  //   Jr*dOmega = k_e*(u - k_e*Omega)/R - c_o*Omega^2   (eq. 1 last line, with tau_M = Jr*R/k_e^2)
  //   steady state: u = k_e*Omega + R*c_o*Omega^2/k_e
  Scalar motor_ke_V_s_rad{};  // back-EMF constant, equal to the torque constant in SI units
  Scalar motor_resistance_ohm{};
  Scalar battery_voltage_V{};
  Scalar gravity_m_s2{static_cast<Scalar>(9.81)};

  template <typename Other>
  [[nodiscard]] VehicleParams<Other> cast() const {
    VehicleParams<Other> out;
    out.mass_kg = static_cast<Other>(mass_kg);
    out.inertia_x_kg_m2 = static_cast<Other>(inertia_x_kg_m2);
    out.inertia_y_kg_m2 = static_cast<Other>(inertia_y_kg_m2);
    out.inertia_z_kg_m2 = static_cast<Other>(inertia_z_kg_m2);
    out.rotor_inertia_kg_m2 = static_cast<Other>(rotor_inertia_kg_m2);
    out.arm_length_m = static_cast<Other>(arm_length_m);
    out.frame = frame;
    out.thrust_coeff_N_s2 = static_cast<Other>(thrust_coeff_N_s2);
    out.torque_coeff_Nm_s2 = static_cast<Other>(torque_coeff_Nm_s2);
    out.drag_x_N_s2_m2 = static_cast<Other>(drag_x_N_s2_m2);
    out.drag_y_N_s2_m2 = static_cast<Other>(drag_y_N_s2_m2);
    out.drag_z_N_s2_m2 = static_cast<Other>(drag_z_N_s2_m2);
    out.rotor_speed_min_rad_s = static_cast<Other>(rotor_speed_min_rad_s);
    out.rotor_speed_max_rad_s = static_cast<Other>(rotor_speed_max_rad_s);
    out.motor_ke_V_s_rad = static_cast<Other>(motor_ke_V_s_rad);
    out.motor_resistance_ohm = static_cast<Other>(motor_resistance_ohm);
    out.battery_voltage_V = static_cast<Other>(battery_voltage_V);
    out.gravity_m_s2 = static_cast<Other>(gravity_m_s2);
    return out;
  }
};

// Calls f(key, field, min, max) for every scalar field; the `frame` choice is read separately
// (sil/config/airframe.hpp). Ranges are physical sanity limits for vehicles from 50 g to 50 kg.
template <typename Params, typename F>
constexpr void for_each_vehicle_field(Params& p, F&& f) {
  f("mass_kg", p.mass_kg, 0.05, 50.0);
  f("inertia_x_kg_m2", p.inertia_x_kg_m2, 1e-6, 10.0);
  f("inertia_y_kg_m2", p.inertia_y_kg_m2, 1e-6, 10.0);
  f("inertia_z_kg_m2", p.inertia_z_kg_m2, 1e-6, 10.0);
  f("rotor_inertia_kg_m2", p.rotor_inertia_kg_m2, 1e-9, 1e-2);
  f("arm_length_m", p.arm_length_m, 0.02, 2.0);
  f("thrust_coeff_N_s2", p.thrust_coeff_N_s2, 1e-9, 1e-2);
  f("torque_coeff_Nm_s2", p.torque_coeff_Nm_s2, 1e-11, 1e-3);
  f("drag_x_N_s2_m2", p.drag_x_N_s2_m2, 0.0, 10.0);
  f("drag_y_N_s2_m2", p.drag_y_N_s2_m2, 0.0, 10.0);
  f("drag_z_N_s2_m2", p.drag_z_N_s2_m2, 0.0, 10.0);
  f("rotor_speed_min_rad_s", p.rotor_speed_min_rad_s, 0.0, 5000.0);
  f("rotor_speed_max_rad_s", p.rotor_speed_max_rad_s, 10.0, 10000.0);
  f("motor_ke_V_s_rad", p.motor_ke_V_s_rad, 1e-5, 1.0);
  f("motor_resistance_ohm", p.motor_resistance_ohm, 1e-4, 100.0);
  f("battery_voltage_V", p.battery_voltage_V, 1.0, 100.0);
  f("gravity_m_s2", p.gravity_m_s2, 1.0, 30.0);
}

}  // namespace windhover::control
