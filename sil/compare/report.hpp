// Aggregation of a campaign's runs per cell (scenario, airframe, rate, controller) over its Monte
// Carlo runs, and the outputs made from it: the Markdown tables and summary.csv.
//
// Statistics are over the runs that did not diverge (a diverged run's metrics cover only the time
// before it diverged); the number that diverged is reported next to them. Sums run in the order of
// the results given (job order), so the same results always give bit-identical statistics.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sil/compare/run_result.hpp"

namespace windhover::sil {

struct Stat {
  double mean{std::numeric_limits<double>::quiet_NaN()};
  double min{std::numeric_limits<double>::quiet_NaN()};
  double max{std::numeric_limits<double>::quiet_NaN()};
  std::uint64_t n{0};  // runs with a finite value
};

struct CellStats {
  std::string scenario;
  std::string airframe;
  double rate_hz{0.0};
  std::string controller;
  std::string state_source{"truth"};
  std::string sensors{"none"};
  std::uint64_t runs{0};
  std::uint64_t diverged{0};  // runs that ended early, failsafes included
  std::uint64_t failsafe{0};  // of those, the runs ended by an unflyable estimate
  Stat position_rms_m;        // 3-D position error RMS
  Stat position_max_abs_m;    // largest |error| of x, y, z
  Stat tilt_rms_rad;          // mean of the roll and pitch RMS errors (against each controller's reference)
  Stat yaw_rms_rad;
  Stat torque_tv_Nm_per_s;  // total variation per second of U1 + U2 + U3 (chattering)
  Stat thrust_tv_N_per_s;   // of U4
  Stat saturated_fraction;
  Stat energy_aero_J;
  Stat energy_electric_J;
  Stat dob_rms_roll_Nm;  // observer estimation error
  Stat dob_rms_z_N;
  Stat dob_rms_x_N;
  Stat eta_final_roll_Nm;  // final switching gains
  Stat eta_final_z_N;
  Stat eta_final_x_N;
  Stat seen_position_rms_m;      // on the estimate: the error the controller sees (RunResult)
  Stat estimate_position_rms_m;  // on the estimate: the estimate's own 3-D position error
  Stat estimate_tilt_rms_rad;
};

// Calls f(name, Stat&) for every statistic of a cell, in summary.csv order.
template <typename Cell, typename F>
void for_each_stat(Cell& c, F&& f) {
  f("position_rms_m", c.position_rms_m);
  f("position_max_abs_m", c.position_max_abs_m);
  f("tilt_rms_rad", c.tilt_rms_rad);
  f("yaw_rms_rad", c.yaw_rms_rad);
  f("torque_tv_Nm_per_s", c.torque_tv_Nm_per_s);
  f("thrust_tv_N_per_s", c.thrust_tv_N_per_s);
  f("saturated_fraction", c.saturated_fraction);
  f("energy_aero_J", c.energy_aero_J);
  f("energy_electric_J", c.energy_electric_J);
  f("dob_rms_roll_Nm", c.dob_rms_roll_Nm);
  f("dob_rms_z_N", c.dob_rms_z_N);
  f("dob_rms_x_N", c.dob_rms_x_N);
  f("eta_final_roll_Nm", c.eta_final_roll_Nm);
  f("eta_final_z_N", c.eta_final_z_N);
  f("eta_final_x_N", c.eta_final_x_N);
  f("seen_position_rms_m", c.seen_position_rms_m);
  f("estimate_position_rms_m", c.estimate_position_rms_m);
  f("estimate_tilt_rms_rad", c.estimate_tilt_rms_rad);
}

// Cells in order of their first run in `results` (job order: scenario, airframe, rate, controller).
[[nodiscard]] std::vector<CellStats> aggregate(const std::vector<RunResult>& results);

// summary.csv: one row per cell, each statistic as _mean, _min, _max (shortest round-trip text).
[[nodiscard]] std::string summary_csv(const std::vector<CellStats>& cells);

struct TableContext {
  std::uint64_t seed{0};
  std::uint64_t runs{0};
  std::uint64_t jobs{0};
  std::vector<std::string> controllers;  // column order of the headline tables
  std::string state_source{"truth"};
  std::string sensors{"none"};
};

// The Markdown report: headline tables (position RMS; chattering) with the controllers side by
// side, then every cell with every statistic.
[[nodiscard]] std::string markdown_report(const std::vector<CellStats>& cells, const TableContext& context);

}  // namespace windhover::sil
