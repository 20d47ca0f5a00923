#include "sil/compare/pid_gains.hpp"

#include "sil/config/airframe.hpp"

namespace windhover::sil {

PidGainSet parse_pid_gains(const nlohmann::json& document, const std::string& context) {
  PidGainSet gains;
  read_json_fields(document, context, KeyPolicy::kAllRequired, [&](JsonFieldReader& reader) {
    reader.text("name", gains.name);
    reader.text("notes", gains.notes);
    control::for_each_pid_field(gains.config, ConfigVisitorReader{reader});
  });
  const control::ConfigIssue issue = control::validate(gains.config);
  if (!issue.ok()) {
    throw ConfigError(format_issue(context, issue));
  }
  return gains;
}

PidGainSet load_pid_gains(const std::filesystem::path& file) {
  const std::string context = "PID gains '" + file.string() + "'";
  return parse_pid_gains(parse_json_file(file, context), context);
}

std::vector<std::string> available_pid_gains() { return available_config_files("pid"); }

std::filesystem::path find_pid_gains(const std::string& name) { return find_config_file("pid", "PID gains", name); }

}  // namespace windhover::sil
