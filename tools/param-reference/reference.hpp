// The parameter reference (docs/parameters-reference.md): one Markdown table per node, made from
// the nodes' own parameter tables (app::ParamTable, sil::PlantParamTable) with their defaults as
// the binaries build them, and the host-only descriptions beside the field lists
// (firmware/app/param_docs.hpp, sil/can/plant_param_docs.hpp). PX4 generates its parameter pages
// from its parameter definitions the same way; app.param_reference_current keeps the committed
// file equal to what this prints.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/app/param_docs.hpp"
#include "firmware/app/params.hpp"
#include "sil/can/plant_params.hpp"

namespace windhover::tools {

// What regenerates the committed file (printed in its header and by the check's failure).
inline constexpr std::string_view kReferenceCommand = "cmake --build build/host-release --target param-reference";

// The unit a name's suffix carries ("_rad_s" -> "rad/s", "_N_s2_m2" -> "N·s²/m²"); empty when the
// name ends in none of the suffixes the lists use (ratios, chi-square gates, gains, factors).
[[nodiscard]] std::string unit_from_name(std::string_view name);

// The entries of `docs` whose pattern matches `name` (app::param_doc_matches).
[[nodiscard]] std::vector<const app::ParamDoc*> matching_docs(std::span<const app::ParamDoc> docs,
                                                              std::string_view name);

// Shortest text that reads back as the same value: a float's digits when the value is a float
// (every real of the flight controller), a double's otherwise.
// Exponents without sign or leading zeros ("1e6", "4.887e-5").
[[nodiscard]] std::string format_number(double value);
// A whole number (integers, choices) in full.
[[nodiscard]] std::string format_whole(double value);

struct ReferenceRow {
  std::size_t index{0};
  std::string name;
  std::string unit;
  std::string type;
  std::string min;
  std::string max;
  std::string default_value;
  std::string applies;
  std::string description;
};

// Rows of the flight controller's and the plant's tables, in index order. `errors` gets one line
// for every parameter without exactly one description.
[[nodiscard]] std::vector<ReferenceRow> fc_rows(const app::ParamTable& table, std::vector<std::string>& errors);
[[nodiscard]] std::vector<ReferenceRow> plant_rows(const sil::PlantParamTable& table, std::vector<std::string>& errors);

// The defaults the binaries start from: windhover-fc with no options (its compiled-in airframe and
// gains through boards/linux's param_defaults), windhover-plant without --noise and --esc-*
// (the models' own values). Throws std::runtime_error if the compiled-in set does not load.
[[nodiscard]] app::ParamSet fc_reference_defaults();
[[nodiscard]] sil::PlantParamSet plant_reference_defaults();

// The whole file. `errors` as above; the text is only meant to be written when it stays empty.
[[nodiscard]] std::string render_reference(std::vector<std::string>& errors);

}  // namespace windhover::tools
