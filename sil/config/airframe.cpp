#include "sil/config/airframe.hpp"

#include "firmware/control/vehicle_params_check.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>

#ifndef WINDHOVER_SIL_CONFIG_SOURCE_DIR
#error "WINDHOVER_SIL_CONFIG_SOURCE_DIR must be defined by the build (sil/config/CMakeLists.txt)"
#endif
#ifndef WINDHOVER_SIL_CONFIG_INSTALL_DIR
#error "WINDHOVER_SIL_CONFIG_INSTALL_DIR must be defined by the build (sil/config/CMakeLists.txt)"
#endif

namespace windhover::sil {

Airframe parse_airframe(const nlohmann::json& document, const std::string& context) {
  Airframe airframe;
  read_json_fields(document, context, KeyPolicy::kAllRequired,
                   [&airframe](JsonFieldReader& reader) { visit_airframe(reader, airframe); });
  const control::ConfigIssue issue = control::validate(airframe.params);
  if (!issue.ok()) {
    throw ConfigError(format_issue(context, issue));
  }
  return airframe;
}

Airframe load_airframe(const std::filesystem::path& file) {
  const std::string context = "airframe '" + file.string() + "'";
  return parse_airframe(parse_json_file(file, context), context);
}

std::vector<std::filesystem::path> config_search_dirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("WINDHOVER_CONFIG_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  }
  dirs.emplace_back(WINDHOVER_SIL_CONFIG_SOURCE_DIR);
  dirs.emplace_back(WINDHOVER_SIL_CONFIG_INSTALL_DIR);
  return dirs;
}

std::vector<std::string> available_config_files(const std::string& folder) {
  std::set<std::string> names;
  for (const std::filesystem::path& dir : config_search_dirs()) {
    std::error_code ec;
    const std::filesystem::path files = dir / folder;
    if (!std::filesystem::is_directory(files, ec)) {
      continue;
    }
    for (const auto& entry : std::filesystem::directory_iterator(files, ec)) {
      if (entry.is_regular_file(ec) && entry.path().extension() == ".json") {
        names.insert(entry.path().stem().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

std::filesystem::path find_config_file(const std::string& folder, const std::string& kind, const std::string& name) {
  std::error_code ec;
  const std::filesystem::path as_path(name);
  if (as_path.extension() == ".json" && std::filesystem::is_regular_file(as_path, ec)) {
    return as_path;
  }
  std::string searched;
  for (const std::filesystem::path& dir : config_search_dirs()) {
    const std::filesystem::path candidate = dir / folder / (name + ".json");
    if (std::filesystem::is_regular_file(candidate, ec)) {
      return candidate;
    }
    searched += (searched.empty() ? "" : ", ") + (dir / folder).string();
  }
  std::string available;
  for (const std::string& n : available_config_files(folder)) {
    available += (available.empty() ? "" : ", ") + n;
  }
  throw ConfigError(kind + " '" + name + "' not found in " + searched + "; available: " +
                    (available.empty() ? "(none)" : available) + " (or give the path of a .json file)");
}

}  // namespace windhover::sil
