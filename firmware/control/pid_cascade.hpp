// A cascaded PID multicopter controller with the structure of PX4's multicopter stack, the
// baseline that windhover-compare flies against the paper's ASMC-DOB. Written from the published
// structure of PX4's PositionControl (mc_pos_control), AttitudeControl (mc_att_control) and
// RateControl (lib/rate_control); no PX4 code. Same shape as control::Cascade: configure / reset /
// step / status, float, no heap, no exceptions, and the same Mixer, EscMap and CascadeOutput.
//
// Frames are this project's (types.hpp): world z up, body z up. PX4 works in NED, so every z sign
// below is flipped with respect to PX4's code. One step, in order:
//   1. position P      v_sp = v_ref + Kp_pos o (p_ref - p); |v_sp_xy| <= v_max_xy,
//                      v_sp_z in [-v_max_down, v_max_up]
//   2. velocity PID    a_sp = a_ref + Kp_v o e_v + I_v - Kd_v o LPF(dv/dt)      (D on the measurement)
//   3. thrust          body_z = normalize(a_sp_x, a_sp_y, g), tilted at most tilt_max from world z;
//                      T = m*(a_sp_z + g) / (body_z . e_z)   (vertical demand, tilt compensation),
//                      T >= T_min; then vertical priority: the vertical thrust keeps a horizontal
//                      margin and the horizontal thrust gets what is left of T_max
//   4. attitude P      quaternion error q_e = q^-1 * q_sp with the yaw part scaled by yaw_weight
//                      (reduced attitude first), rate_sp = 2*sgn(q_e.w)*Kp_att o vec(q_e)
//                      + (world z in body)*yaw_rate_ref, clamped to the rate limits
//   5. body-rate PID   alpha = Kp_w o e_w + I_w - Kd_w o LPF(dw/dt) + Kff_w o w_sp (D on the
//                      measurement), in angular acceleration (rad/s^2)
//   6. wrench          U1..U3 = J o alpha (nominal inertias), U4 = |T|; mixer; ESC map
// Anti-windup, as PX4 does it:
//   - rate integrators: an axis the mixer saturated last step (achieved torque short of the demand
//     in one direction) does not integrate further in that direction; the integration gain fades as
//     (1 - (e/400 deg/s)^2) for large errors; each integrator is clamped to its limit;
//   - vertical velocity integrator: frozen while the vertical thrust demand is below T_min and the
//     error asks for less, or above T_max (or the mixer cut the thrust) and the error asks for more;
//     clamped to +-g;
//   - horizontal velocity integrators: tracking anti-windup (Rundqwist): while the produced
//     horizontal acceleration is smaller than the demand, the integrator input is
//     e_v - (2/Kp_v)*(a_demand - a_produced).
// Gains are in acceleration units, so that one set of position, velocity and attitude gains fits
// any airframe (as PX4's MPC_*_ACC and MC_*_P are); the rate gains are in rad/s^2 per rad/s and
// are scaled per airframe (sil/config/pid/*.json gives the rule).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "firmware/control/cascade.hpp"
#include "firmware/control/config_check.hpp"
#include "firmware/control/mixer.hpp"
#include "firmware/control/types.hpp"
#include "firmware/control/vehicle_params.hpp"

namespace windhover::control {

// One body axis of the rate loop, in angular-acceleration units.
struct RateAxisGains {
  float p{0.0F};               // 1/s: rad/s^2 per rad/s of rate error (PX4 MC_*RATE_P, scaled)
  float i{0.0F};               // 1/s^2: rad/s^2 per rad of integrated rate error (MC_*RATE_I)
  float d{0.0F};               // dimensionless: rad/s^2 per rad/s^2 of measured angular acceleration
  float ff{0.0F};              // 1/s: feed-forward of the rate setpoint (MC_*RATE_FF)
  float integral_limit{0.0F};  // rad/s^2: |I term| bound (MC_RR_INT_LIM and alike, scaled)
};

struct PidConfig {
  // 1. Position P (PX4 MPC_XY_P, MPC_Z_P), 1/s, and the velocity limits (MPC_XY_VEL_MAX,
  //    MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN), m/s.
  float position_p_xy{0.95F};
  float position_p_z{1.0F};
  float velocity_max_xy_m_s{12.0F};
  float velocity_max_up_m_s{3.0F};
  float velocity_max_down_m_s{1.5F};
  // 2. Velocity PID in acceleration units (MPC_XY_VEL_P_ACC, _I_ACC, _D_ACC and the Z ones):
  //    P in 1/s, I in 1/s^2, D dimensionless; the derivative of the measured velocity is low-passed
  //    at velocity_d_cutoff_hz (PX4 MPC_VELD_LP).
  float velocity_p_xy{1.8F};
  float velocity_i_xy{0.4F};
  float velocity_d_xy{0.2F};
  float velocity_p_z{4.0F};
  float velocity_i_z{2.0F};
  float velocity_d_z{0.0F};
  float velocity_d_cutoff_hz{5.0F};
  // 3. Thrust: tilt limit (MPC_TILTMAX_AIR, 45 deg), thrust range as fractions of the rotors' full
  //    thrust 4*Ct*Omega_max^2 (MPC_THR_MIN, MPC_THR_MAX) and the horizontal margin kept when the
  //    vertical demand is high (MPC_THR_XY_MARG).
  float tilt_max_rad{0.785F};
  float thrust_min_ratio{0.12F};
  float thrust_max_ratio{1.0F};
  float thrust_xy_margin_ratio{0.3F};
  // 4. Attitude P (MC_ROLL_P, MC_PITCH_P, MC_YAW_P), 1/s, the yaw weight (MC_YAW_WEIGHT) and the
  //    rate limits (MC_ROLLRATE_MAX = MC_PITCHRATE_MAX 220 deg/s, MC_YAWRATE_MAX 200 deg/s).
  float attitude_p_roll{6.5F};
  float attitude_p_pitch{6.5F};
  float attitude_p_yaw{2.8F};
  float yaw_weight{0.4F};
  float rate_max_roll_pitch_rad_s{3.84F};
  float rate_max_yaw_rad_s{3.49F};
  // 5. Body-rate PID per axis (roll, pitch, yaw); no useful default: it depends on the airframe.
  std::array<RateAxisGains, 3> rate{};
  float rate_d_cutoff_hz{30.0F};  // low-pass of the measured angular acceleration (IMU_DGYRO_CUTOFF)
  // 6. Mixer, as for the cascade.
  MixerPriority mixer_priority{MixerPriority::kAttitudeFirst};
  bool ideal_actuators{false};  // U applied directly, no rotor limits (the paper's nominal setting)
};

inline constexpr std::array<const char*, 3> kRateAxisNames{"roll", "pitch", "yaw"};

// Calls f(key, float& field, min, max), f(key, Enum& field, names) or f(key, bool& field) for every
// field, with dotted keys ("rate.roll.p"), as for_each_controller_field() does.
template <typename Config, typename F>
void for_each_pid_field(Config& c, F&& f) {
  f("position.p_xy", c.position_p_xy, 0.0, 100.0);
  f("position.p_z", c.position_p_z, 0.0, 100.0);
  f("position.velocity_max_xy_m_s", c.velocity_max_xy_m_s, 0.1, 100.0);
  f("position.velocity_max_up_m_s", c.velocity_max_up_m_s, 0.1, 100.0);
  f("position.velocity_max_down_m_s", c.velocity_max_down_m_s, 0.1, 100.0);
  f("velocity.p_xy", c.velocity_p_xy, 0.01, 100.0);
  f("velocity.i_xy", c.velocity_i_xy, 0.0, 100.0);
  f("velocity.d_xy", c.velocity_d_xy, 0.0, 10.0);
  f("velocity.p_z", c.velocity_p_z, 0.01, 100.0);
  f("velocity.i_z", c.velocity_i_z, 0.0, 100.0);
  f("velocity.d_z", c.velocity_d_z, 0.0, 10.0);
  f("velocity.d_cutoff_hz", c.velocity_d_cutoff_hz, 0.1, 1000.0);
  f("thrust.tilt_max_rad", c.tilt_max_rad, 0.05, 1.4);
  f("thrust.min_ratio", c.thrust_min_ratio, 0.001, 0.9);
  f("thrust.max_ratio", c.thrust_max_ratio, 0.1, 1.0);
  f("thrust.xy_margin_ratio", c.thrust_xy_margin_ratio, 0.0, 0.9);
  f("attitude.p_roll", c.attitude_p_roll, 0.0, 100.0);
  f("attitude.p_pitch", c.attitude_p_pitch, 0.0, 100.0);
  f("attitude.p_yaw", c.attitude_p_yaw, 0.0, 100.0);
  f("attitude.yaw_weight", c.yaw_weight, 0.0, 1.0);
  f("attitude.rate_max_roll_pitch_rad_s", c.rate_max_roll_pitch_rad_s, 0.1, 50.0);
  f("attitude.rate_max_yaw_rad_s", c.rate_max_yaw_rad_s, 0.1, 50.0);
  detail::KeyBuffer key;
  for (std::size_t i = 0; i < c.rate.size(); ++i) {
    detail::KeyBuffer prefix;
    const char* axis = prefix.join("rate", kRateAxisNames[i]);
    auto& g = c.rate[i];
    f(key.join(axis, "p"), g.p, 0.0, 1e4);
    f(key.join(axis, "i"), g.i, 0.0, 1e5);
    f(key.join(axis, "d"), g.d, 0.0, 10.0);
    f(key.join(axis, "ff"), g.ff, 0.0, 10.0);
    f(key.join(axis, "integral_limit"), g.integral_limit, 0.0, 1e4);
  }
  f("rate.d_cutoff_hz", c.rate_d_cutoff_hz, 0.1, 1000.0);
  f("mixer_priority", c.mixer_priority, kMixerPriorityNames);
  f("ideal_actuators", c.ideal_actuators);
}

// Range checks of every number, then the relations between fields.
[[nodiscard]] ConfigIssue validate(const PidConfig& config);

struct PidStatus {
  Vec3f velocity_setpoint_m_s{Vec3f::Zero()};       // world, after the limits
  Vec3f acceleration_setpoint_m_s2{Vec3f::Zero()};  // world, the velocity PID's demand
  Vec3f velocity_integral_m_s2{Vec3f::Zero()};
  Vec3f thrust_setpoint_N{Vec3f::Zero()};                                // world, after the tilt and thrust limits
  Eigen::Quaternionf attitude_setpoint{Eigen::Quaternionf::Identity()};  // body to world
  Vec3f attitude_setpoint_rad{Vec3f::Zero()};                            // the same as Z-Y-X Euler angles
  Vec3f rate_setpoint_rad_s{Vec3f::Zero()};                              // body
  Vec3f angular_accel_setpoint_rad_s2{Vec3f::Zero()};
  Vec3f rate_integral_rad_s2{Vec3f::Zero()};
  bool tilt_limited{false};                  // body_z was pulled back to tilt_max
  bool thrust_limited{false};                // the thrust vector was cut to [T_min, T_max]
  bool velocity_z_integral_held{false};      // vertical anti-windup acted this step
  std::array<bool, 3> rate_integral_held{};  // an axis' integration was blocked by mixer saturation
};

class PidCascade {
 public:
  // Validates and stores the nominal model and the gains; rate_hz fixes dt = 1/rate_hz.
  [[nodiscard]] ConfigIssue configure(const VehicleParams<float>& nominal, const PidConfig& config, float rate_hz);

  // Integrators, filters and the saturation memory back to zero (on arming).
  void reset();

  // One control step at the configured rate.
  const CascadeOutput& step(const VehicleState& state, const Setpoint& setpoint);

  [[nodiscard]] const PidStatus& status() const { return status_; }
  [[nodiscard]] const CascadeOutput& output() const { return output_; }
  [[nodiscard]] const PidConfig& config() const { return config_; }
  [[nodiscard]] const Mixer& mixer() const { return mixer_; }
  [[nodiscard]] float dt_s() const { return dt_s_; }
  [[nodiscard]] float thrust_max_N() const { return thrust_max_N_; }

 private:
  [[nodiscard]] Vec3f velocity_control(const VehicleState& state, const Setpoint& sp);
  [[nodiscard]] Vec3f attitude_control(const Eigen::Quaternionf& q, const Eigen::Quaternionf& q_sp,
                                       float yaw_rate_ref_rad_s) const;
  [[nodiscard]] Vec3f rate_control(const VehicleState& state, const Vec3f& rate_sp_rad_s);

  VehicleParams<float> nominal_{};
  PidConfig config_{};
  float dt_s_{1.0e-3F};
  Vec3f inertia_kg_m2_{Vec3f::Ones()};
  float thrust_max_N_{1.0F};
  float thrust_min_N_{0.0F};
  float velocity_d_pole_{0.0F};  // exp(-2 pi f_c dt) of the first-order derivative filters
  float rate_d_pole_{0.0F};
  float yaw_gain_scale_{1.0F};  // 1/yaw_weight: restores the yaw gain the weighting scales down
  Mixer mixer_{};
  EscMap esc_map_{};

  // State.
  Vec3f velocity_integral_{Vec3f::Zero()};
  Vec3f rate_integral_{Vec3f::Zero()};
  Vec3f velocity_previous_{Vec3f::Zero()};
  Vec3f velocity_derivative_{Vec3f::Zero()};
  Vec3f rate_previous_{Vec3f::Zero()};
  Vec3f rate_derivative_{Vec3f::Zero()};
  bool has_previous_{false};

  CascadeOutput output_{};
  PidStatus status_{};
};

// Helpers of the attitude path, public for the unit tests.
// q of Z-Y-X Euler angles (roll, pitch, yaw): body to world, R = Rz(yaw)*Ry(pitch)*Rx(roll).
[[nodiscard]] Eigen::Quaternionf quaternion_from_euler(const Vec3f& attitude_rad);
// Z-Y-X Euler angles of a rotation.
[[nodiscard]] Vec3f euler_from_quaternion(const Eigen::Quaternionf& q);
// The unit vector `body_z` pulled towards world z until its tilt is at most tilt_max_rad.
[[nodiscard]] Vec3f limit_tilt(const Vec3f& body_z, float tilt_max_rad, bool* limited);
// The attitude whose body z is `body_z` (unit) and whose heading is yaw_rad (PX4's bodyzToAttitude).
[[nodiscard]] Eigen::Quaternionf attitude_from_body_z(const Vec3f& body_z, float yaw_rad);

}  // namespace windhover::control
