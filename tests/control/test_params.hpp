// Airframe constants shared by the control tests: Bouabdallah's OS4 (the numbers),
// with the motor assumption documented in sil/config/airframes/os4.json.
#pragma once

#include "firmware/control/vehicle_params.hpp"

namespace windhover::control::testing {

inline VehicleParams<float> os4_params() {
  VehicleParams<float> p;
  p.mass_kg = 0.65F;
  p.inertia_x_kg_m2 = 7.5e-3F;
  p.inertia_y_kg_m2 = 7.5e-3F;
  p.inertia_z_kg_m2 = 1.3e-2F;
  p.rotor_inertia_kg_m2 = 6e-5F;
  p.arm_length_m = 0.23F;
  p.frame = FrameType::kPlus;
  p.thrust_coeff_N_s2 = 3.13e-5F;
  p.torque_coeff_Nm_s2 = 7.5e-7F;
  p.drag_x_N_s2_m2 = 0.01F;
  p.drag_y_N_s2_m2 = 0.01F;
  p.drag_z_N_s2_m2 = 0.01F;
  p.rotor_speed_min_rad_s = 50.0F;
  p.rotor_speed_max_rad_s = 400.0F;
  p.motor_ke_V_s_rad = 0.025F;
  p.motor_resistance_ohm = 0.2F;
  p.battery_voltage_V = 11.1F;
  return p;
}

}  // namespace windhover::control::testing
