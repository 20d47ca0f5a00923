// The settings compiled into firmware images are exactly the SIL's airframe and gain files.
#include "firmware/app/settings.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sil/config/airframe.hpp"
#include "sil/sim/gain_file.hpp"
#include "windhover/compiled_settings.hpp"

namespace windhover::app {
namespace {

TEST(CompiledSettings, EveryAirframeEqualsItsJsonFile) {
  ASSERT_GE(compiled::kAirframeSets.size(), 2U);
  for (const SettingSet& set : compiled::kAirframeSets) {
    SCOPED_TRACE(set.name);
    control::VehicleParams<float> from_table;
    const control::ConfigIssue issue = apply_airframe(set.settings, from_table);
    ASSERT_TRUE(issue.ok()) << issue.key;
    const control::VehicleParams<float> from_json = sil::load_airframe_by_name(set.name).params.cast<float>();
    EXPECT_EQ(from_table.frame, from_json.frame);
    control::VehicleParams<float> a = from_table;
    control::VehicleParams<float> b = from_json;
    int fields = 0;
    control::for_each_vehicle_field(a, [&](const char* key, float& va, double, double) {
      float vb = 0.0F;
      control::for_each_vehicle_field(b, [&](const char* kb, float& f, double, double) {
        if (std::strcmp(kb, key) == 0) vb = f;
      });
      EXPECT_EQ(va, vb) << key;
      ++fields;
    });
    EXPECT_EQ(fields, 17);
  }
}

TEST(CompiledSettings, EveryCascadeGainSetEqualsItsJsonFile) {
  for (const SettingSet& set : compiled::kGainsSets) {
    if (std::string(set.name).rfind("pid", 0) == 0) {
      continue;  // PID gain files describe another controller (sil/compare)
    }
    SCOPED_TRACE(set.name);
    control::ControllerConfig from_table;
    const control::ConfigIssue issue = apply_gains(set.settings, from_table);
    ASSERT_TRUE(issue.ok()) << issue.key;
    const control::ControllerConfig from_json = sil::load_gains(sil::find_gains(set.name)).config;
    for (std::size_t i = 0; i < control::kAxisCount; ++i) {
      const control::ChannelGains& x = from_table.channel[i];
      const control::ChannelGains& y = from_json.channel[i];
      EXPECT_EQ(x.c1, y.c1);
      EXPECT_EQ(x.c2, y.c2);
      EXPECT_EQ(x.h, y.h);
      EXPECT_EQ(x.rho, y.rho);
      EXPECT_EQ(x.eta0, y.eta0);
      EXPECT_EQ(x.epsilon, y.epsilon);
      EXPECT_EQ(x.switching, y.switching);
      EXPECT_EQ(x.adaptation.projection, y.adaptation.projection);
      EXPECT_EQ(x.adaptation.eta_max, y.adaptation.eta_max);
      EXPECT_EQ(from_table.observer.gain_b[i], from_json.observer.gain_b[i]);
    }
    EXPECT_EQ(from_table.tilt_max_rad, from_json.tilt_max_rad);
    EXPECT_EQ(from_table.ideal_actuators, from_json.ideal_actuators);
    EXPECT_EQ(from_table.attitude_filter_bandwidth_rad_s, from_json.attitude_filter_bandwidth_rad_s);
  }
}

TEST(CompiledSettings, UnknownKeyBadChoiceAndRangeAreReported) {
  control::ControllerConfig c;
  const Setting unknown[] = {{"roll.c9", 1.0, nullptr}};
  control::ConfigIssue issue = apply_gains(unknown, c);
  EXPECT_STREQ(issue.key, "roll.c9");
  const Setting choice[] = {{"yaw.switching", 0.0, "smooth"}};
  issue = apply_gains(choice, c);
  EXPECT_STREQ(issue.key, "yaw.switching");
  const Setting range[] = {{"tilt_max_rad", 2.0, nullptr}};
  issue = apply_gains(range, c);
  EXPECT_STREQ(issue.key, "tilt_max_rad");
  EXPECT_EQ(issue.max, 1.4);
}

}  // namespace
}  // namespace windhover::app
