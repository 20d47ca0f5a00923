// The controller's side of one flown step, as named, typed columns: windhover-fc's CSV log
// (StepLog) and its ULog topic windhover_fc_step (fc_ulog.hpp) are both written from this one
// list, so the two files cannot disagree (docs/ulog.md, "What is logged"). A visitor gets
// (name, value) per column, value a std::uint32_t, std::uint8_t, std::int16_t or float.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/safety.hpp"
#include "firmware/app/state_check.hpp"
#include "firmware/control/cascade.hpp"
#include "hal/state_input.hpp"

namespace windhover::fc {

// Whether the step just run is one the CSV and windhover_fc_step log: armed, on a fresh state.
template <typename Loop>
[[nodiscard]] bool flew(const Loop& loop) {
  return loop.last_check() == app::SampleCheck::kFresh && loop.safety().mode() == app::FlightMode::kArmed;
}

template <typename Loop, typename Visitor>
void for_each_step_column(const Loop& loop, std::uint32_t seq, Visitor&& v) {
  static constexpr std::array<const char*, 4> kDemand{"U1_demand_Nm", "U2_demand_Nm", "U3_demand_Nm", "U4_demand_N"};
  static constexpr std::array<const char*, 6> kFHat{"F1_hat", "F2_hat", "F3_hat", "F4_hat", "F5_hat", "F6_hat"};
  static constexpr std::array<const char*, 6> kTheta{"theta_hat_roll", "theta_hat_pitch", "theta_hat_yaw",
                                                     "m_hat_z",        "m_hat_x",         "m_hat_y"};
  static constexpr std::array<const char*, 6> kEta{"eta_hat_roll", "eta_hat_pitch", "eta_hat_yaw",
                                                   "eta_hat_z",    "eta_hat_x",     "eta_hat_y"};
  static constexpr std::array<const char*, 6> kSurface{"S_roll", "S_pitch", "S_yaw", "S_z", "S_x", "S_y"};
  static constexpr std::array<const char*, 4> kOmega{"omega1_cmd", "omega2_cmd", "omega3_cmd", "omega4_cmd"};
  static constexpr std::array<const char*, 4> kEsc{"esc1", "esc2", "esc3", "esc4"};
  static constexpr std::array<const char*, 3> kOffset{"mission_offset_x_m", "mission_offset_y_m", "mission_offset_z_m"};
  const control::CascadeStatus& st = loop.cascade().status();
  const control::CascadeOutput& out = loop.cascade().output();
  const control::Setpoint& sp = loop.setpoint();
  v("seq", seq);
  v("mode", static_cast<std::uint8_t>(loop.safety().mode()));
  v("x_ref_m", sp.x.pos);
  v("y_ref_m", sp.y.pos);
  v("z_ref_m", sp.z.pos);
  v("yaw_ref_rad", sp.yaw.pos);
  v("roll_ref_rad", static_cast<float>(st.attitude_ref_rad(0)));
  v("pitch_ref_rad", static_cast<float>(st.attitude_ref_rad(1)));
  const std::array<float, 4> demand{out.demand.roll_Nm, out.demand.pitch_Nm, out.demand.yaw_Nm, out.demand.thrust_N};
  for (std::size_t i = 0; i < 4; ++i) v(kDemand[i], demand[i]);
  for (std::size_t i = 0; i < 6; ++i) v(kFHat[i], static_cast<float>(st.disturbance_estimate[i]));
  for (std::size_t i = 0; i < 6; ++i) v(kTheta[i], static_cast<float>(st.channel[i].theta_hat));
  for (std::size_t i = 0; i < 6; ++i) v(kEta[i], static_cast<float>(st.channel[i].eta_hat));
  for (std::size_t i = 0; i < 6; ++i) v(kSurface[i], static_cast<float>(st.channel[i].surface));
  for (std::size_t i = 0; i < 4; ++i) v(kOmega[i], static_cast<float>(out.mixer.rotor_speed_rad_s[i]));
  const control::AxisSaturation& s = out.mixer.saturation;
  v("sat_roll", static_cast<std::uint8_t>(s.roll));
  v("sat_pitch", static_cast<std::uint8_t>(s.pitch));
  v("sat_yaw", static_cast<std::uint8_t>(s.yaw));
  v("sat_thrust", static_cast<std::uint8_t>(s.thrust));
  v("tilt_limited", static_cast<std::uint8_t>(st.tilt_limited));
  for (std::size_t i = 0; i < 4; ++i) v(kEsc[i], static_cast<std::int16_t>(loop.command().raw[i]));
  for (std::size_t i = 0; i < 3; ++i) v(kOffset[i], loop.mission_offset_m()[i]);
}

// The state the step flew on (the plant's VehicleState, or the on-board estimate) with the rotor
// speeds the ESC telemetry reported: windhover_fc_state.
template <typename Visitor>
void for_each_state_column(const hal::StateSample& s, Visitor&& v) {
  static constexpr std::array<const char*, 3> kPos{"x_m", "y_m", "z_m"};
  static constexpr std::array<const char*, 3> kVel{"vx_m_s", "vy_m_s", "vz_m_s"};
  static constexpr std::array<const char*, 3> kAtt{"roll_rad", "pitch_rad", "yaw_rad"};
  static constexpr std::array<const char*, 3> kRate{"p_rad_s", "q_rad_s", "r_rad_s"};
  static constexpr std::array<const char*, 4> kRotor{"omega1_rad_s", "omega2_rad_s", "omega3_rad_s", "omega4_rad_s"};
  v("sequence", s.sequence);
  v("valid", static_cast<std::uint8_t>(s.valid));
  for (std::size_t i = 0; i < 3; ++i) v(kPos[i], s.position_m[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kVel[i], s.velocity_m_s[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kAtt[i], s.attitude_rad[i]);
  for (std::size_t i = 0; i < 3; ++i) v(kRate[i], s.body_rate_rad_s[i]);
  v("rotor_speed_valid", static_cast<std::uint8_t>(s.rotor_speed_valid));
  for (std::size_t i = 0; i < 4; ++i) v(kRotor[i], s.rotor_speed_rad_s[i]);
}

}  // namespace windhover::fc
