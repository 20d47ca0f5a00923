// The parameter reference (tools/param-reference, docs/parameters-reference.md): every parameter
// of both nodes has exactly one description and no description is left over, units come from
// the names' suffixes or the fields' declared units, and the rows are the tables' own.
#include "tools/param-reference/reference.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "sil/can/plant_param_docs.hpp"

namespace windhover::tools {
namespace {

std::vector<std::string> fc_names() {
  const app::ParamTable table(fc_reference_defaults());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    names.emplace_back(table.info(i).name_view());
  }
  return names;
}

std::vector<std::string> plant_names() {
  const sil::PlantParamTable table(plant_reference_defaults());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    names.emplace_back(table.info(i).name_view());
  }
  return names;
}

// Each name matches exactly one entry; each entry matches at least one name; one line each.
void expect_docs_cover(std::span<const app::ParamDoc> docs, const std::vector<std::string>& names) {
  std::set<const app::ParamDoc*> used;
  for (const std::string& name : names) {
    const std::vector<const app::ParamDoc*> found = matching_docs(docs, name);
    EXPECT_EQ(found.size(), 1U) << name << " needs exactly one description";
    used.insert(found.begin(), found.end());
  }
  for (const app::ParamDoc& d : docs) {
    EXPECT_TRUE(used.count(&d) == 1) << "description '" << d.pattern << "' matches no parameter: remove it";
    const std::string text = d.description;
    EXPECT_GE(text.size(), 8U) << d.pattern;
    EXPECT_EQ(text.find('\n'), std::string::npos) << d.pattern << ": one line";
  }
}

TEST(ParamReference, EveryFlightControllerParameterHasExactlyOneDescription) {
  const std::vector<std::string> names = fc_names();
  ASSERT_EQ(names.size(), 191U);
  expect_docs_cover(app::kFcParamDocs, names);
}

TEST(ParamReference, EveryPlantParameterHasExactlyOneDescription) {
  const std::vector<std::string> names = plant_names();
  ASSERT_EQ(names.size(), 48U);
  expect_docs_cover(sil::kPlantParamDocs, names);
}

TEST(ParamReference, PatternStandsForOneWholeComponent) {
  EXPECT_TRUE(app::param_doc_matches("ctrl.*.c1", "ctrl.roll.c1"));
  EXPECT_FALSE(app::param_doc_matches("ctrl.*.c1", "ctrl.roll.adaptation.c1"));
  EXPECT_FALSE(app::param_doc_matches("ctrl.*.c1", "ctrl..c1"));
  EXPECT_FALSE(app::param_doc_matches("ctrl.*.c1", "ctrl.roll.c12"));
  EXPECT_FALSE(app::param_doc_matches("ctrl.*.h", "ctrl.roll.rho"));
  EXPECT_TRUE(app::param_doc_matches("loop.rate_hz", "loop.rate_hz"));
  EXPECT_FALSE(app::param_doc_matches("loop.rate_hz", "loop.rate_hz2"));
}

TEST(ParamReference, UnitComesFromTheNamesSuffix) {
  EXPECT_EQ(unit_from_name("loop.rate_hz"), "Hz");
  EXPECT_EQ(unit_from_name("ctrl.tilt_max_rad"), "rad");
  EXPECT_EQ(unit_from_name("loop.limits.max_rate_rad_s"), "rad/s");
  EXPECT_EQ(unit_from_name("airframe.torque_coeff_Nm_s2"), "N·m·s²");
  EXPECT_EQ(unit_from_name("airframe.drag_x_N_s2_m2"), "N·s²/m²");
  EXPECT_EQ(unit_from_name("airframe.inertia_x_kg_m2"), "kg·m²");
  EXPECT_EQ(unit_from_name("est.accel_noise_density_m_s2_sqrt_hz"), "m/s²/√Hz");
  EXPECT_EQ(unit_from_name("sensor.baro.drift_Pa_sqrt_s"), "Pa/√s");
  EXPECT_EQ(unit_from_name("sensor.imu.vibration_gyro_rad_s_at_1000_rad_s"), "rad/s at 1000 rad/s");
  EXPECT_EQ(unit_from_name("ctrl.roll.adaptation.leakage_per_s"), "1/s");
  EXPECT_EQ(unit_from_name("esc.thermal_resistance_K_W"), "K/W");
  EXPECT_EQ(unit_from_name("esc.command_timeout_us"), "µs");
  EXPECT_EQ(unit_from_name("airframe.motor_resistance_ohm"), "Ω");
  // No unit in the name: empty, never a guess.
  EXPECT_EQ(unit_from_name("ctrl.roll.h"), "");
  EXPECT_EQ(unit_from_name("ctrl.roll.c2"), "");
  EXPECT_EQ(unit_from_name("ctrl.thrust_floor_ratio"), "");
  EXPECT_EQ(unit_from_name("est.mag_gate_chi2"), "");
  EXPECT_EQ(unit_from_name("mismatch.inertia_x"), "");
  EXPECT_EQ(unit_from_name("loop.pilot.stick_deadband"), "");
}

// A declared unit is for names that carry none, so the two can never disagree.
TEST(ParamReference, DeclaredUnitsOnlyWhereTheNameHasNone) {
  for (const std::string& name : fc_names()) {
    for (const app::ParamDoc* d : matching_docs(app::kFcParamDocs, name)) {
      if (d->unit != nullptr) {
        EXPECT_EQ(unit_from_name(name), "") << name << " has a unit suffix and a declared unit";
      }
    }
  }
  for (const app::ParamDoc& d : sil::kPlantParamDocs) {
    EXPECT_EQ(d.unit, nullptr) << d.pattern;
  }
}

TEST(ParamReference, NumbersReadBackAsTheSameValue) {
  EXPECT_EQ(format_number(static_cast<double>(0.1F)), "0.1");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(static_cast<double>(4.887e-5F)), "4.887e-5");
  EXPECT_EQ(format_number(1e4), "10000");
  EXPECT_EQ(format_number(1e6), "1e6");
  EXPECT_EQ(format_number(1e-11), "1e-11");
  EXPECT_EQ(format_whole(10'000'000.0), "10000000");
  EXPECT_EQ(format_number(0.05235987755982988), "0.05235987755982988");
  EXPECT_EQ(format_number(-3.1416), "-3.1416");
}

TEST(ParamReference, RowsAreTheTablesOwn) {
  const app::ParamTable table(fc_reference_defaults());
  std::vector<std::string> errors;
  const std::vector<ReferenceRow> rows = fc_rows(table, errors);
  EXPECT_TRUE(errors.empty());
  ASSERT_EQ(rows.size(), table.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].index, i);
    EXPECT_EQ(rows[i].name, table.info(i).name_view());
  }
  const auto row = [&](const char* name) { return rows[*table.find(name)]; };
  EXPECT_EQ(row("ctrl.roll.switching").type, "choice: 0 sgn, 1 sat, 2 tanh");
  EXPECT_EQ(row("ctrl.roll.switching").min, "0");
  EXPECT_EQ(row("ctrl.roll.switching").max, "2");
  EXPECT_EQ(row("ctrl.tilt_max_rad").min, "0.05");
  EXPECT_EQ(row("ctrl.tilt_max_rad").max, "1.4");
  EXPECT_EQ(row("ctrl.tilt_max_rad").unit, "rad");
  EXPECT_EQ(row("ctrl.roll.c1").unit, "1/s");
  EXPECT_EQ(row("ctrl.observer.b.z").unit, "N·s/m");
  EXPECT_EQ(row("ctrl.observer.enabled").type, "boolean");
  EXPECT_EQ(row("ctrl.observer.enabled").min, "");
  EXPECT_EQ(row("loop.rate_hz").default_value, format_number(table.info(*table.find("loop.rate_hz")).default_value));
  EXPECT_EQ(row("loop.telemetry_every_steps").type, "integer");
  EXPECT_EQ(row("loop.limits.max_tilt_rad").applies, "live");
  EXPECT_EQ(row("loop.rate_hz").applies, "disarmed");

  const sil::PlantParamTable plant(plant_reference_defaults());
  const std::vector<ReferenceRow> plant_table = plant_rows(plant, errors);
  EXPECT_TRUE(errors.empty());
  ASSERT_EQ(plant_table.size(), plant.size());
  EXPECT_EQ(plant_table[*plant.find("esc.command_timeout_us")].default_value, "100000");
  EXPECT_EQ(plant_table[*plant.find("esc.command_timeout_us")].type, "integer");
  EXPECT_EQ(plant_table[*plant.find("sensor.gnss.rate_hz")].applies, "restart");
}

// The defaults are the ones windhover-fc flies: they pass the whole-configuration check.
TEST(ParamReference, FlightControllerDefaultsAreValid) {
  EXPECT_TRUE(app::validate(fc_reference_defaults()).ok());
  EXPECT_TRUE(sil::validate(plant_reference_defaults()).ok());
}

TEST(ParamReference, DocumentHasItsHeaderAndEveryRow) {
  std::vector<std::string> errors;
  const std::string text = render_reference(errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_NE(text.find(std::string(kReferenceCommand)), std::string::npos);
  EXPECT_EQ(text.rfind("# Parameter reference\n\nGenerated by tools/param-reference", 0), 0U);
  EXPECT_NE(text.find("| 190 | `est.history_spacing_s` |"), std::string::npos);
  EXPECT_NE(text.find("| 47 | `mismatch.torque_coeff` |"), std::string::npos);
  // Two tables, a header and a rule each, one line per parameter.
  std::size_t rows = 0;
  for (std::size_t at = text.find("\n| "); at != std::string::npos; at = text.find("\n| ", at + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 191U + 48U + 2U * 2U);
}

}  // namespace
}  // namespace windhover::tools
