// Builds RunConfigs for the closed-loop tests from the repo's own scenario, airframe and gain files.
#pragma once

#include <string>

#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::sil::testing {

inline RunConfig make_config(const std::string& scenario, const std::string& airframe, double rate_hz,
                             const std::string& gains = "") {
  RunConfig cfg;
  cfg.scenario = find_scenario(scenario);
  cfg.airframe_name = airframe;
  cfg.airframe = load_airframe_by_name(airframe).params;
  cfg.gains_name = gains.empty() ? (cfg.scenario.default_gains.empty() ? airframe : cfg.scenario.default_gains) : gains;
  cfg.gains = load_gains(find_gains(cfg.gains_name)).config;
  cfg.rate_hz = rate_hz;
  cfg.duration_s = cfg.scenario.duration_s;
  cfg.log_rate_hz = 0.0;
  return cfg;
}

}  // namespace windhover::sil::testing
