// PID gain files (sil/config/pid/<airframe>.json) for control::PidCascade, read strictly with the
// generic loader of sil/config/json_fields.hpp: every key of control::for_each_pid_field() is
// required (a PID set is complete or it is wrong), unknown keys, wrong types and values out of
// range are errors naming the key, and the result passes control::validate(). Nested JSON objects
// name the dotted keys: {"rate": {"roll": {"p": 12.6}}} is "rate.roll.p".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "firmware/control/pid_cascade.hpp"
#include "sil/config/json_fields.hpp"

namespace windhover::sil {

struct PidGainSet {
  std::string name;
  std::string notes;
  control::PidConfig config;
};

// Throws ConfigError; messages start with "PID gains '<file>'".
[[nodiscard]] PidGainSet load_pid_gains(const std::filesystem::path& file);
[[nodiscard]] PidGainSet parse_pid_gains(const nlohmann::json& document, const std::string& context);

// "iris" -> <dir>/pid/iris.json in the first config search directory (config_search_dirs()) that
// has it; a path to an existing .json file is returned as it is. Throws ConfigError listing the
// available names.
[[nodiscard]] std::filesystem::path find_pid_gains(const std::string& name);
[[nodiscard]] std::vector<std::string> available_pid_gains();

}  // namespace windhover::sil
