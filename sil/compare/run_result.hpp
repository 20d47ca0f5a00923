// One flown run of the comparison: which cell of the matrix it is, what the plant was, and its
// metrics. for_each_result_column() lists every field once, with its CSV column name (units in the
// name), for both the writer and the reader (results_csv.hpp), so the two cannot disagree.
//
// Metrics are those of sil::Summary (over [settle_s, end], closed_loop.hpp) plus the ones the
// comparison adds through RunConfig::on_step (energy_meter.hpp). Values that a controller does not
// have are NaN, never 0: the observer error and switching gains of pid, and the estimate's metrics
// of a flight on the truth. position_rms_m is always the true position's error.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

namespace windhover::sil {

inline constexpr std::array<const char*, 6> kChannelColumnNames{"roll", "pitch", "yaw", "z", "x", "y"};
inline constexpr std::array<const char*, 6> kErrorUnits{"rad", "rad", "rad", "m", "m", "m"};
inline constexpr std::array<const char*, 6> kForceUnits{"Nm", "Nm", "Nm", "N", "N", "N"};

inline constexpr double kNaNResult = std::numeric_limits<double>::quiet_NaN();

struct RunResult {
  // Which run.
  std::uint64_t job{0};  // index in the campaign's job list (campaign.hpp)
  std::string scenario;
  std::string airframe;
  double rate_hz{0.0};
  std::string controller;
  std::string state_source{"truth"};  // what it flew on: "truth" or "estimate" (campaign.hpp)
  std::string sensors{"none"};        // estimate: "outdoor" (GNSS) or "indoor" (motion capture)
  std::uint64_t run{0};               // Monte Carlo run index
  std::uint64_t seed{0};              // turbulence and sensor-noise seed of the run
  // The plant it flew: truth = factor x nominal.
  double mass_factor{1.0};
  double inertia_x_factor{1.0};
  double inertia_y_factor{1.0};
  double inertia_z_factor{1.0};
  double motor_time_constant_factor{1.0};
  double thrust_coeff_factor{1.0};
  std::uint64_t delay_steps{0};
  // Outcome.
  bool diverged{false};  // ended early (also when by a failsafe); its metrics cover the time before
  bool failsafe{false};  // ended because the estimate was not flyable (before take-off or in flight)
  double diverged_at_s{-1.0};
  std::string end_reason;  // why it ended early ("" if it did not): the plant's or the estimator's reason
  std::uint64_t steps{0};
  std::array<double, 6> rms_error{};  // roll, pitch (against the controller's reference), yaw, z, x, y
  std::array<double, 6> max_abs_error{};
  double position_rms_m{0.0};
  std::array<double, 6> dob_rms_error{};        // observer estimate - true F (NaN for pid)
  std::array<double, 6> disturbance_max_abs{};  // max |F_i| the nominal model missed
  std::array<double, 4> control_tv_per_s{};     // total variation per second of U1..U4 applied
  std::array<double, 6> eta_hat_final{};        // switching gains at the end (NaN for pid)
  double saturated_fraction{0.0};               // steps with any mixer axis saturated
  double tilt_limited_fraction{0.0};
  double energy_aero_J{0.0};      // integral of sum_i Co*Omega_i^3 (rotor shaft power)
  double energy_electric_J{0.0};  // integral of sum_i max(0, u_i*i_i); NaN on the nominal plant
  // On the estimate (NaN on the truth), over the same window:
  double seen_position_rms_m{kNaNResult};    // 3-D error of the estimated position from the reference
  double estimate_tilt_rms_rad{kNaNResult};  // mean of the roll and pitch RMS errors of the estimate
  double estimate_yaw_rms_rad{kNaNResult};
  double estimate_velocity_rms_m_s{kNaNResult};
  double estimate_position_rms_m{kNaNResult};  // 3-D error of the estimated position from the truth
};

// Calls f(column_name, field) for every field, in CSV order. Field types: std::uint64_t, double,
// bool, std::string.
template <typename Result, typename F>
void for_each_result_column(Result& r, F&& f) {
  f("job", r.job);
  f("scenario", r.scenario);
  f("airframe", r.airframe);
  f("rate_hz", r.rate_hz);
  f("controller", r.controller);
  f("state_source", r.state_source);
  f("sensors", r.sensors);
  f("run", r.run);
  f("seed", r.seed);
  f("mass_factor", r.mass_factor);
  f("inertia_x_factor", r.inertia_x_factor);
  f("inertia_y_factor", r.inertia_y_factor);
  f("inertia_z_factor", r.inertia_z_factor);
  f("motor_time_constant_factor", r.motor_time_constant_factor);
  f("thrust_coeff_factor", r.thrust_coeff_factor);
  f("delay_steps", r.delay_steps);
  f("diverged", r.diverged);
  f("failsafe", r.failsafe);
  f("diverged_at_s", r.diverged_at_s);
  f("end_reason", r.end_reason);
  f("steps", r.steps);
  std::string name;
  const auto per_channel = [&](const char* prefix, auto& values, const auto& units) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      name = std::string(prefix) + "_" + kChannelColumnNames[i] + "_" + units[i];
      f(name.c_str(), values[i]);
    }
  };
  per_channel("rms_error", r.rms_error, kErrorUnits);
  per_channel("max_abs_error", r.max_abs_error, kErrorUnits);
  f("position_rms_m", r.position_rms_m);
  per_channel("dob_rms_error", r.dob_rms_error, kForceUnits);
  per_channel("disturbance_max_abs", r.disturbance_max_abs, kForceUnits);
  constexpr std::array<const char*, 4> kTvNames{"control_tv_U1_Nm_per_s", "control_tv_U2_Nm_per_s",
                                                "control_tv_U3_Nm_per_s", "control_tv_U4_N_per_s"};
  for (std::size_t i = 0; i < 4; ++i) {
    f(kTvNames[i], r.control_tv_per_s[i]);
  }
  per_channel("eta_hat_final", r.eta_hat_final, kForceUnits);
  f("saturated_fraction", r.saturated_fraction);
  f("tilt_limited_fraction", r.tilt_limited_fraction);
  f("energy_aero_J", r.energy_aero_J);
  f("energy_electric_J", r.energy_electric_J);
  f("seen_position_rms_m", r.seen_position_rms_m);
  f("estimate_tilt_rms_rad", r.estimate_tilt_rms_rad);
  f("estimate_yaw_rms_rad", r.estimate_yaw_rms_rad);
  f("estimate_velocity_rms_m_s", r.estimate_velocity_rms_m_s);
  f("estimate_position_rms_m", r.estimate_position_rms_m);
}

}  // namespace windhover::sil
