// The flight controller's parameter table (docs/parameters.md): every controller gain, observer,
// mixer, airframe, loop, safety and estimator setting, as DroneCAN parameters.
//
// There is ONE list of keys and ranges: the config loader's for_each_*_field lists
// (control::for_each_controller_field, control::for_each_vehicle_field, for_each_loop_field,
// estimation::for_each_eskf_field). The table walks them in a fixed order (ctrl., airframe.,
// loop., est.; inside a group the list's order), which is the parameter index; names are the
// lists' dotted keys with the group in front ("ctrl.roll.c1", "airframe.frame", "loop.rate_hz",
// "est.imu_timeout_s"). Numbers are real (float fields) or integer (whole-number fields), flags
// boolean, choices (enums) integer 0..N-1 in the order of their names.
//
// A set is checked as the loader checks: the same control::check_range on the key's range, then
// the whole-configuration validate() (validate_controller_setup, the loop's, the estimator's); a
// refused value leaves the old one. Settings that configure() must rebuild (all but the live ones
// below) are refused while the loop is not disarmed. Accepted values are staged: the board puts
// them into force between two steps (FlightLoop::apply_staged), never inside one.
// No heap: a fixed array of descriptors and the configuration structs themselves.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "firmware/app/loop_config.hpp"
#include "firmware/app/settings.hpp"
#include "firmware/control/config_check.hpp"
#include "firmware/control/controller_config.hpp"
#include "firmware/control/vehicle_params.hpp"
#include "firmware/control/vehicle_params_check.hpp"
#include "firmware/estimation/eskf_config.hpp"
#include "firmware/protocol/crc.hpp"

namespace windhover::app {

// Everything the table holds: one complete configuration.
struct ParamSet {
  control::ControllerConfig controller{};
  control::VehicleParams<float> airframe{};
  LoopConfig loop{};
  estimation::EskfConfig estimator{};
};

enum class ParamGroup : std::uint8_t { kController = 0, kAirframe = 1, kLoop = 2, kEstimator = 3 };
inline constexpr std::array<const char*, 4> kParamGroupPrefixes{"ctrl.", "airframe.", "loop.", "est."};

enum class ParamKind : std::uint8_t { kReal = 0, kInteger = 1, kBoolean = 2, kChoice = 3 };

// When a change may take effect (docs/parameters.md, "Safety rule").
enum class ParamApply : std::uint8_t {
  kLive = 0,          // read by the loop every step: taken at the next step boundary, armed or not
  kWhileDisarmed = 1  // configure() rebuilds from it: refused unless the loop is disarmed
};

inline constexpr std::size_t kParamNameCapacity = 92;  // DroneCAN's uint8[<=92] name

struct ParamInfo {
  std::array<char, kParamNameCapacity + 1> name{};
  std::uint8_t name_length{0};
  std::uint8_t key_offset{0};  // where the list's key starts in name (after the group prefix)
  ParamGroup group{ParamGroup::kController};
  ParamKind kind{ParamKind::kReal};
  ParamApply apply{ParamApply::kWhileDisarmed};
  double min{0.0};
  double max{0.0};
  double default_value{0.0};

  [[nodiscard]] std::string_view name_view() const { return {name.data(), name_length}; }
  [[nodiscard]] const char* key() const { return name.data() + key_offset; }
};

enum class ParamSetStatus : std::uint8_t {
  kOk = 0,
  kNoSuchParameter,
  kWrongType,           // e.g. a real for an integer, a string for anything
  kOutOfRange,          // outside the list's [min, max] (the loader's check_range)
  kInvalidCombination,  // in range, but the whole-configuration validate() refuses it
  kRefusedWhileArmed,   // a kWhileDisarmed setting while the loop is armed or failed safe
};

[[nodiscard]] inline const char* to_string(ParamSetStatus s) {
  switch (s) {
    case ParamSetStatus::kOk:
      return "ok";
    case ParamSetStatus::kNoSuchParameter:
      return "no such parameter";
    case ParamSetStatus::kWrongType:
      return "wrong type";
    case ParamSetStatus::kOutOfRange:
      return "out of range";
    case ParamSetStatus::kInvalidCombination:
      return "refused by the configuration check";
    case ParamSetStatus::kRefusedWhileArmed:
      return "refused while armed";
  }
  return "?";
}

struct ParamSetResult {
  ParamSetStatus status{ParamSetStatus::kOk};
  control::ConfigIssue issue{};  // the check's report when refused for range or combination
  [[nodiscard]] bool ok() const { return status == ParamSetStatus::kOk; }
};

// A value as the table handles it: the number (a float's value, a whole number, 0/1, a choice's
// index) with what it was given as.
struct ParamNumber {
  ParamKind given_as{ParamKind::kReal};
  double value{0.0};
};

// A real over the bus is a float32 (param.Value's real_value, docs/dronecan.md), and the node
// answers a parameter's value, default and bounds rounded to float32. A tool that sends one of
// those back, or a user who types the bound the tool showed, sends that rounding, which can lie
// just outside [min, max] (1e-6 goes out as 9.99999997e-07) or differ from the value in its last
// bits. A float equal to the rounding of one of these numbers therefore means that number; any
// other float is taken as it is. Info is ParamInfo or a node's own table entry with the same fields.
template <typename Info>
[[nodiscard]] double real_from_wire(float wire, const Info& p, double current) {
  const std::array<double, 4> known{current, p.default_value, p.min, p.max};
  for (const double k : known) {
    if (wire == static_cast<float>(k)) {
      return k;
    }
  }
  return static_cast<double>(wire);
}

// Pending changes, as bits: what the board has to put into force.
inline constexpr std::uint8_t kStagedLive = 1U;
inline constexpr std::uint8_t kStagedRebuild = 2U;

namespace detail {

// Walks every field of a ParamSet in the table's order: f(group, key, field, min, max) for numbers,
// f(group, key, Enum& field, names) for choices, f(group, key, bool& field) for flags. The loop's
// for_each_loop_field omits the mission (a command-line choice, not a setting).
template <typename F>
struct GroupBound {
  ParamGroup group;
  F* f;
  template <typename... Args>
  void operator()(const char* key, Args&&... args) const {
    (*f)(group, key, std::forward<Args>(args)...);
  }
};

template <typename Set, typename F>
void for_each_param_field(Set& s, F&& f) {
  using Bound = GroupBound<std::remove_reference_t<F>>;
  control::for_each_controller_field(s.controller, Bound{ParamGroup::kController, &f});
  Bound airframe{ParamGroup::kAirframe, &f};
  airframe("frame", s.airframe.frame, kFrameNames);
  control::for_each_vehicle_field(s.airframe, airframe);
  for_each_loop_field(s.loop, Bound{ParamGroup::kLoop, &f});
  estimation::for_each_eskf_field(s.estimator, Bound{ParamGroup::kEstimator, &f});
}

struct ParamCounter {
  std::size_t* n;
  template <typename... Args>
  void operator()(ParamGroup /*g*/, const char* /*key*/, Args&&... /*args*/) const {
    ++*n;
  }
};

// The loop reads these every step (FlightLoop::step: check_sample's limits, the telemetry
// interval): the only settings that may change while armed.
[[nodiscard]] inline bool is_live(ParamGroup group, const char* key) {
  return group == ParamGroup::kLoop &&
         (std::strncmp(key, "limits.", 7) == 0 || std::strcmp(key, "telemetry_every_steps") == 0);
}

}  // namespace detail

[[nodiscard]] inline std::size_t count_params() {
  std::size_t n = 0;
  ParamSet s{};
  detail::for_each_param_field(s, detail::ParamCounter{&n});
  return n;
}

// The whole-configuration check a set must pass: what FlightLoop::configure() and
// Eskf::configure() check (validate_controller_setup, the loop's validate, the estimator's).
[[nodiscard]] inline control::ConfigIssue validate(const ParamSet& s) {
  control::ConfigIssue issue = control::validate_controller_setup(s.airframe, s.controller, s.loop.rate_hz);
  if (issue.ok()) {
    issue = validate(s.loop);
  }
  if (issue.ok()) {
    issue = estimation::validate(s.estimator);
  }
  return issue;
}

class ParamTable {
 public:
  // 115 controller + 18 airframe + 10 loop + 35 estimator fields (178); a test checks the count.
  static constexpr std::size_t kCapacity = 192;

  // `defaults`: the configuration the board starts from (compiled-in airframe and gains, command
  // line); it must pass validate(). The values start as the defaults.
  explicit ParamTable(const ParamSet& defaults) : defaults_(defaults), active_(defaults), staged_(defaults) {
    ParamSet copy = defaults;
    detail::for_each_param_field(copy, Describer{this});
  }

  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] const ParamInfo& info(std::size_t index) const { return info_[index]; }

  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (info_[i].name_view() == name) {
        return i;
      }
    }
    return std::nullopt;
  }

  // The value a get answers: the last accepted one (in force from the next step boundary on).
  [[nodiscard]] double value(std::size_t index) const { return read(staged_, index); }
  [[nodiscard]] double active_value(std::size_t index) const { return read(active_, index); }

  // Sets one parameter; on any refusal nothing changes.
  ParamSetResult set(std::size_t index, ParamNumber number) {
    ParamSetResult r;
    if (index >= count_) {
      r.status = ParamSetStatus::kNoSuchParameter;
      return r;
    }
    const ParamInfo& p = info_[index];
    if (!type_fits(p.kind, number)) {
      r.status = ParamSetStatus::kWrongType;
      return r;
    }
    // The loader's range check, on the key the list gives (without the group prefix).
    r.issue = control::check_range(p.key(), number.value, p.min, p.max);
    if (!r.issue.ok()) {
      r.status = ParamSetStatus::kOutOfRange;
      return r;
    }
    if (p.apply == ParamApply::kWhileDisarmed && !disarmed_) {
      r.status = ParamSetStatus::kRefusedWhileArmed;
      return r;
    }
    ParamSet candidate = staged_;
    write(candidate, index, number.value);
    r.issue = validate(candidate);
    if (!r.issue.ok()) {
      r.status = ParamSetStatus::kInvalidCombination;
      return r;
    }
    if (read(candidate, index) != read(staged_, index)) {
      staged_ = candidate;
      pending_ |= p.apply == ParamApply::kLive ? kStagedLive : kStagedRebuild;
    }
    return r;
  }

  // The loop's state, from the board at every step boundary: kWhileDisarmed settings are taken
  // only while this is true.
  void set_disarmed(bool disarmed) { disarmed_ = disarmed; }
  [[nodiscard]] bool disarmed() const { return disarmed_; }

  // What the board must put into force (kStagedLive | kStagedRebuild bits), and the set to use.
  [[nodiscard]] std::uint8_t pending() const { return pending_; }
  [[nodiscard]] const ParamSet& staged() const { return staged_; }
  [[nodiscard]] const ParamSet& active() const { return active_; }
  [[nodiscard]] const ParamSet& defaults() const { return defaults_; }

  // The board put the live settings into force (FlightLoop::apply_staged without rebuild).
  void commit_live() {
    active_.loop.limits = staged_.loop.limits;
    active_.loop.telemetry_every_steps = staged_.loop.telemetry_every_steps;
    pending_ = static_cast<std::uint8_t>(pending_ & ~kStagedLive);
  }
  // The board rebuilt from the staged set: all of it is in force.
  void commit_all() {
    active_ = staged_;
    pending_ = 0;
  }
  // The board could not put the staged set into force: back to what is.
  void revert() {
    staged_ = active_;
    pending_ = 0;
  }

  // A stored set, already checked (param_record.hpp), replaces the values at start-up (before
  // the loop is configured from active()).
  void replace_at_start(const ParamSet& s) {
    active_ = s;
    staged_ = s;
    pending_ = 0;
  }

  // A hash of every name and kind in index order (CRC-64-WE): a stored set carries it, so that a
  // set from a build with other parameters is refused.
  [[nodiscard]] std::uint64_t names_hash() const { return names_hash_; }

  [[nodiscard]] static bool type_fits(ParamKind kind, const ParamNumber& n) {
    switch (kind) {
      case ParamKind::kReal:
        return n.given_as == ParamKind::kReal || n.given_as == ParamKind::kInteger;
      case ParamKind::kInteger:
      case ParamKind::kChoice:
        return n.given_as == ParamKind::kInteger;
      case ParamKind::kBoolean:
        return n.given_as == ParamKind::kBoolean;
    }
    return false;
  }

  // Reads / writes field `index` of any set (the codec of param_record.hpp uses them too).
  [[nodiscard]] static double read(const ParamSet& s, std::size_t index) {
    ParamSet copy = s;  // the lists take a mutable reference
    double out = 0.0;
    std::size_t i = 0;
    detail::for_each_param_field(copy, Reader{index, &i, &out});
    return out;
  }
  static void write(ParamSet& s, std::size_t index, double value) {
    std::size_t i = 0;
    detail::for_each_param_field(s, Writer{index, &i, value});
  }

 private:
  struct Describer {
    ParamTable* t;
    void add(ParamGroup g, const char* key, ParamKind kind, double min, double max, double def) {
      if (t->count_ >= kCapacity) {
        ++t->overflow_;
        return;
      }
      ParamInfo& p = t->info_[t->count_];
      std::size_t n = 0;
      for (const char* c = kParamGroupPrefixes[static_cast<std::size_t>(g)]; *c != '\0'; ++c) {
        p.name[n++] = *c;
      }
      p.key_offset = static_cast<std::uint8_t>(n);
      for (const char* c = key; *c != '\0' && n < kParamNameCapacity; ++c) {
        p.name[n++] = *c;
      }
      p.name[n] = '\0';
      p.name_length = static_cast<std::uint8_t>(n);
      p.group = g;
      p.kind = kind;
      p.apply = detail::is_live(g, key) ? ParamApply::kLive : ParamApply::kWhileDisarmed;
      p.min = min;
      p.max = max;
      p.default_value = def;
      dronecan::Crc64We crc = dronecan::Crc64We::extending(t->names_hash_);
      for (std::size_t k = 0; k < n; ++k) {
        crc.add(static_cast<std::uint8_t>(p.name[k]));
      }
      crc.add(static_cast<std::uint8_t>(kind));
      t->names_hash_ = crc.value();
      ++t->count_;
    }
    template <typename Number>
    void operator()(ParamGroup g, const char* key, Number& field, double min, double max) {
      add(g, key, std::is_floating_point_v<Number> ? ParamKind::kReal : ParamKind::kInteger, min, max,
          static_cast<double>(field));
    }
    template <typename Enum, std::size_t N>
    void operator()(ParamGroup g, const char* key, Enum& field, const std::array<const char*, N>& /*names*/) {
      add(g, key, ParamKind::kChoice, 0.0, static_cast<double>(N - 1),
          static_cast<double>(static_cast<std::underlying_type_t<Enum>>(field)));
    }
    void operator()(ParamGroup g, const char* key, bool& field) {
      add(g, key, ParamKind::kBoolean, 0.0, 1.0, field ? 1.0 : 0.0);
    }
  };

  struct Reader {
    std::size_t index;
    std::size_t* i;
    double* out;
    template <typename Field, typename... Rest>
    void operator()(ParamGroup /*g*/, const char* /*key*/, Field& field, Rest&&... /*rest*/) const {
      if ((*i)++ == index) {
        if constexpr (std::is_same_v<Field, bool>) {
          *out = field ? 1.0 : 0.0;
        } else if constexpr (std::is_enum_v<Field>) {
          *out = static_cast<double>(static_cast<std::underlying_type_t<Field>>(field));
        } else {
          *out = static_cast<double>(field);
        }
      }
    }
  };
  struct Writer {
    std::size_t index;
    std::size_t* i;
    double value;
    template <typename Field, typename... Rest>
    void operator()(ParamGroup /*g*/, const char* /*key*/, Field& field, Rest&&... /*rest*/) const {
      if ((*i)++ == index) {
        if constexpr (std::is_same_v<Field, bool>) {
          field = value != 0.0;
        } else if constexpr (std::is_enum_v<Field>) {
          field = static_cast<Field>(static_cast<std::underlying_type_t<Field>>(value));
        } else {
          field = static_cast<Field>(value);
        }
      }
    }
  };

  ParamSet defaults_;
  ParamSet active_;
  ParamSet staged_;
  std::array<ParamInfo, kCapacity> info_{};
  std::size_t count_{0};
  std::size_t overflow_{0};  // fields beyond kCapacity (a test keeps it 0)
  std::uint64_t names_hash_{0};
  std::uint8_t pending_{0};
  bool disarmed_{true};

 public:
  [[nodiscard]] std::size_t overflow() const { return overflow_; }
};

}  // namespace windhover::app
