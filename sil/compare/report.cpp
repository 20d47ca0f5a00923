#include "sil/compare/report.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace windhover::sil {
namespace {

// Accumulates a Stat in the order values arrive.
struct StatSum {
  double sum{0.0};
  Stat stat;

  void add(double v) {
    if (!std::isfinite(v)) {
      return;
    }
    sum += v;
    stat.min = stat.n == 0 ? v : std::min(stat.min, v);
    stat.max = stat.n == 0 ? v : std::max(stat.max, v);
    ++stat.n;
    stat.mean = sum / static_cast<double>(stat.n);
  }
};

constexpr std::size_t kStatCount = 18;

struct CellSums {
  CellStats cell;
  std::array<StatSum, kStatCount> sums{};
};

// The per-run values behind each statistic, in for_each_stat() order.
std::array<double, kStatCount> run_values(const RunResult& r) {
  const double pos_max = std::max({r.max_abs_error[3], r.max_abs_error[4], r.max_abs_error[5]});
  return {r.position_rms_m,
          pos_max,
          0.5 * (r.rms_error[0] + r.rms_error[1]),
          r.rms_error[2],
          r.control_tv_per_s[0] + r.control_tv_per_s[1] + r.control_tv_per_s[2],
          r.control_tv_per_s[3],
          r.saturated_fraction,
          r.energy_aero_J,
          r.energy_electric_J,
          r.dob_rms_error[0],
          r.dob_rms_error[3],
          r.dob_rms_error[4],
          r.eta_hat_final[0],
          r.eta_hat_final[3],
          r.eta_hat_final[4],
          r.seen_position_rms_m,
          r.estimate_position_rms_m,
          r.estimate_tilt_rms_rad};
}

void append_double(std::string& out, double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

// Three significant digits; large values without an exponent; NaN as "n/a".
std::string fmt(double v) {
  if (!std::isfinite(v)) {
    return "n/a";
  }
  std::array<char, 64> buf{};
  if (std::fabs(v) >= 1000.0) {
    std::snprintf(buf.data(), buf.size(), "%.0f", v);
  } else {
    std::snprintf(buf.data(), buf.size(), "%.3g", v);
  }
  return buf.data();
}

std::string fmt_rate(double hz) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%g", hz);
  return buf.data();
}

std::string diverged_text(const CellStats& c) { return std::to_string(c.diverged) + "/" + std::to_string(c.runs); }

// ", k failsafe" when runs ended on an unflyable estimate ("" else).
std::string failsafe_text(const CellStats& c) {
  return c.failsafe > 0 ? ", " + std::to_string(c.failsafe) + " failsafe" : "";
}

// "mean [max]" of a statistic, or "diverged" when no run survived.
std::string mean_max(const CellStats& c, const Stat& s) {
  if (s.n == 0) {
    return c.diverged == c.runs ? "diverged" : "n/a";
  }
  return fmt(s.mean) + " [" + fmt(s.max) + "]";
}

std::string mean_only(const CellStats& c, const Stat& s) {
  if (s.n == 0) {
    return c.diverged == c.runs ? "diverged" : "n/a";
  }
  return fmt(s.mean);
}

// One headline table: rows (scenario, airframe, rate), columns the controllers.
std::string headline(const std::vector<CellStats>& cells, const TableContext& context, const std::string& title,
                     const std::string& note, Stat CellStats::*stat, bool with_max) {
  std::string out = "### " + title + "\n\n" + note + "\n\n| scenario | airframe | rate (Hz) |";
  for (const std::string& c : context.controllers) {
    out += " " + c + " |";
  }
  out += "\n|---|---|---:|";
  for (std::size_t i = 0; i < context.controllers.size(); ++i) {
    out += "---:|";
  }
  out += "\n";
  using RowKey = std::tuple<std::string, std::string, double>;
  std::vector<RowKey> rows;
  for (const CellStats& c : cells) {
    const RowKey key{c.scenario, c.airframe, c.rate_hz};
    if (std::find(rows.begin(), rows.end(), key) == rows.end()) {
      rows.push_back(key);
    }
  }
  for (const RowKey& row : rows) {
    out += "| " + std::get<0>(row) + " | " + std::get<1>(row) + " | " + fmt_rate(std::get<2>(row)) + " |";
    for (const std::string& controller : context.controllers) {
      const auto it = std::find_if(cells.begin(), cells.end(), [&](const CellStats& c) {
        return c.scenario == std::get<0>(row) && c.airframe == std::get<1>(row) && c.rate_hz == std::get<2>(row) &&
               c.controller == controller;
      });
      std::string text = "-";
      if (it != cells.end()) {
        text = with_max ? mean_max(*it, (*it).*stat) : mean_only(*it, (*it).*stat);
        if (it->diverged > 0 && it->diverged < it->runs) {
          text += " (" + diverged_text(*it) + " div" + failsafe_text(*it) + ")";
        } else if (it->failsafe > 0) {
          text += " (" + failsafe_text(*it).substr(2) + ")";
        }
      }
      out += " " + text + " |";
    }
    out += "\n";
  }
  return out + "\n";
}

}  // namespace

std::vector<CellStats> aggregate(const std::vector<RunResult>& results) {
  std::vector<CellSums> cells;
  std::map<std::tuple<std::string, std::string, double, std::string>, std::size_t> index;
  for (const RunResult& r : results) {
    const auto key = std::make_tuple(r.scenario, r.airframe, r.rate_hz, r.controller);
    auto it = index.find(key);
    if (it == index.end()) {
      CellSums c;
      c.cell.scenario = r.scenario;
      c.cell.airframe = r.airframe;
      c.cell.rate_hz = r.rate_hz;
      c.cell.controller = r.controller;
      c.cell.state_source = r.state_source;
      c.cell.sensors = r.sensors;
      it = index.emplace(key, cells.size()).first;
      cells.push_back(c);
    }
    CellSums& c = cells[it->second];
    ++c.cell.runs;
    if (r.diverged) {
      ++c.cell.diverged;
      c.cell.failsafe += r.failsafe ? 1U : 0U;
      continue;
    }
    const std::array<double, kStatCount> values = run_values(r);
    for (std::size_t i = 0; i < values.size(); ++i) {
      c.sums[i].add(values[i]);
    }
  }
  std::vector<CellStats> out;
  out.reserve(cells.size());
  for (CellSums& c : cells) {
    std::size_t i = 0;
    for_each_stat(c.cell, [&](const char* /*name*/, Stat& s) { s = c.sums[i++].stat; });
    out.push_back(c.cell);
  }
  return out;
}

std::string summary_csv(const std::vector<CellStats>& cells) {
  std::string out = "scenario,airframe,rate_hz,controller,runs,diverged";
  // Appended after the original columns, so that readers by position stay valid.
  CellStats header;
  for_each_stat(header, [&](const char* name, const Stat& /*s*/) {
    const std::string n(name);
    out += "," + n + "_mean," + n + "_min," + n + "_max";
  });
  out += ",state_source,sensors,failsafe\n";
  for (const CellStats& c : cells) {
    out += c.scenario + "," + c.airframe + ",";
    append_double(out, c.rate_hz);
    out += "," + c.controller + "," + std::to_string(c.runs) + "," + std::to_string(c.diverged);
    for_each_stat(c, [&](const char* /*name*/, const Stat& s) {
      for (const double v : {s.mean, s.min, s.max}) {
        out += ",";
        append_double(out, v);
      }
    });
    out += "," + c.state_source + "," + c.sensors + "," + std::to_string(c.failsafe) + "\n";
  }
  return out;
}

std::string markdown_report(const std::vector<CellStats>& cells, const TableContext& context) {
  const bool estimate = context.state_source == "estimate";
  std::string out = "## windhover-compare: " + std::to_string(context.runs) + " Monte Carlo runs, campaign seed " +
                    std::to_string(context.seed) + ", " + std::to_string(context.jobs) + " flights" +
                    (estimate ? ", on the estimate (" + context.sensors + " sensors)" : "") + "\n\n";
  out +=
      "Statistics over the runs that did not diverge: mean [worst]; \"(k/N div)\" counts the runs that diverged, "
      "\"diverged\" means all did. Deterministic scenarios (paper, step) are flown once.\n\n";
  if (estimate) {
    out += "Every controller flies on the on-board estimator fed by the simulated raw sensors (" + context.sensors +
           (context.sensors == "indoor" ? ": IMU, barometer, magnetometer, motion capture"
                                        : ": IMU, barometer, "
                                          "magnetometer, GNSS") +
           "); the errors are the true state's. \"k failsafe\" counts the runs that ended because the estimate was "
           "not flyable (the firmware's failsafe); they are among the diverged.\n\n";
  }
  out +=
      headline(cells, context, "Tracking: 3-D position error RMS (m)",
               "After each scenario's settling time (paper, hover, figure8 and their variants: 5 s; step: from t = 0).",
               &CellStats::position_rms_m, true);
  out += headline(cells, context, "Chattering: total variation of the applied torques U1 + U2 + U3 (N m/s)",
                  "sum over steps of |U_i[k] - U_i[k-1]|, per second of flight: what a switching term that chatters "
                  "drives up.",
                  &CellStats::torque_tv_Nm_per_s, false);
  out += headline(cells, context, "Energy: rotor shaft energy, integral of sum Co*Omega^3 (J)",
                  "Over the same window as the errors.", &CellStats::energy_aero_J, false);
  if (estimate) {
    out += headline(cells, context, "Tracking as the controller sees it: position error RMS against the estimate (m)",
                    "The reference minus the estimated position; the true error above is this plus the estimate's "
                    "own error.",
                    &CellStats::seen_position_rms_m, true);
    out += headline(cells, context, "The estimate's own error: 3-D position RMS against the truth (m)",
                    "The same estimator on every controller's flight; it differs only through the flight flown.",
                    &CellStats::estimate_position_rms_m, false);
  }

  out += "### Every cell\n\n";
  out +=
      "| scenario | airframe | rate (Hz) | controller | diverged | pos RMS (m) | max pos err (m) | roll/pitch RMS "
      "(rad) | yaw RMS (rad) | torque TV (N m/s) | thrust TV (N/s) | saturated | E aero (J) | E elec (J) | "
      "eta roll / z / x | DOB err roll (N m) / z / x (N) |\n";
  out += "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const CellStats& c : cells) {
    out += "| " + c.scenario + " | " + c.airframe + " | " + fmt_rate(c.rate_hz) + " | " + c.controller + " | " +
           diverged_text(c) + " | " + mean_max(c, c.position_rms_m) + " | " + mean_max(c, c.position_max_abs_m) +
           " | " + mean_only(c, c.tilt_rms_rad) + " | " + mean_only(c, c.yaw_rms_rad) + " | " +
           mean_only(c, c.torque_tv_Nm_per_s) + " | " + mean_only(c, c.thrust_tv_N_per_s) + " | " +
           (c.saturated_fraction.n > 0 ? fmt(100.0 * c.saturated_fraction.mean) + " %" : "n/a") + " | " +
           mean_only(c, c.energy_aero_J) + " | " + mean_only(c, c.energy_electric_J) + " | " +
           fmt(c.eta_final_roll_Nm.mean) + " / " + fmt(c.eta_final_z_N.mean) + " / " + fmt(c.eta_final_x_N.mean) +
           " | " + fmt(c.dob_rms_roll_Nm.mean) + " / " + fmt(c.dob_rms_z_N.mean) + " / " + fmt(c.dob_rms_x_N.mean) +
           " |\n";
  }
  return out;
}

}  // namespace windhover::sil
