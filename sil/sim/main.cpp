// windhover-sim: the paper's controller against the simulated plant, in one process.
#include <signal.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/gain_file.hpp"
#include "sil/sim/sim_options.hpp"
#include "sil/sim/step_ulog.hpp"
#include "sil/sim/summary_json.hpp"
#include "windhover/build_revision.hpp"

namespace {

using namespace windhover::sil;

constexpr int kExitUsage = 2;

// SIGINT / SIGTERM end the run after the current step: log.csv is closed whole and summary.json
// says "interrupted": true. A second signal of the same kind kills at once (SA_RESETHAND).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int signal) { g_signal = signal; }

void catch_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  action.sa_flags = static_cast<int>(SA_RESETHAND | SA_RESTART);  // SA_RESTART: no write is cut by EINTR
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The output folder, created on demand; on failure it is left as it was found: the .partial
// files removed, and the folder itself if this run created it and nothing else is in it.
class OutputFolder {
 public:
  explicit OutputFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}
  void create() {
    std::error_code ec;
    existed_ = std::filesystem::is_directory(dir_, ec);
    if (!existed_ && !std::filesystem::create_directories(dir_, ec)) {
      throw std::runtime_error("cannot create the output folder " + dir_.string() + ": " + ec.message() +
                               "; give --out a folder you can write to");
    }
  }
  void clean_up() const {
    std::error_code ec;
    std::filesystem::remove(dir_ / "log.csv.partial", ec);
    std::filesystem::remove(dir_ / "log.ulg.partial", ec);
    std::filesystem::remove(dir_ / "summary.json.partial", ec);
    if (!existed_ && std::filesystem::is_empty(dir_, ec)) {
      std::filesystem::remove(dir_, ec);
    }
  }
  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  bool existed_{true};
};

// Writes `text` to `path` through a temporary file, so a reader never sees half a file.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) {
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::filesystem::rename(tmp, path);
}

// log.ulg's definitions: what flew (information) and every setting of the flight (parameters:
// the flown gains and airframe, the loop at the flight's rate, the estimator's defaults).
std::unique_ptr<StepUlog> open_step_ulog(const std::string& path, const SimOptions& options, const RunConfig& config) {
  windhover::app::ParamSet set;
  set.controller = config.gains;
  set.airframe = config.airframe.cast<float>();
  set.loop.rate_hz = static_cast<float>(config.rate_hz);
  const windhover::app::ParamTable params(set);
  const std::vector<std::pair<std::string, std::string>> info{{"sys_name", "Windhover"},
                                                              {"ver_sw", windhover::build::kVcsRevisionText},
                                                              {"sys_toolchain", "windhover-sim"},
                                                              {"scenario", options.scenario},
                                                              {"airframe", config.airframe_name},
                                                              {"gains", config.gains_name},
                                                              {"state_source", options.state_source},
                                                              {"seed", std::to_string(options.seed)}};
  std::string error;
  std::unique_ptr<StepUlog> log = StepUlog::open(path, info, params, error);
  if (!log) std::cerr << "windhover-sim: " << error << "\n";
  return log;
}

// Rows the file sink had no room for (the disk did not keep up): the file marks each gap with a
// dropout message; say so, since the CSV has those rows.
void report_ulog_drops(const StepUlog& log) {
  const windhover::hal::posix::UlogSinkCounters c = log.sink_counters();
  if (c.dropped_messages > 0) {
    std::cerr << "windhover-sim: log.ulg lost " << c.dropped_messages << " rows in " << c.dropouts
              << " gaps (the disk did not keep up; log.csv has them)\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  SimOptions options;
  RunConfig config;
  try {
    options = parse_sim_options(std::vector<std::string>(argv + 1, argv + argc));
    if (options.help) {
      std::cout << sim_usage();
      return 0;
    }
    if (options.list) {
      for (const ScenarioSpec& s : scenarios()) {
        std::cout << s.name << ": " << s.description << " (" << s.default_airframe << ", " << s.default_rate_hz
                  << " Hz, " << s.duration_s << " s)\n";
      }
      return 0;
    }
    config = make_run_config(options);
  } catch (const UsageError& e) {
    std::cerr << "windhover-sim: " << e.what() << "\n";
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << "windhover-sim: " << e.what() << "\n";
    return kExitUsage;
  }

  OutputFolder out(options.out_dir);
  std::FILE* log = nullptr;
  try {
    out.create();
    const std::filesystem::path& out_dir = out.path();
    const std::filesystem::path log_path = out_dir / "log.csv";
    const std::filesystem::path log_tmp = out_dir / "log.csv.partial";
    log = config.log_rate_hz > 0.0 ? std::fopen(log_tmp.c_str(), "w") : nullptr;
    if (config.log_rate_hz > 0.0 && log == nullptr) {
      std::cerr << "windhover-sim: cannot create " << log_tmp << "; check that the folder is writable\n";
      out.clean_up();
      return kExitUsage;
    }
    std::FILE* estimate_log = nullptr;
    const std::filesystem::path estimate_path = out_dir / "estimate.csv";
    const std::filesystem::path estimate_tmp = out_dir / "estimate.csv.partial";
    if (config.state_source == StateSource::kEstimate && log != nullptr) {
      estimate_log = std::fopen(estimate_tmp.c_str(), "w");
      if (estimate_log == nullptr) {
        std::fclose(log);
        std::cerr << "windhover-sim: cannot create " << estimate_tmp << "; check that the folder is writable\n";
        out.clean_up();
        return kExitUsage;
      }
      config.estimate_log_csv = estimate_log;
    }
    // log.ulg: the same rows as log.csv, for the ULog tools (docs/ulog.md).
    const std::filesystem::path ulog_path = out_dir / "log.ulg";
    const std::filesystem::path ulog_tmp = out_dir / "log.ulg.partial";
    std::unique_ptr<StepUlog> ulog;
    if (log != nullptr) {
      ulog = open_step_ulog(ulog_tmp.string(), options, config);
      if (!ulog) {
        std::fclose(log);
        if (estimate_log != nullptr) std::fclose(estimate_log);
        out.clean_up();
        return kExitUsage;
      }
      config.on_log_row = [&ulog](const StepRecord& r) { ulog->row(r); };
    }
    catch_stop_signals();
    config.stop_requested = [] { return g_signal != 0; };
    const Summary summary = run_closed_loop(config, log);
    if (ulog) {
      std::string error;
      if (!ulog->close(error)) throw std::runtime_error(error);
      report_ulog_drops(*ulog);
      std::filesystem::rename(ulog_tmp, ulog_path);
    }
    const bool wrote_log = log != nullptr;
    if (log != nullptr) {
      const bool written = std::ferror(log) == 0;
      const bool closed = std::fclose(log) == 0;
      log = nullptr;
      if (!written || !closed) {
        throw std::runtime_error("cannot write " + log_tmp.string() + " (disk full?)");
      }
      std::filesystem::rename(log_tmp, log_path);
    }
    if (estimate_log != nullptr) {
      const bool written = std::ferror(estimate_log) == 0;
      const bool closed = std::fclose(estimate_log) == 0;
      if (!written || !closed) {
        throw std::runtime_error("cannot write " + estimate_tmp.string() + " (disk full?)");
      }
      std::filesystem::rename(estimate_tmp, estimate_path);
    }
    const int signal = g_signal;
    nlohmann::json j = summary_to_json(summary);
    j["interrupted"] = signal != 0;
    if (signal != 0) {
      j["interrupted_by"] = signal == SIGINT ? "SIGINT" : "SIGTERM";
      j["interrupted_at_s"] = static_cast<double>(summary.steps) / config.rate_hz;
    }
    write_atomically(out_dir / "summary.json", j.dump(2) + "\n");
    std::cout << summary_table(summary);
    if (summary.metric_samples == 0) {
      std::cerr << "windhover-sim: no metrics: " << metrics_absent_reason(summary) << "\n";
    }
    if (signal != 0) {
      std::cout << "interrupted by " << (signal == SIGINT ? "SIGINT" : "SIGTERM") << " after "
                << static_cast<double>(summary.steps) / config.rate_hz << " s of " << config.duration_s
                << " s; the files cover the flight up to there\n";
    }
    std::cout << "wrote " << (wrote_log ? log_path.string() + " and " + ulog_path.string() + " and " : std::string())
              << (estimate_log != nullptr ? estimate_path.string() + " and " : std::string())
              << (out_dir / "summary.json").string() << "\n";
    if (signal != 0) {
      return 128 + signal;  // as a shell reports a program stopped by that signal
    }
    return summary.diverged ? 1 : 0;
  } catch (const std::exception& e) {
    if (log != nullptr) {
      std::fclose(log);
    }
    out.clean_up();
    std::cerr << "windhover-sim: " << e.what() << "\n";
    return kExitUsage;
  }
}
