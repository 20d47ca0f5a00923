#include "tools/replay/replay.hpp"

#include <array>
#include <cinttypes>
#include <cstring>
#include <map>
#include <memory>
#include <type_traits>
#include <vector>

#include "boards/linux/fc_options.hpp"
#include "boards/linux/fc_step_columns.hpp"
#include "boards/linux/fc_step_inputs.hpp"
#include "firmware/app/estimated_state.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/params.hpp"
#include "firmware/estimation/eskf.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/missions/mission_player.hpp"

namespace windhover::replay {
namespace {

constexpr const char* kInputTopic = "windhover_fc_input";
constexpr const char* kStepTopic = "windhover_fc_step";

// A sensor queue refilled every step with the samples the log says the estimator took in it.
template <typename Sample>
struct LoggedQueue {
  std::vector<Sample> samples;
  std::size_t head{0};
  bool next(Sample& out) {
    if (head == samples.size()) return false;
    out = samples[head++];
    return true;
  }
  void refill() {
    samples.clear();
    head = 0;
  }
};

// The on-board estimator run again on the logged sensor samples (the estimate source).
struct ReplayEstimator {
  estimation::Eskf filter;
  LoggedQueue<hal::ImuSample> imu;
  LoggedQueue<hal::BaroSample> baro;
  LoggedQueue<hal::MagSample> mag;
  LoggedQueue<hal::GnssSample> gnss;
  LoggedQueue<hal::ExtPositionSample> ext;
  app::EstimatedState<LoggedQueue<hal::ImuSample>, LoggedQueue<hal::BaroSample>, LoggedQueue<hal::MagSample>,
                      LoggedQueue<hal::GnssSample>, LoggedQueue<hal::ExtPositionSample>>
      state{filter, imu, baro, mag, gnss, ext};
};

// The state input: the logged sample as logged (also what latest() left in its argument when it
// had nothing), or with the estimate source the replayed estimator's output with the logged ESC
// telemetry's rotor speeds (windhover-fc adds them to the estimate: FcNode::add_rotor_speeds).
// What it handed out is kept, to be compared with the log.
struct LoggedState {
  bool have{false};
  hal::StateSample sample{};
  const ReplayEstimator* estimator{nullptr};
  mutable bool handed_have{false};
  mutable hal::StateSample handed{};
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    if (estimator == nullptr) {
      out = sample;
      handed_have = have;
    } else {
      handed_have = estimator->state.latest(out);
      if (handed_have) {
        out.rotor_speed_rad_s = sample.rotor_speed_rad_s;
        out.rotor_speed_valid = sample.rotor_speed_valid;
      }
    }
    handed = out;
    return handed_have;
  }
};
struct LoggedPilot {
  bool have{false};
  hal::PilotSample sample{};
  [[nodiscard]] bool latest(hal::PilotSample& out) const {
    out = sample;
    return have;
  }
};
struct ReplayBoard {
  hal::memory::ManualClock clock;
  LoggedState state;
  hal::memory::MemoryEsc esc;
  hal::memory::MemoryArming arming;
  hal::memory::MemoryTelemetry<app::TelemetryRecord> telemetry;
  LoggedPilot pilot;
  ReplayEstimator* estimator{nullptr};
  void service(std::uint64_t now_us) {
    if (estimator != nullptr) estimator->state.service(now_us);
  }
};
using Loop = app::FlightLoop<ReplayBoard, missions::MissionPlayer>;

template <typename T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, float>)
    return "float";
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return "uint8_t";
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return "int16_t";
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return "uint32_t";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "uint64_t";
  else
    static_assert(sizeof(T) == 0, "a column type the topics do not use");
}

// Each field the list visits, found once in the logged format (name and type).
struct FieldMap {
  const UlogFormat* format;
  std::vector<const UlogField*> fields;
  std::string error;
  template <typename T>
  void operator()(const char* name, const T& /*value*/) {
    const UlogField* f = format->find(name);
    if (f == nullptr || f->type != type_name<T>() || f->count != 1) {
      if (error.empty()) {
        error = format->name + (f == nullptr
                                    ? " has no field " + std::string(name)
                                    : " field " + std::string(name) + " is " + f->type + ", not " + type_name<T>());
      }
      fields.push_back(nullptr);
      return;
    }
    fields.push_back(f);
  }
};

// Fills the visited fields from one logged message (the fields as FieldMap found them).
struct Decoder {
  const std::vector<const UlogField*>* fields;
  const std::vector<std::uint8_t>* payload;
  std::size_t i{0};
  template <typename T>
  void operator()(const char* /*name*/, T& value) {
    const UlogField& f = *(*fields)[i++];
    if constexpr (std::is_same_v<T, bool>) {
      value = field_value<std::uint8_t>(*payload, f) != 0;
    } else {
      value = field_value<T>(*payload, f);
    }
  }
};

template <typename T>
std::string show(T v) {
  char text[64];
  if constexpr (std::is_same_v<T, float>) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    std::snprintf(text, sizeof(text), "%.9g (0x%08" PRIx32 ")", static_cast<double>(v), bits);
  } else {
    std::snprintf(text, sizeof(text), "%lld", static_cast<long long>(v));
  }
  return text;
}

// Compares the replayed loop's columns with one logged message, bit for bit.
struct Comparer {
  const std::vector<const UlogField*>* fields;
  const std::vector<std::uint8_t>* payload;
  std::size_t i{0};
  std::optional<ReplayDifference> first;
  template <typename T>
  void operator()(const char* name, T replayed) {
    const UlogField& f = *(*fields)[i++];
    const T logged = field_value<T>(*payload, f);
    if (!first && std::memcmp(&logged, &replayed, sizeof(T)) != 0) {
      first = ReplayDifference{0, 0, 0, name, show(logged), show(replayed)};
    }
  }
};

struct CsvRow {
  std::FILE* out;
  bool first{true};
  template <typename T>
  void operator()(const char* name, T /*value*/) {
    std::fprintf(out, first ? "%s" : ",%s", name);
    first = false;
  }
};
struct CsvValues {
  std::FILE* out;
  bool first{true};
  template <typename T>
  void operator()(const char* /*name*/, T v) {
    if (!first) std::fputc(',', out);
    first = false;
    if constexpr (std::is_same_v<T, float>) {
      std::fprintf(out, "%.9g", static_cast<double>(v));
    } else {
      std::fprintf(out, "%lld", static_cast<long long>(v));
    }
  }
};

// One sensor topic of the log, fed into its queue step by step (its messages carry the step).
template <typename Sample, typename List>
struct SensorFeed {
  const std::vector<UlogData>* messages{nullptr};
  const UlogField* step_field{nullptr};
  FieldMap fields{nullptr, {}, {}};
  std::size_t next{0};
  List list;

  // False and `error` when the topic's fields are not this build's.
  bool bind(const UlogFile& log, const char* topic, std::string& error) {
    const UlogFormat* f = log.format(topic);
    if (f == nullptr || log.topic(topic) == nullptr) {
      error = std::string("the log has no topic ") + topic + ", which an estimate-source replay needs";
      return false;
    }
    messages = log.topic(topic);
    step_field = f->find("step");
    fields.format = f;
    Sample probe{};
    list(probe, fields);
    if (step_field == nullptr || step_field->type != "uint32_t" || !fields.error.empty()) {
      error = fields.error.empty() ? std::string(topic) + " has no field 'uint32_t step'" : fields.error;
      error += ": the log comes from a windhover-fc with other topics";
      return false;
    }
    return true;
  }
  void feed(std::size_t step, LoggedQueue<Sample>& queue) {
    queue.refill();
    while (next < messages->size() && field_value<std::uint32_t>((*messages)[next].payload, *step_field) == step) {
      Sample s{};
      list(s, Decoder{&fields.fields, &(*messages)[next].payload});
      queue.samples.push_back(s);
      ++next;
    }
  }
};
template <typename Sample, typename List>
SensorFeed<Sample, List> sensor_feed(List list) {
  SensorFeed<Sample, List> f{};
  f.list = list;
  return f;
}

// The bits of every field a list visits, by name.
struct Bits {
  std::vector<std::pair<const char*, std::uint64_t>> fields;
  std::vector<std::string> shown;
  template <typename T>
  void operator()(const char* name, const T& value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof(T));
    fields.emplace_back(name, bits);
    shown.push_back(show(value));
  }
};

// The estimate the replayed estimator handed the loop against the logged one, field by field.
std::optional<ReplayDifference> compare_state(const fc::StepInputs& logged, const fc::StepInputs& replayed) {
  Bits a;
  Bits b;
  fc::for_each_input_field(logged, a);
  fc::for_each_input_field(replayed, b);
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    if (a.fields[i].second != b.fields[i].second) {
      return ReplayDifference{0, 0, 0, std::string("estimate ") + a.fields[i].first, a.shown[i], b.shown[i]};
    }
  }
  return std::nullopt;
}

// One information string the replay needs, or an error naming it.
bool info_text(const UlogFile& log, const char* key, std::string& value, std::string& error) {
  const auto it = log.info.find(key);
  if (it == log.info.end()) {
    error = std::string("the log has no information '") + key + "' (the loop's settings besides its parameters)";
    return false;
  }
  value = it->second.text();
  return true;
}

// The configuration the flight ran: every parameter of this build's table from the log (the
// table GetSet serves, firmware/app/params.hpp), then the settings windhover-fc's command line
// gives (fc_ulog.hpp, write_replay_info()).
bool rebuild(const UlogFile& log, app::ParamSet& set, missions::Mission& mission, std::string& error) {
  const auto table = std::make_unique<app::ParamTable>(app::ParamSet{});
  std::map<std::string, const UlogValue*> logged;
  for (const auto& [name, value] : log.parameters) logged[name] = &value;
  std::string missing;
  std::size_t n_missing = 0;
  for (std::size_t i = 0; i < table->size(); ++i) {
    const app::ParamInfo& p = table->info(i);
    const auto it = logged.find(std::string(p.name_view()));
    const char* want = p.kind == app::ParamKind::kReal ? "float" : "int32_t";
    if (it == logged.end() || it->second->type != want || !it->second->number()) {
      if (n_missing++ < 3) missing += (missing.empty() ? "" : ", ") + std::string(p.name_view());
      continue;
    }
    app::ParamTable::write(set, i, *it->second->number());
    logged.erase(it);
  }
  if (n_missing > 0 || !logged.empty()) {
    error = "the log's parameters are not this build's (" + std::to_string(n_missing) + " of its " +
            std::to_string(table->size()) + " missing or of another type" + (missing.empty() ? "" : ": " + missing) +
            "; " + std::to_string(logged.size()) + " it does not know" +
            (logged.empty() ? "" : ": " + logged.begin()->first) +
            "); replay it with the windhover-replay built with the windhover-fc that wrote it";
    return false;
  }
  std::string v;
  if (!info_text(log, "mission", v, error)) return false;
  bool found = false;
  for (const missions::Mission m :
       {missions::Mission::kPaper, missions::Mission::kHold, missions::Mission::kStep, missions::Mission::kFigure8}) {
    if (v == boards::linux_board::mission_name(m)) {
      mission = m;
      found = true;
    }
  }
  if (!found) {
    error = "the log's mission '" + v + "' is not one of this build's: hold, step, figure8, paper";
    return false;
  }
  if (!info_text(log, "mission_frame", v, error)) return false;
  set.loop.mission_frame = v == "arming" ? app::MissionFrame::kFromArming : app::MissionFrame::kAbsolute;
  if (!info_text(log, "pilot", v, error)) return false;
  set.loop.pilot.enabled = v == "rc";
  if (!info_text(log, "rc_loss", v, error)) return false;
  set.loop.pilot.rc_loss_action = v == "hold" ? app::RcLossAction::kHold : app::RcLossAction::kLand;
  const auto timeout = log.info.find("rc_loss_timeout_s");
  if (timeout == log.info.end() || timeout->second.type != "float" || !timeout->second.number()) {
    error = "the log has no information 'float rc_loss_timeout_s'";
    return false;
  }
  set.loop.pilot.rc_loss_timeout_s = static_cast<float>(*timeout->second.number());
  return true;
}

}  // namespace

ReplayReport replay_log(const UlogFile& log, std::FILE* csv) {
  ReplayReport r;
  const UlogFormat* input_format = log.format(kInputTopic);
  const UlogFormat* step_format = log.format(kStepTopic);
  if (step_format == nullptr) {
    r.error = "the log has no topic windhover_fc_step: it is not a windhover-fc log";
    return r;
  }
  if (input_format == nullptr) {
    r.error =
        "the log has no topic windhover_fc_input: it was written by an older windhover-fc, which did not log the "
        "loop's inputs; fly again with this build to get a log that replays";
    return r;
  }
  if (log.dropouts > 0) {
    r.error = "the log lost messages (" + std::to_string(log.dropouts) + " dropouts, " +
              std::to_string(log.dropout_ms) + " ms): a replay needs every step's inputs";
    return r;
  }
  app::ParamSet set;
  missions::Mission mission = missions::Mission::kHold;
  if (!rebuild(log, set, mission, r.error)) return r;

  fc::StepInputs probe;
  FieldMap inputs{input_format, {}, {}};
  fc::for_each_input_field(probe, inputs);
  auto board = std::make_unique<ReplayBoard>();
  auto loop = std::make_unique<Loop>(*board, missions::MissionPlayer(mission));
  FieldMap steps{step_format, {}, {}};
  fc::for_each_step_column(*loop, 0, steps);
  if (!inputs.error.empty() || !steps.error.empty()) {
    r.error =
        (inputs.error.empty() ? steps.error : inputs.error) +
        ": the log comes from a windhover-fc with other topics; replay it with the windhover-replay built with it";
    return r;
  }
  const UlogField* seq_field = step_format->find("seq");
  if (const control::ConfigIssue issue = loop->configure(set.airframe, set.controller, set.loop); !issue.ok()) {
    r.error = std::string("the log's configuration is refused: '") + issue.key + "' = " + std::to_string(issue.value) +
              (issue.reason != nullptr ? std::string(": ") + issue.reason : std::string());
    return r;
  }
  // The estimate source: the estimator runs again on the logged sensor samples, and the state it
  // hands the loop is compared with the logged one every step.
  const auto source = log.info.find("state_source");
  const bool estimate = source != log.info.end() && source->second.text() == "estimate";
  std::unique_ptr<ReplayEstimator> estimator;
  auto imu = sensor_feed<hal::ImuSample>([](auto& x, auto&& v) { fc::for_each_imu_field(x, v); });
  auto baro = sensor_feed<hal::BaroSample>([](auto& x, auto&& v) { fc::for_each_baro_field(x, v); });
  auto mag = sensor_feed<hal::MagSample>([](auto& x, auto&& v) { fc::for_each_mag_field(x, v); });
  auto gnss = sensor_feed<hal::GnssSample>([](auto& x, auto&& v) { fc::for_each_gnss_field(x, v); });
  auto ext = sensor_feed<hal::ExtPositionSample>([](auto& x, auto&& v) { fc::for_each_ext_field(x, v); });
  if (estimate) {
    if (!imu.bind(log, "windhover_fc_imu", r.error) || !baro.bind(log, "windhover_fc_baro", r.error) ||
        !mag.bind(log, "windhover_fc_mag", r.error) || !gnss.bind(log, "windhover_fc_gnss", r.error) ||
        !ext.bind(log, "windhover_fc_ext", r.error)) {
      return r;
    }
    estimator = std::make_unique<ReplayEstimator>();
    if (const control::ConfigIssue issue = estimator->filter.configure(set.estimator); !issue.ok()) {
      r.error = std::string("the log's estimator configuration is refused: '") + issue.key + "'";
      return r;
    }
    board->estimator = estimator.get();
    board->state.estimator = estimator.get();
  }
  if (csv != nullptr) {
    CsvRow header{csv};
    fc::for_each_step_column(*loop, 0, header);
    std::fputc('\n', csv);
  }

  const std::vector<UlogData>& input_data = *log.topic(kInputTopic);
  const std::vector<UlogData>& step_data = *log.topic(kStepTopic);
  std::size_t flown = 0;
  for (const UlogData& message : input_data) {
    fc::StepInputs in;
    fc::for_each_input_field(in, Decoder{&inputs.fields, &message.payload});
    board->clock.set_ns(in.step_time_ns);
    board->state.have = in.have_state;
    board->state.sample = in.state;
    board->arming.request(static_cast<hal::ArmRequest>(in.arm_request));
    board->pilot = LoggedPilot{in.have_pilot, in.pilot};
    const std::size_t step = r.steps++;
    if (estimator) {
      imu.feed(step, estimator->imu);
      baro.feed(step, estimator->baro);
      mag.feed(step, estimator->mag);
      gnss.feed(step, estimator->gnss);
      ext.feed(step, estimator->ext);
    }
    loop->step(in.step_time_ns);
    bool counted = false;  // a step that differs counts once
    if (estimator) {
      fc::StepInputs replayed = in;
      replayed.have_state = board->state.handed_have;
      replayed.state = board->state.handed;
      if (std::optional<ReplayDifference> d = compare_state(in, replayed)) {
        ++r.differing;
        counted = true;
        if (!r.first) {
          r.first = *d;
          r.first->step = step;
          r.first->step_time_ns = in.step_time_ns;
          r.first->flown_step = flown;
        }
      }
    }
    if (!fc::flew(*loop)) continue;
    if (flown == step_data.size()) {
      r.differing += counted ? 0U : 1U;
      if (!r.first) {
        r.first = ReplayDifference{step, in.step_time_ns, flown, "(message)", "none: the log has no more", "flown"};
      }
      ++flown;
      continue;
    }
    const UlogData& logged = step_data[flown];
    const std::uint32_t seq = field_value<std::uint32_t>(logged.payload, *seq_field);  // a label, logged as is
    Comparer cmp{&steps.fields, &logged.payload, 0, std::nullopt};
    fc::for_each_step_column(*loop, seq, cmp);
    ++r.compared;
    if (cmp.first) {
      r.differing += counted ? 0U : 1U;
      if (!r.first) {
        r.first = *cmp.first;
        r.first->step = step;
        r.first->step_time_ns = in.step_time_ns;
        r.first->flown_step = flown;
      }
    }
    if (csv != nullptr) {
      CsvValues row{csv};
      fc::for_each_step_column(*loop, seq, row);
      std::fputc('\n', csv);
    }
    ++flown;
  }
  if (flown < step_data.size()) {
    ++r.differing;
    if (!r.first) {
      r.first = ReplayDifference{r.steps,
                                 0,
                                 flown,
                                 "(message)",
                                 std::to_string(step_data.size() - flown) + " more logged",
                                 "none: the replay did not fly"};
    }
  }
  return r;
}

std::string describe(const ReplayReport& r) {
  if (!r.error.empty()) return r.error;
  std::string s =
      std::to_string(r.steps) + " steps replayed, " + std::to_string(r.compared) + " flown steps compared: ";
  if (r.identical()) return s + "bit-identical";
  const ReplayDifference& d = *r.first;
  char when[64];
  std::snprintf(when, sizeof(when), "%.6f", static_cast<double>(d.step_time_ns) * 1e-9);
  return s + std::to_string(r.differing) + " differ; the first at step " + std::to_string(d.step) + " (t = " + when +
         " s, flown step " + std::to_string(d.flown_step) + "): " + d.field + " logged " + d.logged + ", replayed " +
         d.replayed;
}

}  // namespace windhover::replay
