#include "sil/sim/gain_file.hpp"

#include "sil/config/airframe.hpp"

namespace windhover::sil {

GainSet parse_gains(const nlohmann::json& document, const std::string& context) {
  GainSet gains;
  read_json_fields(document, context, KeyPolicy::kKeepDefaults, [&](JsonFieldReader& reader) {
    reader.text("name", gains.name);
    reader.text("notes", gains.notes);
    control::for_each_controller_field(gains.config, ConfigVisitorReader{reader});
  });
  const control::ConfigIssue issue = control::validate(gains.config);
  if (!issue.ok()) {
    throw ConfigError(format_issue(context, issue));
  }
  return gains;
}

GainSet load_gains(const std::filesystem::path& file) {
  const std::string context = "gains '" + file.string() + "'";
  return parse_gains(parse_json_file(file, context), context);
}

std::vector<std::string> available_gains() { return available_config_files("gains"); }

std::filesystem::path find_gains(const std::string& name) { return find_config_file("gains", "gains", name); }

}  // namespace windhover::sil
