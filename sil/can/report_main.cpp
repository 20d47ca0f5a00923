// windhover-sil-report: the summary.json and log.csv of a SIL flight over CAN, from the two nodes'
// logs (windhover-plant --log, windhover-fc --log) joined on the state sequence: plant row n is the
// truth at the time of state n, controller row n what the controller computed from state n. The
// records, metrics and columns are windhover-sim's (sil/sim/step_record.hpp), so the two
// summaries mean the same thing and can be compared number by number.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sil/sim/closed_loop.hpp"
#include "sil/sim/scenario.hpp"
#include "sil/sim/step_record.hpp"
#include "sil/sim/summary_json.hpp"

namespace {

using namespace windhover::sil;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name, const std::string& file) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw std::runtime_error(file + ": no column '" + name + "'");
  }
};

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  }
  Table t;
  std::string line;
  if (!std::getline(in, line)) {
    throw std::runtime_error(path + " is empty");
  }
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) t.header.push_back(cell);
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    std::vector<double> row;
    row.reserve(t.header.size());
    const char* p = line.c_str();
    while (*p != '\0') {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p) break;
      p = *end == ',' ? end + 1 : end;
    }
    if (row.size() != t.header.size()) {
      std::cerr << "windhover-sil-report: " << path << ":" << line_no << ": " << row.size() << " fields, expected "
                << t.header.size() << "; skipped (a flight cut short leaves a partial last line)\n";
      continue;
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

constexpr const char* kUsage =
    "usage: windhover-sil-report --plant-log FILE --fc-log FILE --out DIR --scenario NAME --airframe NAME "
    "--gains NAME --rate-hz HZ [--mode lockstep|realtime] [--wall-time-s S] [--log-rate-hz HZ] [--interrupted]\n"
    "  [--state-source truth|estimate]\n"
    "Joins a SIL flight's plant and controller logs (windhover-plant --log, windhover-fc --log) on the state\n"
    "sequence into DIR/log.csv and DIR/summary.json, as windhover-sim writes them. --interrupted marks a\n"
    "flight that was stopped early (summary.json: \"interrupted\": true). --state-source says what the\n"
    "controller flew on (summary.json's state_source; default truth).\n";

int usage(const std::string& why) {
  std::cerr << "windhover-sil-report: " << why << "\n" << kUsage;
  return 2;
}

// A number option in [min, max]; throws std::invalid_argument with the message.
double number(const std::string& option, const std::string& text, double min, double max) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < min || v > max) {
    std::ostringstream m;
    m << "--" << option << " = '" << text << "' is not a number in [" << min << ", " << max << "]";
    throw std::invalid_argument(m.str());
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> opt;
  bool interrupted = false;
  const std::vector<std::string> known{"plant-log", "fc-log", "out",         "scenario",    "airframe",    "gains",
                                       "rate-hz",   "mode",   "wall-time-s", "log-rate-hz", "state-source"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--interrupted") {
      interrupted = true;
      continue;
    }
    if (a.rfind("--", 0) != 0 || std::find(known.begin(), known.end(), a.substr(2)) == known.end()) {
      return usage("unknown argument '" + a + "'; see --help");
    }
    if (i + 1 >= argc) {
      return usage(a + " needs a value");
    }
    opt[a.substr(2)] = argv[++i];
  }
  for (const char* required : {"plant-log", "fc-log", "out", "scenario", "airframe", "gains", "rate-hz"}) {
    if (opt.count(required) == 0) {
      return usage(std::string("--") + required + " is required");
    }
  }
  double rate_hz = 0.0;
  double log_rate_hz = 500.0;
  double wall_time_s = -1.0;
  try {
    rate_hz = number("rate-hz", opt["rate-hz"], 10.0, 1e6);
    if (opt.count("log-rate-hz")) {
      log_rate_hz = number("log-rate-hz", opt["log-rate-hz"], 1e-3, 1e6);
    }
    if (opt.count("wall-time-s")) {
      wall_time_s = number("wall-time-s", opt["wall-time-s"], 0.0, 1e7);
    }
    if (opt.count("mode") && opt["mode"] != "lockstep" && opt["mode"] != "realtime") {
      throw std::invalid_argument("--mode = '" + opt["mode"] + "' is not one of: lockstep, realtime");
    }
    if (opt.count("state-source") && opt["state-source"] != "truth" && opt["state-source"] != "estimate") {
      throw std::invalid_argument("--state-source = '" + opt["state-source"] + "' is not one of: truth, estimate");
    }
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  }
  const std::filesystem::path out_dir(opt["out"]);
  std::error_code exists_ec;
  const bool out_existed = std::filesystem::is_directory(out_dir, exists_ec);
  // On failure the output folder is left as it was found: no .partial files, and no folder
  // if this run created it.
  auto clean_up = [&] {
    std::error_code ec;
    std::filesystem::remove(out_dir / "log.csv.partial", ec);
    std::filesystem::remove(out_dir / "summary.json.partial", ec);
    if (!out_existed && std::filesystem::is_empty(out_dir, ec)) {
      std::filesystem::remove(out_dir, ec);
    }
  };
  try {
    const ScenarioSpec spec = find_scenario(opt["scenario"]);
    const Table plant = read_csv(opt["plant-log"]);
    const Table fc = read_csv(opt["fc-log"]);
    const std::string& pf = opt["plant-log"];
    const std::string& ff = opt["fc-log"];

    std::map<std::uint32_t, std::size_t> fc_by_seq;
    const std::size_t fc_seq = fc.column("seq", ff);
    for (std::size_t i = 0; i < fc.rows.size(); ++i) {
      fc_by_seq[static_cast<std::uint32_t>(fc.rows[i][fc_seq])] = i;
    }
    auto p = [&](const char* name) { return plant.column(name, pf); };
    auto f = [&](const char* name) { return fc.column(name, ff); };
    const std::size_t p_seq = p("seq"), p_t = p("t_s"), p_x = p("x_m"), p_vx = p("vx_m_s"), p_roll = p("roll_rad"),
                      p_droll = p("droll_rad_s"), p_u1 = p("U1_Nm"), p_f1 = p("F1_Nm"), p_w1 = p("omega1");
    const std::size_t f_xref = f("x_ref_m"), f_rollref = f("roll_ref_rad"), f_ud = f("U1_demand_Nm"),
                      f_fh = f("F1_hat"), f_th = f("theta_hat_roll"), f_eta = f("eta_hat_roll"), f_s = f("S_roll"),
                      f_wc = f("omega1_cmd"), f_sat = f("sat_roll");
    // The controller's setpoint is in its state's frame; with --mission-frame arming that frame's
    // origin sits mission_offset from the mission's (MissionFrame, firmware/app/setpoint_source.hpp).
    // The truth is scored against the mission itself: where the vehicle is relative to where it
    // stood at arming (the plant holds it at the mission's start point until then), as in
    // windhover-sim.
    const std::size_t f_offset = f("mission_offset_x_m");

    Summary summary;
    summary.scenario = spec.name;
    summary.airframe = opt["airframe"];
    summary.gains = opt["gains"];
    summary.fidelity = "full";
    summary.state_source = opt.count("state-source") != 0 ? opt["state-source"] : "truth";
    summary.control_rate_hz = rate_hz;
    summary.settle_s = spec.settle_s;
    Metrics metrics(spec.settle_s);
    {
      bool any = false;
      for (const std::vector<double>& row : plant.rows) {
        any = any || fc_by_seq.count(static_cast<std::uint32_t>(row[p_seq])) != 0;
      }
      if (!any) {
        throw std::runtime_error("no step of " + ff + " matches a state of " + pf + ": did the controller fly at all?");
      }
    }
    std::error_code ec;
    if (!out_existed && !std::filesystem::create_directories(out_dir, ec)) {
      throw std::runtime_error("cannot create the output folder " + out_dir.string() + ": " + ec.message());
    }
    const std::filesystem::path log_tmp = out_dir / "log.csv.partial";
    std::FILE* log = std::fopen(log_tmp.c_str(), "w");
    if (log == nullptr) {
      throw std::runtime_error("cannot create " + log_tmp.string() + ": " + std::strerror(errno));
    }
    std::fprintf(log, "%s\n", log_header().c_str());
    const auto log_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(rate_hz / log_rate_hz)));
    const std::vector<double>* controller = nullptr;
    std::uint64_t joined = 0;
    std::uint64_t held = 0;
    double last_t = 0.0;
    for (const std::vector<double>& row : plant.rows) {
      const auto seq = static_cast<std::uint32_t>(row[p_seq]);
      const auto it = fc_by_seq.find(seq);
      if (it != fc_by_seq.end()) {
        controller = &fc.rows[it->second];
        ++joined;
      } else if (controller != nullptr) {
        ++held;  // no command computed from this state: the last one still acts
      }
      if (controller == nullptr) {
        continue;  // before the controller's first flown step
      }
      if (summary.diverged) {
        break;  // as windhover-sim: the metrics end where the flight diverged
      }
      const std::vector<double>& c = *controller;
      StepRecord r;
      r.t_s = row[p_t];
      last_t = r.t_s;
      for (int i = 0; i < 3; ++i) {
        const auto k = static_cast<std::size_t>(i);
        r.position_m(i) = row[p_x + k];
        r.velocity_m_s(i) = row[p_vx + k];
        r.attitude_rad(i) = row[p_roll + k];
        r.euler_rate_rad_s(i) = row[p_droll + k];
      }
      for (std::size_t i = 0; i < 4; ++i) {
        r.reference[i] = c[f_xref + i] - (i < 3 ? c[f_offset + i] : 0.0);
        r.u_applied[i] = row[p_u1 + i];
        r.u_demand[i] = c[f_ud + i];
        r.rotor_speed_rad_s[i] = row[p_w1 + i];
        r.rotor_command_rad_s[i] = c[f_wc + i];
      }
      r.attitude_reference = {c[f_rollref], c[f_rollref + 1]};
      for (std::size_t i = 0; i < 6; ++i) {
        r.f_true[i] = row[p_f1 + i];
        r.f_hat[i] = c[f_fh + i];
        r.theta_hat[i] = c[f_th + i];
        r.eta_hat[i] = c[f_eta + i];
        r.surface[i] = c[f_s + i];
      }
      for (std::size_t i = 0; i < 5; ++i) {
        r.saturation[i] = c[f_sat + i] != 0.0;
      }
      metrics.record(r);
      if (seq % log_every == 0) {
        write_log_row(log, r);
      }
      if (!summary.diverged) {
        const std::string why = divergence_reason(r);
        if (!why.empty()) {
          summary.diverged = true;
          summary.diverged_reason = why;
          summary.diverged_at_s = r.t_s;
        }
      }
      ++summary.steps;
    }
    std::fclose(log);
    std::filesystem::rename(log_tmp, out_dir / "log.csv");
    if (controller == nullptr) {
      throw std::runtime_error("no step of " + ff + " matches a state of " + pf + ": did the controller fly at all?");
    }
    metrics.fill(summary);
    const std::vector<double>& last = *controller;
    for (std::size_t i = 0; i < 6; ++i) {
      summary.eta_hat_final[i] = last[f_eta + i];
      summary.theta_hat_final[i] = last[f_th + i];
    }
    summary.duration_s = last_t;
    if (wall_time_s >= 0.0) {
      summary.wall_time_s = wall_time_s;
      summary.realtime_factor = summary.wall_time_s > 0 ? last_t / summary.wall_time_s : 0.0;
    }
    nlohmann::json j = summary_to_json(summary);
    j["interrupted"] = interrupted;
    j["sil"] = {{"mode", opt.count("mode") ? opt["mode"] : "unknown"},
                {"plant_steps", plant.rows.size()},
                {"controller_steps", fc.rows.size()},
                {"joined_steps", joined},
                {"steps_without_a_new_command", held}};
    {
      std::ofstream s(out_dir / "summary.json.partial");
      s << j.dump(2) << "\n";
    }
    std::filesystem::rename(out_dir / "summary.json.partial", out_dir / "summary.json");
    std::cout << summary_table(summary);
    if (summary.metric_samples == 0) {
      std::cerr << "windhover-sil-report: no metrics: " << metrics_absent_reason(summary) << "\n";
    }
    std::cout << "joined " << joined << " controller steps to " << plant.rows.size() << " plant steps (" << held
              << " plant steps without a new command); wrote " << (out_dir / "log.csv").string() << " and "
              << (out_dir / "summary.json").string() << "\n";
    return summary.diverged ? 1 : 0;
  } catch (const std::exception& e) {
    clean_up();
    std::cerr << "windhover-sil-report: " << e.what() << "\n";
    return 2;
  }
}
