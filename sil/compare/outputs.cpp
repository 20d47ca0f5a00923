#include "sil/compare/outputs.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "sil/compare/report.hpp"
#include "sil/compare/results_csv.hpp"
#include "sil/config/json_fields.hpp"

namespace windhover::sil {
namespace {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      throw std::runtime_error("cannot write " + tmp.string() + "; check that the folder is writable");
    }
  }
  std::filesystem::rename(tmp, path);
}

std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";
  for (const char c : p.string()) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

}  // namespace

std::string write_campaign(const std::filesystem::path& dir, const CampaignSpec& spec, const Shard& shard,
                           std::uint64_t total_jobs, const std::vector<RunResult>& results) {
  std::filesystem::create_directories(dir);
  write_atomically(dir / "results.csv", results_csv(results));
  write_atomically(dir / "campaign.json", campaign_to_json(spec, shard, total_jobs).dump(2) + "\n");
  if (shard.count != 1) {
    return "";
  }
  const std::vector<CellStats> cells = aggregate(results);
  TableContext context;
  context.seed = spec.seed;
  context.runs = spec.runs;
  context.jobs = total_jobs;
  for (const ControllerKind k : spec.controllers) {
    context.controllers.emplace_back(controller_name(k));
  }
  context.state_source = state_source_name(spec.state_source);
  context.sensors = sensors_label(spec.state_source, spec.sensors);
  const std::string table = markdown_report(cells, context);
  write_atomically(dir / "summary.csv", summary_csv(cells));
  write_atomically(dir / "table.md", table);
  return table;
}

MergedCampaign read_shards(const std::vector<std::filesystem::path>& dirs) {
  MergedCampaign merged;
  std::vector<CampaignFile> files;
  for (const std::filesystem::path& dir : dirs) {
    const std::filesystem::path json_path = dir / "campaign.json";
    const std::string context = json_path.string();
    CampaignFile f;
    try {
      f = campaign_from_json(parse_json_file(json_path, context), context);
    } catch (const std::runtime_error& e) {  // ConfigError (unreadable JSON) or a bad field
      throw MergeError(e.what());
    }
    if (!files.empty()) {
      const CampaignFile& first = files.front();
      const std::string first_name = (dirs.front() / "campaign.json").string();
      if (!(f.spec == first.spec) || f.jobs != first.jobs) {
        throw MergeError(context + " and " + first_name +
                         " describe different campaigns (seed, runs, controllers, scenarios, airframes, rates, "
                         "duration, state source or sensors differ); only shards of one campaign can be merged");
      }
      if (f.shard.count != first.shard.count) {
        throw MergeError(context + " is shard " + std::to_string(f.shard.index) + "/" + std::to_string(f.shard.count) +
                         " but " + first_name + " is of " + std::to_string(first.shard.count) + " shards");
      }
      for (std::size_t k = 0; k < files.size(); ++k) {
        if (files[k].shard.index == f.shard.index) {
          throw MergeError(context + " and " + (dirs[k] / "campaign.json").string() + " are both shard " +
                           std::to_string(f.shard.index) + "/" + std::to_string(f.shard.count));
        }
      }
    }
    files.push_back(f);
    std::vector<RunResult> rows;
    try {
      rows = read_results_csv(dir / "results.csv");
    } catch (const std::runtime_error& e) {
      throw MergeError(e.what());
    }
    for (RunResult& r : rows) {
      if (!f.shard.contains(r.job)) {
        throw MergeError((dir / "results.csv").string() + ": flight " + std::to_string(r.job) +
                         " does not belong to shard " + std::to_string(f.shard.index) + "/" +
                         std::to_string(f.shard.count));
      }
      merged.results.push_back(std::move(r));
    }
  }
  const CampaignFile& first = files.front();
  if (files.size() != first.shard.count) {
    std::string missing;
    for (std::uint64_t i = 0; i < first.shard.count; ++i) {
      if (std::none_of(files.begin(), files.end(), [&](const CampaignFile& f) { return f.shard.index == i; })) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(first.shard.count);
      }
    }
    throw MergeError("shards missing: " + missing);
  }
  std::stable_sort(merged.results.begin(), merged.results.end(),
                   [](const RunResult& a, const RunResult& b) { return a.job < b.job; });
  const std::vector<Job> jobs = enumerate_jobs(first.spec);
  if (jobs.size() != first.jobs) {
    throw MergeError("the shards list " + std::to_string(first.jobs) + " flights but this version enumerates " +
                     std::to_string(jobs.size()) + " for their campaign; merge with the version that flew them");
  }
  for (std::size_t i = 0; i < merged.results.size(); ++i) {
    const RunResult& r = merged.results[i];
    if (r.job != i) {
      throw MergeError(r.job > i ? "flight " + std::to_string(i) + " is missing (its shard's results.csv is incomplete)"
                                 : "flight " + std::to_string(r.job) + " appears twice");
    }
    const Job& j = jobs[i];
    if (r.scenario != j.scenario->name || r.airframe != j.airframe || r.rate_hz != j.rate_hz ||
        r.controller != controller_name(j.controller) || r.run != j.run ||
        r.state_source != state_source_name(first.spec.state_source) ||
        r.sensors != sensors_label(first.spec.state_source, first.spec.sensors)) {
      throw MergeError("flight " + std::to_string(i) + " in the shards is " + r.scenario + "/" + r.airframe + "/" +
                       r.controller + " but this version's flight " + std::to_string(i) + " is " + j.scenario->name +
                       "/" + j.airframe + "/" + controller_name(j.controller) + " (or flew on " + r.state_source + "/" +
                       r.sensors + " in a campaign on " + state_source_name(first.spec.state_source) + "/" +
                       sensors_label(first.spec.state_source, first.spec.sensors) + ")");
    }
  }
  if (merged.results.size() != jobs.size()) {
    throw MergeError("flights " + std::to_string(merged.results.size()) + " to " + std::to_string(jobs.size() - 1) +
                     " are missing (a shard's results.csv is incomplete)");
  }
  merged.spec = first.spec;
  merged.jobs = first.jobs;
  return merged;
}

std::string draw_figures(const std::filesystem::path& dir) {
  const std::filesystem::path script(WINDHOVER_COMPARE_PLOT_SCRIPT);
  const std::filesystem::path python("/usr/bin/python3");
  std::error_code ec;
  if (!std::filesystem::exists(python, ec)) {
    return "/usr/bin/python3 not found (apt-get install -y python3 python3-matplotlib)";
  }
  if (!std::filesystem::exists(script, ec)) {
    return script.string() + " not found";
  }
  const std::string command = quoted(python) + " " + quoted(script) + " " + quoted(dir) + " >&2";
  const int status = std::system(command.c_str());
  if (status != 0) {
    return "the plot script failed (status " + std::to_string(status) +
           "); draw the figures later with: " + python.string() + " " + script.string() + " " + dir.string();
  }
  return "";
}

}  // namespace windhover::sil
