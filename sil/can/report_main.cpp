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
#include <optional>
#include <sstream>
#include <stdexcept>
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

struct Options {
  std::map<std::string, std::string> opt;  // --NAME VALUE, by NAME
  bool interrupted{false};
  double rate_hz{0.0};
  double log_rate_hz{500.0};
  double wall_time_s{-1.0};  // < 0: not given
};

// The command line; std::nullopt with the exit status when it is done (--help, or a usage error).
std::optional<Options> parse_options(int argc, char** argv, int& status) {
  Options o;
  const std::vector<std::string> known{"plant-log", "fc-log", "out",         "scenario",    "airframe",    "gains",
                                       "rate-hz",   "mode",   "wall-time-s", "log-rate-hz", "state-source"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      status = 0;
      return std::nullopt;
    }
    if (a == "--interrupted") {
      o.interrupted = true;
      continue;
    }
    if (a.rfind("--", 0) != 0 || std::find(known.begin(), known.end(), a.substr(2)) == known.end()) {
      status = usage("unknown argument '" + a + "'; see --help");
      return std::nullopt;
    }
    if (i + 1 >= argc) {
      status = usage(a + " needs a value");
      return std::nullopt;
    }
    o.opt[a.substr(2)] = argv[++i];
  }
  for (const char* required : {"plant-log", "fc-log", "out", "scenario", "airframe", "gains", "rate-hz"}) {
    if (o.opt.count(required) == 0) {
      status = usage(std::string("--") + required + " is required");
      return std::nullopt;
    }
  }
  try {
    o.rate_hz = number("rate-hz", o.opt["rate-hz"], 10.0, 1e6);
    if (o.opt.count("log-rate-hz")) {
      o.log_rate_hz = number("log-rate-hz", o.opt["log-rate-hz"], 1e-3, 1e6);
    }
    if (o.opt.count("wall-time-s")) {
      o.wall_time_s = number("wall-time-s", o.opt["wall-time-s"], 0.0, 1e7);
    }
    if (o.opt.count("mode") && o.opt["mode"] != "lockstep" && o.opt["mode"] != "realtime") {
      throw std::invalid_argument("--mode = '" + o.opt["mode"] + "' is not one of: lockstep, realtime");
    }
    if (o.opt.count("state-source") && o.opt["state-source"] != "truth" && o.opt["state-source"] != "estimate") {
      throw std::invalid_argument("--state-source = '" + o.opt["state-source"] + "' is not one of: truth, estimate");
    }
  } catch (const std::invalid_argument& e) {
    status = usage(e.what());
    return std::nullopt;
  }
  return o;
}

// Where each field of a StepRecord is in the two logs (the first column of each group; the rest
// follow in order).
struct Columns {
  std::size_t p_seq, p_t, p_x, p_vx, p_roll, p_droll, p_u1, p_f1, p_w1;
  std::size_t f_xref, f_rollref, f_ud, f_fh, f_th, f_eta, f_s, f_wc, f_sat;
  // The controller's setpoint is in its state's frame; with --mission-frame arming that frame's
  // origin sits mission_offset from the mission's (MissionFrame, firmware/app/setpoint_source.hpp).
  // The truth is scored against the mission itself: where the vehicle is relative to where it
  // stood at arming (the plant holds it at the mission's start point until then), as in
  // windhover-sim.
  std::size_t f_offset;
};

Columns find_columns(const Table& plant, const std::string& pf, const Table& fc, const std::string& ff) {
  auto p = [&](const char* name) { return plant.column(name, pf); };
  auto f = [&](const char* name) { return fc.column(name, ff); };
  return Columns{p("seq"),
                 p("t_s"),
                 p("x_m"),
                 p("vx_m_s"),
                 p("roll_rad"),
                 p("droll_rad_s"),
                 p("U1_Nm"),
                 p("F1_Nm"),
                 p("omega1"),
                 f("x_ref_m"),
                 f("roll_ref_rad"),
                 f("U1_demand_Nm"),
                 f("F1_hat"),
                 f("theta_hat_roll"),
                 f("eta_hat_roll"),
                 f("S_roll"),
                 f("omega1_cmd"),
                 f("sat_roll"),
                 f("mission_offset_x_m")};
}

// One joined step: the truth from the plant's row, what the controller computed from its row.
StepRecord joined_record(const std::vector<double>& row, const std::vector<double>& c, const Columns& k) {
  StepRecord r;
  r.t_s = row[k.p_t];
  for (int i = 0; i < 3; ++i) {
    const auto j = static_cast<std::size_t>(i);
    r.position_m(i) = row[k.p_x + j];
    r.velocity_m_s(i) = row[k.p_vx + j];
    r.attitude_rad(i) = row[k.p_roll + j];
    r.euler_rate_rad_s(i) = row[k.p_droll + j];
  }
  for (std::size_t i = 0; i < 4; ++i) {
    r.reference[i] = c[k.f_xref + i] - (i < 3 ? c[k.f_offset + i] : 0.0);
    r.u_applied[i] = row[k.p_u1 + i];
    r.u_demand[i] = c[k.f_ud + i];
    r.rotor_speed_rad_s[i] = row[k.p_w1 + i];
    r.rotor_command_rad_s[i] = c[k.f_wc + i];
  }
  r.attitude_reference = {c[k.f_rollref], c[k.f_rollref + 1]};
  for (std::size_t i = 0; i < 6; ++i) {
    r.f_true[i] = row[k.p_f1 + i];
    r.f_hat[i] = c[k.f_fh + i];
    r.theta_hat[i] = c[k.f_th + i];
    r.eta_hat[i] = c[k.f_eta + i];
    r.surface[i] = c[k.f_s + i];
  }
  for (std::size_t i = 0; i < 5; ++i) {
    r.saturation[i] = c[k.f_sat + i] != 0.0;
  }
  return r;
}

struct Joined {
  const std::vector<double>* last_controller{nullptr};  // the controller's last row that acted
  std::uint64_t joined{0};                              // plant steps with a command from their state
  std::uint64_t held{0};                                // plant steps on the last command
  double last_t_s{0.0};
};

// Walks the plant's steps, each with the controller row computed from its state (or the last one,
// still acting), into the metrics, the summary's divergence and the log (every log_every-th
// sequence); as windhover-sim, the metrics end where the flight diverged.
Joined join_steps(const Table& plant, const Table& fc, const std::map<std::uint32_t, std::size_t>& fc_by_seq,
                  const Columns& k, std::uint64_t log_every, Metrics& metrics, Summary& summary, std::FILE* log) {
  Joined j;
  for (const std::vector<double>& row : plant.rows) {
    const auto seq = static_cast<std::uint32_t>(row[k.p_seq]);
    const auto it = fc_by_seq.find(seq);
    if (it != fc_by_seq.end()) {
      j.last_controller = &fc.rows[it->second];
      ++j.joined;
    } else if (j.last_controller != nullptr) {
      ++j.held;  // no command computed from this state: the last one still acts
    }
    if (j.last_controller == nullptr) {
      continue;  // before the controller's first flown step
    }
    if (summary.diverged) {
      break;
    }
    const StepRecord r = joined_record(row, *j.last_controller, k);
    j.last_t_s = r.t_s;
    metrics.record(r);
    if (seq % log_every == 0) {
      write_log_row(log, r);
    }
    const std::string why = divergence_reason(r);
    if (!why.empty()) {
      summary.diverged = true;
      summary.diverged_reason = why;
      summary.diverged_at_s = r.t_s;
    }
    ++summary.steps;
  }
  return j;
}

// Runs the report; throws std::runtime_error with what is wrong.
int report(Options& o, const std::filesystem::path& out_dir, bool out_existed) {
  const ScenarioSpec spec = find_scenario(o.opt["scenario"]);
  const std::string& pf = o.opt["plant-log"];
  const std::string& ff = o.opt["fc-log"];
  const Table plant = read_csv(pf);
  const Table fc = read_csv(ff);

  std::map<std::uint32_t, std::size_t> fc_by_seq;
  const std::size_t fc_seq = fc.column("seq", ff);
  for (std::size_t i = 0; i < fc.rows.size(); ++i) {
    fc_by_seq[static_cast<std::uint32_t>(fc.rows[i][fc_seq])] = i;
  }
  const Columns k = find_columns(plant, pf, fc, ff);
  const auto matches = [&](const std::vector<double>& row) {
    return fc_by_seq.count(static_cast<std::uint32_t>(row[k.p_seq])) != 0;
  };
  const std::string no_match = "no step of " + ff + " matches a state of " + pf + ": did the controller fly at all?";
  if (std::none_of(plant.rows.begin(), plant.rows.end(), matches)) {
    throw std::runtime_error(no_match);
  }

  Summary summary;
  summary.scenario = spec.name;
  summary.airframe = o.opt["airframe"];
  summary.gains = o.opt["gains"];
  summary.fidelity = "full";
  summary.state_source = o.opt.count("state-source") != 0 ? o.opt["state-source"] : "truth";
  summary.control_rate_hz = o.rate_hz;
  summary.settle_s = spec.settle_s;
  Metrics metrics(spec.settle_s);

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
  const auto log_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(o.rate_hz / o.log_rate_hz)));
  const Joined j = join_steps(plant, fc, fc_by_seq, k, log_every, metrics, summary, log);
  std::fclose(log);
  std::filesystem::rename(log_tmp, out_dir / "log.csv");
  if (j.last_controller == nullptr) {
    throw std::runtime_error(no_match);
  }

  metrics.fill(summary);
  const std::vector<double>& last = *j.last_controller;
  for (std::size_t i = 0; i < 6; ++i) {
    summary.eta_hat_final[i] = last[k.f_eta + i];
    summary.theta_hat_final[i] = last[k.f_th + i];
  }
  summary.duration_s = j.last_t_s;
  if (o.wall_time_s >= 0.0) {
    summary.wall_time_s = o.wall_time_s;
    summary.realtime_factor = summary.wall_time_s > 0 ? j.last_t_s / summary.wall_time_s : 0.0;
  }
  nlohmann::json doc = summary_to_json(summary);
  doc["interrupted"] = o.interrupted;
  doc["sil"] = {{"mode", o.opt.count("mode") ? o.opt["mode"] : "unknown"},
                {"plant_steps", plant.rows.size()},
                {"controller_steps", fc.rows.size()},
                {"joined_steps", j.joined},
                {"steps_without_a_new_command", j.held}};
  {
    std::ofstream s(out_dir / "summary.json.partial");
    s << doc.dump(2) << "\n";
  }
  std::filesystem::rename(out_dir / "summary.json.partial", out_dir / "summary.json");
  std::cout << summary_table(summary);
  if (summary.metric_samples == 0) {
    std::cerr << "windhover-sil-report: no metrics: " << metrics_absent_reason(summary) << "\n";
  }
  std::cout << "joined " << j.joined << " controller steps to " << plant.rows.size() << " plant steps (" << j.held
            << " plant steps without a new command); wrote " << (out_dir / "log.csv").string() << " and "
            << (out_dir / "summary.json").string() << "\n";
  return summary.diverged ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int status = 0;
  std::optional<Options> o = parse_options(argc, argv, status);
  if (!o) {
    return status;
  }
  const std::filesystem::path out_dir(o->opt["out"]);
  std::error_code exists_ec;
  const bool out_existed = std::filesystem::is_directory(out_dir, exists_ec);
  try {
    return report(*o, out_dir, out_existed);
  } catch (const std::exception& e) {
    // On failure the output folder is left as it was found: no .partial files, and no folder
    // if this run created it.
    std::error_code ec;
    std::filesystem::remove(out_dir / "log.csv.partial", ec);
    std::filesystem::remove(out_dir / "summary.json.partial", ec);
    if (!out_existed && std::filesystem::is_empty(out_dir, ec)) {
      std::filesystem::remove(out_dir, ec);
    }
    std::cerr << "windhover-sil-report: " << e.what() << "\n";
    return 2;
  }
}
