#include "sil/plant/mismatch.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windhover::sil {

control::VehicleParams<double> apply_mismatch(const control::VehicleParams<double>& nominal, const MismatchSpec& spec) {
  MismatchSpec copy = spec;
  for_each_mismatch_field(copy, [](const char* key, double value, double /*min*/, double /*max*/) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(std::string("MismatchSpec: factor '") + key + "' must be finite and > 0");
    }
  });
  control::VehicleParams<double> truth = nominal;
  truth.mass_kg *= spec.mass;
  truth.inertia_x_kg_m2 *= spec.inertia_x;
  truth.inertia_y_kg_m2 *= spec.inertia_y;
  truth.inertia_z_kg_m2 *= spec.inertia_z;
  truth.thrust_coeff_N_s2 *= spec.thrust_coeff;
  truth.torque_coeff_Nm_s2 *= spec.torque_coeff;
  truth.rotor_inertia_kg_m2 *= spec.motor_time_constant;  // tau is proportional to Jr
  return truth;
}

}  // namespace windhover::sil
