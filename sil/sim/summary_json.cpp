#include "sil/sim/summary_json.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace windhover::sil {
namespace {

// A metric that was not measured (NaN) is written as null, explicitly: readers test for it.
nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

template <std::size_t N>
nlohmann::json numbers(const std::array<double, N>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) {
    a.push_back(number(x));
  }
  return a;
}

nlohmann::json axes6(const std::array<double, 6>& v, const char* rot_unit, const char* lin_unit) {
  const std::string r(rot_unit);
  const std::string l(lin_unit);
  return {{"roll_" + r, number(v[0])}, {"pitch_" + r, number(v[1])}, {"yaw_" + r, number(v[2])},
          {"z_" + l, number(v[3])},    {"x_" + l, number(v[4])},     {"y_" + l, number(v[5])}};
}

const char* sensor_key(estimation::Sensor s) {
  switch (s) {
    case estimation::Sensor::kBaro:
      return "baro";
    case estimation::Sensor::kMag:
      return "mag_heading";
    case estimation::Sensor::kGnssPosition:
      return "gnss_position";
    case estimation::Sensor::kGnssVelocity:
      return "gnss_velocity";
    case estimation::Sensor::kExtPosition:
      return "ext_position";
    case estimation::Sensor::kExtYaw:
      return "ext_yaw";
    default:
      return "none";
  }
}

}  // namespace

std::string metrics_absent_reason(const Summary& s) {
  if (s.metric_samples > 0) {
    return "";
  }
  char text[320];
  const int n = std::snprintf(
      text, sizeof text,
      "no step at or after settle_s = %.3g s (the scenario's settling time, where its metrics start): the flight "
      "%s at t = %.3f s%s%.3g s for metrics",
      s.settle_s, s.diverged ? "diverged" : "ended", s.diverged ? s.diverged_at_s : s.last_step_t_s,
      s.diverged ? ", so it has none; it would need to fly past " : "; fly longer than ", s.settle_s);
  return n > 0 ? std::string(text) : std::string("no step at or after settle_s");
}

nlohmann::json summary_to_json(const Summary& s) {
  nlohmann::json j;
  j["scenario"] = s.scenario;
  j["airframe"] = s.airframe;
  j["gains"] = s.gains;
  j["fidelity"] = s.fidelity;
  j["control_rate_hz"] = s.control_rate_hz;
  j["plant_substeps"] = s.plant_substeps;
  j["duration_s"] = s.duration_s;
  j["settle_s"] = s.settle_s;
  j["seed"] = s.seed;
  j["steps"] = s.steps;
  j["diverged"] = s.diverged;
  if (s.diverged) {
    j["diverged_at_s"] = s.diverged_at_s;
    j["diverged_reason"] = s.diverged_reason;
  }
  j["metric_samples"] = s.metric_samples;
  if (s.metric_samples == 0) {
    j["metrics_absent"] = metrics_absent_reason(s);
  }
  j["rms_error"] = axes6(s.rms_error, "rad", "m");
  j["max_abs_error"] = axes6(s.max_abs_error, "rad", "m");
  j["position_rms_error_m"] = number(s.position_rms_m);
  j["dob_rms_error"] = axes6(s.dob_rms_error, "Nm", "N");
  j["control_total_variation"] = {{"U1", number(s.control_total_variation_per_s[0])},
                                  {"U2", number(s.control_total_variation_per_s[1])},
                                  {"U3", number(s.control_total_variation_per_s[2])},
                                  {"U4", number(s.control_total_variation_per_s[3])},
                                  {"unit", "N*m/s for U1..U3, N/s for U4"}};
  j["eta_hat_final"] = numbers(s.eta_hat_final);
  j["theta_hat_final"] = numbers(s.theta_hat_final);
  j["max_abs_u"] = numbers(s.max_abs_u);
  j["saturated_fraction"] = number(s.saturated_fraction);
  j["tilt_limited_fraction"] = number(s.tilt_limited_fraction);
  j["wall_time_s"] = s.wall_time_s;
  j["realtime_factor"] = s.realtime_factor;
  j["state_source"] = s.state_source;
  if (s.estimation) {
    const EstimationSummary& e = *s.estimation;
    nlohmann::json sensors;
    for (std::size_t i = 1; i < estimation::kSensorCount; ++i) {
      sensors[sensor_key(static_cast<estimation::Sensor>(i))] = {{"accepted", e.accepted[i]},
                                                                 {"rejected", e.rejected[i]}};
    }
    j["estimation"] = {{"profile", e.profile},
                       {"samples", e.samples},
                       {"attitude_rms_error_rad",
                        {{"roll", number(e.attitude_rms_rad[0])},
                         {"pitch", number(e.attitude_rms_rad[1])},
                         {"yaw", number(e.attitude_rms_rad[2])}}},
                       {"attitude_max_error_rad",
                        {{"roll", number(e.attitude_max_rad[0])},
                         {"pitch", number(e.attitude_max_rad[1])},
                         {"yaw", number(e.attitude_max_rad[2])}}},
                       {"velocity_rms_error_m_s", number(e.velocity_rms_m_s)},
                       {"horizontal_position_rms_error_m", number(e.horizontal_position_rms_m)},
                       {"vertical_position_rms_error_m", number(e.vertical_position_rms_m)},
                       {"gnss_horizontal_error_rms_m", number(e.gnss_horizontal_error_rms_m)},
                       {"invalid_steps", e.invalid_steps},
                       {"align_restarts", e.align_restarts},
                       {"sensors", sensors}};
    if (!e.first_invalid_reason.empty()) {
      j["estimation"]["first_invalid"] = e.first_invalid_reason;
    }
  }
  return j;
}

std::string summary_table(const Summary& s) {
  std::string out;
  char line[256];
  auto add = [&out, &line](int n) {
    if (n > 0) {
      out.append(line, static_cast<std::size_t>(std::min(n, static_cast<int>(sizeof(line) - 1))));
    }
  };
  add(std::snprintf(line, sizeof line,
                    "scenario %s, airframe %s, gains %s, %s plant, %.0f Hz, %.1f s (metrics after %.1f s)\n",
                    s.scenario.c_str(), s.airframe.c_str(), s.gains.c_str(), s.fidelity.c_str(), s.control_rate_hz,
                    s.duration_s, s.settle_s));
  if (s.diverged) {
    add(std::snprintf(line, sizeof line, "DIVERGED at t = %.3f s: %s\n", s.diverged_at_s, s.diverged_reason.c_str()));
  }
  if (s.metric_samples == 0) {
    // Say why instead of printing a table of numbers that were never measured.
    out += "no metrics (null in summary.json): " + metrics_absent_reason(s) + "\n";
    add(std::snprintf(line, sizeof line, "eta_hat final: %.3g %.3g %.3g %.3g %.3g %.3g\n", s.eta_hat_final[0],
                      s.eta_hat_final[1], s.eta_hat_final[2], s.eta_hat_final[3], s.eta_hat_final[4],
                      s.eta_hat_final[5]));
    add(std::snprintf(line, sizeof line, "wall time %.3f s, real-time factor %.3gx (%llu steps)\n", s.wall_time_s,
                      s.realtime_factor, static_cast<unsigned long long>(s.steps)));
    return out;
  }
  add(std::snprintf(line, sizeof line, "| axis  | RMS error   | max error   | DOB RMS error |\n"));
  add(std::snprintf(line, sizeof line, "|-------|-------------|-------------|---------------|\n"));
  const char* names[6] = {"roll", "pitch", "yaw", "z", "x", "y"};
  for (std::size_t i = 0; i < 6; ++i) {
    const char* unit = i < 3 ? "rad" : "m  ";
    const char* funit = i < 3 ? "N*m" : "N  ";
    add(std::snprintf(line, sizeof line, "| %-5s | %8.5f %s | %8.5f %s | %9.4f %s |\n", names[i], s.rms_error[i], unit,
                      s.max_abs_error[i], unit, s.dob_rms_error[i], funit));
  }
  add(std::snprintf(line, sizeof line, "position RMS %.4f m; control TV per s U1..U4: %.3g %.3g %.3g %.3g\n",
                    s.position_rms_m, s.control_total_variation_per_s[0], s.control_total_variation_per_s[1],
                    s.control_total_variation_per_s[2], s.control_total_variation_per_s[3]));
  add(std::snprintf(line, sizeof line, "eta_hat final: %.3g %.3g %.3g %.3g %.3g %.3g; saturated %.1f%% of steps\n",
                    s.eta_hat_final[0], s.eta_hat_final[1], s.eta_hat_final[2], s.eta_hat_final[3], s.eta_hat_final[4],
                    s.eta_hat_final[5], 100.0 * s.saturated_fraction));
  if (s.estimation) {
    const EstimationSummary& e = *s.estimation;
    constexpr double kDeg = 180.0 / std::numbers::pi;
    add(std::snprintf(line, sizeof line,
                      "estimate (%s sensors) vs truth, RMS: roll %.3f, pitch %.3f, yaw %.3f deg; velocity %.3f m/s; "
                      "position %.3f m horizontal, %.3f m vertical\n",
                      e.profile.c_str(), e.attitude_rms_rad[0] * kDeg, e.attitude_rms_rad[1] * kDeg,
                      e.attitude_rms_rad[2] * kDeg, e.velocity_rms_m_s, e.horizontal_position_rms_m,
                      e.vertical_position_rms_m));
  }
  add(std::snprintf(line, sizeof line, "wall time %.3f s, real-time factor %.3gx (%llu steps)\n", s.wall_time_s,
                    s.realtime_factor, static_cast<unsigned long long>(s.steps)));
  return out;
}

}  // namespace windhover::sil
