#include "tools/param-reference/reference.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "boards/linux/fc_options.hpp"
#include "sil/can/plant_param_docs.hpp"

namespace windhover::tools {

namespace {

// Every unit suffix the field lists use, as the name spells it and as it reads; the longest
// suffix that ends the name at a word boundary wins ("_m_s2" before "_s").
struct UnitSuffix {
  std::string_view suffix;
  std::string_view unit;
};
constexpr std::array kUnitSuffixes{
    UnitSuffix{"m_s2_at_1000_rad_s", "m/s² at 1000 rad/s"},
    UnitSuffix{"rad_s_at_1000_rad_s", "rad/s at 1000 rad/s"},
    UnitSuffix{"rad_s2_sqrt_hz", "rad/s²/√Hz"},
    UnitSuffix{"rad_s_sqrt_hz", "rad/s/√Hz"},
    UnitSuffix{"m_s2_sqrt_hz", "m/s²/√Hz"},
    UnitSuffix{"m_s3_sqrt_hz", "m/s³/√Hz"},
    UnitSuffix{"m_s_sqrt_hz", "m/s/√Hz"},
    UnitSuffix{"Pa_sqrt_s", "Pa/√s"},
    UnitSuffix{"N_s2_m2", "N·s²/m²"},
    UnitSuffix{"V_s_rad", "V·s/rad"},
    UnitSuffix{"kg_m2", "kg·m²"},
    UnitSuffix{"Nm_s2", "N·m·s²"},
    UnitSuffix{"N_s2", "N·s²"},
    UnitSuffix{"rad_s", "rad/s"},
    UnitSuffix{"m_s2", "m/s²"},
    UnitSuffix{"per_s", "1/s"},
    UnitSuffix{"m_s", "m/s"},
    UnitSuffix{"K_W", "K/W"},
    UnitSuffix{"periods", "loop periods"},
    UnitSuffix{"steps", "steps"},
    UnitSuffix{"gauss", "gauss"},
    UnitSuffix{"ohm", "Ω"},
    UnitSuffix{"rad", "rad"},
    UnitSuffix{"kg", "kg"},
    UnitSuffix{"hz", "Hz"},
    UnitSuffix{"us", "µs"},
    UnitSuffix{"Pa", "Pa"},
    UnitSuffix{"m", "m"},
    UnitSuffix{"s", "s"},
    UnitSuffix{"V", "V"},
    UnitSuffix{"K", "K"},
};

std::string escape_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c;
    }
  }
  return out;
}

std::string kind_name(app::ParamKind kind) {
  switch (kind) {
    case app::ParamKind::kReal:
      return "real";
    case app::ParamKind::kInteger:
      return "integer";
    case app::ParamKind::kBoolean:
      return "boolean";
    case app::ParamKind::kChoice:
      return "choice";
  }
  return "?";
}

// The choices' names of every flight-controller parameter, by index (empty for the others),
// from the same walk the table makes.
struct ChoiceCollector {
  std::vector<std::vector<std::string>>* out;
  template <typename Number>
  void operator()(app::ParamGroup /*g*/, const char* /*key*/, Number& /*field*/, double /*min*/, double /*max*/) const {
    out->emplace_back();
  }
  template <typename Enum, std::size_t N>
  void operator()(app::ParamGroup /*g*/, const char* /*key*/, Enum& /*field*/,
                  const std::array<const char*, N>& names) const {
    out->emplace_back(names.begin(), names.end());
  }
  void operator()(app::ParamGroup /*g*/, const char* /*key*/, bool& /*field*/) const { out->emplace_back(); }
};

std::vector<std::vector<std::string>> fc_choice_names() {
  std::vector<std::vector<std::string>> names;
  app::ParamSet s{};
  app::detail::for_each_param_field(s, ChoiceCollector{&names});
  return names;
}

// Description and unit of one parameter; one error line when not exactly one entry matches.
void describe(std::span<const app::ParamDoc> docs, ReferenceRow& row, std::vector<std::string>& errors,
              std::string_view doc_file) {
  const std::vector<const app::ParamDoc*> found = matching_docs(docs, row.name);
  if (found.size() != 1) {
    errors.push_back(row.name + ": " + std::to_string(found.size()) + " descriptions in " + std::string(doc_file) +
                     " (want exactly 1)");
  }
  row.unit = unit_from_name(row.name);
  if (!found.empty()) {
    row.description = found.front()->description;
    if (found.front()->unit != nullptr) {
      row.unit = found.front()->unit;
    }
  }
}

// min, max and default cells of a number, a flag or a choice.
void fill_values(ReferenceRow& row, app::ParamKind kind, double min, double max, double def,
                 const std::vector<std::string>& choices) {
  row.type = kind_name(kind);
  switch (kind) {
    case app::ParamKind::kBoolean:
      row.default_value = def != 0.0 ? "true" : "false";
      return;
    case app::ParamKind::kChoice: {
      row.type += ":";
      for (std::size_t i = 0; i < choices.size(); ++i) {
        row.type += (i == 0 ? " " : ", ") + std::to_string(i) + " " + choices[i];
      }
      const auto index = static_cast<std::size_t>(def);
      row.default_value = format_whole(def) + (index < choices.size() ? " (" + choices[index] + ")" : "");
      row.min = format_whole(min);
      row.max = format_whole(max);
      return;
    }
    case app::ParamKind::kInteger:
      row.default_value = format_whole(def);
      row.min = format_whole(min);
      row.max = format_whole(max);
      return;
    case app::ParamKind::kReal:
      row.default_value = format_number(def);
      row.min = format_number(min);
      row.max = format_number(max);
      return;
  }
}

std::string table_text(const std::vector<ReferenceRow>& rows) {
  std::string out =
      "| Index | Name | Unit | Type | Min | Max | Default | Applies | Description |\n"
      "| ---: | --- | --- | --- | ---: | ---: | ---: | --- | --- |\n";
  for (const ReferenceRow& r : rows) {
    out += "| " + std::to_string(r.index) + " | `" + r.name + "` | " + escape_cell(r.unit) + " | " +
           escape_cell(r.type) + " | " + r.min + " | " + r.max + " | " + escape_cell(r.default_value) + " | " +
           r.applies + " | " + escape_cell(r.description) + " |\n";
  }
  return out;
}

std::string hex64(std::uint64_t v) {
  std::array<char, 19> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%016llx", static_cast<unsigned long long>(v));
  return buf.data();
}

}  // namespace

std::string unit_from_name(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  const std::string_view last = dot == std::string_view::npos ? name : name.substr(dot + 1);
  const UnitSuffix* best = nullptr;
  for (const UnitSuffix& u : kUnitSuffixes) {
    // The suffix must follow an underscore: "rate_hz" has one, the gain "h" does not.
    if (last.size() > u.suffix.size() && last.ends_with(u.suffix) && last[last.size() - u.suffix.size() - 1] == '_' &&
        (best == nullptr || u.suffix.size() > best->suffix.size())) {
      best = &u;
    }
  }
  return best == nullptr ? std::string{} : std::string(best->unit);
}

std::vector<const app::ParamDoc*> matching_docs(std::span<const app::ParamDoc> docs, std::string_view name) {
  std::vector<const app::ParamDoc*> found;
  for (const app::ParamDoc& d : docs) {
    if (app::param_doc_matches(d.pattern, name)) {
      found.push_back(&d);
    }
  }
  return found;
}

std::string format_number(double value) {
  std::array<char, 64> buf{};
  const auto as_float = static_cast<float>(value);
  const auto r = static_cast<double>(as_float) == value ? std::to_chars(buf.data(), buf.data() + buf.size(), as_float)
                                                        : std::to_chars(buf.data(), buf.data() + buf.size(), value);
  // "1e+06" reads as "1e6", "4.887e-05" as "4.887e-5": the lists' own spelling.
  std::string text(buf.data(), r.ptr);
  const std::size_t e = text.find('e');
  if (e != std::string::npos) {
    std::size_t digits = e + 1;
    std::string sign;
    if (digits < text.size() && (text[digits] == '+' || text[digits] == '-')) {
      sign = text[digits] == '-' ? "-" : "";
      ++digits;
    }
    while (digits + 1 < text.size() && text[digits] == '0') {
      ++digits;
    }
    text = text.substr(0, e + 1) + sign + text.substr(digits);
  }
  return text;
}

std::string format_whole(double value) { return std::to_string(static_cast<long long>(value)); }

std::vector<ReferenceRow> fc_rows(const app::ParamTable& table, std::vector<std::string>& errors) {
  const std::vector<std::vector<std::string>> choices = fc_choice_names();
  std::vector<ReferenceRow> rows;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const app::ParamInfo& p = table.info(i);
    ReferenceRow row;
    row.index = i;
    row.name = std::string(p.name_view());
    fill_values(row, p.kind, p.min, p.max, p.default_value,
                i < choices.size() ? choices[i] : std::vector<std::string>{});
    row.applies = p.apply == app::ParamApply::kLive ? "live" : "disarmed";
    describe(app::kFcParamDocs, row, errors, "firmware/app/param_docs.hpp");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ReferenceRow> plant_rows(const sil::PlantParamTable& table, std::vector<std::string>& errors) {
  std::vector<ReferenceRow> rows;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const sil::PlantParamInfo& p = table.info(i);
    ReferenceRow row;
    row.index = i;
    row.name = std::string(p.name_view());
    fill_values(row, p.kind, p.min, p.max, p.default_value, {});
    row.applies = p.apply == sil::PlantParamApply::kLive ? "live" : "restart";
    describe(sil::kPlantParamDocs, row, errors, "sil/can/plant_param_docs.hpp");
    rows.push_back(std::move(row));
  }
  return rows;
}

app::ParamSet fc_reference_defaults() {
  boards::linux_board::FcOptions o = boards::linux_board::parse_fc_options({});
  control::VehicleParams<float> airframe;
  control::ControllerConfig gains;
  if (!boards::linux_board::load_compiled(o, airframe, gains)) {
    throw std::runtime_error("the compiled-in airframe '" + o.airframe + "' or gain set '" + o.gains +
                             "' does not load");
  }
  return boards::linux_board::param_defaults(o, airframe, gains);
}

sil::PlantParamSet plant_reference_defaults() { return sil::PlantParamSet{}; }

std::string render_reference(std::vector<std::string>& errors) {
  const boards::linux_board::FcOptions o = boards::linux_board::parse_fc_options({});
  const app::ParamTable fc(fc_reference_defaults());
  const sil::PlantParamTable plant(plant_reference_defaults());
  const std::vector<ReferenceRow> fc_table = fc_rows(fc, errors);
  const std::vector<ReferenceRow> plant_table = plant_rows(plant, errors);

  std::string out = "# Parameter reference\n\n";
  out += "Generated by tools/param-reference from the nodes' own parameter tables; do not edit. Regenerate with `" +
         std::string(kReferenceCommand) + "`.\n\n";
  out +=
      "Every parameter the two nodes serve over `uavcan.protocol.param.GetSet`, in index order (the index a "
      "GetSet by index uses). How the tables are built, checked, staged and stored: docs/parameters.md. "
      "Names are as sent on the bus. Unit: the one the name's suffix carries, or the field's declared unit; "
      "empty where the code declares none (ratios, gates, gains in the unit of the sliding surface). Min and "
      "max are the field list's range, which a set must meet (`control::check_range`); a set must also pass "
      "the whole-configuration check, which the table cannot show. Reals travel as float.\n\n";

  out += "## Flight controller (`windhover-fc`, node " + std::to_string(o.node_id) + ")\n\n";
  out += std::to_string(fc.size()) + " parameters; names hash " + hex64(fc.names_hash()) +
         " (the stored form's, docs/parameters.md). Default: what `windhover-fc` starts from with no stored set "
         "and no options: airframe `" +
         o.airframe + "` and its gain set, `--rate-hz " + format_number(o.rate_hz) + "`, `--telemetry-every " +
         std::to_string(o.telemetry_every_steps) + "`, `--stale-limit-periods " + format_number(o.stale_limit_periods) +
         "`, `--mag-declination-deg " + format_number(o.mag_declination_deg) +
         "`. Applies: `live` at the next step boundary, armed or not; `disarmed` refused unless the loop is "
         "disarmed (docs/parameters.md, \"Safety rule\").\n\n";
  out += table_text(fc_table);

  out += "\n## Plant node (`windhover-plant`, node 20)\n\n";
  out += std::to_string(plant.size()) + " parameters; names hash " + hex64(plant.names_hash()) +
         ". Default: what `windhover-plant` starts from with no stored set, without `--noise`, `--esc-timeout-ms` "
         "and `--esc-status-hz` (the models' own values). Applies: `live` at the next step boundary; `restart` "
         "stored, in force after a restart (docs/parameters.md, \"The plant node's parameters\").\n\n";
  out += table_text(plant_table);
  return out;
}

}  // namespace windhover::tools
