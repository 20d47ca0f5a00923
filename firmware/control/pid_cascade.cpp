#include "firmware/control/pid_cascade.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/control/vehicle_params_check.hpp"

namespace windhover::control {
namespace {

constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;
// PX4 RateControl: the integration gain fades with the rate error, (1 - (e/400 deg/s)^2).
constexpr float kIntegralFadeRate_rad_s = 6.98131700797732F;  // 400 deg/s

// exp(-2 pi f dt): pole of a first-order low-pass with cut-off f, discretized exactly.
float low_pass_pole(float cutoff_hz, float dt_s) { return std::exp(-kTwoPi * cutoff_hz * dt_s); }

// Shortest rotation taking unit vector `from` onto unit vector `to` (both in the same frame).
Eigen::Quaternionf rotation_between(const Vec3f& from, const Vec3f& to) {
  const float w = 1.0F + from.dot(to);
  if (w < 1.0e-6F) {
    // Opposite vectors: half a turn about any axis perpendicular to `from`.
    Vec3f axis = from.cross(Vec3f::UnitX());
    if (axis.squaredNorm() < 1.0e-6F) {
      axis = from.cross(Vec3f::UnitY());
    }
    axis.normalize();
    return {0.0F, axis(0), axis(1), axis(2)};
  }
  const Vec3f v = from.cross(to);
  Eigen::Quaternionf q(w, v(0), v(1), v(2));  // (1 + cos a, sin a * n) = 2 cos(a/2) * (cos(a/2), sin(a/2) n)
  q.normalize();
  return q;
}

// q or -q, whichever has w >= 0 (the same rotation, the shorter way round).
Eigen::Quaternionf canonical(const Eigen::Quaternionf& q) {
  return q.w() < 0.0F ? Eigen::Quaternionf(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

}  // namespace

ConfigIssue validate(const PidConfig& config) {
  ConfigIssue issue = check_fields(config, [](auto& c, auto&& f) { for_each_pid_field(c, f); });
  if (!issue.ok()) {
    return issue;
  }
  if (!(config.thrust_min_ratio < config.thrust_max_ratio)) {
    return ConfigIssue::make("thrust.min_ratio", static_cast<double>(config.thrust_min_ratio), 0.001,
                             static_cast<double>(config.thrust_max_ratio), "must be below thrust.max_ratio");
  }
  return ConfigIssue{};
}

Eigen::Quaternionf quaternion_from_euler(const Vec3f& attitude_rad) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(attitude_rad(2), Vec3f::UnitZ()) *
                            Eigen::AngleAxisf(attitude_rad(1), Vec3f::UnitY()) *
                            Eigen::AngleAxisf(attitude_rad(0), Vec3f::UnitX()));
}

Vec3f euler_from_quaternion(const Eigen::Quaternionf& q) {
  const Eigen::Matrix3f r = q.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0F, 1.0F)), std::atan2(r(1, 0), r(0, 0))};
}

Vec3f limit_tilt(const Vec3f& body_z, float tilt_max_rad, bool* limited) {
  *limited = false;
  const float tilt = std::acos(std::clamp(body_z(2), -1.0F, 1.0F));
  const Vec3f horizontal(body_z(0), body_z(1), 0.0F);
  const float horizontal_norm = horizontal.norm();
  if (tilt <= tilt_max_rad || horizontal_norm < 1.0e-6F) {
    return body_z;
  }
  *limited = true;
  // Rotate within the plane of world z and body_z, to the tilt limit (PX4 ControlMath::limitTilt).
  return std::cos(tilt_max_rad) * Vec3f::UnitZ() + std::sin(tilt_max_rad) * horizontal / horizontal_norm;
}

Eigen::Quaternionf attitude_from_body_z(const Vec3f& body_z, float yaw_rad) {
  // The heading's left axis y_C = (-sin psi, cos psi, 0); body x = y_C x body z, body y = z x x.
  // body_z has a positive z component (tilt limit < 90 deg), so y_C x body_z never vanishes.
  const Vec3f y_c(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0F);
  const Vec3f body_x = y_c.cross(body_z).normalized();
  const Vec3f body_y = body_z.cross(body_x);
  Eigen::Matrix3f r;
  r.col(0) = body_x;
  r.col(1) = body_y;
  r.col(2) = body_z;
  return Eigen::Quaternionf(r).normalized();
}

ConfigIssue PidCascade::configure(const VehicleParams<float>& nominal, const PidConfig& config, float rate_hz) {
  const ConfigIssue issue = validate_controller_setup(nominal, config, rate_hz);
  if (!issue.ok()) {
    return issue;
  }
  nominal_ = nominal;
  config_ = config;
  dt_s_ = 1.0F / rate_hz;
  inertia_kg_m2_ = Vec3f(nominal.inertia_x_kg_m2, nominal.inertia_y_kg_m2, nominal.inertia_z_kg_m2);
  const float thrust_full_N =
      4.0F * nominal.thrust_coeff_N_s2 * nominal.rotor_speed_max_rad_s * nominal.rotor_speed_max_rad_s;
  thrust_max_N_ = config.thrust_max_ratio * thrust_full_N;
  thrust_min_N_ = config.thrust_min_ratio * thrust_full_N;
  velocity_d_pole_ = low_pass_pole(config.velocity_d_cutoff_hz, dt_s_);
  rate_d_pole_ = low_pass_pole(config.rate_d_cutoff_hz, dt_s_);
  // PX4 AttitudeControl::setProportionalGain: the yaw weight scales the yaw error down, the yaw gain
  // is divided by it so that small yaw errors still see MC_YAW_P.
  yaw_gain_scale_ = config.yaw_weight > 1.0e-4F ? 1.0F / config.yaw_weight : 1.0F;
  mixer_.configure(nominal, config.mixer_priority, config.ideal_actuators);
  esc_map_.configure(nominal);
  reset();
  return ConfigIssue{};
}

void PidCascade::reset() {
  velocity_integral_.setZero();
  rate_integral_.setZero();
  velocity_previous_.setZero();
  velocity_derivative_.setZero();
  rate_previous_.setZero();
  rate_derivative_.setZero();
  has_previous_ = false;
  output_ = CascadeOutput{};
  status_ = PidStatus{};
}

// Steps 1-3: position P, velocity PID and the thrust vector with its limits. Returns the limited
// thrust vector (world, N).
Vec3f PidCascade::velocity_control(const VehicleState& state, const Setpoint& sp) {
  const PidConfig& c = config_;
  const float g = nominal_.gravity_m_s2;
  const float m = nominal_.mass_kg;
  const Vec3f& pos = state.position_m;
  const Vec3f& vel = state.velocity_m_s;

  // 1. Position P with velocity feed-forward, then the velocity limits.
  Vec3f vel_sp(sp.x.vel + c.position_p_xy * (sp.x.pos - pos(0)), sp.y.vel + c.position_p_xy * (sp.y.pos - pos(1)),
               sp.z.vel + c.position_p_z * (sp.z.pos - pos(2)));
  const float vel_xy = std::hypot(vel_sp(0), vel_sp(1));
  if (vel_xy > c.velocity_max_xy_m_s) {
    vel_sp.head<2>() *= c.velocity_max_xy_m_s / vel_xy;
  }
  vel_sp(2) = std::clamp(vel_sp(2), -c.velocity_max_down_m_s, c.velocity_max_up_m_s);

  // 2. Velocity PID, D on the low-passed derivative of the measured velocity.
  if (has_previous_) {
    const Vec3f raw = (vel - velocity_previous_) / dt_s_;
    velocity_derivative_ = velocity_d_pole_ * velocity_derivative_ + (1.0F - velocity_d_pole_) * raw;
  }
  velocity_previous_ = vel;
  const Vec3f kp(c.velocity_p_xy, c.velocity_p_xy, c.velocity_p_z);
  const Vec3f ki(c.velocity_i_xy, c.velocity_i_xy, c.velocity_i_z);
  const Vec3f kd(c.velocity_d_xy, c.velocity_d_xy, c.velocity_d_z);
  Vec3f vel_error = vel_sp - vel;
  const Vec3f acc_sp = Vec3f(sp.x.acc, sp.y.acc, sp.z.acc) + kp.cwiseProduct(vel_error) + velocity_integral_ -
                       kd.cwiseProduct(velocity_derivative_);

  // 3. Thrust direction from the horizontal demand against g (PX4 assumes g vertically for the
  //    attitude), the tilt limit, then the collective from the vertical demand, tilt-compensated.
  bool tilt_limited = false;
  const Vec3f body_z = limit_tilt(Vec3f(acc_sp(0), acc_sp(1), g).normalized(), c.tilt_max_rad, &tilt_limited);
  const float thrust_z_demand_N = m * (acc_sp(2) + g);
  const float collective_N = std::max(thrust_z_demand_N / body_z(2), thrust_min_N_);
  Vec3f thrust = body_z * collective_N;
  bool limited = collective_N != thrust_z_demand_N / body_z(2);

  // Vertical anti-windup (PX4 PositionControl): no integration towards a thrust limit, including
  // the limit the mixer met last step (achieved thrust short of, or above, the demand).
  const MixerOutput& last = output_.mixer;
  const bool mixer_short = last.saturation.thrust && last.achieved.thrust_N < output_.demand.thrust_N;
  const bool mixer_over = last.saturation.thrust && last.achieved.thrust_N > output_.demand.thrust_N;
  const bool z_at_min = thrust(2) <= thrust_min_N_ || mixer_over;
  const bool z_at_max = thrust_z_demand_N >= thrust_max_N_ || mixer_short;
  status_.velocity_z_integral_held = (z_at_min && vel_error(2) <= 0.0F) || (z_at_max && vel_error(2) >= 0.0F);
  if (status_.velocity_z_integral_held) {
    vel_error(2) = 0.0F;
  }

  // Vertical priority: the vertical thrust leaves room for min(|T_xy|, margin) of horizontal
  // thrust, the horizontal thrust gets what remains of T_max.
  const float thrust_max_sq = thrust_max_N_ * thrust_max_N_;
  const float thrust_xy_N = thrust.head<2>().norm();
  const float reserved_xy_N = std::min(thrust_xy_N, c.thrust_xy_margin_ratio * thrust_max_N_);
  const float thrust_z_max_N = std::sqrt(thrust_max_sq - reserved_xy_N * reserved_xy_N);
  if (thrust(2) > thrust_z_max_N) {
    thrust(2) = thrust_z_max_N;
    limited = true;
  }
  const float thrust_xy_max_N = std::sqrt(std::max(0.0F, thrust_max_sq - thrust(2) * thrust(2)));
  if (thrust_xy_N > thrust_xy_max_N) {
    thrust.head<2>() *= thrust_xy_max_N / thrust_xy_N;
    limited = true;
  }

  // Horizontal tracking anti-windup (Rundqwist 1990, as PX4): feed back what the limits removed.
  const Eigen::Vector2f acc_xy = acc_sp.head<2>();
  const Eigen::Vector2f acc_produced_xy = thrust.head<2>() / m;
  const Eigen::Vector2f acc_limited_xy =
      acc_xy.squaredNorm() > acc_produced_xy.squaredNorm() ? acc_produced_xy : acc_xy;
  vel_error.head<2>() -= (2.0F / c.velocity_p_xy) * (acc_xy - acc_limited_xy);

  velocity_integral_ += ki.cwiseProduct(vel_error) * dt_s_;
  velocity_integral_(2) = std::clamp(velocity_integral_(2), -g, g);

  status_.velocity_setpoint_m_s = vel_sp;
  status_.acceleration_setpoint_m_s2 = acc_sp;
  status_.velocity_integral_m_s2 = velocity_integral_;
  status_.tilt_limited = tilt_limited;
  status_.thrust_limited = limited;
  return thrust;
}

// Step 4: quaternion attitude P with the yaw part deprioritized (PX4 AttitudeControl::update).
Vec3f PidCascade::attitude_control(const Eigen::Quaternionf& q, const Eigen::Quaternionf& q_sp,
                                   float yaw_rate_ref_rad_s) const {
  const PidConfig& c = config_;
  // Reduced attitude: the rotation that tilts the current body z onto the desired one, keeping yaw.
  const Vec3f e_z = q * Vec3f::UnitZ();
  const Vec3f e_z_sp = q_sp * Vec3f::UnitZ();
  Eigen::Quaternionf q_red = rotation_between(e_z, e_z_sp);
  if (std::fabs(q_red.x()) > 1.0F - 1.0e-5F || std::fabs(q_red.y()) > 1.0F - 1.0e-5F) {
    q_red = q_sp;  // upside down: full attitude control (a corner case; the tilt limit avoids it)
  } else {
    q_red = q_red * q;  // world-frame tilt correction applied to the current attitude
  }
  // q_sp = q_red * q_yaw: keep the fraction yaw_weight of the remaining yaw rotation.
  Eigen::Quaternionf q_yaw = canonical(q_red.conjugate() * q_sp);
  const float yaw_w = std::clamp(q_yaw.w(), -1.0F, 1.0F);
  const float yaw_z = std::clamp(q_yaw.z(), -1.0F, 1.0F);
  const Eigen::Quaternionf q_mixed = q_red * Eigen::Quaternionf(std::cos(c.yaw_weight * std::acos(yaw_w)), 0.0F, 0.0F,
                                                                std::sin(c.yaw_weight * std::asin(yaw_z)));
  // Error rotation from q to the mixed setpoint; 2*vec(q_e) is the rotation vector for small errors.
  const Eigen::Quaternionf q_e = canonical(q.conjugate() * q_mixed);
  const Vec3f error = 2.0F * q_e.vec();
  Vec3f rate_sp(c.attitude_p_roll * error(0), c.attitude_p_pitch * error(1),
                c.attitude_p_yaw * yaw_gain_scale_ * error(2));
  // Yaw-rate feed-forward about world z, expressed in the body frame.
  rate_sp += (q.conjugate() * Vec3f::UnitZ()) * yaw_rate_ref_rad_s;
  rate_sp(0) = std::clamp(rate_sp(0), -c.rate_max_roll_pitch_rad_s, c.rate_max_roll_pitch_rad_s);
  rate_sp(1) = std::clamp(rate_sp(1), -c.rate_max_roll_pitch_rad_s, c.rate_max_roll_pitch_rad_s);
  rate_sp(2) = std::clamp(rate_sp(2), -c.rate_max_yaw_rad_s, c.rate_max_yaw_rad_s);
  return rate_sp;
}

// Step 5: body-rate PID (PX4 RateControl::update and updateIntegral). Returns alpha (rad/s^2).
Vec3f PidCascade::rate_control(const VehicleState& state, const Vec3f& rate_sp_rad_s) {
  const Vec3f& rate = state.body_rate_rad_s;
  if (has_previous_) {
    const Vec3f raw = (rate - rate_previous_) / dt_s_;
    rate_derivative_ = rate_d_pole_ * rate_derivative_ + (1.0F - rate_d_pole_) * raw;
  }
  rate_previous_ = rate;

  const Vec3f error = rate_sp_rad_s - rate;
  Vec3f alpha = Vec3f::Zero();
  // Saturation the mixer reported last step, with its direction (the allocator's feedback in PX4).
  const Wrench& demand = output_.demand;
  const Wrench& achieved = output_.mixer.achieved;
  const AxisSaturation& sat = output_.mixer.saturation;
  const std::array<bool, 3> saturated{sat.roll, sat.pitch, sat.yaw};
  const std::array<float, 3> short_by{demand.roll_Nm - achieved.roll_Nm, demand.pitch_Nm - achieved.pitch_Nm,
                                      demand.yaw_Nm - achieved.yaw_Nm};
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RateAxisGains& g = config_.rate[k];
    alpha(i) = g.p * error(i) + rate_integral_(i) - g.d * rate_derivative_(i) + g.ff * rate_sp_rad_s(i);

    float e = error(i);
    const bool positive = saturated[k] && short_by[k] > 0.0F;  // could not give more
    const bool negative = saturated[k] && short_by[k] < 0.0F;  // could not give less
    if (positive) {
      e = std::min(e, 0.0F);
    }
    if (negative) {
      e = std::max(e, 0.0F);
    }
    status_.rate_integral_held[k] = e != error(i);
    const float fade = e / kIntegralFadeRate_rad_s;
    const float gain_factor = std::max(0.0F, 1.0F - fade * fade);
    rate_integral_(i) =
        std::clamp(rate_integral_(i) + gain_factor * g.i * e * dt_s_, -g.integral_limit, g.integral_limit);
  }
  status_.rate_integral_rad_s2 = rate_integral_;
  return alpha;
}

const CascadeOutput& PidCascade::step(const VehicleState& state, const Setpoint& sp) {
  const Vec3f thrust_N = velocity_control(state, sp);
  const float collective_N = thrust_N.norm();  // >= T_min > 0
  const Vec3f body_z_sp = thrust_N / collective_N;

  const Eigen::Quaternionf q = quaternion_from_euler(state.attitude_rad);
  const Eigen::Quaternionf q_sp = attitude_from_body_z(body_z_sp, sp.yaw.pos);
  const Vec3f rate_sp = attitude_control(q, q_sp, sp.yaw.vel);
  const Vec3f alpha = rate_control(state, rate_sp);
  has_previous_ = true;

  // 6. Torques from the nominal inertias, thrust along body z.
  const Vec3f torque_Nm = inertia_kg_m2_.cwiseProduct(alpha);
  output_.demand = Wrench{torque_Nm(0), torque_Nm(1), torque_Nm(2), collective_N};
  output_.mixer = mixer_.mix(output_.demand);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRotorCount); ++i) {
    output_.throttle[i] = esc_map_.throttle_for_speed(output_.mixer.rotor_speed_rad_s[i]);
    output_.esc_raw[i] = EscMap::raw_from_throttle(output_.throttle[i]);
  }

  status_.thrust_setpoint_N = thrust_N;
  status_.attitude_setpoint = q_sp;
  status_.attitude_setpoint_rad = euler_from_quaternion(q_sp);
  status_.rate_setpoint_rad_s = rate_sp;
  status_.angular_accel_setpoint_rad_s2 = alpha;
  return output_;
}

}  // namespace windhover::control
