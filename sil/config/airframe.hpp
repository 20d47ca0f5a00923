// Airframes as JSON files (sil/config/airframes/<name>.json), loaded strictly into
// control::VehicleParams<double>.
//
// A file holds "name", "source" (citation) and "notes" (assumptions) strings, "frame": "plus" | "x",
// and every key of control::for_each_vehicle_field(), all required. After the per-key checks the
// whole set goes through control::validate() (ranges and cross-field checks).
#pragma once

#include "firmware/control/vehicle_params.hpp"
#include "sil/config/json_fields.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace windhover::sil {

inline constexpr std::array<EnumName<control::FrameType>, 2> kFrameNames{
    {{"plus", control::FrameType::kPlus}, {"x", control::FrameType::kX}}};

struct Airframe {
  std::string name;
  std::string source;
  std::string notes;
  control::VehicleParams<double> params;
};

// Visits every field of an airframe with a JsonFieldReader-like callback.
template <typename Reader>
void visit_airframe(Reader& reader, Airframe& airframe) {
  reader.text("name", airframe.name);
  reader.text("source", airframe.source);
  reader.text("notes", airframe.notes);
  reader.enumeration("frame", airframe.params.frame, kFrameNames);
  control::for_each_vehicle_field(airframe.params, reader);
}

// Throws ConfigError; messages start with "airframe '<file>'".
[[nodiscard]] Airframe load_airframe(const std::filesystem::path& file);
[[nodiscard]] Airframe parse_airframe(const nlohmann::json& document, const std::string& context);

// Where config files are looked for, in order: $WINDHOVER_CONFIG_DIR (if set), the source tree's
// sil/config (compiled in), the installed share/windhover/config.
[[nodiscard]] std::vector<std::filesystem::path> config_search_dirs();

// Names (file stems) of the .json files in `folder` (airframes, gains, pid) of the search
// directories, sorted, without duplicates.
[[nodiscard]] std::vector<std::string> available_config_files(const std::string& folder);

// "os4" -> <dir>/<folder>/os4.json in the first search directory that has it; a path to an
// existing .json file is returned as it is. Throws ConfigError naming `kind` ("airframe", "gains"),
// the folders searched and the available names.
[[nodiscard]] std::filesystem::path find_config_file(const std::string& folder, const std::string& kind,
                                                     const std::string& name);

// Names (file stems) of the airframes found in the search directories, sorted, without duplicates.
[[nodiscard]] inline std::vector<std::string> available_airframes() { return available_config_files("airframes"); }

// "os4" -> <dir>/airframes/os4.json in the first search directory that has it. A path to an
// existing .json file is returned as it is. Throws ConfigError listing the available names.
[[nodiscard]] inline std::filesystem::path find_airframe(const std::string& name) {
  return find_config_file("airframes", "airframe", name);
}

[[nodiscard]] inline Airframe load_airframe_by_name(const std::string& name) {
  return load_airframe(find_airframe(name));
}

}  // namespace windhover::sil
