// windhover-sim: the paper's controller against the simulated plant, in one process.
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
#include "sil/sim/summary_json.hpp"

namespace {

using namespace windhover::sil;

constexpr int kExitUsage = 2;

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
        std::cout << s.name << ": " << s.description << " (" << s.default_airframe << ", "
                  << s.default_rate_hz << " Hz, " << s.duration_s << " s)\n";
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

  try {
    const std::filesystem::path out_dir(options.out_dir);
    std::filesystem::create_directories(out_dir);
    const std::filesystem::path log_path = out_dir / "log.csv";
    const std::filesystem::path log_tmp = out_dir / "log.csv.partial";
    std::FILE* log = config.log_rate_hz > 0.0 ? std::fopen(log_tmp.c_str(), "w") : nullptr;
    if (config.log_rate_hz > 0.0 && log == nullptr) {
      std::cerr << "windhover-sim: cannot create " << log_tmp << "; check that the folder is writable\n";
      return kExitUsage;
    }
    const Summary summary = run_closed_loop(config, log);
    if (log != nullptr) {
      std::fclose(log);
      std::filesystem::rename(log_tmp, log_path);
    }
    write_atomically(out_dir / "summary.json", summary_to_json(summary).dump(2) + "\n");
    std::cout << summary_table(summary);
    std::cout << "wrote " << (log != nullptr ? log_path.string() + " and " : std::string()) << (out_dir / "summary.json").string()
              << "\n";
    return summary.diverged ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "windhover-sim: " << e.what() << "\n";
    return kExitUsage;
  }
}
