// The in-process closed loop: sensor model -> control cascade (float, the firmware's code) ->
// actuators -> plant (double), at a fixed control rate, without a bus. Used by windhover-sim, the
// closed-loop tests and the benchmarks.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "firmware/control/controller_config.hpp"
#include "firmware/control/vehicle_params.hpp"
#include "sil/plant/mismatch.hpp"
#include "sil/plant/raw_sensors.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/plant/wind.hpp"
#include "sil/sim/estimated_flight.hpp"
#include "sil/sim/flight_controller.hpp"
#include "sil/sim/scenario.hpp"

namespace windhover::sil {

struct StepRecord;  // sil/sim/step_record.hpp

class Plant;

// What RunConfig::on_step sees once per control step; the references are valid during the call only.
struct StepSample {
  double t_s;
  const Plant& plant;                     // true state and truth parameters, before the step
  const control::CascadeOutput& command;  // the controller's output this step
  const control::CascadeStatus& status;
  const std::array<double, 6>& disturbance_true;  // F1..F6 the nominal model misses (eq. 6)
};

struct RunConfig {
  ScenarioSpec scenario;
  std::string airframe_name;
  control::VehicleParams<double> airframe;  // nominal parameters: the controller's model
  std::string gains_name;
  control::ControllerConfig gains;
  double rate_hz{1000.0};
  double duration_s{20.0};
  std::uint64_t seed{1};
  int substeps{0};          // RK4 steps per control period; 0 = enough for <= 1 ms each (default_substeps)
  MismatchSpec mismatch{};  // applied on top of the scenario's mass/inertia mismatch
  SensorNoise noise{};
  int delay_steps{0};
  // What the controller flies on: the truth through `noise` and `delay_steps`, or the on-board
  // estimator on the raw sensors of `sensors` (sil/sim/estimated_flight.hpp), aligned during
  // preflight_s with the vehicle held at its start.
  StateSource state_source{StateSource::kTruth};
  RawSensorParams sensors{};
  double preflight_s{5.0};
  std::FILE* estimate_log_csv{nullptr};  // estimate mode: one row per logged step (may be null)
  std::optional<WindParams> wind;        // replaces scenario_wind() for DisturbanceKind::kWind
  double log_rate_hz{500.0};             // rows per second in log.csv; 0 = no log
  // Called with every row log.csv gets (at log_rate_hz; also without a CSV); empty: never.
  // windhover-sim writes log.ulg from it.
  std::function<void(const StepRecord&)> on_log_row;
  // Builds the controller to fly from the nominal model and the rate; empty: the paper's cascade
  // with `gains` (CascadeController).
  std::function<std::unique_ptr<FlightController>(const control::VehicleParams<float>&, float rate_hz)> make_controller;
  // Called once per control step after the metrics are recorded and before the plant advances (also
  // on the step that diverges); empty: never called. For metrics Summary lacks (windhover-compare).
  std::function<void(const StepSample&)> on_step;
  // Polled before every control step; returning true ends the run there, as if its duration had
  // been reached (Summary::steps says how far it got). Empty: never stops early. windhover-sim
  // uses it for SIGINT/SIGTERM, so that an interrupted run still writes whole files.
  std::function<bool()> stop_requested;
};

// Everything summary.json reports. All metrics are taken over [settle_s, end of run]; when that
// window holds no step (the flight ended or diverged before settle_s) they are NaN: absent, not 0.
struct Summary {
  std::string scenario;
  std::string airframe;
  std::string gains;
  std::string fidelity;
  double control_rate_hz{0.0};
  int plant_substeps{0};
  double duration_s{0.0};
  double settle_s{0.0};
  std::uint64_t seed{0};
  bool diverged{false};
  double diverged_at_s{-1.0};
  std::string diverged_reason;
  std::array<double, 6> rms_error{};  // roll, pitch, yaw (rad), z, x, y (m)
  std::array<double, 6> max_abs_error{};
  std::array<double, 6> dob_rms_error{};                  // F_hat - F: roll, pitch, yaw (N m), z, x, y (N)
  std::array<double, 4> control_total_variation_per_s{};  // U1..U4 applied
  std::array<double, 6> eta_hat_final{};
  std::array<double, 6> theta_hat_final{};  // inertia / mass estimates
  std::array<double, 4> max_abs_u{};
  double saturated_fraction{0.0};  // steps with any mixer axis saturated
  double tilt_limited_fraction{0.0};
  double position_rms_m{0.0};  // 3-D position error RMS
  double wall_time_s{0.0};
  double realtime_factor{0.0};
  std::uint64_t steps{0};
  std::uint64_t metric_samples{0};  // steps in [settle_s, end]: 0 means the metrics are absent
  double last_step_t_s{0.0};        // time of the last step recorded
  std::string state_source{"truth"};
  std::optional<EstimationSummary> estimation;  // estimate mode only
};

// Opens `log_csv` (may be null for no log) and runs the whole scenario. Throws std::runtime_error
// if the configuration cannot be used (the message names the key).
[[nodiscard]] Summary run_closed_loop(const RunConfig& config, std::FILE* log_csv);

// The wind of the gusty scenarios (hover, figure8): a steady breeze, three 1-cosine gusts and
// light Dryden turbulence at a centre of pressure 2 cm above the centre of mass.
[[nodiscard]] WindParams scenario_wind();

// The substeps run_closed_loop() uses when config.substeps is 0.
[[nodiscard]] int default_substeps(double rate_hz);

}  // namespace windhover::sil
