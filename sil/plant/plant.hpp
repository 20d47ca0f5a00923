// The simulated quadrotor (double precision, host only; never linked into firmware).
//
// One Plant::step(input, dt) covers one control period: the input and the disturbance are held
// (zero-order hold) while `substeps` classical RK4 steps of dt/substeps integrate the model.
// step() does not allocate and makes one virtual call (the disturbance) per step.
//
// Fidelity kNominal: exactly the controller's model, docs/equations.md section 1 (paper eq. 5, 7):
//   Jx*ddphi   = a1*dtheta*dpsi + l_g*dtheta + U1 + F1      a1 = Jy - Jz
//   Jy*ddtheta = a2*dphi*dpsi   - l_g*dphi   + U2 + F2      a2 = Jz - Jx
//   Jz*ddpsi   = a3*dphi*dtheta              + U3 + F3      a3 = Jx - Jy
//   m*ddz = -kz*|dz - wz|*(dz - wz) - m*g + B4*U4 + F4      B4 = cos(phi)cos(theta)
//   m*ddx = -kx*|dx - wx|*(dx - wx)       + B5*U4 + F5      B5 = cphi*stheta*cpsi + sphi*spsi
//   m*ddy = -ky*|dy - wy|*(dy - wy)       + B6*U4 + F6      B6 = cphi*stheta*spsi - sphi*cpsi
// with U = input.wrench applied directly (no saturation) and w the wind (zero without one).
// Gyroscopic coupling l_g = Jr*Omega_r with Omega_r = W1 - W2 + W3 - W4 of the rotor speeds that
// would produce U (rotor_speeds_for_wrench(), the mixer's inversion without its clamp). Decision:
// this is what a controller computes from its own mixer's speeds, so with matching parameters the
// nominal plant has no hidden gyroscopic disturbance; a controller that takes l_g = 0 sees
// Jr*Omega_r*dtheta (and -..*dphi) as part of F1 (F2), which its observer then estimates.
// Body rates are output through the inverse kinematics p = dphi - stheta*dpsi,
// q = cphi*dtheta + sphi*ctheta*dpsi, r = -sphi*dtheta + cphi*ctheta*dpsi.
//
// Fidelity kFull: the truth plant.
//   Kinematics (eq. 1, first three lines; singular at theta = +-90 deg):
//     dphi = p + (q sphi + r cphi) ttheta,  dtheta = q cphi - r sphi,  dpsi = (q sphi + r cphi)/ctheta
//   Rigid body with spinning rotors. Rotors 1, 3 make positive yaw reaction torque, so they spin
//   clockwise seen from above and their angular momentum is along -z; 2, 4 along +z. The rotors'
//   total angular momentum is h_r = -Jr*Omega_r*e_z. Euler's equation for body plus rotors,
//     J*dw + d(h_r)/dt + w x (J*w + h_r) = tau_ext,
//   gives -w x h_r = Jr*Omega_r*(w x e_z) = Jr*Omega_r*(q, -p, 0), i.e. eq. 1:
//     Jx*dp = (Jy - Jz)*q*r + Jr*Omega_r*q + tau_x
//     Jy*dq = (Jz - Jx)*p*r - Jr*Omega_r*p + tau_y
//     Jz*dr = (Jx - Jy)*p*q + tau_z + Jr*dOmega_r
//   Physics check: with q > 0 the body turns h_r (pointing down) so that dh_r/dt = w x h_r =
//   -q*Jr*Omega_r*e_x; conservation of the total then requires Jx*dp = +q*Jr*Omega_r. The last
//   term, Jr*dOmega_r = -d(h_r)_z/dt, is the reaction of the motors accelerating their rotors; eq. 1
//   leaves it out, here it is kept (it conserves total angular momentum exactly, see the tests) and
//   a controller sees it inside F3.
//   tau_ext = (U1, U2, U3) of the rotor speeds (eq. 2 / X geometry, rotor_model.hpp) + F1..F3.
//   Rotors: Jr*dW_i = k_e*(u_i - k_e*W_i)/R - Co*W_i^2, u_i = clamp(throttle_i, 0, 1)*V_batt, W_i kept
//   in [0, rotor_speed_max_rad_s].
//   Translation (world): m*dv = R(phi, theta, psi)*(0, 0, U4) - m*g*e_z - k o |v - w| o (v - w)
//   + (F5, F6, F4), with R*e_z = (B5, B6, B4).
#pragma once

#include "firmware/control/vehicle_params.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant_types.hpp"

#include <Eigen/Core>
#include <array>

namespace windhover::sil {

class Plant {
 public:
  // `disturbance` may be null (no disturbance); it is not owned and must outlive the plant. It is
  // not const because stateful models (turbulence) advance with every step.
  // Throws std::invalid_argument for substeps < 1 or parameters the chosen fidelity cannot use.
  Plant(const control::VehicleParams<double>& truth, Fidelity fidelity, int substeps = 1,
        DisturbanceModel* disturbance = nullptr);

  // Sets the state and resets the disturbance model (a reset run repeats exactly). Read from
  // `initial`: time, attitude, position, velocity, and euler_rate_rad_s (kNominal) or
  // body_rate_rad_s and rotor_speed_rad_s (kFull); the other rate is recomputed from it.
  void reset(const PlantState& initial);

  // Advances by dt_s (> 0) with `input` and the disturbance held over the step.
  void step(const ActuatorInput& input, double dt_s);

  [[nodiscard]] const PlantState& state() const { return state_; }

  // A flat ground at height ground_z_m (windhover-plant --ground-at-start, docs/pilot.md): a
  // vehicle at or below it is put on it, standing level and still, unless it is climbing away.
  // Rotor speeds and yaw are kept; the disturbance model is not touched. True while in contact.
  bool rest_on_ground(double ground_z_m);

  // d(dphi, dtheta, dpsi)/dt and dv/dt (world) at the current state with the last input and the
  // last disturbance sample: what the true generalized disturbance is computed from
  // (nominal_model_residual()).
  [[nodiscard]] Eigen::Vector3d euler_accel_rad_s2() const;
  [[nodiscard]] Eigen::Vector3d linear_accel_m_s2() const;

  // The wrench U actually produced: kNominal the input; kFull eq. 2 / X geometry of the current
  // rotor speeds.
  [[nodiscard]] std::array<double, kRotors> applied_wrench() const;

  // F1..F6 injected during the last step (see disturbance.hpp for how each fidelity applies them),
  // and the wind the drag used.
  [[nodiscard]] GeneralizedForces injected_disturbance() const { return held_.forces; }
  [[nodiscard]] const Eigen::Vector3d& wind_m_s() const { return held_.wind_m_s; }

  [[nodiscard]] const control::VehicleParams<double>& params() const { return p_; }
  [[nodiscard]] Fidelity fidelity() const { return fidelity_; }
  [[nodiscard]] int substeps() const { return substeps_; }
  [[nodiscard]] const Eigen::Matrix4d& allocation() const { return allocation_; }

 private:
  using NominalVec = Eigen::Matrix<double, 12, 1>;  // euler(3), euler rate(3), position(3), velocity(3)
  using FullVec = Eigen::Matrix<double, 16, 1>;     // euler(3), body rate(3), position(3), velocity(3), W(4)

  [[nodiscard]] NominalVec nominal_derivative(const NominalVec& x) const;
  [[nodiscard]] FullVec full_derivative(const FullVec& x) const;
  void sync_state();

  control::VehicleParams<double> p_;
  Fidelity fidelity_;
  int substeps_;
  DisturbanceModel* disturbance_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d allocation_inverse_;

  // Constants of the model.
  double inv_jx_, inv_jy_, inv_jz_, inv_m_;
  double a1_, a2_, a3_;
  Eigen::Vector3d drag_N_s2_m2_;

  // Held over a step (zero-order hold).
  DisturbanceSample held_;
  std::array<double, kRotors> wrench_{};               // kNominal input
  double gyro_coupling_Nms_{0.0};                      // kNominal l_g = Jr*Omega_r
  std::array<double, kRotors> nominal_rotor_speed_{};  // kNominal speeds behind l_g
  std::array<double, kRotors> voltage_V_{};            // kFull motor voltages

  NominalVec xn_{NominalVec::Zero()};
  FullVec xf_{FullVec::Zero()};
  PlantState state_;
};

// F of eq. 5 that makes the nominal model (with `nominal` parameters, U = wrench and gyroscopic
// coupling l_g = gyro_coupling_Nms) reproduce the given accelerations: the true generalized
// disturbance of eq. 6 as a controller with that model sees it, F = (everything it misses).
//   F1 = Jx*ddphi - a1*dtheta*dpsi - l_g*dtheta - U1, ..., F4 = m*ddz + kz*|dz|*dz + m*g - B4*U4, ...
// (drag on the ground-relative velocity, as the controller models it: wind shows up in F4..F6).
[[nodiscard]] GeneralizedForces nominal_model_residual(
    const control::VehicleParams<double>& nominal, const PlantState& state, const Eigen::Vector3d& euler_accel_rad_s2,
    const Eigen::Vector3d& linear_accel_m_s2, const std::array<double, kRotors>& wrench, double gyro_coupling_Nms);

// At rest at `position_m` with yaw `yaw_rad`, rotors at hover_rotor_speed_rad_s().
[[nodiscard]] PlantState hover_state(const control::VehicleParams<double>& p,
                                     const Eigen::Vector3d& position_m = Eigen::Vector3d::Zero(), double yaw_rad = 0.0);

// The input that holds hover_state(): wrench (0, 0, 0, m*g) and, per rotor,
// throttle_for_rotor_speed(hover_rotor_speed_rad_s()).
[[nodiscard]] ActuatorInput hover_input(const control::VehicleParams<double>& p);

}  // namespace windhover::sil
