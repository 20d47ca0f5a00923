// Command line of windhover-sim. Parsing is separate from running so that every bad input is
// tested: each error is a UsageError whose message names the option, the bad value and the fix.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace windhover::sil {

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct SimOptions {
  bool help{false};
  bool list{false};
  std::string scenario{"paper"};
  std::string out_dir;
  std::optional<std::string> airframe;
  std::optional<std::string> gains;
  std::optional<double> rate_hz;
  std::optional<double> duration_s;
  std::uint64_t seed{1};
  std::optional<std::string> fidelity;     // nominal | full
  std::optional<std::string> disturbance;  // none | paper | wind
  std::optional<double> mismatch;          // fraction, replaces the scenario's
  int substeps{0};
  double log_rate_hz{500.0};
  bool noise{false};
  int delay_steps{0};
  std::string state_source{"truth"};  // truth | estimate
  std::string sensors{"outdoor"};     // outdoor | indoor (estimate only)
  std::optional<double> preflight_s;
  std::vector<std::string> sensor_faults;  // SENSOR:KIND:START_S[:DURATION_S[:MAGNITUDE]], estimate only
};

// Throws UsageError. require_out: --out DIR must be given (windhover-sim; the plant node has none).
[[nodiscard]] SimOptions parse_sim_options(const std::vector<std::string>& args, bool require_out = true);

// The run the options describe: scenario with its overrides, airframe and gains loaded from their
// files. Throws UsageError or ConfigError (sil/config/json_fields.hpp).
struct RunConfig;
[[nodiscard]] RunConfig make_run_config(const SimOptions& options);

[[nodiscard]] std::string sim_usage();

// One --sensor-fault value; throws UsageError naming what is wrong.
struct SensorFault;
[[nodiscard]] SensorFault parse_sensor_fault(const std::string& spec);

}  // namespace windhover::sil
