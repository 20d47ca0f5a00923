// Start-up validation of VehicleParams: each field in its range, then the relations between
// fields that make an airframe flyable by this controller.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/control/config_check.hpp"
#include "firmware/control/vehicle_params.hpp"

namespace windhover::control {

// Steady-state motor voltage for a rotor speed (vehicle_params.hpp, motor model):
// u = k_e*Omega + R*c_o*Omega^2/k_e.
template <typename Scalar>
[[nodiscard]] Scalar motor_voltage_for_speed_V(const VehicleParams<Scalar>& p, Scalar omega_rad_s) {
  return p.motor_ke_V_s_rad * omega_rad_s +
         p.motor_resistance_ohm * p.torque_coeff_Nm_s2 * omega_rad_s * omega_rad_s / p.motor_ke_V_s_rad;
}

template <typename Scalar>
[[nodiscard]] ConfigIssue validate(const VehicleParams<Scalar>& p) {
  ConfigIssue issue = check_fields(p, [](auto& params, auto&& f) { for_each_vehicle_field(params, f); });
  if (!issue.ok()) {
    return issue;
  }
  if (p.frame != FrameType::kPlus && p.frame != FrameType::kX) {
    return ConfigIssue::make("frame", static_cast<double>(p.frame), 0.0, 1.0, "must be plus or x");
  }
  // Principal moments of inertia of any rigid body obey the triangle inequality
  // (Ixx = Int(y^2 + z^2) dm <= Iyy + Izz = Int(x^2 + y^2 + 2 z^2) dm, and so on): a set that breaks
  // it describes no vehicle, and the plant would fly it without complaint. Equality is a flat body
  // (a lamina); the relative slack lets such a one, written to float rounding, through.
  {
    const std::array<double, 3> inertia{static_cast<double>(p.inertia_x_kg_m2), static_cast<double>(p.inertia_y_kg_m2),
                                        static_cast<double>(p.inertia_z_kg_m2)};
    constexpr std::array<const char*, 3> kKeys{"inertia_x_kg_m2", "inertia_y_kg_m2", "inertia_z_kg_m2"};
    constexpr std::array<const char*, 3> kRules{
        "is more than inertia_y_kg_m2 + inertia_z_kg_m2: no rigid body has such principal inertias (triangle "
        "inequality)",
        "is more than inertia_x_kg_m2 + inertia_z_kg_m2: no rigid body has such principal inertias (triangle "
        "inequality)",
        "is more than inertia_x_kg_m2 + inertia_y_kg_m2: no rigid body has such principal inertias (triangle "
        "inequality)"};
    constexpr double kSlack = 1e-6;
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = inertia[(i + 1) % 3];
      const double b = inertia[(i + 2) % 3];
      if (inertia[i] > (a + b) * (1.0 + kSlack)) {
        // The range shown is what this axis may be given the other two: [|a - b|, a + b].
        return ConfigIssue::make(kKeys[i], inertia[i], std::fabs(a - b), a + b, kRules[i]);
      }
    }
  }
  if (!(p.rotor_speed_min_rad_s < p.rotor_speed_max_rad_s)) {
    return ConfigIssue::make("rotor_speed_min_rad_s", static_cast<double>(p.rotor_speed_min_rad_s), 0.0,
                             static_cast<double>(p.rotor_speed_max_rad_s), "must be below rotor_speed_max_rad_s");
  }
  // The battery must be able to drive the motor to its maximum speed.
  const auto u_max = static_cast<double>(motor_voltage_for_speed_V(p, p.rotor_speed_max_rad_s));
  if (u_max > static_cast<double>(p.battery_voltage_V)) {
    return ConfigIssue::make("battery_voltage_V", static_cast<double>(p.battery_voltage_V), u_max, 100.0,
                             "cannot drive the motors to rotor_speed_max_rad_s (the minimum shown is what they need)");
  }
  // Hover needs margin: full thrust at least 1.3 x weight, so that attitude control keeps authority.
  const double thrust_max_N = 4.0 * static_cast<double>(p.thrust_coeff_N_s2) *
                              static_cast<double>(p.rotor_speed_max_rad_s) *
                              static_cast<double>(p.rotor_speed_max_rad_s);
  const double weight_N = static_cast<double>(p.mass_kg) * static_cast<double>(p.gravity_m_s2);
  if (thrust_max_N < 1.3 * weight_N) {
    return ConfigIssue::make("rotor_speed_max_rad_s", static_cast<double>(p.rotor_speed_max_rad_s),
                             std::sqrt(1.3 * weight_N / (4.0 * static_cast<double>(p.thrust_coeff_N_s2))), 10000.0,
                             "gives less than 1.3 x weight of thrust at full speed");
  }
  return ConfigIssue{};
}

// What every controller's configure() checks first: the airframe, the controller's own
// configuration (its validate() overload) and the control rate, in that order.
template <typename ControllerConfigType>
[[nodiscard]] ConfigIssue validate_controller_setup(const VehicleParams<float>& nominal,
                                                    const ControllerConfigType& config, float rate_hz) {
  ConfigIssue issue = validate(nominal);
  if (!issue.ok()) {
    return issue;
  }
  issue = validate(config);
  if (!issue.ok()) {
    return issue;
  }
  return check_range("control_rate_hz", static_cast<double>(rate_hz), 10.0, 1.0e6);
}

}  // namespace windhover::control
