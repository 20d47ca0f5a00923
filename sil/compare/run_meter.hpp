// The metrics sil::Summary does not have, accumulated through RunConfig::on_step over the same
// window [settle_s, end]:
//   energy_aero_J      integral of sum_i Co*Omega_i^3: the power the rotors deliver to the air
//                      (drag torque Co*Omega^2 times Omega), truth Co and truth rotor speeds; on the
//                      nominal plant the speeds are those that would produce the applied wrench.
//   energy_electric_J  integral of sum_i max(0, u_i*i_i) from the plant's motor model (plant.hpp):
//                      u_i = throttle_i*V_batt, i_i = (u_i - k_e*Omega_i)/R; an ESC does not give
//                      braking energy back, hence max(0, .). It includes the copper loss i^2*R and the
//                      power that accelerates the rotors, so chattering costs energy here. NaN on the
//                      nominal plant (no motors).
//   disturbance_max_abs  max |F_i| of the true generalized disturbance (eq. 6).
// Rectangle rule: the sample at t_k stands for [t_k, t_k + dt].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "firmware/control/esc_map.hpp"
#include "sil/plant/plant.hpp"
#include "sil/sim/closed_loop.hpp"

namespace windhover::sil {

class RunMeter {
 public:
  RunMeter(double settle_s, double dt_s) : settle_s_(settle_s), dt_s_(dt_s) {}

  void record(const StepSample& s) {
    if (s.t_s < settle_s_) {
      return;
    }
    const control::VehicleParams<double>& p = s.plant.params();
    const PlantState& x = s.plant.state();
    double aero_W = 0.0;
    double electric_W = 0.0;
    for (std::size_t i = 0; i < kRotors; ++i) {
      const double omega = x.rotor_speed_rad_s[i];
      aero_W += p.torque_coeff_Nm_s2 * omega * omega * omega;
      const double u_V =
          static_cast<double>(control::EscMap::throttle_from_raw(s.command.esc_raw[i])) * p.battery_voltage_V;
      const double current_A = (u_V - p.motor_ke_V_s_rad * omega) / p.motor_resistance_ohm;
      electric_W += std::max(0.0, u_V * current_A);
    }
    energy_aero_J_ += aero_W * dt_s_;
    energy_electric_J_ += electric_W * dt_s_;
    nominal_plant_ = s.plant.fidelity() == Fidelity::kNominal;
    for (std::size_t i = 0; i < disturbance_max_abs_.size(); ++i) {
      disturbance_max_abs_[i] = std::max(disturbance_max_abs_[i], std::fabs(s.disturbance_true[i]));
    }
  }

  [[nodiscard]] double energy_aero_J() const { return energy_aero_J_; }
  [[nodiscard]] double energy_electric_J() const {
    return nominal_plant_ ? std::numeric_limits<double>::quiet_NaN() : energy_electric_J_;
  }
  [[nodiscard]] const std::array<double, 6>& disturbance_max_abs() const { return disturbance_max_abs_; }

 private:
  double settle_s_;
  double dt_s_;
  double energy_aero_J_{0.0};
  double energy_electric_J_{0.0};
  bool nominal_plant_{false};
  std::array<double, 6> disturbance_max_abs_{};
};

}  // namespace windhover::sil
