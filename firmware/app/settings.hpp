// Configuration compiled into a firmware image: (dotted key, value) pairs applied at start-up
// through the same field lists as the SIL's JSON files (for_each_vehicle_field,
// for_each_controller_field), so a board needs no parser. tools/gen_settings.py turns
// sil/config/airframes/*.json and sil/config/gains/*.json into tables of them at build time.
// Unknown keys, out-of-range values and unknown choice names are reported, never ignored.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/control/config_check.hpp"
#include "firmware/control/controller_config.hpp"
#include "firmware/control/vehicle_params_check.hpp"

namespace windhover::app {

struct Setting {
  const char* key;
  double number;     // numbers and flags (0/1)
  const char* text;  // choices by name ("sat", "x"); nullptr for numbers
};

struct SettingSet {
  const char* name;
  std::span<const Setting> settings;
};

inline constexpr std::array<const char*, 2> kFrameNames{"plus", "x"};

namespace detail {

// Applies one setting to the field with its key, if this is that field.
struct SettingApplier {
  const Setting* setting;
  bool* found;
  control::ConfigIssue* issue;

  template <typename Number>
  void operator()(const char* key, Number& field, double min, double max) const {
    if (takes_number(key, min, max)) {
      field = static_cast<Number>(setting->number);
    }
  }
  // Out of line, as control::RangeCheckVisitor::check is (the same flash reason): whether this
  // setting is the field `key` and a number in [min, max]; records the issue when it is not.
  [[gnu::noinline]] bool takes_number(const char* key, double min, double max) const {
    if (*found || std::strcmp(key, setting->key) != 0) {
      return false;
    }
    *found = true;
    const control::ConfigIssue range = control::check_range(key, setting->number, min, max);
    if (!range.ok() || setting->text != nullptr) {
      *issue = range.ok() ? control::ConfigIssue::make(key, 0.0, min, max, "must be a number") : range;
      return false;
    }
    return true;
  }
  void operator()(const char* key, bool& field) const {
    if (*found || std::strcmp(key, setting->key) != 0) {
      return;
    }
    *found = true;
    if (setting->text != nullptr || (setting->number != 0.0 && setting->number != 1.0)) {
      *issue = control::ConfigIssue::make(key, setting->number, 0.0, 1.0, "must be true or false");
      return;
    }
    field = setting->number != 0.0;
  }
  template <typename Enum, std::size_t N>
  void operator()(const char* key, Enum& field, const std::array<const char*, N>& names) const {
    if (*found || std::strcmp(key, setting->key) != 0) {
      return;
    }
    *found = true;
    for (std::size_t i = 0; setting->text != nullptr && i < N; ++i) {
      if (std::strcmp(setting->text, names[i]) == 0) {
        field = static_cast<Enum>(i);
        return;
      }
    }
    *issue = control::ConfigIssue::make(key, 0.0, 0.0, static_cast<double>(N - 1), "is not one of the choices");
  }
};

template <typename Visit>
control::ConfigIssue apply(std::span<const Setting> settings, Visit&& visit) {
  for (const Setting& s : settings) {
    bool found = false;
    control::ConfigIssue issue{};
    visit(SettingApplier{&s, &found, &issue});
    if (!issue.ok()) {
      return issue;
    }
    if (!found) {
      return control::ConfigIssue::make(s.key, s.number, 0.0, 0.0, "is not a known key");
    }
  }
  return control::ConfigIssue{};
}

}  // namespace detail

// Airframe: the "frame" choice and every field of for_each_vehicle_field, then validate().
[[nodiscard]] inline control::ConfigIssue apply_airframe(std::span<const Setting> settings,
                                                         control::VehicleParams<float>& out) {
  control::VehicleParams<float> p{};
  const control::ConfigIssue issue = detail::apply(settings, [&p](const auto& applier) {
    applier("frame", p.frame, kFrameNames);
    control::for_each_vehicle_field(p, applier);
  });
  if (!issue.ok()) {
    return issue;
  }
  const control::ConfigIssue valid = control::validate(p);
  if (valid.ok()) {
    out = p;
  }
  return valid;
}

// Gains: an overlay on the defaults (the paper's values), then validate().
[[nodiscard]] inline control::ConfigIssue apply_gains(std::span<const Setting> settings,
                                                      control::ControllerConfig& out) {
  control::ControllerConfig c{};
  const control::ConfigIssue issue =
      detail::apply(settings, [&c](const auto& applier) { control::for_each_controller_field(c, applier); });
  if (!issue.ok()) {
    return issue;
  }
  const control::ConfigIssue valid = control::validate(c);
  if (valid.ok()) {
    out = c;
  }
  return valid;
}

}  // namespace windhover::app
