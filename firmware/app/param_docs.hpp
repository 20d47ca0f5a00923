// HOST ONLY: a one-line description of every flight-controller parameter (params.hpp), and its
// unit where the name carries none but the field declares one, for the generated reference
// (docs/parameters-reference.md, written by tools/param-reference). No firmware source includes
// this header, so the strings stay out of the stm32h743 image's flash budget (docs/parameters.md,
// "Reference").
//
// Keys and ranges stay in the field lists (for_each_*_field); this table only adds words to them.
// A pattern is a table name in which "*" stands for one dotted component (the axis of
// "ctrl.*.c1"). app_param_reference_test fails when a parameter matches no entry or two, or when
// an entry matches no parameter: adding, renaming or removing a field means editing this table.
#pragma once

#if defined(__arm__) && !defined(__linux__)
#error "firmware/app/param_docs.hpp is host only: its strings must not reach a bare-metal image's flash"
#endif

#include <array>
#include <string_view>

namespace windhover::app {

struct ParamDoc {
  const char* pattern;
  const char* unit;  // nullptr: the unit is the name's suffix (_m, _rad_s, ...), or none
  const char* description;
};

// True when `name` is `pattern` with each "*" standing for one whole dotted component.
[[nodiscard]] constexpr bool param_doc_matches(std::string_view pattern, std::string_view name) {
  std::size_t p = 0;
  std::size_t n = 0;
  while (p < pattern.size()) {
    if (pattern[p] == '*') {
      const std::size_t start = n;
      while (n < name.size() && name[n] != '.') {
        ++n;
      }
      if (n == start) {
        return false;
      }
      ++p;
      continue;
    }
    if (n >= name.size() || pattern[p] != name[n]) {
      return false;
    }
    ++p;
    ++n;
  }
  return n == name.size();
}

// In the table's order (ctrl., airframe., loop., est.; docs/parameters.md, "Table").
inline constexpr std::array kFcParamDocs{
    // The attitude, altitude and position laws, per channel (docs/equations.md sections 3 to 5).
    ParamDoc{"ctrl.*.c1", "1/s", "Sliding surface: weight of the error e in z2 = de + c1*e"},
    ParamDoc{"ctrl.*.c2", "1/s²", "Sliding surface: weight of the error's integral in S = c2*Int(e) + z2"},
    ParamDoc{"ctrl.*.h", nullptr, "Reaching gain: the -h*S term of the control law (force or torque per unit of S)"},
    ParamDoc{"ctrl.*.rho", nullptr,
             "Adaptation gain of theta_hat, the channel's inertia or mass estimate (rho_i; lambda_1, lambda_x, "
             "lambda_y)"},
    ParamDoc{"ctrl.*.gamma", nullptr, "Adaptation gain of eta_hat, the switching gain (gamma_i)"},
    ParamDoc{"ctrl.*.eta0", nullptr, "Switching gain at arming, eta_hat(0) (the paper's eta_i = 5)"},
    ParamDoc{"ctrl.*.theta0_ratio", nullptr,
             "Inertia or mass estimate at arming, theta_hat(0), as a multiple of the nominal value (the paper: 0)"},
    ParamDoc{"ctrl.*.epsilon", nullptr, "Boundary-layer width of sat(S/epsilon) and tanh(S/epsilon) (unit of S)"},
    ParamDoc{"ctrl.*.integral_limit", nullptr, "Anti-windup clamp on |Int(e)| (unit of e times s)"},
    ParamDoc{"ctrl.*.switching", nullptr, "Switching function sw(S) of the law"},
    ParamDoc{"ctrl.*.adaptation.dead_zone", nullptr, "No adaptation while |S| is at or below this (unit of S); 0: off"},
    ParamDoc{"ctrl.*.adaptation.projection", nullptr,
             "Clamp theta_hat and eta_hat to their bounds (theta_*_ratio, eta_min, eta_max)"},
    ParamDoc{"ctrl.*.adaptation.theta_min_ratio", nullptr,
             "Lower bound of theta_hat as a multiple of the nominal inertia or mass (with projection)"},
    ParamDoc{"ctrl.*.adaptation.theta_max_ratio", nullptr,
             "Upper bound of theta_hat as a multiple of the nominal inertia or mass (with projection)"},
    ParamDoc{"ctrl.*.adaptation.eta_min", nullptr, "Lower bound of eta_hat (unit of force or torque; with projection)"},
    ParamDoc{"ctrl.*.adaptation.eta_max", nullptr, "Upper bound of eta_hat (unit of force or torque; with projection)"},
    ParamDoc{"ctrl.*.adaptation.leakage_per_s", nullptr,
             "Sigma-modification: rate at which the estimates are pulled back to their initial values; 0: off"},
    // The disturbance observer (docs/equations.md section 2): bandwidth b/J or b/m.
    ParamDoc{"ctrl.observer.enabled", nullptr,
             "Compensate the observers' disturbance estimates (off: still estimated and reported)"},
    ParamDoc{"ctrl.observer.b.roll", "N·m·s/rad", "Roll disturbance observer gain b: estimate bandwidth b/Jx"},
    ParamDoc{"ctrl.observer.b.pitch", "N·m·s/rad", "Pitch disturbance observer gain b: estimate bandwidth b/Jy"},
    ParamDoc{"ctrl.observer.b.yaw", "N·m·s/rad", "Yaw disturbance observer gain b: estimate bandwidth b/Jz"},
    ParamDoc{"ctrl.observer.b.z", "N·s/m", "Altitude disturbance observer gain b: estimate bandwidth b/m"},
    ParamDoc{"ctrl.observer.b.x", "N·s/m", "x disturbance observer gain b: estimate bandwidth b/m"},
    ParamDoc{"ctrl.observer.b.y", "N·s/m", "y disturbance observer gain b: estimate bandwidth b/m"},
    ParamDoc{"ctrl.tilt_max_rad", nullptr, "Limit on the tilt the position laws demand"},
    ParamDoc{"ctrl.attitude_filter_bandwidth_rad_s", nullptr,
             "Bandwidth of the command filter that gives phi_d, theta_d and their derivatives"},
    ParamDoc{"ctrl.thrust_floor_ratio", nullptr,
             "Floor on U4 as the position laws' divisor, as a multiple of m*g (docs/equations.md section 5)"},
    ParamDoc{"ctrl.mixer_priority", nullptr, "What the mixer keeps when rotors saturate: the torques or the thrust"},
    ParamDoc{"ctrl.use_measured_rotor_speeds", nullptr,
             "Observer input and gyroscopic term Jr*Omega_r from the ESCs' measured rotor speeds when valid"},
    ParamDoc{"ctrl.ideal_actuators", nullptr, "Apply U directly, without rotor limits (the paper's nominal setting)"},
    // The controller's nominal model (firmware/control/vehicle_params.hpp, docs/equations.md section 1).
    ParamDoc{"airframe.frame", nullptr, "Rotor layout: plus (the paper's eq. 2) or x (plus turned by -45 degrees)"},
    ParamDoc{"airframe.mass_kg", nullptr, "Vehicle mass m"},
    ParamDoc{"airframe.inertia_x_kg_m2", nullptr, "Moment of inertia about body x, Jx"},
    ParamDoc{"airframe.inertia_y_kg_m2", nullptr, "Moment of inertia about body y, Jy"},
    ParamDoc{"airframe.inertia_z_kg_m2", nullptr, "Moment of inertia about body z, Jz"},
    ParamDoc{"airframe.rotor_inertia_kg_m2", nullptr, "Inertia of one rotor with its motor about its spin axis, Jr"},
    ParamDoc{"airframe.arm_length_m", nullptr, "Rotor hub to centre of mass, l of eq. 2"},
    ParamDoc{"airframe.thrust_coeff_N_s2", nullptr, "Thrust of one rotor per squared rotor speed, C_tau of eq. 2"},
    ParamDoc{"airframe.torque_coeff_Nm_s2", nullptr,
             "Reaction torque of one rotor per squared rotor speed, c_o of eq. 2"},
    ParamDoc{"airframe.drag_x_N_s2_m2", nullptr, "Quadratic body drag along x: force = -k*|v|*v"},
    ParamDoc{"airframe.drag_y_N_s2_m2", nullptr, "Quadratic body drag along y: force = -k*|v|*v"},
    ParamDoc{"airframe.drag_z_N_s2_m2", nullptr, "Quadratic body drag along z: force = -k*|v|*v"},
    ParamDoc{"airframe.rotor_speed_min_rad_s", nullptr, "Idle rotor speed while armed"},
    ParamDoc{"airframe.rotor_speed_max_rad_s", nullptr, "Highest rotor speed"},
    ParamDoc{"airframe.motor_ke_V_s_rad", nullptr,
             "Motor back-EMF constant (equal to the torque constant in SI units)"},
    ParamDoc{"airframe.motor_resistance_ohm", nullptr, "Motor winding resistance of the DC motor model"},
    ParamDoc{"airframe.battery_voltage_V", nullptr, "Battery voltage: a motor gets throttle times this"},
    ParamDoc{"airframe.gravity_m_s2", nullptr, "Gravitational acceleration g of the model"},
    // The flight loop (firmware/app/loop_config.hpp, safety.hpp, state_check.hpp, pilot.hpp).
    ParamDoc{"loop.rate_hz", nullptr, "Fixed control loop rate"},
    ParamDoc{"loop.stale_limit_periods", nullptr, "A state older than this many loop periods is stale"},
    ParamDoc{"loop.safety.invalid_limit_steps", nullptr,
             "Rejected state samples with no fresh valid one between them before failsafe"},
    ParamDoc{"loop.safety.arm_max_thrust_ratio", nullptr,
             "Arming is refused while the thrust demand exceeds this multiple of the weight"},
    ParamDoc{"loop.limits.max_tilt_rad", nullptr, "State check: largest |roll| and |pitch| accepted"},
    ParamDoc{"loop.limits.max_rate_rad_s", nullptr, "State check: largest |p|, |q|, |r| accepted"},
    ParamDoc{"loop.limits.max_position_m", nullptr, "State check: largest |x|, |y|, |z| accepted"},
    ParamDoc{"loop.limits.max_speed_m_s", nullptr, "State check: largest |vx|, |vy|, |vz| accepted"},
    ParamDoc{"loop.limits.max_rotor_speed_rad_s", nullptr, "State check: largest rotor speed accepted"},
    ParamDoc{"loop.telemetry_every_steps", nullptr, "One telemetry record every this many steps (0: none)"},
    ParamDoc{"loop.pilot.enabled", nullptr,
             "Fly what the pilot selects (RC, docs/pilot.md); off: the mission source from arming"},
    ParamDoc{"loop.pilot.max_horizontal_speed_m_s", nullptr, "Horizontal speed at full stick"},
    ParamDoc{"loop.pilot.max_climb_m_s", nullptr, "Climb speed at full throttle"},
    ParamDoc{"loop.pilot.max_descent_m_s", nullptr, "Descent speed at zero throttle"},
    ParamDoc{"loop.pilot.max_yaw_rate_rad_s", nullptr, "Yaw rate at full yaw stick"},
    ParamDoc{"loop.pilot.stick_deadband", nullptr, "A stick deflection below this commands nothing"},
    ParamDoc{"loop.pilot.arm_max_throttle", nullptr, "Arming needs the throttle at or below this"},
    ParamDoc{"loop.pilot.rc_loss_timeout_s", nullptr, "No usable RCInput this long: RC lost"},
    ParamDoc{"loop.pilot.land_speed_m_s", nullptr, "Descent speed of the RC-loss landing"},
    ParamDoc{"loop.pilot.land_max_thrust_ratio", nullptr,
             "Land detector: thrust demand below this multiple of the weight"},
    ParamDoc{"loop.pilot.land_max_speed_m_s", nullptr, "Land detector: vertical speed below this"},
    ParamDoc{"loop.pilot.land_time_s", nullptr,
             "Land detector: disarm after its conditions held this long (a climb was asked for since arming)"},
    ParamDoc{"loop.pilot.preflight_disarm_s", nullptr,
             "Land detector: disarm after its conditions held this long (no climb asked for since arming)"},
    // The estimator (firmware/estimation/eskf_config.hpp, docs/estimator.md).
    ParamDoc{"est.gyro_noise_density_rad_s_sqrt_hz", nullptr, "Gyroscope white-noise density"},
    ParamDoc{"est.accel_noise_density_m_s2_sqrt_hz", nullptr, "Accelerometer white-noise density"},
    ParamDoc{"est.gyro_bias_random_walk_rad_s2_sqrt_hz", nullptr, "Gyroscope bias random walk"},
    ParamDoc{"est.accel_bias_random_walk_m_s3_sqrt_hz", nullptr, "Accelerometer bias random walk"},
    ParamDoc{"est.baro_offset_random_walk_m_s_sqrt_hz", nullptr, "Random walk of the barometer's height offset state"},
    ParamDoc{"est.gravity_m_s2", nullptr, "Gravity the filter uses (windhover-fc: the airframe's)"},
    ParamDoc{"est.imu_dt_max_s", nullptr, "A longer IMU interval (a gap) is integrated as this long"},
    ParamDoc{"est.init_tilt_std_rad", nullptr,
             "Initial 1-sigma tilt uncertainty, besides the accelerometer bias's part"},
    ParamDoc{"est.init_yaw_std_rad", nullptr, "Initial 1-sigma heading uncertainty"},
    ParamDoc{"est.init_velocity_std_m_s", nullptr, "Initial 1-sigma velocity uncertainty"},
    ParamDoc{"est.init_position_std_m", nullptr, "Initial 1-sigma position uncertainty"},
    ParamDoc{"est.init_gyro_bias_std_rad_s", nullptr, "Initial 1-sigma gyroscope bias uncertainty"},
    ParamDoc{"est.init_accel_bias_std_m_s2", nullptr, "Initial 1-sigma accelerometer bias uncertainty"},
    ParamDoc{"est.align_duration_s", nullptr,
             "Alignment at rest: how long the accelerometer and magnetometer are averaged"},
    ParamDoc{"est.align_max_rate_rad_s", nullptr, "Alignment starts again when the rotation rate exceeds this"},
    ParamDoc{"est.align_max_accel_error_m_s2", nullptr, "Alignment starts again when | |f| - g | exceeds this"},
    ParamDoc{"est.mag_declination_rad", nullptr, "Magnetic north east of true north (positive east)"},
    ParamDoc{"est.mag_heading_noise_rad", nullptr, "1-sigma noise of the magnetometer heading"},
    ParamDoc{"est.mag_gate_chi2", nullptr, "Innovation gate of the heading (chi-square, 1 dof; 9: 3 sigma)"},
    ParamDoc{"est.baro_height_noise_m", nullptr, "1-sigma noise of the barometric height"},
    ParamDoc{"est.baro_gate_chi2", nullptr, "Innovation gate of the barometric height (chi-square, 1 dof)"},
    ParamDoc{"est.gnss_position_noise_min_m", nullptr, "Floor on the GNSS receiver's position accuracy"},
    ParamDoc{"est.gnss_velocity_noise_min_m_s", nullptr, "Floor on the GNSS receiver's velocity accuracy"},
    ParamDoc{"est.gnss_position_gate_chi2", nullptr, "Innovation gate of GNSS position (chi-square, 3 dof)"},
    ParamDoc{"est.gnss_velocity_gate_chi2", nullptr, "Innovation gate of GNSS velocity (chi-square, 3 dof)"},
    ParamDoc{"est.gnss_reset_after_s", nullptr, "GNSS rejected consistently this long: reset the state to GNSS"},
    ParamDoc{"est.ext_position_noise_min_m", nullptr, "Floor on the external (motion-capture) position noise"},
    ParamDoc{"est.ext_yaw_noise_min_rad", nullptr, "Floor on the external (motion-capture) yaw noise"},
    ParamDoc{"est.ext_position_gate_chi2", nullptr, "Innovation gate of external position (chi-square, 3 dof)"},
    ParamDoc{"est.ext_yaw_gate_chi2", nullptr, "Innovation gate of external yaw (chi-square, 1 dof)"},
    ParamDoc{"est.ext_reset_after_s", nullptr,
             "External position or yaw rejected consistently this long: reset the state to it"},
    ParamDoc{"est.imu_timeout_s", nullptr, "No IMU sample this long: the estimate is not healthy"},
    ParamDoc{"est.imu_stuck_timeout_s", nullptr, "Bit-identical IMU samples this long: the estimate is not healthy"},
    ParamDoc{"est.position_timeout_s", nullptr, "No accepted GNSS or external position this long: position not valid"},
    ParamDoc{"est.history_spacing_s", nullptr,
             "Spacing of the state history kept for the latency compensation of delayed measurements"},
};

}  // namespace windhover::app
