// Controller gain files (sil/config/gains/<name>.json): a partial overlay on the defaults of
// control::ControllerConfig (the paper's values). Keys are the dotted paths of
// control::for_each_controller_field(), nested in JSON: {"roll": {"c1": 15, "adaptation":
// {"projection": true}}, "observer": {"b": {"z": 3}}}. Unknown keys, wrong types and values out of
// range are errors that name the key (ConfigError); the result passes control::validate().
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "firmware/control/controller_config.hpp"
#include "sil/config/json_fields.hpp"

namespace windhover::sil {

struct GainSet {
  std::string name;
  std::string notes;
  control::ControllerConfig config;
};

// Throws ConfigError; messages start with "gains '<file>'".
[[nodiscard]] GainSet load_gains(const std::filesystem::path& file);
[[nodiscard]] GainSet parse_gains(const nlohmann::json& document, const std::string& context);

// "paper" -> <dir>/gains/paper.json in the first config search directory that has it; a path to
// an existing .json file is returned as it is. Throws ConfigError listing the available names.
[[nodiscard]] std::filesystem::path find_gains(const std::string& name);
[[nodiscard]] std::vector<std::string> available_gains();

}  // namespace windhover::sil
