#include "sil/plant/plant.hpp"

#include "sil/plant/rotor_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace windhover::sil {
namespace {

void require(bool ok, const char* what) {
  if (!ok) {
    throw std::invalid_argument(std::string("Plant: ") + what);
  }
}

// Classical fourth-order Runge-Kutta step of x' = f(x).
template <typename Vec, typename Derivative>
void rk4(Vec& x, double h, const Derivative& f) {
  const Vec k1 = f(x);
  const Vec k2 = f((x + 0.5 * h * k1).eval());
  const Vec k3 = f((x + 0.5 * h * k2).eval());
  const Vec k4 = f((x + h * k3).eval());
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Quadratic drag per world axis on the air-relative velocity: -k o |v - w| o (v - w).
Eigen::Vector3d drag_N(const Eigen::Vector3d& k, const Eigen::Vector3d& v, const Eigen::Vector3d& wind) {
  const Eigen::Vector3d v_air = v - wind;
  return -k.cwiseProduct(v_air.cwiseAbs()).cwiseProduct(v_air);
}

// Euler rates from body rates (eq. 1, first three lines).
Eigen::Vector3d euler_rates(const Eigen::Vector3d& euler, const Eigen::Vector3d& pqr) {
  const double sphi = std::sin(euler.x());
  const double cphi = std::cos(euler.x());
  const double ctheta = std::cos(euler.y());
  const double ttheta = std::tan(euler.y());
  const double a = pqr.y() * sphi + pqr.z() * cphi;
  return {pqr.x() + a * ttheta, pqr.y() * cphi - pqr.z() * sphi, a / ctheta};
}

// Body rates from Euler rates (the inverse of the kinematics above).
Eigen::Vector3d body_rates(const Eigen::Vector3d& euler, const Eigen::Vector3d& de) {
  const double sphi = std::sin(euler.x());
  const double cphi = std::cos(euler.x());
  const double stheta = std::sin(euler.y());
  const double ctheta = std::cos(euler.y());
  return {de.x() - stheta * de.z(), cphi * de.y() + sphi * ctheta * de.z(), -sphi * de.y() + cphi * ctheta * de.z()};
}

}  // namespace

Plant::Plant(const control::VehicleParams<double>& truth, Fidelity fidelity, int substeps,
             DisturbanceModel* disturbance)
    : p_(truth),
      fidelity_(fidelity),
      substeps_(substeps),
      disturbance_(disturbance),
      allocation_(allocation_matrix(truth)),
      allocation_inverse_(Eigen::Matrix4d::Zero()),
      inv_jx_(1.0 / truth.inertia_x_kg_m2),
      inv_jy_(1.0 / truth.inertia_y_kg_m2),
      inv_jz_(1.0 / truth.inertia_z_kg_m2),
      inv_m_(1.0 / truth.mass_kg),
      a1_(truth.inertia_y_kg_m2 - truth.inertia_z_kg_m2),  // eq. 7
      a2_(truth.inertia_z_kg_m2 - truth.inertia_x_kg_m2),
      a3_(truth.inertia_x_kg_m2 - truth.inertia_y_kg_m2),
      drag_N_s2_m2_(truth.drag_x_N_s2_m2, truth.drag_y_N_s2_m2, truth.drag_z_N_s2_m2) {
  require(substeps >= 1, "substeps must be >= 1");
  require(truth.mass_kg > 0.0, "mass_kg must be > 0");
  require(truth.inertia_x_kg_m2 > 0.0 && truth.inertia_y_kg_m2 > 0.0 && truth.inertia_z_kg_m2 > 0.0,
          "inertias must be > 0");
  require(truth.rotor_inertia_kg_m2 >= 0.0, "rotor_inertia_kg_m2 must be >= 0");
  require(drag_N_s2_m2_.minCoeff() >= 0.0, "drag coefficients must be >= 0");
  if (fidelity == Fidelity::kNominal) {
    require(truth.arm_length_m > 0.0 && truth.thrust_coeff_N_s2 > 0.0 && truth.torque_coeff_Nm_s2 > 0.0,
            "kNominal needs arm_length_m, thrust_coeff_N_s2, torque_coeff_Nm_s2 > 0 (mixer inversion)");
    allocation_inverse_ = allocation_.inverse();
  } else {
    require(truth.rotor_inertia_kg_m2 > 0.0 && truth.motor_ke_V_s_rad > 0.0 && truth.motor_resistance_ohm > 0.0 &&
                truth.battery_voltage_V > 0.0 && truth.rotor_speed_max_rad_s > 0.0,
            "kFull needs rotor inertia, motor constants, battery voltage and max rotor speed > 0");
    require(truth.thrust_coeff_N_s2 >= 0.0 && truth.torque_coeff_Nm_s2 >= 0.0, "rotor coefficients must be >= 0");
  }
  reset(PlantState{});
}

void Plant::reset(const PlantState& initial) {
  state_ = initial;
  held_ = DisturbanceSample{};
  wrench_ = {};
  gyro_coupling_Nms_ = 0.0;
  nominal_rotor_speed_ = initial.rotor_speed_rad_s;
  voltage_V_ = {};
  xn_.segment<3>(0) = initial.attitude_rad;
  xn_.segment<3>(3) = initial.euler_rate_rad_s;
  xn_.segment<3>(6) = initial.position_m;
  xn_.segment<3>(9) = initial.velocity_m_s;
  xf_.segment<3>(0) = initial.attitude_rad;
  xf_.segment<3>(3) = initial.body_rate_rad_s;
  xf_.segment<3>(6) = initial.position_m;
  xf_.segment<3>(9) = initial.velocity_m_s;
  for (int i = 0; i < kRotors; ++i) {
    xf_(12 + i) = std::clamp(initial.rotor_speed_rad_s[static_cast<std::size_t>(i)], 0.0, p_.rotor_speed_max_rad_s);
  }
  if (disturbance_ != nullptr) {
    disturbance_->reset();
  }
  sync_state();
}

void Plant::step(const ActuatorInput& input, double dt_s) {
  if (!(dt_s > 0.0)) {
    throw std::invalid_argument("Plant::step: dt_s must be > 0");
  }
  held_ = disturbance_ != nullptr ? disturbance_->sample(state_, dt_s) : DisturbanceSample{};
  const double h = dt_s / substeps_;
  if (fidelity_ == Fidelity::kNominal) {
    wrench_ = input.wrench;
    nominal_rotor_speed_ = rotor_speeds_for_wrench(allocation_inverse_, wrench_);
    gyro_coupling_Nms_ = p_.rotor_inertia_kg_m2 * gyro_speed_rad_s(nominal_rotor_speed_);  // l = Jr*Omega_r
    const auto f = [this](const NominalVec& x) { return nominal_derivative(x); };
    for (int k = 0; k < substeps_; ++k) {
      rk4(xn_, h, f);
    }
  } else {
    for (std::size_t i = 0; i < voltage_V_.size(); ++i) {
      const double throttle = input.throttle[i] >= 0.0 ? std::min(input.throttle[i], 1.0) : 0.0;  // NaN -> 0
      voltage_V_[i] = throttle * p_.battery_voltage_V;  // voltage-mode ESC: u = throttle*V_batt
    }
    const auto f = [this](const FullVec& x) { return full_derivative(x); };
    for (int k = 0; k < substeps_; ++k) {
      rk4(xf_, h, f);
      for (int i = 12; i < 16; ++i) {
        xf_(i) = std::clamp(xf_(i), 0.0, p_.rotor_speed_max_rad_s);  // rotor speed range
      }
    }
  }
  state_.time_s += dt_s;
  sync_state();
}

Plant::NominalVec Plant::nominal_derivative(const NominalVec& x) const {
  const double sphi = std::sin(x(0));
  const double cphi = std::cos(x(0));
  const double stheta = std::sin(x(1));
  const double ctheta = std::cos(x(1));
  const double spsi = std::sin(x(2));
  const double cpsi = std::cos(x(2));
  const double dphi = x(3);
  const double dtheta = x(4);
  const double dpsi = x(5);
  const double lg = gyro_coupling_Nms_;
  const GeneralizedForces& f = held_.forces;
  const double u4 = wrench_[3];
  NominalVec dx;
  dx.segment<3>(0) = x.segment<3>(3);
  dx(3) = (a1_ * dtheta * dpsi + lg * dtheta + wrench_[0] + f.roll_Nm) * inv_jx_;  // eq. 5, x2
  dx(4) = (a2_ * dphi * dpsi - lg * dphi + wrench_[1] + f.pitch_Nm) * inv_jy_;     // eq. 5, x4
  dx(5) = (a3_ * dphi * dtheta + wrench_[2] + f.yaw_Nm) * inv_jz_;                 // eq. 5, x6
  dx.segment<3>(6) = x.segment<3>(9);
  const double b4 = cphi * ctheta;                       // eq. 7
  const double b5 = cphi * stheta * cpsi + sphi * spsi;  // eq. 7
  const double b6 = cphi * stheta * spsi - sphi * cpsi;  // eq. 7
  const Eigen::Vector3d drag = drag_N(drag_N_s2_m2_, x.segment<3>(9), held_.wind_m_s);
  dx(9) = (drag.x() + b5 * u4 + f.x_N) * inv_m_;                     // eq. 5, x10
  dx(10) = (drag.y() + b6 * u4 + f.y_N) * inv_m_;                    // eq. 5, x12
  dx(11) = (drag.z() + b4 * u4 + f.z_N) * inv_m_ - p_.gravity_m_s2;  // eq. 5, x8
  return dx;
}

Plant::FullVec Plant::full_derivative(const FullVec& x) const {
  const double sphi = std::sin(x(0));
  const double cphi = std::cos(x(0));
  const double stheta = std::sin(x(1));
  const double ctheta = std::cos(x(1));
  const double spsi = std::sin(x(2));
  const double cpsi = std::cos(x(2));
  const double p = x(3);
  const double q = x(4);
  const double r = x(5);

  // Rotors: Jr*dW = k_e*(u - k_e*W)/R - Co*W^2 (vehicle_params.hpp), W in [0, W_max].
  const double wmax = p_.rotor_speed_max_rad_s;
  const double ke = p_.motor_ke_V_s_rad;
  const double inv_r = 1.0 / p_.motor_resistance_ohm;
  const double inv_jr = 1.0 / p_.rotor_inertia_kg_m2;
  Eigen::Vector4d w;
  Eigen::Vector4d w2;
  Eigen::Vector4d dw;
  for (int i = 0; i < kRotors; ++i) {
    w(i) = std::clamp(x(12 + i), 0.0, wmax);
    w2(i) = w(i) * w(i);
    const double motor_torque_Nm = ke * (voltage_V_[static_cast<std::size_t>(i)] - ke * w(i)) * inv_r;
    double d = (motor_torque_Nm - p_.torque_coeff_Nm_s2 * w2(i)) * inv_jr;
    if ((w(i) >= wmax && d > 0.0) || (w(i) <= 0.0 && d < 0.0)) {
      d = 0.0;  // held at the limit
    }
    dw(i) = d;
  }
  const Eigen::Vector4d u = allocation_ * w2;        // eq. 2 / X geometry
  const double omega_r = w(0) - w(1) + w(2) - w(3);  // Omega_r
  const double domega_r = dw(0) - dw(1) + dw(2) - dw(3);
  const double jr = p_.rotor_inertia_kg_m2;
  const GeneralizedForces& f = held_.forces;
  const double tau_x = u(0) + f.roll_Nm;
  const double tau_y = u(1) + f.pitch_Nm;
  const double tau_z = u(2) + f.yaw_Nm + jr * domega_r;  // + reaction of the rotors' spin-up

  FullVec dx;
  const double a = q * sphi + r * cphi;
  dx(0) = p + a * stheta / ctheta;  // eq. 1 kinematics
  dx(1) = q * cphi - r * sphi;
  dx(2) = a / ctheta;
  dx(3) = (a1_ * q * r + jr * omega_r * q + tau_x) * inv_jx_;  // eq. 1: dp
  dx(4) = (a2_ * p * r - jr * omega_r * p + tau_y) * inv_jy_;  // eq. 1: dq
  dx(5) = (a3_ * p * q + tau_z) * inv_jz_;                     // eq. 1: dr
  dx.segment<3>(6) = x.segment<3>(9);
  const Eigen::Vector3d thrust_axis(cphi * stheta * cpsi + sphi * spsi,  // R*e_z = (B5, B6, B4)
                                    cphi * stheta * spsi - sphi * cpsi, cphi * ctheta);
  const Eigen::Vector3d drag = drag_N(drag_N_s2_m2_, x.segment<3>(9), held_.wind_m_s);
  dx.segment<3>(9) = (u(3) * thrust_axis + drag + f.force_world_N()) * inv_m_;
  dx(11) -= p_.gravity_m_s2;
  dx.segment<4>(12) = dw;
  return dx;
}

bool Plant::rest_on_ground(double ground_z_m) {
  const Eigen::Index z = 8;  // position z in both state vectors
  auto contact = [&](auto& x) {
    if (x(z) > ground_z_m) {
      return false;
    }
    const bool climbing = x(11) > 0.0;
    x(z) = ground_z_m;
    if (!climbing) {
      x.template segment<3>(9).setZero();  // velocity
      x(0) = 0.0;                          // roll, pitch level on the ground
      x(1) = 0.0;
      x.template segment<3>(3).setZero();  // Euler rates (nominal) or body rates (full)
    }
    return true;
  };
  const bool on = fidelity_ == Fidelity::kNominal ? contact(xn_) : contact(xf_);
  sync_state();
  return on;
}

void Plant::sync_state() {
  if (fidelity_ == Fidelity::kNominal) {
    state_.attitude_rad = xn_.segment<3>(0);
    state_.euler_rate_rad_s = xn_.segment<3>(3);
    state_.body_rate_rad_s = body_rates(state_.attitude_rad, state_.euler_rate_rad_s);
    state_.position_m = xn_.segment<3>(6);
    state_.velocity_m_s = xn_.segment<3>(9);
    state_.rotor_speed_rad_s = nominal_rotor_speed_;
  } else {
    state_.attitude_rad = xf_.segment<3>(0);
    state_.body_rate_rad_s = xf_.segment<3>(3);
    state_.euler_rate_rad_s = euler_rates(state_.attitude_rad, state_.body_rate_rad_s);
    state_.position_m = xf_.segment<3>(6);
    state_.velocity_m_s = xf_.segment<3>(9);
    for (int i = 0; i < kRotors; ++i) {
      state_.rotor_speed_rad_s[static_cast<std::size_t>(i)] = xf_(12 + i);
    }
  }
}

Eigen::Vector3d Plant::euler_accel_rad_s2() const {
  if (fidelity_ == Fidelity::kNominal) {
    return nominal_derivative(xn_).segment<3>(3);
  }
  // d/dt of the kinematics: the Euler rates are W(phi, theta)*w, so dde = W*dw + dW/dt*w.
  const FullVec dx = full_derivative(xf_);
  const double sphi = std::sin(xf_(0));
  const double cphi = std::cos(xf_(0));
  const double stheta = std::sin(xf_(1));
  const double ctheta = std::cos(xf_(1));
  const double ttheta = stheta / ctheta;
  const double q = xf_(4);
  const double r = xf_(5);
  const double dp = dx(3);
  const double dq = dx(4);
  const double dr = dx(5);
  const double dphi = dx(0);
  const double dtheta = dx(1);
  const double a = q * sphi + r * cphi;  // appears in dphi and dpsi
  const double da_rates = dq * sphi + dr * cphi;
  const double da_angle = (q * cphi - r * sphi) * dphi;
  const double sec2 = 1.0 / (ctheta * ctheta);
  return {dp + (da_rates + da_angle) * ttheta + a * sec2 * dtheta, dq * cphi - dr * sphi - a * dphi,
          (da_rates + da_angle) / ctheta + a * stheta * sec2 * dtheta};
}

Eigen::Vector3d Plant::linear_accel_m_s2() const {
  if (fidelity_ == Fidelity::kNominal) {
    return nominal_derivative(xn_).segment<3>(9);
  }
  return full_derivative(xf_).segment<3>(9);
}

std::array<double, kRotors> Plant::applied_wrench() const {
  if (fidelity_ == Fidelity::kNominal) {
    return wrench_;
  }
  return wrench_from_rotor_speeds(allocation_, state_.rotor_speed_rad_s);
}

GeneralizedForces nominal_model_residual(const control::VehicleParams<double>& nominal, const PlantState& s,
                                         const Eigen::Vector3d& euler_accel_rad_s2,
                                         const Eigen::Vector3d& linear_accel_m_s2,
                                         const std::array<double, kRotors>& wrench, double gyro_coupling_Nms) {
  const double jx = nominal.inertia_x_kg_m2;
  const double jy = nominal.inertia_y_kg_m2;
  const double jz = nominal.inertia_z_kg_m2;
  const double m = nominal.mass_kg;
  const double phi = s.attitude_rad.x();
  const double theta = s.attitude_rad.y();
  const double psi = s.attitude_rad.z();
  const double dphi = s.euler_rate_rad_s.x();
  const double dtheta = s.euler_rate_rad_s.y();
  const double dpsi = s.euler_rate_rad_s.z();
  const double lg = gyro_coupling_Nms;
  const Eigen::Vector3d& v = s.velocity_m_s;
  const double b4 = std::cos(phi) * std::cos(theta);  // eq. 7
  const double b5 = std::cos(phi) * std::sin(theta) * std::cos(psi) + std::sin(phi) * std::sin(psi);
  const double b6 = std::cos(phi) * std::sin(theta) * std::sin(psi) - std::sin(phi) * std::cos(psi);
  GeneralizedForces f;
  f.roll_Nm = jx * euler_accel_rad_s2.x() - (jy - jz) * dtheta * dpsi - lg * dtheta - wrench[0];  // eq. 5
  f.pitch_Nm = jy * euler_accel_rad_s2.y() - (jz - jx) * dphi * dpsi + lg * dphi - wrench[1];
  f.yaw_Nm = jz * euler_accel_rad_s2.z() - (jx - jy) * dphi * dtheta - wrench[2];
  f.z_N = m * linear_accel_m_s2.z() + nominal.drag_z_N_s2_m2 * std::abs(v.z()) * v.z() + m * nominal.gravity_m_s2 -
          b4 * wrench[3];
  f.x_N = m * linear_accel_m_s2.x() + nominal.drag_x_N_s2_m2 * std::abs(v.x()) * v.x() - b5 * wrench[3];
  f.y_N = m * linear_accel_m_s2.y() + nominal.drag_y_N_s2_m2 * std::abs(v.y()) * v.y() - b6 * wrench[3];
  return f;
}

PlantState hover_state(const control::VehicleParams<double>& p, const Eigen::Vector3d& position_m, double yaw_rad) {
  PlantState s;
  s.attitude_rad = Eigen::Vector3d(0.0, 0.0, yaw_rad);
  s.position_m = position_m;
  s.rotor_speed_rad_s.fill(hover_rotor_speed_rad_s(p));
  return s;
}

ActuatorInput hover_input(const control::VehicleParams<double>& p) {
  ActuatorInput in;
  in.wrench = {0.0, 0.0, 0.0, p.mass_kg * p.gravity_m_s2};
  in.throttle.fill(throttle_for_rotor_speed(p, hover_rotor_speed_rad_s(p)));
  return in;
}

}  // namespace windhover::sil
