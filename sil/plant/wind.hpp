// Wind: a world-frame air-velocity field = steady wind + discrete 1-cosine gusts + Dryden
// turbulence. It acts through the drag on the air-relative velocity, -k_i*|v_i - w_i|*(v_i - w_i)
// per world axis, in both plant fidelities, and optionally as a torque from a centre of pressure
// that is offset from the centre of mass.
//
// Sources:
//  - MIL-F-8785C, "Flying Qualities of Piloted Airplanes" (1980), 3.7.2 (continuous random
//    turbulence, Dryden form), 3.7.2.3 (low altitude, h < 1000 ft) and 3.7.4 (discrete gust); the same
//    models in MIL-HDBK-1797 (1997) 4.9 / appendix A, as implemented by the MathWorks Aerospace
//    Blockset "Dryden Wind Turbulence Model" and "Discrete Wind Gust Model" blocks (their docs list
//    the spectra and the forming filters below).
//  - Low altitude, h in ft (clamped to [10, 1000]): L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2;
//    sigma_w = 0.1*W20, sigma_u = sigma_v = sigma_w/(0.177 + 0.000823 h)^0.4, W20 the wind speed at
//    20 ft: light 15 kt, moderate 30 kt, severe 45 kt.
//  - Temporal spectra for a speed V through a frozen field (Taylor's hypothesis), T = L/V:
//      Phi_u(w) = sigma_u^2 (2 L_u/(pi V)) / (1 + (T_u w)^2)          <=> H_u(s) ~ 1/(1 + T_u s)
//      Phi_v(w) = sigma_v^2 (L_v/(pi V)) (1 + 3 (T_v w)^2)/(1 + (T_v w)^2)^2
//                                                                 <=> H_v(s) ~ (1 + sqrt(3) T_v s)/(1 + T_v s)^2
//    and alike for w. Here each forming filter driven by white noise is discretized EXACTLY
//    (u: a first-order Gauss-Markov recursion; v, w: the state transition e^{A dt} and the exact
//    noise covariance of the two-state filter), and started from its stationary distribution, so
//    the samples have exactly the Dryden variance and autocorrelation at any step size.
//  - Axes: u along the horizontal steady-wind direction (world x if there is none), v horizontal
//    to its left, w vertical (world z). For a hovering multirotor V is not the flight speed: the
//    field is carried past the vehicle by the mean wind, so V = advection_speed_m_s, by default
//    max(|steady wind|, 1 m/s).
//  - Discrete gust (MIL-F-8785C 3.7.4): v(x) = V_m/2 (1 - cos(pi x/d_m)) for 0 <= x <= d_m, V_m beyond
//    (ramp and hold). With returns_to_zero it holds for hold_length_m and falls back with the mirror
//    image, a full 1-cosine pulse of length 2 d_m + hold. x = V*(t - start_time_s).
#pragma once

#include "firmware/control/vehicle_params.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/random.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace windhover::sil {

inline constexpr double kKnot_m_s = 0.514444;  // 1 kt in m/s
inline constexpr double kFoot_m = 0.3048;      // 1 ft in m
// W20 of MIL-F-8785C 3.7.2.3 for the named intensities.
inline constexpr double kW20Light_m_s = 15.0 * kKnot_m_s;
inline constexpr double kW20Moderate_m_s = 30.0 * kKnot_m_s;
inline constexpr double kW20Severe_m_s = 45.0 * kKnot_m_s;

struct DiscreteGust {
  double start_time_s{0.0};
  double length_m{10.0};                                // d_m: distance over which it builds up to the amplitude
  double amplitude_m_s{0.0};                            // V_m
  Eigen::Vector3d direction{Eigen::Vector3d::UnitX()};  // world frame; normalized internally
  double hold_length_m{0.0};                            // plateau at the peak (returns_to_zero only)
  bool returns_to_zero{true};                           // false: the MIL-F-8785C ramp-and-hold shape
};

// Gust speed (m/s, along its direction) after the gust front has travelled distance_m past the vehicle.
[[nodiscard]] double gust_speed_m_s(const DiscreteGust& gust, double distance_m);

struct TurbulenceParams {
  double wind_speed_at_20ft_m_s{0.0};  // W20; 0 turns turbulence off
  double altitude_m{10.0};             // sets the scale lengths (low-altitude model)
};

struct DrydenScales {
  double sigma_u_m_s{0.0}, sigma_v_m_s{0.0}, sigma_w_m_s{0.0};
  double length_u_m{0.0}, length_v_m{0.0}, length_w_m{0.0};
};

// MIL-F-8785C 3.7.2.3 low-altitude intensities and scale lengths.
[[nodiscard]] DrydenScales dryden_low_altitude(const TurbulenceParams& params);

// Three independent forming filters (u, v, w), exactly discretized; one shared seeded RNG.
class DrydenTurbulence {
 public:
  DrydenTurbulence(const DrydenScales& scales, double speed_m_s, std::uint64_t seed);

  void reset();
  // The turbulence (u, v, w) at the current time, then the state advances by dt_s.
  [[nodiscard]] Eigen::Vector3d sample_and_advance(double dt_s);
  [[nodiscard]] const DrydenScales& scales() const { return scales_; }

 private:
  // First order (u): x' = -a x + noise, variance sigma^2, a = V/L.
  struct FirstOrder {
    double a{0.0}, sigma{0.0};
    double x{0.0};
    double phi{0.0}, noise_gain{0.0}, dt_cached{-1.0};
  };
  // Second order (v, w): x1' = x2, x2' = -a^2 x1 - 2a x2 + n (unit-intensity white n);
  // output gain * (a^2 x1 + sqrt(3) a x2), gain = sigma/sqrt(a) so that its variance is sigma^2.
  struct SecondOrder {
    double a{0.0}, gain{0.0};
    Eigen::Vector2d x{Eigen::Vector2d::Zero()};
    Eigen::Matrix2d phi{Eigen::Matrix2d::Identity()};
    Eigen::Matrix2d noise_chol{Eigen::Matrix2d::Zero()};
    double dt_cached{-1.0};
  };
  void start_first(FirstOrder& f);
  void start_second(SecondOrder& f);
  double step_first(FirstOrder& f, double dt_s);
  double step_second(SecondOrder& f, double dt_s);

  DrydenScales scales_;
  std::uint64_t seed_;
  Rng rng_;
  FirstOrder u_;
  SecondOrder v_, w_;
};

struct WindParams {
  Eigen::Vector3d steady_m_s{Eigen::Vector3d::Zero()};  // world frame
  std::vector<DiscreteGust> gusts;
  TurbulenceParams turbulence;
  double advection_speed_m_s{0.0};  // V of the frozen field; <= 0: max(|steady_m_s|, 1 m/s)
  // Torque option: the drag acts at this body-frame point, so the body feels r_cp x F_drag (N m).
  // A multirotor's centre of pressure sits a few cm above or below its centre of mass; with
  // 0.03 m and a 2 N gust load that is 0.06 N m, 8 rad/s^2 on a 7.5e-3 kg m^2 roll inertia: enough to
  // matter for attitude control in gusts. Zero (the default) turns it off.
  Eigen::Vector3d center_of_pressure_body_m{Eigen::Vector3d::Zero()};
};

class WindDisturbance final : public DisturbanceModel {
 public:
  // `truth` supplies the drag coefficients for the torque option. Throws std::invalid_argument
  // on a non-positive gust length, a zero gust direction or non-finite values.
  WindDisturbance(const WindParams& params, const control::VehicleParams<double>& truth, std::uint64_t seed);

  void reset() override;
  DisturbanceSample sample(const PlantState& state, double dt_s) override;

  // Air velocity (world) at time t without the turbulence (steady + gusts); for tests and plots.
  [[nodiscard]] Eigen::Vector3d deterministic_wind_m_s(double t_s) const;
  [[nodiscard]] double advection_speed_m_s() const { return speed_m_s_; }
  [[nodiscard]] bool has_turbulence() const { return turbulence_enabled_; }
  [[nodiscard]] const DrydenTurbulence& turbulence() const { return turbulence_; }

 private:
  WindParams params_;
  Eigen::Vector3d drag_N_s2_m2_;
  double speed_m_s_;
  Eigen::Matrix3d turbulence_to_world_;  // columns: u, v, w axes in world
  bool turbulence_enabled_;
  DrydenTurbulence turbulence_;
};

}  // namespace windhover::sil
