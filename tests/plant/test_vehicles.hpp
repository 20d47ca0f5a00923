// Vehicle parameters for the plant tests, written out here so that the dynamics tests do not
// depend on the config loader (config_test.cpp checks the JSON files separately).
#pragma once

#include "firmware/control/vehicle_params.hpp"

namespace windhover::sil::test {

// The numbers of sil/config/airframes/os4.json.
inline control::VehicleParams<double> os4_params() {
  control::VehicleParams<double> p;
  p.mass_kg = 0.65;
  p.inertia_x_kg_m2 = 7.5e-3;
  p.inertia_y_kg_m2 = 7.5e-3;
  p.inertia_z_kg_m2 = 1.3e-2;
  p.rotor_inertia_kg_m2 = 6e-5;
  p.arm_length_m = 0.23;
  p.frame = control::FrameType::kPlus;
  p.thrust_coeff_N_s2 = 3.13e-5;
  p.torque_coeff_Nm_s2 = 7.5e-7;
  p.drag_x_N_s2_m2 = 0.02;
  p.drag_y_N_s2_m2 = 0.02;
  p.drag_z_N_s2_m2 = 0.05;
  p.rotor_speed_min_rad_s = 60.0;
  p.rotor_speed_max_rad_s = 375.0;
  p.motor_ke_V_s_rad = 0.02543;
  p.motor_resistance_ohm = 0.2431;
  p.battery_voltage_V = 11.1;
  p.gravity_m_s2 = 9.81;
  return p;
}

// The numbers of sil/config/airframes/iris.json.
inline control::VehicleParams<double> iris_params() {
  control::VehicleParams<double> p;
  p.mass_kg = 1.5;
  p.inertia_x_kg_m2 = 0.029125;
  p.inertia_y_kg_m2 = 0.029125;
  p.inertia_z_kg_m2 = 0.055225;
  p.rotor_inertia_kg_m2 = 2.74e-5;
  p.arm_length_m = 0.247;
  p.frame = control::FrameType::kX;
  p.thrust_coeff_N_s2 = 5.84e-6;
  p.torque_coeff_Nm_s2 = 3.504e-7;
  p.drag_x_N_s2_m2 = 0.11;
  p.drag_y_N_s2_m2 = 0.11;
  p.drag_z_N_s2_m2 = 0.11;
  p.rotor_speed_min_rad_s = 100.0;
  p.rotor_speed_max_rad_s = 1100.0;
  p.motor_ke_V_s_rad = 0.007758;
  p.motor_resistance_ohm = 0.0368;
  p.battery_voltage_V = 11.1;
  p.gravity_m_s2 = 9.81;
  return p;
}

// OS4 with three different principal inertias (Jx != Jy != Jz), for the rigid-body checks.
inline control::VehicleParams<double> asymmetric_params(control::FrameType frame) {
  control::VehicleParams<double> p = os4_params();
  p.inertia_x_kg_m2 = 0.010;
  p.inertia_y_kg_m2 = 0.015;
  p.inertia_z_kg_m2 = 0.021;
  p.frame = frame;
  return p;
}

}  // namespace windhover::sil::test
