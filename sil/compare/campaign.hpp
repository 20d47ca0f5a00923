// A comparison campaign: the matrix controllers x scenarios x airframes x control rates, flown for
// Monte Carlo runs 0..runs-1, as a flat list of jobs in a fixed order (run, scenario, airframe,
// rate, controller). What a job flies depends only on the campaign spec and its run index:
//
//   draw_run(campaign seed, run index) gives the run's turbulence and noise seed and its parameter
//   draws, from a random stream of its own; all cells of one run share them (common random numbers:
//   the controllers are compared on the same plants and the same air).
//
// So any subset of the jobs, in any order, on any machine, gives the same rows: shards
// (job index mod N == i) and a thread pool cannot change a result.
//
// state_source says what every controller of the campaign flies on: the true state (through the
// scenario's SensorModel noise and delay), or the on-board estimator (sil/sim/estimated_flight.hpp)
// fed by the simulated raw sensors of the chosen profile. In estimate mode each flight has its own
// estimator and sensors, seeded by the run's seed: the controllers of one run see the same sensor
// noise, and a flight still repeats bit for bit. A flight whose estimate stops being flyable ends
// there as a failsafe (RunResult::failsafe), as the firmware's safety monitor would end it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/control/controller_config.hpp"
#include "firmware/control/pid_cascade.hpp"
#include "firmware/control/vehicle_params.hpp"
#include "sil/compare/controllers.hpp"
#include "sil/compare/run_result.hpp"
#include "sil/compare/scenarios.hpp"
#include "sil/plant/raw_sensors.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/estimated_flight.hpp"

namespace windhover::sil {

// Ranges of the Monte Carlo draws (uniform), as multiples of the nominal value.
inline constexpr double kMassInertiaMin = 0.7;
inline constexpr double kMassInertiaMax = 1.3;
inline constexpr double kMotorTimeConstantMin = 0.5;
inline constexpr double kMotorTimeConstantMax = 2.0;
// thrust-loss: the thrust coefficient is cut so that full thrust (4*Ct*Omega_max^2) is this many
// times the weight, whatever the airframe's own margin (the Iris has 1.92, the OS4 2.76).
inline constexpr double kThrustMarginMin = 1.05;
inline constexpr double kThrustMarginMax = 1.25;

struct CampaignSpec {
  std::uint64_t seed{1};
  std::uint64_t runs{10};
  std::vector<ControllerKind> controllers{kAllControllers.begin(), kAllControllers.end()};
  std::vector<std::string> scenarios;  // empty: all comparison_scenarios()
  std::vector<std::string> airframes{"iris", "os4"};
  std::vector<std::string> rates{"400", "1000", "native"};  // Hz, or "native": the scenario's own rate
  std::optional<double> duration_s;                         // replaces every scenario's duration
  StateSource state_source{StateSource::kTruth};
  SensorProfile sensors{SensorProfile::kOutdoor};  // estimate only

  bool operator==(const CampaignSpec&) const = default;
};

// "truth" / "estimate" and "outdoor" / "indoor"; throw std::invalid_argument naming the allowed values.
[[nodiscard]] StateSource parse_state_source(const std::string& name);
[[nodiscard]] SensorProfile parse_sensor_profile(const std::string& name);
// The sensor profile of a run's row: "outdoor" or "indoor" on the estimate, "none" on the truth.
[[nodiscard]] std::string sensors_label(StateSource source, SensorProfile sensors);

// Job j belongs to shard index iff j mod count == index.
struct Shard {
  std::uint64_t index{0};
  std::uint64_t count{1};

  [[nodiscard]] bool contains(std::uint64_t job) const { return job % count == index; }
  bool operator==(const Shard&) const = default;
};

struct Job {
  std::uint64_t index{0};
  std::uint64_t run{0};
  const ComparisonScenario* scenario{nullptr};
  std::string airframe;
  double rate_hz{0.0};
  ControllerKind controller{ControllerKind::kAsmcDob};
};

struct RunDraw {
  std::uint64_t seed{0};  // turbulence and sensor noise
  double mass{1.0};
  double inertia_x{1.0};
  double inertia_y{1.0};
  double inertia_z{1.0};
  double motor_time_constant{1.0};
  double thrust_margin{1.0};  // full thrust / weight for thrust-loss
};

// The thrust coefficient factor that leaves `thrust_margin` x the weight of full thrust.
[[nodiscard]] double thrust_coeff_factor_for_margin(const control::VehicleParams<double>& airframe,
                                                    double thrust_margin);

[[nodiscard]] RunDraw draw_run(std::uint64_t campaign_seed, std::uint64_t run);

// Whether a scenario can be flown on the estimate: not one that puts noise or delay on the true
// state (noise-delay), since on the estimate the noise and latency are the simulated sensors' own.
[[nodiscard]] bool flies_on_estimate(const ComparisonScenario& scenario);

// The scenarios of the spec, in comparison_scenarios() order. Throws std::invalid_argument on an
// unknown name, or on a scenario that does not fly on the estimate in an estimate campaign.
[[nodiscard]] std::vector<const ComparisonScenario*> campaign_scenarios(const CampaignSpec& spec);

// The control rates one scenario is flown at: the spec's list with "native" resolved, duplicates
// dropped, in the spec's order. Throws std::invalid_argument on a malformed token.
[[nodiscard]] std::vector<double> resolve_rates(const CampaignSpec& spec, const ComparisonScenario& scenario);

// Every job of the campaign, index = position. Deterministic scenarios are flown in run 0 only, and
// each scenario only on its airframes. Throws std::invalid_argument if the list would be empty.
[[nodiscard]] std::vector<Job> enumerate_jobs(const CampaignSpec& spec);

// Airframes and gain sets, loaded once before any run (read-only while the runs fly).
struct AirframeResources {
  std::string name;
  control::VehicleParams<double> params;
  control::ControllerConfig tuned;  // gains/<name>.json
  control::PidConfig pid;           // pid/<name>.json
};

struct Resources {
  std::vector<AirframeResources> airframes;
  control::ControllerConfig paper;  // gains/paper.json

  [[nodiscard]] const AirframeResources& airframe(const std::string& name) const;
};

// Throws ConfigError (sil/config/json_fields.hpp) naming the file and key.
[[nodiscard]] Resources load_resources(const CampaignSpec& spec);

[[nodiscard]] RunConfig make_run_config(const Job& job, const RunDraw& draw, const Resources& resources,
                                        const CampaignSpec& spec);

// Flies one job. Throws std::runtime_error if its configuration is rejected.
[[nodiscard]] RunResult run_job(const Job& job, const Resources& resources, const CampaignSpec& spec);

// campaign.json: the spec, the number of jobs and the shard; read back for merging. The state
// source and sensor profile are written for an estimate campaign ("state_source": "estimate",
// "sensors": "indoor"|"outdoor"); a campaign.json without them is a truth campaign (as every one
// before the estimate existed, and as tests/baselines/compare.json records the default campaign).
[[nodiscard]] nlohmann::json campaign_to_json(const CampaignSpec& spec, const Shard& shard, std::uint64_t jobs);
struct CampaignFile {
  CampaignSpec spec;
  Shard shard;
  std::uint64_t jobs{0};
};
// Throws std::runtime_error naming the context and the key.
[[nodiscard]] CampaignFile campaign_from_json(const nlohmann::json& document, const std::string& context);

}  // namespace windhover::sil
