// The whole control step: observer -> adaptive sliding-mode channels -> attitude references ->
// mixer -> ESC map, in the order of docs/equations.md section 5:
//   1. disturbance observers (eq. 22-23), fed with the input applied over the last period;
//   2. altitude (eq. 24-31) gives U4;
//   3. horizontal (eq. 32-34) gives Ux, Uy using U4;
//   4. attitude references phi_d, theta_d from (Ux, Uy, psi), tilt-limited and command-filtered;
//   5. attitude laws (eq. 10-21) give U1..U3;
//   6. compensation U_i = U_si - F_hat_i (eq. 18), mixer (inverse of eq. 2), ESC commands.
// Pure: no IO, no clock, no allocation. dt is fixed by the rate given to configure().
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/command_filter.hpp"
#include "firmware/control/config_check.hpp"
#include "firmware/control/controller_config.hpp"
#include "firmware/control/disturbance_observer.hpp"
#include "firmware/control/esc_map.hpp"
#include "firmware/control/mixer.hpp"
#include "firmware/control/sliding_mode_channel.hpp"
#include "firmware/control/types.hpp"
#include "firmware/control/vehicle_params.hpp"

namespace windhover::control {

struct CascadeOutput {
  Wrench demand{};                                  // U after compensation, before the mixer
  MixerOutput mixer{};                              // rotor speeds, achieved wrench, saturation per axis
  std::array<float, kRotorCount> throttle{};        // normalized [0, 1]
  std::array<std::int16_t, kRotorCount> esc_raw{};  // DroneCAN RawCommand units 0..8191
};

struct CascadeStatus {
  std::array<ChannelStatus, kAxisCount> channel{};       // roll, pitch, yaw, z, x, y
  std::array<float, kAxisCount> disturbance_estimate{};  // F_hat1..6 (N*m, N*m, N*m, N, N, N)
  Vec3f attitude_ref_rad{Vec3f::Zero()};                 // phi_d, theta_d, psi_d (filtered)
  Vec3f attitude_ref_rate_rad_s{Vec3f::Zero()};
  Vec3f euler_rate_rad_s{Vec3f::Zero()};  // measured, from body rates
  float ux{0.0F};                         // demanded B5, B6 after the tilt limit
  float uy{0.0F};
  bool tilt_limited{false};
  Wrench applied_last_period{};  // the input the observers were fed with this step
};

class Cascade {
 public:
  // Validates and stores the nominal model and the gains; rate_hz fixes dt = 1/rate_hz.
  // Returns the first problem found (nothing is configured then).
  [[nodiscard]] ConfigIssue configure(const VehicleParams<float>& nominal, const ControllerConfig& config,
                                      float rate_hz);

  // Integrals, adaptive estimates, observers and filters back to their initial values (on arming).
  void reset();

  // The next step's sample does not follow the last one by exactly one period (a gap): the
  // observers keep their estimates but skip one difference (disturbance_observer.hpp).
  void skip_observer_sample();

  // One control step at the configured rate.
  const CascadeOutput& step(const VehicleState& state, const Setpoint& setpoint);

  [[nodiscard]] const CascadeStatus& status() const { return status_; }
  [[nodiscard]] const CascadeOutput& output() const { return output_; }
  [[nodiscard]] const ControllerConfig& config() const { return config_; }
  [[nodiscard]] const VehicleParams<float>& nominal() const { return nominal_; }
  [[nodiscard]] const Mixer& mixer() const { return mixer_; }
  [[nodiscard]] const EscMap& esc_map() const { return esc_map_; }
  [[nodiscard]] float dt_s() const { return dt_s_; }

 private:
  // Forces of the nominal model other than the control (docs/equations.md section 1), at a state.
  struct KnownForces {
    std::array<float, kAxisCount> n{};  // N_roll, N_pitch, N_yaw, drag_z - m*g, drag_x, drag_y
    float b4{1.0F};
    float b5{0.0F};
    float b6{0.0F};
  };
  [[nodiscard]] KnownForces known_forces(const Vec3f& attitude_rad, const Vec3f& euler_rate_rad_s,
                                         const Vec3f& velocity_m_s, float net_rotor_speed) const;
  [[nodiscard]] Wrench applied_wrench_last_period(const VehicleState& state);

  VehicleParams<float> nominal_{};
  ControllerConfig config_{};
  float dt_s_{1.0e-3F};
  std::array<float, kAxisCount> inertia_{};  // Jx, Jy, Jz, m, m, m
  std::array<SlidingModeChannel, kAxisCount> channel_{};
  std::array<DisturbanceObserver, kAxisCount> observer_{};
  CommandFilter roll_filter_{};
  CommandFilter pitch_filter_{};
  Mixer mixer_{};
  EscMap esc_map_{};

  // Memory of the previous step.
  KnownForces previous_forces_{};
  Wrench previous_measured_{};
  bool has_previous_measured_{false};
  AxisSaturation previous_saturation_{};
  bool previous_tilt_limited_{false};

  CascadeOutput output_{};
  CascadeStatus status_{};
};

}  // namespace windhover::control
