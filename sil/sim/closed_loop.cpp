#include "sil/sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "firmware/control/esc_map.hpp"
#include "sil/sim/plant_harness.hpp"
#include "sil/sim/step_record.hpp"

namespace windhover::sil {

WindParams scenario_wind() {
  WindParams w;
  w.steady_m_s = {1.5, 0.5, 0.0};
  DiscreteGust g1;
  g1.start_time_s = 6.0;
  g1.length_m = 3.0;
  g1.amplitude_m_s = 3.0;
  g1.direction = {1.0, 0.0, 0.0};
  g1.hold_length_m = 2.0;
  DiscreteGust g2;
  g2.start_time_s = 14.0;
  g2.length_m = 2.0;
  g2.amplitude_m_s = 3.0;
  g2.direction = {0.0, 1.0, 0.2};
  DiscreteGust g3;
  g3.start_time_s = 22.0;
  g3.length_m = 3.0;
  g3.amplitude_m_s = 4.0;
  g3.direction = {-1.0, 1.0, 0.0};
  g3.hold_length_m = 1.0;
  w.gusts = {g1, g2, g3};
  w.turbulence.wind_speed_at_20ft_m_s = kW20Light_m_s;
  w.turbulence.altitude_m = 10.0;
  w.center_of_pressure_body_m = {0.0, 0.0, 0.02};
  return w;
}

void fill_controller_columns(StepRecord& r, const control::CascadeOutput& out, const control::CascadeStatus& st,
                             const control::Setpoint& sp) {
  r.reference = {static_cast<double>(sp.x.pos), static_cast<double>(sp.y.pos), static_cast<double>(sp.z.pos),
                 static_cast<double>(sp.yaw.pos)};
  r.attitude_reference = {static_cast<double>(st.attitude_ref_rad(0)), static_cast<double>(st.attitude_ref_rad(1))};
  r.u_demand = {static_cast<double>(out.demand.roll_Nm), static_cast<double>(out.demand.pitch_Nm),
                static_cast<double>(out.demand.yaw_Nm), static_cast<double>(out.demand.thrust_N)};
  for (std::size_t i = 0; i < 6; ++i) {
    r.f_hat[i] = static_cast<double>(st.disturbance_estimate[i]);
    r.theta_hat[i] = static_cast<double>(st.channel[i].theta_hat);
    r.eta_hat[i] = static_cast<double>(st.channel[i].eta_hat);
    r.surface[i] = static_cast<double>(st.channel[i].surface);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    r.rotor_command_rad_s[i] = static_cast<double>(out.mixer.rotor_speed_rad_s[i]);
  }
  const control::AxisSaturation& s = out.mixer.saturation;
  r.saturation = {s.roll, s.pitch, s.yaw, s.thrust, st.tilt_limited};
}

void fill_plant_columns(StepRecord& r, const PlantState& x, const std::array<double, 4>& u_applied,
                        const std::array<double, 6>& f_true) {
  r.position_m = x.position_m;
  r.velocity_m_s = x.velocity_m_s;
  r.attitude_rad = x.attitude_rad;
  r.euler_rate_rad_s = x.euler_rate_rad_s;
  r.rotor_speed_rad_s = x.rotor_speed_rad_s;
  r.u_applied = u_applied;
  r.f_true = f_true;
}

Summary run_closed_loop(const RunConfig& cfg, std::FILE* log_csv) {
  const ScenarioSpec& sc = cfg.scenario;
  const control::VehicleParams<float> model = cfg.airframe.cast<float>();
  const auto rate = static_cast<float>(cfg.rate_hz);
  const std::unique_ptr<FlightController> controller =
      cfg.make_controller ? cfg.make_controller(model, rate)
                          : std::make_unique<CascadeController>(model, cfg.gains, rate);
  PlantHarness vehicle(cfg);

  Summary summary;
  summary.scenario = sc.name;
  summary.airframe = cfg.airframe_name;
  summary.gains = cfg.gains_name;
  summary.fidelity = sc.fidelity == Fidelity::kNominal ? "nominal" : "full";
  summary.control_rate_hz = cfg.rate_hz;
  summary.plant_substeps = vehicle.substeps();
  summary.duration_s = cfg.duration_s;
  // The scenario's own settling time, also when the flight is shorter: its metrics are then
  // absent rather than taken over a window the scenario does not mean.
  summary.settle_s = sc.settle_s;
  summary.seed = cfg.seed;

  Metrics metrics(summary.settle_s);
  const double dt_s = 1.0 / cfg.rate_hz;
  const auto steps = static_cast<std::uint64_t>(std::llround(cfg.duration_s * cfg.rate_hz));
  const std::uint64_t log_every =
      cfg.log_rate_hz > 0.0
          ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(cfg.rate_hz / cfg.log_rate_hz)))
          : 0;
  if (log_csv != nullptr && log_every > 0) {
    std::fprintf(log_csv, "%s\n", log_header().c_str());
  }

  summary.state_source = state_source_name(cfg.state_source);
  std::unique_ptr<EstimatedFlight> estimator;
  if (cfg.state_source == StateSource::kEstimate) {
    estimator = std::make_unique<EstimatedFlight>(cfg.sensors, cfg.airframe.gravity_m_s2, cfg.rate_hz, cfg.seed,
                                                  summary.settle_s, cfg.preflight_s);
    if (cfg.estimate_log_csv != nullptr && log_every > 0) {
      std::fprintf(cfg.estimate_log_csv, "%s\n", EstimatedFlight::log_header().c_str());
    }
  }

  const auto start = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  bool ready = true;
  if (estimator && !estimator->preflight(vehicle.state(), summary.diverged_reason)) {
    summary.diverged = true;  // never took off: the estimate was not flyable before t = 0
    summary.diverged_at_s = 0.0;
    ready = false;
  }
  for (; ready && k < steps; ++k) {
    if (cfg.stop_requested && cfg.stop_requested()) {
      break;
    }
    const double t = static_cast<double>(k) * dt_s;
    const control::Setpoint sp = missions::mission_setpoint(sc.mission, static_cast<float>(t));
    control::VehicleState measured = vehicle.measure();
    if (estimator) {
      estimator->score(t, vehicle.state(), log_every > 0 && k % log_every == 0 ? cfg.estimate_log_csv : nullptr);
      if (!estimator->measure(k, measured)) {
        // The firmware would not fly on this estimate (its safety monitor fails safe): the run
        // ends here as failed, with the estimator's reason.
        summary.diverged = true;
        summary.diverged_at_s = t;
        summary.diverged_reason = "estimate not flyable: " + estimator->first_invalid_reason();
        break;
      }
    }
    const control::CascadeOutput& out = controller->step(measured, sp);

    std::array<double, 4> throttle{};
    std::array<double, 4> wrench{};
    if (vehicle.fidelity() == Fidelity::kNominal) {
      const control::Wrench& u = out.mixer.achieved;
      wrench = {static_cast<double>(u.roll_Nm), static_cast<double>(u.pitch_Nm), static_cast<double>(u.yaw_Nm),
                static_cast<double>(u.thrust_N)};
    } else {
      for (std::size_t i = 0; i < 4; ++i) {
        throttle[i] = static_cast<double>(control::EscMap::throttle_from_raw(out.esc_raw[i]));
      }
    }

    StepRecord r;
    r.t_s = t;
    fill_plant_columns(r, vehicle.state(), vehicle.fidelity() == Fidelity::kNominal ? wrench : vehicle.applied_wrench(),
                       vehicle.true_disturbance());
    fill_controller_columns(r, out, controller->status(), sp);
    metrics.record(r);
    if (cfg.on_step) {
      cfg.on_step(StepSample{t, vehicle.plant(), out, controller->status(), vehicle.true_disturbance()});
    }
    if (log_every > 0 && k % log_every == 0) {
      if (log_csv != nullptr) write_log_row(log_csv, r);
      if (cfg.on_log_row) cfg.on_log_row(r);
    }
    summary.diverged_reason = divergence_reason(r);
    if (!summary.diverged_reason.empty()) {
      summary.diverged = true;
      summary.diverged_at_s = t;
      break;
    }

    const PlantState before = vehicle.state();
    if (vehicle.fidelity() == Fidelity::kNominal) {
      vehicle.step_wrench(wrench, dt_s);
    } else {
      vehicle.step_throttle(throttle, dt_s);
    }
    if (estimator) {
      estimator->after_step(k, before, vehicle.state());
    }
  }
  const auto stop = std::chrono::steady_clock::now();

  metrics.fill(summary);
  for (std::size_t i = 0; i < 6; ++i) {
    summary.eta_hat_final[i] = static_cast<double>(controller->status().channel[i].eta_hat);
    summary.theta_hat_final[i] = static_cast<double>(controller->status().channel[i].theta_hat);
  }
  summary.steps = k;
  if (estimator) {
    summary.estimation = estimator->summary();
  }
  summary.wall_time_s = std::chrono::duration<double>(stop - start).count();
  const double simulated_s = static_cast<double>(k) * dt_s;
  summary.realtime_factor = summary.wall_time_s > 0.0 ? simulated_s / summary.wall_time_s : 0.0;
  return summary;
}

}  // namespace windhover::sil
