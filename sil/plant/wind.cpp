#include "sil/plant/wind.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace windhover::sil {
namespace {

constexpr double kMinAdvectionSpeed_m_s = 1.0;
const double kSqrt3 = std::sqrt(3.0);

// I_n = integral_0^h tau^n e^{-b tau} d tau, n = 0..2, without cancellation for small b*h.
double exp_moment(int n, double b, double h) {
  const double bh = b * h;
  if (bh < 1.0) {
    // Series of e^{-b tau}: sum_j (-b)^j h^{n+j+1} / (j! (n+j+1)); terms fall like bh^j/j!.
    double term = std::pow(h, n + 1);  // (-b)^j h^{n+j+1} / j!
    double sum = 0.0;
    for (int j = 0; j < 30; ++j) {
      sum += term / static_cast<double>(n + j + 1);
      term *= -bh / static_cast<double>(j + 1);
    }
    return sum;
  }
  // Closed form n!/b^{n+1} (1 - e^{-bh} sum_{k<=n} (bh)^k/k!).
  double partial = 0.0;
  double power = 1.0;
  double factorial = 1.0;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) {
      power *= bh;
      factorial *= static_cast<double>(k);
    }
    partial += power / factorial;
  }
  return factorial / std::pow(b, n + 1) * (1.0 - std::exp(-bh) * partial);
}

// R = Rz(psi) Ry(theta) Rx(phi), body to world (Z-Y-X Euler angles).
Eigen::Matrix3d body_to_world(const Eigen::Vector3d& euler_rad) {
  return (Eigen::AngleAxisd(euler_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(euler_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(euler_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double advection_speed(const WindParams& p) {
  if (p.advection_speed_m_s > 0.0) {
    return p.advection_speed_m_s;
  }
  return std::max(p.steady_m_s.norm(), kMinAdvectionSpeed_m_s);
}

Eigen::Matrix3d turbulence_axes(const Eigen::Vector3d& steady_m_s) {
  Eigen::Vector3d u_axis(steady_m_s.x(), steady_m_s.y(), 0.0);
  if (u_axis.norm() < 1e-9) {
    u_axis = Eigen::Vector3d::UnitX();
  }
  u_axis.normalize();
  Eigen::Matrix3d axes;
  axes.col(0) = u_axis;
  axes.col(1) = Eigen::Vector3d::UnitZ().cross(u_axis);  // horizontal, to the left of u
  axes.col(2) = Eigen::Vector3d::UnitZ();
  return axes;
}

WindParams checked(WindParams p) {
  const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  if (!finite(p.steady_m_s) || !finite(p.center_of_pressure_body_m) || !std::isfinite(p.advection_speed_m_s) ||
      !std::isfinite(p.turbulence.altitude_m) || !(p.turbulence.wind_speed_at_20ft_m_s >= 0.0)) {
    throw std::invalid_argument("WindParams: non-finite or negative value");
  }
  for (DiscreteGust& g : p.gusts) {
    if (!(g.length_m > 0.0) || !(g.hold_length_m >= 0.0) || !std::isfinite(g.amplitude_m_s) ||
        !std::isfinite(g.start_time_s) || !finite(g.direction) || g.direction.norm() < 1e-12) {
      throw std::invalid_argument(
          "DiscreteGust: length_m must be > 0, hold_length_m >= 0, direction non-zero, values finite");
    }
    g.direction.normalize();
  }
  return p;
}

}  // namespace

double gust_speed_m_s(const DiscreteGust& gust, double distance_m) {
  const double d = gust.length_m;
  const double vm = gust.amplitude_m_s;
  if (distance_m <= 0.0) {
    return 0.0;
  }
  if (distance_m < d) {
    return 0.5 * vm * (1.0 - std::cos(std::numbers::pi * distance_m / d));  // MIL-F-8785C 3.7.4
  }
  const double past_peak_m = distance_m - d;
  if (!gust.returns_to_zero || past_peak_m <= gust.hold_length_m) {
    return vm;
  }
  const double falling_m = past_peak_m - gust.hold_length_m;
  if (falling_m < d) {
    return 0.5 * vm * (1.0 + std::cos(std::numbers::pi * falling_m / d));  // mirror image of the rise
  }
  return 0.0;
}

DrydenScales dryden_low_altitude(const TurbulenceParams& params) {
  const double h_ft = std::clamp(params.altitude_m / kFoot_m, 10.0, 1000.0);  // model's validity range
  const double base = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.length_w_m = h_ft * kFoot_m;                        // L_w = h
  s.length_u_m = h_ft / std::pow(base, 1.2) * kFoot_m;  // L_u = h/(0.177+0.000823h)^1.2
  s.length_v_m = s.length_u_m;                          // L_v = L_u
  s.sigma_w_m_s = 0.1 * params.wind_speed_at_20ft_m_s;  // sigma_w = 0.1 W20
  s.sigma_u_m_s = s.sigma_w_m_s / std::pow(base, 0.4);  // sigma_u/sigma_w = 1/(...)^0.4
  s.sigma_v_m_s = s.sigma_u_m_s;
  return s;
}

DrydenTurbulence::DrydenTurbulence(const DrydenScales& scales, double speed_m_s, std::uint64_t seed)
    : scales_(scales), seed_(seed), rng_(seed, 0x7475726275ULL) {
  if (!(speed_m_s > 0.0) || !(scales.length_u_m > 0.0) || !(scales.length_v_m > 0.0) || !(scales.length_w_m > 0.0)) {
    throw std::invalid_argument("DrydenTurbulence: speed and scale lengths must be positive");
  }
  u_.a = speed_m_s / scales.length_u_m;
  u_.sigma = scales.sigma_u_m_s;
  v_.a = speed_m_s / scales.length_v_m;
  v_.gain = scales.sigma_v_m_s / std::sqrt(v_.a);
  w_.a = speed_m_s / scales.length_w_m;
  w_.gain = scales.sigma_w_m_s / std::sqrt(w_.a);
  reset();
}

void DrydenTurbulence::reset() {
  rng_.reseed(seed_, 0x7475726275ULL);
  start_first(u_);
  start_second(v_);
  start_second(w_);
}

void DrydenTurbulence::start_first(FirstOrder& f) { f.x = f.sigma * rng_.normal(); }

void DrydenTurbulence::start_second(SecondOrder& f) {
  // Stationary covariance of the companion form with unit-intensity noise, solving
  // A P + P A^T + B B^T = 0: P = diag(1/(2 a0 a1), 1/(2 a1)) with a0 = a^2, a1 = 2a.
  const double a = f.a;
  f.x.x() = std::sqrt(1.0 / (4.0 * a * a * a)) * rng_.normal();
  f.x.y() = std::sqrt(1.0 / (4.0 * a)) * rng_.normal();
}

double DrydenTurbulence::step_first(FirstOrder& f, double dt_s) {
  if (dt_s != f.dt_cached) {
    f.phi = std::exp(-f.a * dt_s);                                       // exact Gauss-Markov transition
    f.noise_gain = f.sigma * std::sqrt(-std::expm1(-2.0 * f.a * dt_s));  // sigma sqrt(1 - phi^2)
    f.dt_cached = dt_s;
  }
  const double y = f.x;
  f.x = f.phi * f.x + f.noise_gain * rng_.normal();
  return y;
}

double DrydenTurbulence::step_second(SecondOrder& f, double dt_s) {
  const double a = f.a;
  if (dt_s != f.dt_cached) {
    const double h = dt_s;
    const double e = std::exp(-a * h);
    // e^{A h} for the double pole at -a.
    f.phi << e * (1.0 + a * h), e * h, -e * a * a * h, e * (1.0 - a * h);
    // Exact discrete noise covariance Q = int_0^h e^{A tau} B B^T e^{A^T tau} d tau with
    // e^{A tau} B = e^{-a tau} (tau, 1 - a tau).
    const double i0 = exp_moment(0, 2.0 * a, h);
    const double i1 = exp_moment(1, 2.0 * a, h);
    const double i2 = exp_moment(2, 2.0 * a, h);
    const double q11 = i2;
    const double q12 = i1 - a * i2;
    const double q22 = i0 - 2.0 * a * i1 + a * a * i2;
    const double l11 = std::sqrt(q11);
    const double l21 = q12 / l11;
    const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
    f.noise_chol << l11, 0.0, l21, l22;
    f.dt_cached = dt_s;
  }
  const double y = f.gain * (a * a * f.x.x() + kSqrt3 * a * f.x.y());  // numerator a^2 + sqrt(3) a s
  const double n1 = rng_.normal();
  const double n2 = rng_.normal();
  f.x = f.phi * f.x + f.noise_chol * Eigen::Vector2d(n1, n2);
  return y;
}

Eigen::Vector3d DrydenTurbulence::sample_and_advance(double dt_s) {
  const double u = step_first(u_, dt_s);
  const double v = step_second(v_, dt_s);
  const double w = step_second(w_, dt_s);
  return {u, v, w};
}

WindDisturbance::WindDisturbance(const WindParams& params, const control::VehicleParams<double>& truth,
                                 std::uint64_t seed)
    : params_(checked(params)),
      drag_N_s2_m2_(truth.drag_x_N_s2_m2, truth.drag_y_N_s2_m2, truth.drag_z_N_s2_m2),
      speed_m_s_(advection_speed(params_)),
      turbulence_to_world_(turbulence_axes(params_.steady_m_s)),
      turbulence_enabled_(params_.turbulence.wind_speed_at_20ft_m_s > 0.0),
      turbulence_(dryden_low_altitude(params_.turbulence), speed_m_s_, seed) {}

void WindDisturbance::reset() { turbulence_.reset(); }

Eigen::Vector3d WindDisturbance::deterministic_wind_m_s(double t_s) const {
  Eigen::Vector3d w = params_.steady_m_s;
  for (const DiscreteGust& g : params_.gusts) {
    w += gust_speed_m_s(g, speed_m_s_ * (t_s - g.start_time_s)) * g.direction;  // frozen gust field
  }
  return w;
}

DisturbanceSample WindDisturbance::sample(const PlantState& state, double dt_s) {
  DisturbanceSample out;
  out.wind_m_s = deterministic_wind_m_s(state.time_s);
  if (turbulence_enabled_) {
    out.wind_m_s += turbulence_to_world_ * turbulence_.sample_and_advance(dt_s);
  }
  if (!params_.center_of_pressure_body_m.isZero()) {
    const Eigen::Vector3d v_air = state.velocity_m_s - out.wind_m_s;
    const Eigen::Vector3d drag_world = -drag_N_s2_m2_.cwiseProduct(v_air.cwiseAbs()).cwiseProduct(v_air);
    const Eigen::Vector3d drag_body = body_to_world(state.attitude_rad).transpose() * drag_world;
    const Eigen::Vector3d torque = params_.center_of_pressure_body_m.cross(drag_body);  // r_cp x F
    out.forces.roll_Nm = torque.x();
    out.forces.pitch_Nm = torque.y();
    out.forces.yaw_Nm = torque.z();
  }
  return out;
}

}  // namespace windhover::sil
