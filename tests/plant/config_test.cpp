// The strict JSON loader: every documented error message, the generic visitor loader with
// nested keys and defaults, and the two airframe files.
#include "firmware/control/vehicle_params_check.hpp"
#include "sil/config/airframe.hpp"
#include "sil/config/json_fields.hpp"
#include "sil/plant/mismatch.hpp"
#include "sil/plant/rotor_model.hpp"
#include "tests/plant/test_vehicles.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace windhover::sil {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path scratch_dir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "windhover_config_test";
  fs::create_directories(dir);
  return dir;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = scratch_dir() / name;
  std::ofstream(path) << text;
  return path;
}

nlohmann::json os4_document() { return parse_json_file(find_airframe("os4"), "os4"); }

// Loads a modified copy of os4.json and returns the error message ("" if it loaded).
std::string load_error(const std::string& file_name, const nlohmann::json& document) {
  const fs::path path = write_file(file_name, document.dump(2));
  try {
    (void)load_airframe(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------- the airframe files

TEST(Airframes, BothFilesLoadValidateAndMatchTheTestVehicles) {
  for (const char* name : {"os4", "iris"}) {
    const Airframe a = load_airframe_by_name(name);
    EXPECT_TRUE(control::validate(a.params).ok()) << name;
    EXPECT_FALSE(a.name.empty());
    EXPECT_FALSE(a.source.empty());
    EXPECT_FALSE(a.notes.empty());
    control::VehicleParams<double> expected = std::string(name) == "os4" ? test::os4_params() : test::iris_params();
    EXPECT_EQ(a.params.frame, expected.frame) << name;
    control::VehicleParams<double> loaded = a.params;
    // Walk both field lists in step: every numeric value equals the test vehicle's.
    std::vector<double> values;
    control::for_each_vehicle_field(loaded, [&](const char*, double& v, double, double) { values.push_back(v); });
    std::size_t i = 0;
    control::for_each_vehicle_field(expected, [&](const char* key, double& v, double, double) {
      EXPECT_DOUBLE_EQ(values[i++], v) << name << " " << key;
    });
  }
}

TEST(Airframes, CitedSourcesAndDesignPointsHold) {
  const Airframe os4 = load_airframe_by_name("os4");
  EXPECT_THAT(os4.source, HasSubstr("EPFL thesis no. 3727"));
  EXPECT_EQ(os4.params.frame, control::FrameType::kPlus);
  const double os4_hover = throttle_for_rotor_speed(os4.params, hover_rotor_speed_rad_s(os4.params));
  EXPECT_NEAR(os4_hover, 0.55, 0.01);  // the stated design point
  EXPECT_NEAR(motor_time_constant_s(os4.params, hover_rotor_speed_rad_s(os4.params)), 0.020, 0.0005);

  const Airframe iris = load_airframe_by_name("iris");
  EXPECT_THAT(iris.source, HasSubstr("PX4/PX4-SITL_gazebo-classic"));
  EXPECT_THAT(iris.source, HasSubstr("568f5768143364884676e4d91558db7ecf20f788"));
  EXPECT_EQ(iris.params.frame, control::FrameType::kX);
  EXPECT_NEAR(motor_time_constant_s(iris.params, hover_rotor_speed_rad_s(iris.params)), 0.0125, 0.0002);
  EXPECT_NEAR(rotor_speed_for_throttle(iris.params, 0.95), 1100.0, 1.0);
}

TEST(Airframes, FindByNameListsTheAvailableOnesWhenMissing) {
  EXPECT_EQ(find_airframe("os4").filename(), "os4.json");
  const auto names = available_airframes();
  EXPECT_NE(std::find(names.begin(), names.end(), "iris"), names.end());
  try {
    (void)find_airframe("no_such_frame");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("airframe 'no_such_frame' not found"));
    EXPECT_THAT(e.what(), HasSubstr("available: iris, os4"));
  }
}

TEST(Airframes, EnvironmentDirectoryIsSearchedFirst) {
  const fs::path dir = scratch_dir() / "env_config";
  fs::create_directories(dir / "airframes");
  nlohmann::json doc = os4_document();
  doc["name"] = "custom";
  std::ofstream(dir / "airframes" / "custom.json") << doc.dump();
  ASSERT_EQ(setenv("WINDHOVER_CONFIG_DIR", dir.c_str(), 1), 0);
  const fs::path found = find_airframe("custom");
  const Airframe a = load_airframe(found);
  unsetenv("WINDHOVER_CONFIG_DIR");
  EXPECT_EQ(a.name, "custom");
  EXPECT_EQ(found, dir / "airframes" / "custom.json");
}

// ---------------------------------------------------------------- error messages

TEST(ConfigErrors, UnknownKeyIsNamedWithASuggestionAndTheKnownKeys) {
  nlohmann::json doc = os4_document();
  doc["mas_kg"] = 0.65;
  const std::string e = load_error("unknown.json", doc);
  EXPECT_THAT(e, HasSubstr("unknown.json': unknown key 'mas_kg' (did you mean 'mass_kg'?)"));
  EXPECT_THAT(e, HasSubstr("known keys: name, source, notes, frame, mass_kg, inertia_x_kg_m2"));
  EXPECT_THAT(e, HasSubstr("gravity_m_s2"));
}

TEST(ConfigErrors, WrongTypeNamesTheKeyAndTheExpectedType) {
  nlohmann::json doc = os4_document();
  doc["mass_kg"] = "heavy";
  EXPECT_THAT(load_error("type.json", doc), HasSubstr("key 'mass_kg' must be a number, got string \"heavy\""));
  doc = os4_document();
  doc["frame"] = 1;
  EXPECT_THAT(load_error("type.json", doc),
              HasSubstr("key 'frame' must be a string, one of \"plus\", \"x\", got number 1"));
  doc = os4_document();
  doc["notes"] = true;
  EXPECT_THAT(load_error("type.json", doc), HasSubstr("key 'notes' must be a string, got boolean true"));
}

TEST(ConfigErrors, OutOfRangeNamesKeyValueAndRange) {
  nlohmann::json doc = os4_document();
  doc["mass_kg"] = 200;
  const fs::path path = scratch_dir() / "range.json";
  EXPECT_EQ(load_error("range.json", doc),
            "airframe '" + path.string() + "': key 'mass_kg' = 200 is out of range [0.05, 50]");
}

TEST(ConfigErrors, CrossFieldChecksOfValidateAreReported) {
  nlohmann::json doc = os4_document();
  doc["rotor_speed_min_rad_s"] = 400.0;
  EXPECT_THAT(
      load_error("cross.json", doc),
      HasSubstr("key 'rotor_speed_min_rad_s' = 400 must be below rotor_speed_max_rad_s (allowed range [0, 375])"));
  doc = os4_document();
  doc["battery_voltage_V"] = 7.4;
  EXPECT_THAT(load_error("cross.json", doc), HasSubstr("key 'battery_voltage_V' = 7.4 cannot drive the motors"));
}

// No rigid body has a principal inertia larger than the sum of the other two.
TEST(ConfigErrors, InertiasThatBreakTheTriangleInequalityAreRejectedWithTheRule) {
  nlohmann::json doc = os4_document();  // Ixx = Iyy = 7.5e-3, Izz = 1.3e-2
  doc["inertia_z_kg_m2"] = 0.02;
  const fs::path path = scratch_dir() / "triangle.json";
  EXPECT_EQ(load_error("triangle.json", doc),
            "airframe '" + path.string() +
                "': key 'inertia_z_kg_m2' = 0.02 is more than inertia_x_kg_m2 + inertia_y_kg_m2: no rigid body has "
                "such principal inertias (triangle inequality) (allowed range [0, 0.015])");
  doc = os4_document();
  doc["inertia_x_kg_m2"] = 0.03;  // > Iyy + Izz = 0.0205
  EXPECT_THAT(load_error("triangle.json", doc),
              HasSubstr("key 'inertia_x_kg_m2' = 0.03 is more than inertia_y_kg_m2 + inertia_z_kg_m2"));
  EXPECT_THAT(load_error("triangle.json", doc), HasSubstr("(allowed range [0.0055, 0.0205])"));
  doc = os4_document();
  doc["inertia_y_kg_m2"] = 0.021;  // > Ixx + Izz = 0.0205
  EXPECT_THAT(load_error("triangle.json", doc),
              HasSubstr("key 'inertia_y_kg_m2' = 0.021 is more than inertia_x_kg_m2 + inertia_z_kg_m2"));
}

TEST(ConfigErrors, AFlatBodyOnTheTriangleBoundLoads) {
  // A lamina in the x-y plane has Izz = Ixx + Iyy exactly; that is a rigid body, if a thin one.
  nlohmann::json doc = os4_document();
  doc["inertia_z_kg_m2"] = 0.015;
  EXPECT_EQ(load_error("lamina.json", doc), "");
  control::VehicleParams<float> as_float = load_airframe(write_file("lamina.json", doc.dump(2))).params.cast<float>();
  EXPECT_TRUE(control::validate(as_float).ok());  // and after the firmware's rounding to float
}

TEST(ConfigErrors, EnumValueOutsideItsNames) {
  nlohmann::json doc = os4_document();
  doc["frame"] = "hexa";
  EXPECT_THAT(load_error("enum.json", doc), HasSubstr("key 'frame' = \"hexa\" is not one of \"plus\", \"x\""));
}

TEST(ConfigErrors, MissingKeyIsNamedWithWhatItShouldBe) {
  nlohmann::json doc = os4_document();
  doc.erase("arm_length_m");
  EXPECT_THAT(load_error("missing.json", doc),
              HasSubstr("missing.json': missing key 'arm_length_m' (a number in [0.02, 2])"));
  doc = os4_document();
  doc.erase("source");
  EXPECT_THAT(load_error("missing.json", doc), HasSubstr("missing key 'source' (a string)"));
}

TEST(ConfigErrors, MissingFileSaysWhichFile) {
  try {
    (void)load_airframe("/nonexistent/dir/ghost.json");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "airframe '/nonexistent/dir/ghost.json': cannot open file: No such file or directory");
  }
}

TEST(ConfigErrors, JsonSyntaxErrorGivesFileLineAndColumn) {
  const fs::path path =
      write_file("syntax.json", "{\n  \"name\": \"x\",\n  \"mass_kg\": 0.65,,\n  \"frame\": \"x\"\n}\n");
  try {
    (void)load_airframe(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("airframe '" + path.string() + "': JSON syntax error at line 3, column 19: "));
    EXPECT_THAT(e.what(), HasSubstr("syntax error while parsing object key"));
  }
}

TEST(ConfigErrors, DuplicateKeyIsAnError) {
  const fs::path path = write_file("dup.json", "{\"roll\": {\"c1\": 1, \"c1\": 2}}");
  EXPECT_THROW(
      {
        try {
          (void)parse_json_file(path, "gains 'dup.json'");
        } catch (const ConfigError& e) {
          EXPECT_STREQ(e.what(), "gains 'dup.json': duplicate key 'roll.c1'");
          throw;
        }
      },
      ConfigError);
}

// ---------------------------------------------------------------- the generic loader

enum class Switching : std::uint8_t { kSign, kSaturation, kTanh };
constexpr std::array<EnumName<Switching>, 3> kSwitchingNames{
    {{"sign", Switching::kSign}, {"sat", Switching::kSaturation}, {"tanh", Switching::kTanh}}};

struct TestGains {
  double roll_c1{1.0};
  double roll_c2{2.0};
  float roll_h{3.0F};
  int loop_divider{4};
  bool adapt{true};
  Switching roll_switching{Switching::kSaturation};
};

template <typename G, typename F>
void for_each_test_gain(G& g, F&& f) {
  f("roll.c1", g.roll_c1, 0.0, 100.0);
  f("roll.c2", g.roll_c2, 0.0, 100.0);
  f("roll.h", g.roll_h, 0.0, 100.0);
  f("loop.divider", g.loop_divider, 1.0, 16.0);
  f("loop.adapt", g.adapt, 0.0, 1.0);
}

TestGains load_gains(const std::string& text, KeyPolicy policy = KeyPolicy::kKeepDefaults) {
  TestGains g;
  read_json_fields(parse_json_text(text, "gains 'test.json'"), "gains 'test.json'", policy, [&](JsonFieldReader& r) {
    for_each_test_gain(g, r);
    r.enumeration("roll.switching", g.roll_switching, kSwitchingNames);
  });
  return g;
}

std::string gains_error(const std::string& text, KeyPolicy policy = KeyPolicy::kKeepDefaults) {
  try {
    (void)load_gains(text, policy);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(GenericLoader, NestedObjectsAreDottedKeysAndMissingKeysKeepDefaults) {
  const TestGains g = load_gains(R"({"roll": {"c1": 15, "switching": "tanh"}, "loop": {"adapt": false}})");
  EXPECT_DOUBLE_EQ(g.roll_c1, 15.0);
  EXPECT_DOUBLE_EQ(g.roll_c2, 2.0);  // default kept
  EXPECT_FLOAT_EQ(g.roll_h, 3.0F);
  EXPECT_EQ(g.loop_divider, 4);
  EXPECT_FALSE(g.adapt);
  EXPECT_EQ(g.roll_switching, Switching::kTanh);
  // A dotted key written flat is the same key.
  EXPECT_DOUBLE_EQ(load_gains(R"({"roll.c2": 7.5})").roll_c2, 7.5);
}

TEST(GenericLoader, ErrorsUseDottedPaths) {
  EXPECT_THAT(gains_error(R"({"roll": {"c3": 1}})"), HasSubstr("unknown key 'roll.c3' (did you mean 'roll.c1'?)"));
  EXPECT_THAT(gains_error(R"({"roll": {"c1": {"x": 1}}})"),
              HasSubstr("key 'roll.c1' must be a number in [0, 100], got an object"));
  EXPECT_THAT(gains_error(R"({"roll": {"c1": 150}})"), HasSubstr("key 'roll.c1' = 150 is out of range [0, 100]"));
  EXPECT_THAT(gains_error(R"({"loop": {"divider": 2.5}})"),
              HasSubstr("key 'loop.divider' must be an integer, got number 2.5"));
  EXPECT_THAT(gains_error(R"({"loop": {"adapt": 1}})"), HasSubstr("key 'loop.adapt' must be a boolean, got number 1"));
  EXPECT_THAT(gains_error(R"({"roll": {"c1": 1}, "roll.c1": 2})"), HasSubstr("key 'roll.c1' given twice"));
  EXPECT_THAT(gains_error("{}", KeyPolicy::kAllRequired), HasSubstr("missing key 'roll.c1'"));
  EXPECT_THAT(gains_error("[1, 2]"), HasSubstr("the document must be a JSON object, got an array"));
}

TEST(GenericLoader, ReadsAnyVisitorDescribedStructSuchAsAMismatchSpec) {
  MismatchSpec spec;
  read_json_fields(parse_json_text(R"({"mass": 1.2, "inertia_z": 0.9})", "mismatch"), "mismatch",
                   KeyPolicy::kKeepDefaults, [&](JsonFieldReader& r) { for_each_mismatch_field(spec, r); });
  EXPECT_DOUBLE_EQ(spec.mass, 1.2);
  EXPECT_DOUBLE_EQ(spec.inertia_z, 0.9);
  EXPECT_DOUBLE_EQ(spec.inertia_x, 1.0);
}

TEST(GenericLoader, NumbersInMessagesAreShort) {
  EXPECT_EQ(format_number(200.0), "200");
  EXPECT_EQ(format_number(0.05), "0.05");
  EXPECT_EQ(format_number(1e-6), "1e-06");
}

}  // namespace
}  // namespace windhover::sil
