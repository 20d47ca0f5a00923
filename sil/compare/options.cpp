#include "sil/compare/options.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <system_error>

namespace windhover::sil {
namespace {

constexpr std::uint64_t kMaxRuns = 100000;
constexpr std::uint64_t kMaxThreads = 256;

std::string one_of(const std::string& option, const std::string& text, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (text == a) {
      return text;
    }
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw UsageError(option + ": '" + text + "' is not one of: " + list);
}

std::vector<std::string> split_list(const std::string& option, const std::string& text) {
  std::vector<std::string> items;
  std::string::size_type start = 0;
  while (true) {
    const std::string::size_type comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) {
      throw UsageError(option + ": empty item in '" + text + "'; give a comma-separated list without spaces");
    }
    items.push_back(item);
    if (comma == std::string::npos) {
      return items;
    }
    start = comma + 1;
  }
}

std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t min, std::uint64_t max) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc{} || r.ptr != text.data() + text.size() || v < min || v > max) {
    throw UsageError(option + ": '" + text + "' is not an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "]");
  }
  return v;
}

std::string names_of_scenarios() {
  std::string out;
  for (const ComparisonScenario& s : comparison_scenarios()) {
    out += (out.empty() ? "" : ", ") + s.name;
  }
  return out;
}

std::string names_of_controllers() {
  std::string out;
  for (const char* n : kControllerNames) {
    out += (out.empty() ? "" : ", ") + std::string(n);
  }
  return out;
}

template <typename T>
void reject_duplicates(const std::string& option, const std::vector<T>& items, const std::vector<std::string>& text) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (items[i] == items[j]) {
        throw UsageError(option + ": '" + text[i] + "' is listed twice");
      }
    }
  }
}

}  // namespace

CompareOptions parse_compare_options(const std::vector<std::string>& args) {
  CompareOptions o;
  for (const ComparisonScenario& s : comparison_scenarios()) {
    o.campaign.scenarios.push_back(s.name);
  }
  bool scenarios_given = false;
  std::string sensors;  // empty: not given
  std::size_t i = 0;
  if (!args.empty() && args[0] == "merge") {
    o.mode = CompareMode::kMerge;
    i = 1;
  }
  const auto value = [&](const std::string& option) -> std::string {
    if (i + 1 >= args.size()) {
      throw UsageError(option + " needs a value; see --help");
    }
    return args[++i];
  };
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool merge = o.mode == CompareMode::kMerge;
    if (a == "--help" || a == "-h") {
      o.mode = CompareMode::kHelp;
      return o;
    }
    if (a == "--out") {
      o.out_dir = value(a);
    } else if (a == "--no-plots") {
      o.plots = false;
    } else if (merge && !a.starts_with("-")) {
      o.inputs.push_back(a);
    } else if (merge) {
      throw UsageError("merge: unknown option '" + a + "'; merge takes --out DIR, --no-plots and the shard folders");
    } else if (a == "--list") {
      o.mode = CompareMode::kList;
    } else if (a == "--runs") {
      o.campaign.runs = parse_count(a, value(a), 1, kMaxRuns);
    } else if (a == "--seed") {
      o.campaign.seed = parse_count(a, value(a), 0, UINT64_MAX);
    } else if (a == "--jobs") {
      o.threads = static_cast<unsigned>(parse_count(a, value(a), 1, kMaxThreads));
    } else if (a == "--controllers") {
      const std::string text = value(a);
      const std::vector<std::string> names = split_list(a, text);
      o.campaign.controllers.clear();
      for (const std::string& n : names) {
        try {
          o.campaign.controllers.push_back(parse_controller(n));
        } catch (const std::invalid_argument& e) {
          throw UsageError(a + ": " + e.what());
        }
      }
      reject_duplicates(a, o.campaign.controllers, names);
    } else if (a == "--scenarios") {
      const std::vector<std::string> names = split_list(a, value(a));
      for (const std::string& n : names) {
        try {
          (void)find_comparison_scenario(n);
        } catch (const std::invalid_argument& e) {
          throw UsageError(a + ": " + e.what());
        }
      }
      reject_duplicates(a, names, names);
      scenarios_given = true;
      o.campaign.scenarios.clear();  // kept in the canonical order of comparison_scenarios()
      for (const ComparisonScenario& s : comparison_scenarios()) {
        if (std::find(names.begin(), names.end(), s.name) != names.end()) {
          o.campaign.scenarios.push_back(s.name);
        }
      }
    } else if (a == "--airframes") {
      o.campaign.airframes = split_list(a, value(a));
      reject_duplicates(a, o.campaign.airframes, o.campaign.airframes);
    } else if (a == "--rates") {
      o.campaign.rates = split_list(a, value(a));
      reject_duplicates(a, o.campaign.rates, o.campaign.rates);
      for (const std::string& r : o.campaign.rates) {
        CampaignSpec probe;
        probe.rates = {r};
        try {
          (void)resolve_rates(probe, comparison_scenarios().front());
        } catch (const std::invalid_argument& e) {
          throw UsageError(a + ": " + e.what());
        }
      }
    } else if (a == "--duration-s") {
      const std::string text = value(a);
      double s = 0.0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), s);
      if (r.ec != std::errc{} || r.ptr != text.data() + text.size() || !(s >= 0.5 && s <= 3600.0)) {
        throw UsageError(a + ": '" + text + "' is not a number of seconds in [0.5, 3600]");
      }
      o.campaign.duration_s = s;
    } else if (a == "--shard") {
      const std::string text = value(a);
      const std::string::size_type slash = text.find('/');
      const std::string bad = a + ": '" + text + "' is not I/N with 0 <= I < N (e.g. --shard 0/4 ... 3/4)";
      if (slash == std::string::npos) {
        throw UsageError(bad);
      }
      try {
        o.shard.count = parse_count(a, text.substr(slash + 1), 1, kMaxRuns * 1000);
        o.shard.index = parse_count(a, text.substr(0, slash), 0, o.shard.count - 1);
      } catch (const UsageError&) {
        throw UsageError(bad);
      }
    } else if (a == "--state-source") {
      o.campaign.state_source = parse_state_source(one_of(a, value(a), {"truth", "estimate"}));
    } else if (a == "--sensors") {
      sensors = one_of(a, value(a), {"outdoor", "indoor"});
    } else if (a == "--progress") {
      o.progress = ProgressMode::kForced;
    } else if (a == "--no-progress") {
      o.progress = ProgressMode::kOff;
    } else {
      throw UsageError("unknown option '" + a + "'; see --help");
    }
  }
  if (o.mode == CompareMode::kList) {
    return o;
  }
  if (!sensors.empty() && o.campaign.state_source != StateSource::kEstimate) {
    throw UsageError("--sensors " + sensors +
                     " applies to flights on the estimate; add --state-source estimate (or drop --sensors)");
  }
  if (o.campaign.state_source == StateSource::kEstimate) {
    o.campaign.sensors = sensors.empty() ? SensorProfile::kOutdoor : parse_sensor_profile(sensors);
    std::vector<std::string> kept;
    for (const std::string& name : o.campaign.scenarios) {
      if (flies_on_estimate(find_comparison_scenario(name))) {
        kept.push_back(name);
      } else if (scenarios_given) {
        throw UsageError("--scenarios: '" + name +
                         "' puts noise and delay on the true state; with --state-source estimate the noise and "
                         "latency are the simulated sensors' own (drop it, or fly --state-source truth)");
      }
    }
    o.campaign.scenarios = kept;
  }
  if (o.out_dir.empty()) {
    throw UsageError("--out DIR is required (the folder for results.csv, summary.csv, table.md and figures/)");
  }
  if (o.mode == CompareMode::kMerge && o.inputs.empty()) {
    throw UsageError("merge: give the output folders of the shards (windhover-compare merge --out DIR SHARD_DIR...)");
  }
  return o;
}

std::string compare_usage() {
  return "usage: windhover-compare --out DIR [options]\n"
         "       windhover-compare merge --out DIR [--no-plots] SHARD_DIR...\n"
         "\n"
         "Flies every controller on every scenario, airframe and control rate, for Monte Carlo runs\n"
         "0..N-1, prints the Markdown tables and writes DIR/results.csv (one row per flight),\n"
         "DIR/summary.csv (per cell), DIR/table.md, DIR/campaign.json and DIR/figures/*.png.\n"
         "Run r's plant draws, turbulence and noise come from (--seed, r) only, so shards flown\n"
         "anywhere and merged give the same files as one run.\n"
         "\n"
         "options:\n"
         "  --out DIR            output folder (created if missing)\n"
         "  --runs N             Monte Carlo runs, 1 to 100000 (default 10)\n"
         "  --seed N             campaign seed (default 1)\n"
         "  --controllers LIST   comma-separated, from: " +
         names_of_controllers() +
         " (default all)\n"
         "  --scenarios LIST     comma-separated, from: " +
         names_of_scenarios() +
         "\n"
         "                       (default all)\n"
         "  --airframes LIST     airframes with gains/<name>.json and pid/<name>.json (default iris,os4)\n"
         "  --rates LIST         control rates in Hz (10 to 1000000) or 'native', the scenario's own\n"
         "                       rate (default 400,1000,native: paper also at 5000 Hz)\n"
         "  --duration-s S       replaces every scenario's flight time, 0.5 to 3600\n"
         "  --state-source S     what every controller flies on: truth (the plant's state; noise-delay adds\n"
         "                       noise and delay to it) or estimate (the on-board estimator on simulated raw\n"
         "                       sensors, its own instance and seeded sensors per flight, aligned during a 5 s\n"
         "                       preflight; a flight whose estimate is not flyable ends as a failsafe).\n"
         "                       Default truth. On the estimate the campaign flies every scenario but\n"
         "                       noise-delay, and a flight costs 2 to 3x the truth's (EKF at the IMU rate, preflight)\n"
         "  --sensors P          estimate only: outdoor (IMU, barometer, magnetometer, GNSS; default) or\n"
         "                       indoor (the same with motion capture instead of GNSS)\n"
         "  --shard I/N          fly only the flights whose index mod N is I (0 <= I < N), then merge\n"
         "  --jobs N             threads, 1 to 256 (default: the number of cores)\n"
         "  --progress           always draw the progress bar on stderr\n"
         "  --no-progress        never draw it (default: on a terminal, once a run takes 2 s)\n"
         "  --no-plots           do not draw DIR/figures (tools/compare/plot_compare.py)\n"
         "  --list               list the controllers and scenarios\n"
         "  --help               this text\n"
         "\n"
         "merge: reads the shards' campaign.json and results.csv, checks that they are the shards\n"
         "0..N-1 of one campaign with every flight exactly once, and writes DIR as one run would.\n";
}

}  // namespace windhover::sil
