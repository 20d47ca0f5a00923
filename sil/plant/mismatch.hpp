// Parameter mismatch: the plant flies the scaled truth while the controller keeps the nominal values.
#pragma once

#include "firmware/control/vehicle_params.hpp"

namespace windhover::sil {

// Multiplicative factors on the nominal parameters (1 = no mismatch).
struct MismatchSpec {
  double mass{1.0};
  double inertia_x{1.0};
  double inertia_y{1.0};
  double inertia_z{1.0};
  // Scales the rotor time constant tau = Jr*R/(k_e^2 + 2*R*Co*W) through Jr, in which tau is exactly
  // proportional at every operating point while the steady-state throttle-to-speed map (which has no
  // Jr) stays the same: the mismatch is purely dynamic. Side effect, physically consistent: the
  // gyroscopic coupling Jr*Omega_r scales too. Applied after the other factors (Co enters tau).
  double motor_time_constant{1.0};
  double thrust_coeff{1.0};
  double torque_coeff{1.0};
};

// Same visitor signature as control::for_each_vehicle_field(), so a mismatch can be read from a
// JSON file by the generic loader (sil/config/json_fields.hpp).
template <typename Spec, typename F>
constexpr void for_each_mismatch_field(Spec& s, F&& f) {
  f("mass", s.mass, 0.1, 10.0);
  f("inertia_x", s.inertia_x, 0.1, 10.0);
  f("inertia_y", s.inertia_y, 0.1, 10.0);
  f("inertia_z", s.inertia_z, 0.1, 10.0);
  f("motor_time_constant", s.motor_time_constant, 0.1, 10.0);
  f("thrust_coeff", s.thrust_coeff, 0.1, 10.0);
  f("torque_coeff", s.torque_coeff, 0.1, 10.0);
}

// The scaled truth. Throws std::invalid_argument if a factor is not finite and positive.
[[nodiscard]] control::VehicleParams<double> apply_mismatch(const control::VehicleParams<double>& nominal,
                                                            const MismatchSpec& spec);

}  // namespace windhover::sil
