#include "sil/sim/gain_file.hpp"


#include "sil/config/airframe.hpp"

namespace windhover::sil {
namespace {

// Adapts JsonFieldReader to the three callback shapes of for_each_controller_field().
struct GainFieldReader {
  JsonFieldReader& reader;

  void operator()(const char* key, float& field, double min, double max) const { reader(key, field, min, max); }
  void operator()(const char* key, bool& field) const { reader(key, field, 0.0, 1.0); }
  template <typename Enum, std::size_t N>
  void operator()(const char* key, Enum& field, const std::array<const char*, N>& names) const {
    std::array<EnumName<Enum>, N> table{};
    for (std::size_t i = 0; i < N; ++i) {
      table[i] = EnumName<Enum>{names[i], static_cast<Enum>(i)};
    }
    reader.enumeration(key, field, table);
  }
};

}  // namespace

GainSet parse_gains(const nlohmann::json& document, const std::string& context) {
  GainSet gains;
  read_json_fields(document, context, KeyPolicy::kKeepDefaults, [&](JsonFieldReader& reader) {
    reader.text("name", gains.name);
    reader.text("notes", gains.notes);
    control::for_each_controller_field(gains.config, GainFieldReader{reader});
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
