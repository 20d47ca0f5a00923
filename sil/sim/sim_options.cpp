#include "sil/sim/sim_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "hal/linux/option_values.hpp"
#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/gain_file.hpp"
#include "sil/sim/scenario.hpp"

namespace windhover::sil {
namespace {

double parse_number(const std::string& option, const std::string& text, double min, double max) {
  return hal::posix::option_number<UsageError>(option, text, min, max);
}

std::uint64_t parse_unsigned(const std::string& option, const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 19) {
    throw UsageError(option + " expects a whole number from 0 to 9999999999999999999, got '" + text + "'");
  }
  return std::strtoull(text.c_str(), nullptr, 10);
}

int parse_int(const std::string& option, const std::string& text, int min, int max) {
  return hal::posix::option_whole<UsageError>(option, text, min, max);
}

std::string one_of(const std::string& option, const std::string& text, const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) {
    if (c == text) {
      return text;
    }
    list += (list.empty() ? "" : ", ") + c;
  }
  throw UsageError(option + " = '" + text + "' is not one of: " + list);
}

}  // namespace

SensorFault parse_sensor_fault(const std::string& spec) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t colon = spec.find(':', from);
    parts.push_back(spec.substr(from, colon == std::string::npos ? std::string::npos : colon - from));
    if (colon == std::string::npos) {
      break;
    }
    from = colon + 1;
  }
  const std::string option = "--sensor-fault " + spec;
  if (parts.size() < 3 || parts.size() > 5) {
    throw UsageError(option + ": expected SENSOR:KIND:START_S[:DURATION_S[:MAGNITUDE]], e.g. gnss:offset:10:2:20");
  }
  SensorFault f;
  const std::string sensor = one_of(option + ": SENSOR", parts[0], {"imu", "baro", "mag", "gnss", "ext"});
  f.sensor = sensor == "imu"    ? FaultSensor::kImu
             : sensor == "baro" ? FaultSensor::kBaro
             : sensor == "mag"  ? FaultSensor::kMag
             : sensor == "gnss" ? FaultSensor::kGnss
                                : FaultSensor::kExt;
  const std::string kind = one_of(option + ": KIND", parts[1], {"stuck", "lost", "offset", "noise"});
  f.kind = kind == "stuck"    ? FaultKind::kStuck
           : kind == "lost"   ? FaultKind::kLost
           : kind == "offset" ? FaultKind::kOffset
                              : FaultKind::kNoise;
  f.start_s = parse_number(option + ": START_S", parts[2], 0.0, 3600.0);
  f.duration_s = parts.size() > 3 ? parse_number(option + ": DURATION_S", parts[3], 0.0, 3600.0) : 0.0;
  if (parts.size() > 4) {
    f.magnitude = parse_number(option + ": MAGNITUDE", parts[4], -1e5, 1e5);
  }
  if ((f.kind == FaultKind::kOffset || f.kind == FaultKind::kNoise) && parts.size() < 5) {
    throw UsageError(option + ": " + kind + " needs a MAGNITUDE (the fifth field)");
  }
  if (f.kind == FaultKind::kNoise && f.magnitude < 0.0) {
    throw UsageError(option + ": a noise factor must be >= 0");
  }
  return f;
}

std::string sim_usage() {
  std::string s =
      "usage: windhover-sim [--scenario NAME] --out DIR [options]\n"
      "\n"
      "Runs the Windhover control cascade against the simulated plant in one process (no bus) and\n"
      "writes DIR/log.csv and DIR/summary.json; tools/plot_figures.py draws the figures from them.\n"
      "\n"
      "options:\n"
      "  --scenario NAME      what to fly (default paper); see --list\n"
      "  --out DIR            output folder (created if missing)\n"
      "  --airframe NAME      airframe file name under sil/config/airframes, or a .json path\n"
      "                       (default: the scenario's)\n"
      "  --gains NAME         gain set under sil/config/gains, or a .json path (default: the scenario's,\n"
      "                       else the airframe's tuned set)\n"
      "  --rate-hz HZ         control rate, 10 to 1000000 (default: the scenario's)\n"
      "  --duration-s S       flight time, 0.01 to 3600 (default: the scenario's)\n"
      "  --seed N             seed of every random part (turbulence, noise); default 1\n"
      "  --fidelity F         nominal (paper eq. 5, ideal actuators) or full (rigid body, motors)\n"
      "  --disturbance D      none, paper (eq. 35) or wind (gusts and turbulence)\n"
      "  --mismatch FRACTION  plant mass and inertias are (1 + FRACTION) x nominal, -0.5 to 1\n"
      "  --substeps N         RK4 steps per control period, 1 to 1000 (default: <= 1 ms each)\n"
      "  --log-rate-hz HZ     rows per second in log.csv, 0 (no log) to the control rate (default 500)\n"
      "  --noise              add sensor noise (0.002 rad, 0.01 rad/s, 0.01 m, 0.02 m/s, 5 rad/s)\n"
      "  --delay-steps N      sensor delay in control periods, 0 to 64\n"
      "  --state-source S     what the controller flies on: truth (the plant's state, with --noise and\n"
      "                       --delay-steps) or estimate (the on-board estimator on simulated IMU,\n"
      "                       barometer, magnetometer and GNSS or motion capture); default truth\n"
      "  --sensors P          estimate only: outdoor (GNSS) or indoor (motion capture); default outdoor\n"
      "  --preflight-s S      estimate only: still time before the mission for alignment, 1.5 to 60\n"
      "                       (default 5)\n"
      "  --sensor-fault F     estimate only, up to 4: SENSOR:KIND:START_S[:DURATION_S[:MAGNITUDE]] with\n"
      "                       SENSOR imu|baro|mag|gnss|ext and KIND stuck|lost|offset|noise, times in\n"
      "                       mission seconds (duration 0: to the end); offset adds MAGNITUDE (imu:\n"
      "                       gyro x rad/s, baro: Pa, mag: field x gauss, gnss/ext: metres north, a\n"
      "                       jump), noise multiplies the sensor's noise by it\n"
      "  --list               list the scenarios\n"
      "  --help               this text\n";
  return s;
}

SimOptions parse_sim_options(const std::vector<std::string>& args, bool require_out) {
  SimOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        throw UsageError(a + " needs a value; see --help");
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--list") {
      o.list = true;
    } else if (a == "--scenario") {
      o.scenario = value();
      try {
        (void)find_scenario(o.scenario);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--scenario: ") + e.what());
      }
    } else if (a == "--out") {
      o.out_dir = value();
      if (o.out_dir.empty()) {
        throw UsageError("--out needs a folder name");
      }
    } else if (a == "--airframe") {
      o.airframe = value();
    } else if (a == "--gains") {
      o.gains = value();
    } else if (a == "--rate-hz") {
      o.rate_hz = parse_number(a, value(), 10.0, 1e6);
    } else if (a == "--duration-s") {
      o.duration_s = parse_number(a, value(), 0.01, 3600.0);
    } else if (a == "--seed") {
      o.seed = parse_unsigned(a, value());
    } else if (a == "--fidelity") {
      o.fidelity = one_of(a, value(), {"nominal", "full"});
    } else if (a == "--disturbance") {
      o.disturbance = one_of(a, value(), {"none", "paper", "wind"});
    } else if (a == "--mismatch") {
      o.mismatch = parse_number(a, value(), -0.5, 1.0);
    } else if (a == "--substeps") {
      o.substeps = parse_int(a, value(), 1, 1000);
    } else if (a == "--log-rate-hz") {
      o.log_rate_hz = parse_number(a, value(), 0.0, 1e6);
    } else if (a == "--noise") {
      o.noise = true;
    } else if (a == "--delay-steps") {
      o.delay_steps = parse_int(a, value(), 0, 64);
    } else if (a == "--state-source") {
      o.state_source = one_of(a, value(), {"truth", "estimate"});
    } else if (a == "--sensors") {
      o.sensors = one_of(a, value(), {"outdoor", "indoor"});
    } else if (a == "--sensor-fault") {
      const std::string spec = value();
      if (o.sensor_faults.size() == kMaxSensorFaults) {
        throw UsageError("--sensor-fault: at most " + std::to_string(kMaxSensorFaults) + " faults per flight");
      }
      (void)parse_sensor_fault(spec);  // checked here, so that the error names the option
      o.sensor_faults.push_back(spec);
    } else if (a == "--preflight-s") {
      o.preflight_s = parse_number(a, value(), 1.5, 60.0);
    } else {
      throw UsageError("unknown option '" + a + "'; see --help");
    }
  }
  if (o.state_source == "truth" && (o.sensors != "outdoor" || o.preflight_s || !o.sensor_faults.empty())) {
    throw UsageError(
        "--sensors, --preflight-s and --sensor-fault apply to the estimator's flight; add "
        "--state-source estimate");
  }
  if (o.state_source == "estimate" && (o.noise || o.delay_steps != 0)) {
    throw UsageError(
        "--noise and --delay-steps act on the true state; with --state-source estimate the noise and "
        "latency are the simulated sensors' own (drop them, or fly --state-source truth)");
  }
  if (require_out && !o.help && !o.list && o.out_dir.empty()) {
    throw UsageError("--out DIR is required (the folder for log.csv and summary.json)");
  }
  return o;
}

RunConfig make_run_config(const SimOptions& o) {
  RunConfig cfg;
  cfg.scenario = find_scenario(o.scenario);
  ScenarioSpec& sc = cfg.scenario;
  if (o.fidelity) {
    sc.fidelity = *o.fidelity == "nominal" ? Fidelity::kNominal : Fidelity::kFull;
  }
  if (o.disturbance) {
    sc.disturbance = *o.disturbance == "none"    ? DisturbanceKind::kNone
                     : *o.disturbance == "paper" ? DisturbanceKind::kPaper
                                                 : DisturbanceKind::kWind;
  }
  if (o.mismatch) {
    sc.mismatch = *o.mismatch;
  }
  const std::string airframe = o.airframe.value_or(sc.default_airframe);
  cfg.airframe = load_airframe(find_airframe(airframe)).params;
  cfg.airframe_name = std::filesystem::path(airframe).stem().string();
  const std::string gains = o.gains.value_or(sc.default_gains.empty() ? cfg.airframe_name : sc.default_gains);
  cfg.gains_name = std::filesystem::path(gains).stem().string();
  std::filesystem::path gains_file;
  try {
    gains_file = find_gains(gains);
  } catch (const ConfigError& e) {
    if (o.gains || !sc.default_gains.empty()) {
      throw;  // a set the user or the scenario named: the plain "not found" says it all
    }
    // The user gave only an airframe: say that the gain set is looked for by the airframe's name,
    // and what to pass, instead of reporting a missing gain set they never asked for.
    std::string available;
    for (const std::string& n : available_gains()) {
      available += (available.empty() ? "" : ", ") + n;
    }
    throw ConfigError("--airframe " + airframe + " has no gain set of its own: without --gains, scenario '" + sc.name +
                      "' flies the gain set named after the airframe ('" + cfg.airframe_name +
                      "'), and there is none; pass --gains NAME (" + (available.empty() ? "none found" : available) +
                      ") or --gains FILE.json tuned for this airframe");
  }
  cfg.gains = load_gains(gains_file).config;
  cfg.rate_hz = o.rate_hz.value_or(sc.default_rate_hz);
  cfg.duration_s = o.duration_s.value_or(sc.duration_s);
  cfg.seed = o.seed;
  cfg.substeps = o.substeps;
  cfg.log_rate_hz = std::min(o.log_rate_hz, cfg.rate_hz);
  cfg.delay_steps = o.delay_steps;
  if (o.noise) {
    cfg.noise = SensorNoise{0.002, 0.01, 0.01, 0.02, 5.0};
  }
  cfg.state_source = o.state_source == "estimate" ? StateSource::kEstimate : StateSource::kTruth;
  cfg.sensors.profile = o.sensors == "indoor" ? SensorProfile::kIndoor : SensorProfile::kOutdoor;
  cfg.preflight_s = o.preflight_s.value_or(cfg.preflight_s);
  for (std::size_t i = 0; i < o.sensor_faults.size(); ++i) {
    cfg.sensors.faults[i] = parse_sensor_fault(o.sensor_faults[i]);
  }
  return cfg;
}

}  // namespace windhover::sil
