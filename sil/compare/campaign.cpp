#include "sil/compare/campaign.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "sil/compare/pid_controller.hpp"
#include "sil/compare/pid_gains.hpp"
#include "sil/compare/run_meter.hpp"
#include "sil/config/airframe.hpp"
#include "sil/plant/random.hpp"
#include "sil/sim/gain_file.hpp"
#include "sil/sim/scenario.hpp"

namespace windhover::sil {
namespace {

constexpr std::uint64_t kDrawStream = 0x436F6D7061726500ULL;  // "Compare\0": separates runs' streams
constexpr const char* kCampaignFormat = "windhover-compare campaign 1";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

// A rate token: "native" or a number of Hz in [10, 1e6].
std::optional<double> parse_rate(const std::string& token) {
  if (token == "native") {
    return std::nullopt;
  }
  double hz = 0.0;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), hz);
  if (r.ec != std::errc{} || r.ptr != token.data() + token.size() || !(hz >= 10.0 && hz <= 1.0e6)) {
    throw std::invalid_argument("rate '" + token + "' is neither a number of Hz in [10, 1000000] nor 'native'");
  }
  return hz;
}

bool flies_on(const ComparisonScenario& s, const std::string& airframe) {
  return s.airframes.empty() || std::find(s.airframes.begin(), s.airframes.end(), airframe) != s.airframes.end();
}

template <typename T>
T required(const nlohmann::json& doc, const char* key, const std::string& context) {
  if (!doc.is_object() || !doc.contains(key)) {
    throw std::runtime_error(context + ": missing key '" + key + "'");
  }
  try {
    return doc.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error(context + ": key '" + key + "' has the wrong type");
  }
}

// The squared position error a controller was given to correct, summed over [settle_s, end]: owned
// by the job, so that it outlives the controller (run_closed_loop() destroys that when it returns).
struct SeenError {
  std::uint64_t samples{0};
  double sum_sq{0.0};
  // The 3-D RMS (NaN when no step was in the window).
  [[nodiscard]] double rms() const { return samples > 0 ? std::sqrt(sum_sq / static_cast<double>(samples)) : kNaN; }
};

// The controller under test, unchanged, and the position error it is given to correct: against the
// estimate this is the error the controller sees, the true error being that plus the estimate's.
class SeenErrorController final : public FlightController {
 public:
  SeenErrorController(std::unique_ptr<FlightController> inner, double settle_s, double rate_hz, SeenError& seen)
      : inner_(std::move(inner)), settle_s_(settle_s), rate_hz_(rate_hz), seen_(seen) {}
  void reset() override { inner_->reset(); }
  const control::CascadeOutput& step(const control::VehicleState& state, const control::Setpoint& sp) override {
    if (static_cast<double>(step_) / rate_hz_ >= settle_s_) {
      const double ex = static_cast<double>(sp.x.pos) - static_cast<double>(state.position_m(0));
      const double ey = static_cast<double>(sp.y.pos) - static_cast<double>(state.position_m(1));
      const double ez = static_cast<double>(sp.z.pos) - static_cast<double>(state.position_m(2));
      seen_.sum_sq += ex * ex + ey * ey + ez * ez;
      ++seen_.samples;
    }
    ++step_;
    return inner_->step(state, sp);
  }
  [[nodiscard]] const control::CascadeStatus& status() const override { return inner_->status(); }

 private:
  std::unique_ptr<FlightController> inner_;
  double settle_s_;
  double rate_hz_;
  SeenError& seen_;
  std::uint64_t step_{0};
};

}  // namespace

StateSource parse_state_source(const std::string& name) {
  if (name == "truth") {
    return StateSource::kTruth;
  }
  if (name == "estimate") {
    return StateSource::kEstimate;
  }
  throw std::invalid_argument("unknown state source '" + name + "'; allowed: truth, estimate");
}

SensorProfile parse_sensor_profile(const std::string& name) {
  if (name == "outdoor") {
    return SensorProfile::kOutdoor;
  }
  if (name == "indoor") {
    return SensorProfile::kIndoor;
  }
  throw std::invalid_argument("unknown sensor profile '" + name + "'; allowed: outdoor, indoor");
}

std::string sensors_label(StateSource source, SensorProfile sensors) {
  return source == StateSource::kEstimate ? profile_name(sensors) : "none";
}

bool flies_on_estimate(const ComparisonScenario& scenario) { return !scenario.noise && scenario.delay_s == 0.0; }

RunDraw draw_run(std::uint64_t campaign_seed, std::uint64_t run) {
  Rng rng(campaign_seed, kDrawStream + run);
  RunDraw d;
  // Fixed order of draws: adding a draw at the end keeps the earlier ones.
  d.seed = rng.next_u64();
  d.mass = uniform(rng, kMassInertiaMin, kMassInertiaMax);
  d.inertia_x = uniform(rng, kMassInertiaMin, kMassInertiaMax);
  d.inertia_y = uniform(rng, kMassInertiaMin, kMassInertiaMax);
  d.inertia_z = uniform(rng, kMassInertiaMin, kMassInertiaMax);
  d.motor_time_constant = uniform(rng, kMotorTimeConstantMin, kMotorTimeConstantMax);
  d.thrust_margin = uniform(rng, kThrustMarginMin, kThrustMarginMax);
  return d;
}

double thrust_coeff_factor_for_margin(const control::VehicleParams<double>& p, double thrust_margin) {
  const double full_thrust_N = 4.0 * p.thrust_coeff_N_s2 * p.rotor_speed_max_rad_s * p.rotor_speed_max_rad_s;
  return thrust_margin * p.mass_kg * p.gravity_m_s2 / full_thrust_N;
}

std::vector<const ComparisonScenario*> campaign_scenarios(const CampaignSpec& spec) {
  for (const std::string& name : spec.scenarios) {
    const ComparisonScenario& s = find_comparison_scenario(name);  // throws on an unknown name
    if (spec.state_source == StateSource::kEstimate && !flies_on_estimate(s)) {
      throw std::invalid_argument("scenario '" + name +
                                  "' puts noise and delay on the true state; on the estimate the noise and latency "
                                  "are the simulated sensors' own (fly it with --state-source truth)");
    }
  }
  std::vector<const ComparisonScenario*> list;
  for (const ComparisonScenario& s : comparison_scenarios()) {
    if (spec.scenarios.empty() ||
        std::find(spec.scenarios.begin(), spec.scenarios.end(), s.name) != spec.scenarios.end()) {
      list.push_back(&s);
    }
  }
  return list;
}

std::vector<double> resolve_rates(const CampaignSpec& spec, const ComparisonScenario& scenario) {
  std::vector<double> rates;
  for (const std::string& token : spec.rates) {
    const double hz = parse_rate(token).value_or(find_scenario(scenario.base).default_rate_hz);
    if (std::find(rates.begin(), rates.end(), hz) == rates.end()) {
      rates.push_back(hz);
    }
  }
  return rates;
}

std::vector<Job> enumerate_jobs(const CampaignSpec& spec) {
  const std::vector<const ComparisonScenario*> scenarios = campaign_scenarios(spec);
  std::vector<Job> jobs;
  for (std::uint64_t run = 0; run < spec.runs; ++run) {
    for (const ComparisonScenario* s : scenarios) {
      if (!s->randomized && run > 0) {
        continue;  // nothing random in it: every run would repeat run 0 exactly
      }
      for (const std::string& airframe : spec.airframes) {
        if (!flies_on(*s, airframe)) {
          continue;
        }
        for (const double hz : resolve_rates(spec, *s)) {
          for (const ControllerKind kind : spec.controllers) {
            Job j;
            j.index = jobs.size();
            j.run = run;
            j.scenario = s;
            j.airframe = airframe;
            j.rate_hz = hz;
            j.controller = kind;
            jobs.push_back(j);
          }
        }
      }
    }
  }
  if (jobs.empty()) {
    throw std::invalid_argument("the campaign has no runs: no chosen scenario flies on the chosen airframes");
  }
  return jobs;
}

const AirframeResources& Resources::airframe(const std::string& name) const {
  for (const AirframeResources& a : airframes) {
    if (a.name == name) {
      return a;
    }
  }
  throw std::invalid_argument("airframe '" + name + "' was not loaded");
}

Resources load_resources(const CampaignSpec& spec) {
  Resources r;
  r.paper = load_gains(find_gains("paper")).config;
  for (const std::string& name : spec.airframes) {
    AirframeResources a;
    a.name = name;
    a.params = load_airframe_by_name(name).params;
    a.tuned = load_gains(find_gains(name)).config;
    a.pid = load_pid_gains(find_pid_gains(name)).config;
    r.airframes.push_back(a);
  }
  return r;
}

RunConfig make_run_config(const Job& job, const RunDraw& draw, const Resources& resources, const CampaignSpec& spec) {
  const ComparisonScenario& cs = *job.scenario;
  const AirframeResources& af = resources.airframe(job.airframe);
  RunConfig cfg;
  cfg.scenario = find_scenario(cs.base);
  cfg.scenario.name = cs.name;
  cfg.scenario.description = cs.description;
  cfg.scenario.mismatch = 0.0;  // folded into cfg.mismatch (scenarios.cpp)
  cfg.airframe_name = af.name;
  cfg.airframe = af.params;

  MismatchSpec& m = cfg.mismatch;
  m.mass = cs.draw_mass_inertia ? draw.mass : cs.mass_inertia_factor;
  m.inertia_x = cs.draw_mass_inertia ? draw.inertia_x : cs.mass_inertia_factor;
  m.inertia_y = cs.draw_mass_inertia ? draw.inertia_y : cs.mass_inertia_factor;
  m.inertia_z = cs.draw_mass_inertia ? draw.inertia_z : cs.mass_inertia_factor;
  m.motor_time_constant = cs.draw_motor_time_constant ? draw.motor_time_constant : 1.0;
  m.thrust_coeff = cs.draw_thrust_coeff ? thrust_coeff_factor_for_margin(af.params, draw.thrust_margin) : 1.0;
  cfg.wind = cs.wind;
  if (cs.noise) {
    cfg.noise = kSensorNoise;
  }
  cfg.delay_steps = static_cast<int>(std::lround(cs.delay_s * job.rate_hz));
  cfg.rate_hz = job.rate_hz;
  cfg.duration_s = spec.duration_s.value_or(cfg.scenario.duration_s);
  cfg.seed = draw.seed;
  cfg.log_rate_hz = 0.0;
  cfg.state_source = spec.state_source;
  cfg.sensors.profile = spec.sensors;

  const bool paper = cs.base == "paper";
  const control::ControllerConfig& base = paper ? resources.paper : af.tuned;
  cfg.gains_name = controller_name(job.controller);
  switch (job.controller) {
    case ControllerKind::kAsmcDob:
      cfg.gains = base;
      break;
    case ControllerKind::kAsmc:
      cfg.gains = without_observer(base);
      break;
    case ControllerKind::kSmc:
      cfg.gains = classic_smc(base, smc_switching_gains(af.params, paper), false);
      break;
    case ControllerKind::kSmcBoundaryLayer:
      cfg.gains = classic_smc(base, smc_switching_gains(af.params, paper), true);
      break;
    case ControllerKind::kPid: {
      control::PidConfig pid = af.pid;
      pid.ideal_actuators = paper;  // the paper's setting, as gains/paper.json has it for the cascade
      cfg.make_controller = [pid](const control::VehicleParams<float>& nominal, float rate_hz) {
        return std::unique_ptr<FlightController>(std::make_unique<PidController>(nominal, pid, rate_hz));
      };
      break;
    }
  }
  return cfg;
}

RunResult run_job(const Job& job, const Resources& resources, const CampaignSpec& spec) {
  const RunDraw draw = draw_run(spec.seed, job.run);
  RunConfig cfg = make_run_config(job, draw, resources, spec);
  RunMeter meter(std::min(cfg.scenario.settle_s, cfg.duration_s), 1.0 / cfg.rate_hz);
  cfg.on_step = [&meter](const StepSample& s) { meter.record(s); };
  const bool estimate = spec.state_source == StateSource::kEstimate;
  SeenError seen;
  if (estimate) {
    // The same controller as make_run_config() chose, behind the meter of what it is given.
    auto make_inner = cfg.make_controller;
    const control::ControllerConfig gains = cfg.gains;
    const double settle_s = cfg.scenario.settle_s;
    cfg.make_controller = [make_inner, gains, settle_s, &seen](const control::VehicleParams<float>& nominal,
                                                               float rate_hz) {
      std::unique_ptr<FlightController> inner =
          make_inner ? make_inner(nominal, rate_hz) : std::make_unique<CascadeController>(nominal, gains, rate_hz);
      seen = SeenError{};  // a controller made again starts its count again
      return std::unique_ptr<FlightController>(
          std::make_unique<SeenErrorController>(std::move(inner), settle_s, static_cast<double>(rate_hz), seen));
    };
  }
  const Summary s = run_closed_loop(cfg, nullptr);

  RunResult r;
  r.job = job.index;
  r.scenario = job.scenario->name;
  r.airframe = job.airframe;
  r.rate_hz = job.rate_hz;
  r.controller = controller_name(job.controller);
  r.state_source = state_source_name(spec.state_source);
  r.sensors = sensors_label(spec.state_source, spec.sensors);
  r.run = job.run;
  r.seed = cfg.seed;
  r.mass_factor = cfg.mismatch.mass;
  r.inertia_x_factor = cfg.mismatch.inertia_x;
  r.inertia_y_factor = cfg.mismatch.inertia_y;
  r.inertia_z_factor = cfg.mismatch.inertia_z;
  r.motor_time_constant_factor = cfg.mismatch.motor_time_constant;
  r.thrust_coeff_factor = cfg.mismatch.thrust_coeff;
  r.delay_steps = static_cast<std::uint64_t>(cfg.delay_steps);
  r.diverged = s.diverged;
  r.diverged_at_s = s.diverged_at_s;
  r.end_reason = s.diverged ? s.diverged_reason : "";
  std::replace(r.end_reason.begin(), r.end_reason.end(), ',', ';');  // one CSV field
  std::replace(r.end_reason.begin(), r.end_reason.end(), '\n', ' ');
  r.steps = s.steps;
  r.rms_error = s.rms_error;
  r.max_abs_error = s.max_abs_error;
  r.position_rms_m = s.position_rms_m;
  r.dob_rms_error = s.dob_rms_error;
  r.disturbance_max_abs = meter.disturbance_max_abs();
  r.control_tv_per_s = s.control_total_variation_per_s;
  r.eta_hat_final = s.eta_hat_final;
  if (job.controller == ControllerKind::kPid) {
    r.dob_rms_error.fill(kNaN);  // no observer, no switching gains
    r.eta_hat_final.fill(kNaN);
  }
  r.saturated_fraction = s.saturated_fraction;
  r.tilt_limited_fraction = s.tilt_limited_fraction;
  r.energy_aero_J = meter.energy_aero_J();
  r.energy_electric_J = meter.energy_electric_J();
  if (estimate && s.estimation) {
    const EstimationSummary& e = *s.estimation;
    // Ended by an unflyable estimate (before take-off or during the flight), not by the plant.
    r.failsafe = s.diverged && (e.invalid_steps > 0 || s.steps == 0);
    r.seen_position_rms_m = seen.rms();
    r.estimate_tilt_rms_rad = 0.5 * (e.attitude_rms_rad[0] + e.attitude_rms_rad[1]);
    r.estimate_yaw_rms_rad = e.attitude_rms_rad[2];
    r.estimate_velocity_rms_m_s = e.velocity_rms_m_s;
    r.estimate_position_rms_m = std::hypot(e.horizontal_position_rms_m, e.vertical_position_rms_m);
  }
  return r;
}

nlohmann::json campaign_to_json(const CampaignSpec& spec, const Shard& shard, std::uint64_t jobs) {
  nlohmann::json doc;
  doc["format"] = kCampaignFormat;
  doc["seed"] = spec.seed;
  doc["runs"] = spec.runs;
  std::vector<std::string> controllers;
  for (const ControllerKind k : spec.controllers) {
    controllers.emplace_back(controller_name(k));
  }
  doc["controllers"] = controllers;
  std::vector<std::string> scenarios;
  for (const ComparisonScenario* s : campaign_scenarios(spec)) {
    scenarios.push_back(s->name);
  }
  doc["scenarios"] = scenarios;
  doc["airframes"] = spec.airframes;
  doc["rates"] = spec.rates;
  doc["duration_s"] = spec.duration_s ? nlohmann::json(*spec.duration_s) : nlohmann::json(nullptr);
  if (spec.state_source == StateSource::kEstimate) {  // absent: truth (campaign.hpp)
    doc["state_source"] = state_source_name(spec.state_source);
    doc["sensors"] = profile_name(spec.sensors);
  }
  doc["jobs"] = jobs;
  doc["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  return doc;
}

CampaignFile campaign_from_json(const nlohmann::json& doc, const std::string& context) {
  if (required<std::string>(doc, "format", context) != kCampaignFormat) {
    throw std::runtime_error(context + ": format is not '" + std::string(kCampaignFormat) + "'");
  }
  CampaignFile f;
  f.spec.seed = required<std::uint64_t>(doc, "seed", context);
  f.spec.runs = required<std::uint64_t>(doc, "runs", context);
  f.spec.controllers.clear();
  try {
    for (const std::string& name : required<std::vector<std::string>>(doc, "controllers", context)) {
      f.spec.controllers.push_back(parse_controller(name));
    }
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(context + ": " + e.what());
  }
  f.spec.scenarios = required<std::vector<std::string>>(doc, "scenarios", context);
  f.spec.airframes = required<std::vector<std::string>>(doc, "airframes", context);
  f.spec.rates = required<std::vector<std::string>>(doc, "rates", context);
  if (doc.contains("duration_s") && !doc.at("duration_s").is_null()) {
    f.spec.duration_s = required<double>(doc, "duration_s", context);
  }
  try {
    if (doc.contains("state_source")) {
      f.spec.state_source = parse_state_source(required<std::string>(doc, "state_source", context));
      if (f.spec.state_source == StateSource::kEstimate) {
        f.spec.sensors = parse_sensor_profile(required<std::string>(doc, "sensors", context));
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(context + ": " + e.what());
  }
  f.jobs = required<std::uint64_t>(doc, "jobs", context);
  const std::string shard = required<std::string>(doc, "shard", context);
  const std::string::size_type slash = shard.find('/');
  const auto parse_u64 = [&](const std::string& text) {
    std::uint64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc{} || r.ptr != text.data() + text.size()) {
      throw std::runtime_error(context + ": shard '" + shard + "' is not I/N");
    }
    return v;
  };
  if (slash == std::string::npos) {
    throw std::runtime_error(context + ": shard '" + shard + "' is not I/N");
  }
  f.shard.index = parse_u64(shard.substr(0, slash));
  f.shard.count = parse_u64(shard.substr(slash + 1));
  if (f.shard.count == 0 || f.shard.index >= f.shard.count) {
    throw std::runtime_error(context + ": shard '" + shard + "' is not I/N with 0 <= I < N");
  }
  return f;
}

}  // namespace windhover::sil
