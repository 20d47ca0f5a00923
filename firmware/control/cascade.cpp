#include "firmware/control/cascade.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/control/attitude_reference.hpp"
#include "firmware/control/euler_kinematics.hpp"
#include "firmware/control/vehicle_params_check.hpp"

namespace windhover::control {

ConfigIssue Cascade::configure(const VehicleParams<float>& nominal, const ControllerConfig& config, float rate_hz) {
  const ConfigIssue issue = validate_controller_setup(nominal, config, rate_hz);
  if (!issue.ok()) {
    return issue;
  }
  nominal_ = nominal;
  config_ = config;
  dt_s_ = 1.0F / rate_hz;
  inertia_ = {nominal.inertia_x_kg_m2, nominal.inertia_y_kg_m2, nominal.inertia_z_kg_m2,
              nominal.mass_kg,         nominal.mass_kg,         nominal.mass_kg};
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    channel_[i].configure(config.channel[i], inertia_[i], dt_s_);
    observer_[i].configure(config.observer.gain_b[i], inertia_[i], dt_s_);
  }
  roll_filter_.configure(config.attitude_filter_bandwidth_rad_s, dt_s_);
  pitch_filter_.configure(config.attitude_filter_bandwidth_rad_s, dt_s_);
  mixer_.configure(nominal, config.mixer_priority, config.ideal_actuators);
  esc_map_.configure(nominal);
  reset();
  return ConfigIssue{};
}

void Cascade::reset() {
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    channel_[i].reset();
    observer_[i].reset();
  }
  roll_filter_.invalidate();
  pitch_filter_.invalidate();
  previous_forces_ = KnownForces{};
  previous_measured_ = Wrench{};
  has_previous_measured_ = false;
  previous_saturation_ = AxisSaturation{};
  previous_tilt_limited_ = false;
  output_ = CascadeOutput{};
  status_ = CascadeStatus{};
}

void Cascade::skip_observer_sample() {
  for (DisturbanceObserver& o : observer_) {
    o.restart_difference();
  }
  has_previous_measured_ = false;
}

Cascade::KnownForces Cascade::known_forces(const Vec3f& attitude_rad, const Vec3f& euler_rate_rad_s,
                                           const Vec3f& velocity_m_s, float net_rotor_speed) const {
  const VehicleParams<float>& p = nominal_;
  const float a1 = p.inertia_y_kg_m2 - p.inertia_z_kg_m2;  // eq. 7
  const float a2 = p.inertia_z_kg_m2 - p.inertia_x_kg_m2;
  const float a3 = p.inertia_x_kg_m2 - p.inertia_y_kg_m2;
  const float gyro = p.rotor_inertia_kg_m2 * net_rotor_speed;  // the paper's l = Jr*Omega_r
  const float dphi = euler_rate_rad_s(0);
  const float dth = euler_rate_rad_s(1);
  const float dpsi = euler_rate_rad_s(2);
  const ThrustDirection dir = thrust_direction(attitude_rad(0), attitude_rad(1), attitude_rad(2));
  KnownForces f;
  f.n[kRoll] = a1 * dth * dpsi + gyro * dth;     // eq. 5, line 2
  f.n[kPitch] = a2 * dphi * dpsi - gyro * dphi;  // eq. 5, line 4
  f.n[kYaw] = a3 * dphi * dth;                   // eq. 5, line 6
  const float vz = velocity_m_s(2);
  const float vx = velocity_m_s(0);
  const float vy = velocity_m_s(1);
  f.n[kZ] = -p.drag_z_N_s2_m2 * std::fabs(vz) * vz - p.mass_kg * p.gravity_m_s2;  // eq. 5, line 8
  f.n[kX] = -p.drag_x_N_s2_m2 * std::fabs(vx) * vx;
  f.n[kY] = -p.drag_y_N_s2_m2 * std::fabs(vy) * vy;
  f.b4 = dir.b4;
  f.b5 = dir.b5;
  f.b6 = dir.b6;
  return f;
}

// The wrench that acted over the last period: from measured rotor speeds (the mean of the
// last two measurements) when ESC telemetry is valid, else what the mixer achieved last step
// (exact for ideal actuators, which hold it over the period).
Wrench Cascade::applied_wrench_last_period(const VehicleState& state) {
  if (config_.use_measured_rotor_speeds && state.rotor_speed_valid) {
    const Wrench now = mixer_.wrench_from_rotor_speeds(state.rotor_speed_rad_s);
    const Wrench before = has_previous_measured_ ? previous_measured_ : now;
    previous_measured_ = now;
    has_previous_measured_ = true;
    return Wrench::from_vector(0.5F * (now.as_vector() + before.as_vector()));
  }
  has_previous_measured_ = false;
  return output_.mixer.achieved;
}

const CascadeOutput& Cascade::step(const VehicleState& state, const Setpoint& sp) {
  const ControllerConfig& cfg = config_;
  const VehicleParams<float>& p = nominal_;
  const Vec3f& att = state.attitude_rad;
  const Vec3f euler_rate = euler_rates_from_body_rates(att, state.body_rate_rad_s);
  const Vec3f& pos = state.position_m;
  const Vec3f& vel = state.velocity_m_s;

  // 1. Observers: F_raw from the channel rates over the last period, with the applied input.
  const Wrench applied = applied_wrench_last_period(state);
  const KnownForces& prev = previous_forces_;
  const std::array<float, kAxisCount> known_last_period{
      prev.n[kRoll] + applied.roll_Nm,         prev.n[kPitch] + applied.pitch_Nm,
      prev.n[kYaw] + applied.yaw_Nm,           prev.n[kZ] + prev.b4 * applied.thrust_N,
      prev.n[kX] + prev.b5 * applied.thrust_N, prev.n[kY] + prev.b6 * applied.thrust_N,
  };
  const std::array<float, kAxisCount> rate{euler_rate(0), euler_rate(1), euler_rate(2), vel(2), vel(0), vel(1)};
  std::array<float, kAxisCount> f_hat{};
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const float estimate = observer_[i].update(rate[i], known_last_period[i]);
    status_.disturbance_estimate[i] = estimate;
    f_hat[i] = cfg.observer.enabled ? estimate : 0.0F;
  }

  const float net_rotor_speed =
      net_rotor_speed_rad_s(cfg.use_measured_rotor_speeds && state.rotor_speed_valid ? state.rotor_speed_rad_s
                                                                                     : output_.mixer.rotor_speed_rad_s);
  const KnownForces now = known_forces(att, euler_rate, vel, net_rotor_speed);

  // 2. Altitude, eq. 29 with the erratum of docs/equations.md 2: U4 = (w - F_hat4)/B4, q4 has +g.
  //    n[kZ] holds drag - m*g; gravity enters through theta_hat*q4 instead, so pass drag only.
  const float drag_z = now.n[kZ] + p.mass_kg * p.gravity_m_s2;
  const float w_z = channel_[kZ].update(pos(2) - sp.z.pos, vel(2) - sp.z.vel, sp.z.acc, drag_z, p.gravity_m_s2,
                                        previous_saturation_.thrust);
  const float b4_min = std::cos(std::max(cfg.tilt_max_rad, 1.2F));  // B4 floor: 1.2 rad of tilt
  const float thrust_N = (w_z - f_hat[kZ]) / std::max(now.b4, b4_min);

  // 3. Horizontal, eq. 33 with the erratum of docs/equations.md 5: Ux = (w - F_hat5)/U4.
  const float thrust_divisor = std::max(thrust_N, cfg.thrust_floor_ratio * p.mass_kg * p.gravity_m_s2);
  const float w_x =
      channel_[kX].update(pos(0) - sp.x.pos, vel(0) - sp.x.vel, sp.x.acc, now.n[kX], 0.0F, previous_tilt_limited_);
  const float w_y =
      channel_[kY].update(pos(1) - sp.y.pos, vel(1) - sp.y.vel, sp.y.acc, now.n[kY], 0.0F, previous_tilt_limited_);
  const float ux = (w_x - f_hat[kX]) / thrust_divisor;
  const float uy = (w_y - f_hat[kY]) / thrust_divisor;

  // 4. Attitude references from (Ux, Uy, psi), tilt-limited, then command-filtered.
  const TiltDemand tilt = attitude_from_horizontal(ux, uy, att(2), cfg.tilt_max_rad);
  const FilteredReference roll_ref = roll_filter_.update(tilt.roll_rad);
  const FilteredReference pitch_ref = pitch_filter_.update(tilt.pitch_rad);

  // 5. Attitude laws (eq. 15, 20) and 6. compensation U_i = U_si - F_hat_i (eq. 18).
  const float w_roll = channel_[kRoll].update(att(0) - roll_ref.pos, euler_rate(0) - roll_ref.vel, roll_ref.acc,
                                              now.n[kRoll], 0.0F, previous_saturation_.roll);
  const float w_pitch = channel_[kPitch].update(att(1) - pitch_ref.pos, euler_rate(1) - pitch_ref.vel, pitch_ref.acc,
                                                now.n[kPitch], 0.0F, previous_saturation_.pitch);
  const float w_yaw = channel_[kYaw].update(wrap_pi(att(2) - sp.yaw.pos), euler_rate(2) - sp.yaw.vel, sp.yaw.acc,
                                            now.n[kYaw], 0.0F, previous_saturation_.yaw);

  output_.demand = Wrench{w_roll - f_hat[kRoll], w_pitch - f_hat[kPitch], w_yaw - f_hat[kYaw], thrust_N};
  output_.mixer = mixer_.mix(output_.demand);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRotorCount); ++i) {
    output_.throttle[i] = esc_map_.throttle_for_speed(output_.mixer.rotor_speed_rad_s[i]);
    output_.esc_raw[i] = EscMap::raw_from_throttle(output_.throttle[i]);
  }

  // Memory for the next step and the status report.
  previous_forces_ = now;
  previous_saturation_ = output_.mixer.saturation;
  previous_tilt_limited_ = tilt.tilt_limited;
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    status_.channel[i] = channel_[i].status();
  }
  status_.attitude_ref_rad = Vec3f(roll_ref.pos, pitch_ref.pos, sp.yaw.pos);
  status_.attitude_ref_rate_rad_s = Vec3f(roll_ref.vel, pitch_ref.vel, sp.yaw.vel);
  status_.euler_rate_rad_s = euler_rate;
  status_.ux = tilt.ux;
  status_.uy = tilt.uy;
  status_.tilt_limited = tilt.tilt_limited;
  status_.applied_last_period = applied;
  return output_;
}

}  // namespace windhover::control
