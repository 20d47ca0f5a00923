// A one-line description of every plant-node parameter (plant_params.hpp), for the generated
// reference (docs/parameters-reference.md, written by tools/param-reference); the flight
// controller's are in firmware/app/param_docs.hpp, with the same form and the same test
// (app_param_reference_test: every parameter matches exactly one entry, every entry one parameter
// at least). Keys and ranges stay in the plant's field lists; this table only adds words.
#pragma once

#include <array>

#include "firmware/app/param_docs.hpp"

namespace windhover::sil {

using app::ParamDoc;

// In the table's order (sensor., state_noise., esc., mismatch.).
inline constexpr std::array kPlantParamDocs{
    // The raw sensors of --state-source estimate (sil/plant/raw_sensors.hpp, docs/estimator.md section 12).
    ParamDoc{"sensor.imu.gyro_noise_density_rad_s_sqrt_hz", nullptr, "Simulated gyroscope white-noise density"},
    ParamDoc{"sensor.imu.accel_noise_density_m_s2_sqrt_hz", nullptr, "Simulated accelerometer white-noise density"},
    ParamDoc{"sensor.imu.gyro_turn_on_bias_max_rad_s", nullptr, "Largest gyroscope bias drawn at turn-on"},
    ParamDoc{"sensor.imu.accel_turn_on_bias_max_m_s2", nullptr, "Largest accelerometer bias drawn at turn-on"},
    ParamDoc{"sensor.imu.accel_calibration_residual_max_m_s2", nullptr,
             "Largest accelerometer offset left by the calibration (0: the whole turn-on bias stays)"},
    ParamDoc{"sensor.imu.gyro_bias_random_walk_rad_s2_sqrt_hz", nullptr, "Gyroscope bias random walk"},
    ParamDoc{"sensor.imu.accel_bias_random_walk_m_s3_sqrt_hz", nullptr, "Accelerometer bias random walk"},
    ParamDoc{"sensor.imu.vibration_accel_m_s2_at_1000_rad_s", nullptr,
             "Rotor vibration on the accelerometer at 1000 rad/s (grows with the rotor speed squared)"},
    ParamDoc{"sensor.imu.vibration_gyro_rad_s_at_1000_rad_s", nullptr,
             "Rotor vibration on the gyroscope at 1000 rad/s (grows with the rotor speed squared)"},
    ParamDoc{"sensor.baro.rate_hz", nullptr, "Barometer sample rate"},
    ParamDoc{"sensor.baro.noise_Pa", nullptr, "Barometer white noise (RMS)"},
    ParamDoc{"sensor.baro.drift_Pa_sqrt_s", nullptr, "Barometer drift (random walk: weather and warm-up)"},
    ParamDoc{"sensor.baro.origin_altitude_m", nullptr, "Height of the world origin above mean sea level"},
    ParamDoc{"sensor.baro.die_temperature_K", nullptr, "Temperature the barometer reports"},
    ParamDoc{"sensor.mag.rate_hz", nullptr, "Magnetometer sample rate"},
    ParamDoc{"sensor.mag.noise_gauss", nullptr, "Magnetometer white noise (RMS)"},
    ParamDoc{"sensor.mag.field_strength_gauss", nullptr, "Strength of the simulated Earth field"},
    ParamDoc{"sensor.mag.inclination_rad", nullptr, "Inclination of the simulated Earth field (positive down)"},
    ParamDoc{"sensor.mag.declination_rad", nullptr, "Declination of the simulated Earth field (positive east)"},
    ParamDoc{"sensor.gnss.rate_hz", nullptr, "GNSS fix rate"},
    ParamDoc{"sensor.gnss.latency_s", nullptr, "Age of a GNSS fix when it is sent"},
    ParamDoc{"sensor.gnss.horizontal_sigma_m", nullptr, "GNSS horizontal position error, 1 sigma per axis"},
    ParamDoc{"sensor.gnss.vertical_sigma_m", nullptr, "GNSS vertical position error, 1 sigma"},
    ParamDoc{"sensor.gnss.error_correlation_time_s", nullptr, "Correlation time of the slow part of the GNSS error"},
    ParamDoc{"sensor.gnss.white_position_noise_m", nullptr, "GNSS fix-to-fix position jitter"},
    ParamDoc{"sensor.gnss.velocity_sigma_m_s", nullptr, "GNSS velocity error, 1 sigma"},
    ParamDoc{"sensor.ext.rate_hz", nullptr, "Motion-capture sample rate"},
    ParamDoc{"sensor.ext.latency_s", nullptr, "Age of a motion-capture pose when it is sent"},
    ParamDoc{"sensor.ext.position_sigma_m", nullptr, "Motion-capture position noise, 1 sigma"},
    ParamDoc{"sensor.ext.yaw_sigma_rad", nullptr, "Motion-capture yaw noise, 1 sigma"},
    // The noise on the VehicleState of --noise (sil/plant/sensor_model.hpp).
    ParamDoc{"state_noise.attitude_rad", nullptr, "Noise on the sent attitude, 1 sigma"},
    ParamDoc{"state_noise.body_rate_rad_s", nullptr, "Noise on the sent body rates, 1 sigma"},
    ParamDoc{"state_noise.position_m", nullptr, "Noise on the sent position, 1 sigma"},
    ParamDoc{"state_noise.velocity_m_s", nullptr, "Noise on the sent velocity, 1 sigma"},
    ParamDoc{"state_noise.rotor_speed_rad_s", nullptr, "Noise on the sent rotor speeds, 1 sigma"},
    // The simulated ESCs (sil/can/esc_emulator.hpp).
    ParamDoc{"esc.command_timeout_us", nullptr, "No RawCommand this long: the motors stop"},
    ParamDoc{"esc.arming_timeout_us", nullptr, "No ArmingStatus this long: the ESCs disarm"},
    ParamDoc{"esc.ambient_K", nullptr, "Ambient temperature of the ESCs' thermal model"},
    ParamDoc{"esc.thermal_resistance_K_W", nullptr, "Thermal resistance from winding and ESC to the air"},
    ParamDoc{"esc.thermal_time_constant_s", nullptr, "Time constant of the ESCs' thermal model"},
    ParamDoc{"esc.status_rate_hz", nullptr, "esc.Status rate per ESC in real time (lockstep: every step)"},
    // The plant's physics against the controller's model (sil/plant/mismatch.hpp), as factors.
    ParamDoc{"mismatch.mass", nullptr, "Factor on the airframe's mass in the simulated plant"},
    ParamDoc{"mismatch.inertia_x", nullptr, "Factor on the airframe's Jx in the simulated plant"},
    ParamDoc{"mismatch.inertia_y", nullptr, "Factor on the airframe's Jy in the simulated plant"},
    ParamDoc{"mismatch.inertia_z", nullptr, "Factor on the airframe's Jz in the simulated plant"},
    ParamDoc{"mismatch.motor_time_constant", nullptr, "Factor on the rotors' time constant (through Jr)"},
    ParamDoc{"mismatch.thrust_coeff", nullptr, "Factor on the rotors' thrust coefficient"},
    ParamDoc{"mismatch.torque_coeff", nullptr, "Factor on the rotors' torque coefficient"},
};

}  // namespace windhover::sil
