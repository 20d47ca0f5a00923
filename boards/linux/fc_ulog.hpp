// windhover-fc's ULog file (docs/ulog.md, "What is logged"), written beside its CSV log through
// the file sink of hal/linux (a thread of its own behind a ring: logging never holds the loop up):
//   windhover_fc_step    the CSV's columns (fc_step_columns.hpp): setpoint, demand, F_hat,
//                        theta_hat, eta_hat, sliding surfaces, rotor commands, saturation, ESC
//                        commands, mission offset; one message per step the CSV logs
//   windhover_fc_state   the state that step flew on (the plant's, or the on-board estimate)
//                        and the rotor speeds of the ESC telemetry
//   windhover_fc_timing  the step's execution time, overruns and rate violations so far
//   windhover_fc_input   every step's inputs as the loop read them (fc_step_inputs.hpp), flown
//                        or not: what windhover-replay feeds back (docs/ulog.md, "Replay")
//   windhover_fc_imu, _baro, _mag, _gnss, _ext
//                        with the on-board estimate: each sensor sample the estimator took, with
//                        the step it took it in (the index of that step's windhover_fc_input)
// with the node's description as information, the loop's settings that are not parameters (the
// mission, its frame, the pilot's), and every parameter of its table; and the flight's transitions
// (armed, disarmed, failsafe, pilot mode, RC link, landing, parameters set and saved) as logged
// text at the loop's time (text()).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "boards/linux/fc_options.hpp"
#include "boards/linux/fc_step_columns.hpp"
#include "boards/linux/fc_step_inputs.hpp"
#include "firmware/app/params.hpp"
#include "firmware/log/param_log.hpp"
#include "firmware/log/ulog.hpp"
#include "hal/linux/ulog_fields.hpp"
#include "hal/linux/ulog_file_sink.hpp"

namespace windhover::fc {

class FcUlog {
 public:
  // 1 MiB: about 2 s of the topics at 1 kHz (some 470 bytes a flown step, more with the sensors of
  // the estimate source); the writer thread empties it every 2 ms.
  static constexpr std::size_t kRingBytes = std::size_t{1} << 20;
  using Writer = ulog::Writer<hal::posix::UlogFileSink, 16, 2048>;

  // Creates path; writes the header, information (`info`, then write_replay_info()), parameters and the
  // topics' definitions (their fields from the column lists, visited on `loop`). nullptr and
  // error on failure.
  template <typename Loop>
  static std::unique_ptr<FcUlog> open(const std::string& path,
                                      const std::vector<std::pair<std::string, std::string>>& info,
                                      const app::ParamTable& params, const Loop& loop, std::string& error) {
    auto sink = hal::posix::UlogFileSink::open(path, kRingBytes, error);
    if (!sink) return nullptr;
    std::unique_ptr<FcUlog> log(new FcUlog(std::move(sink)));
    Writer& w = log->writer_;
    bool ok = ulog::write_head(w, info, params);
    ok = write_replay_info(w, loop) && ok;
    FieldList step;
    for_each_step_column(loop, 0, step);
    log->step_topic_ = w.add_topic("windhover_fc_step", step.fields);
    FieldList state;
    for_each_state_column(hal::StateSample{}, state);
    log->state_topic_ = w.add_topic("windhover_fc_state", state.fields);
    log->timing_topic_ = w.add_topic(
        "windhover_fc_timing", "uint64_t timestamp;uint32_t execution_ns;uint32_t overruns;uint32_t rate_violations;");
    FieldList input;
    const StepInputs none{};
    for_each_input_field(none, input);
    log->input_topic_ = w.add_topic("windhover_fc_input", input.fields);
    log->imu_topic_ = sensor_topic(
        w, "windhover_fc_imu", [](auto& s, auto& v) { for_each_imu_field(s, v); }, hal::ImuSample{});
    log->baro_topic_ = sensor_topic(
        w, "windhover_fc_baro", [](auto& s, auto& v) { for_each_baro_field(s, v); }, hal::BaroSample{});
    log->mag_topic_ = sensor_topic(
        w, "windhover_fc_mag", [](auto& s, auto& v) { for_each_mag_field(s, v); }, hal::MagSample{});
    log->gnss_topic_ = sensor_topic(
        w, "windhover_fc_gnss", [](auto& s, auto& v) { for_each_gnss_field(s, v); }, hal::GnssSample{});
    log->ext_topic_ = sensor_topic(
        w, "windhover_fc_ext", [](auto& s, auto& v) { for_each_ext_field(s, v); }, hal::ExtPositionSample{});
    ok = w.begin_data() && ok;  // every format above: the specification ends the definitions here
    const bool topics = log->step_topic_ >= 0 && log->state_topic_ >= 0 && log->timing_topic_ >= 0 &&
                        log->input_topic_ >= 0 && log->imu_topic_ >= 0 && log->baro_topic_ >= 0 &&
                        log->mag_topic_ >= 0 && log->gnss_topic_ >= 0 && log->ext_topic_ >= 0;
    if (!ok || !topics) {
      error = "cannot write the definitions of " + path + " (" + std::to_string(w.counters().malformed) + " malformed)";
      std::string ignored;
      log->close(ignored);
      return nullptr;
    }
    return log;
  }

  // One flown step at t_us (the loop's clock): its columns, the state it flew on, its timing.
  template <typename Loop>
  void step(const Loop& loop, std::uint32_t seq, std::uint64_t t_us, const hal::StateSample& state) {
    Packer p;
    p.put(t_us);
    for_each_step_column(loop, seq, p);
    (void)writer_.data(step_topic_, p.bytes());
    Packer s;
    s.put(t_us);
    for_each_state_column(state, s);
    (void)writer_.data(state_topic_, s.bytes());
    const auto& sup = loop.supervisor();
    const std::uint64_t sum_ns = sup.execution().sum_ns;
    Packer t;
    t.put(t_us);
    t.put(static_cast<std::uint32_t>(sum_ns - execution_sum_ns_));  // this step's: the sum's growth
    t.put(static_cast<std::uint32_t>(sup.overruns()));
    t.put(static_cast<std::uint32_t>(sup.rate_violations()));
    execution_sum_ns_ = sum_ns;
    (void)writer_.data(timing_topic_, t.bytes());
  }

  // Every step, flown or not: what the loop read (InputRecorder::inputs()), stamped with the
  // step's start.
  void input(const StepInputs& in) {
    Packer p;
    p.put(in.step_time_ns / 1000U);
    for_each_input_field(in, p);
    (void)writer_.data(input_topic_, p.bytes());
    ++inputs_;
  }

  // With the on-board estimate, before input(): the samples the estimator took in this step
  // (RecordedSensors), stamped with the step's start and its index.
  template <typename Sensors>
  void sensors(const Sensors& s, std::uint64_t step_time_ns) {
    samples(imu_topic_, s.imu.taken(), step_time_ns, [](auto& x, auto& v) { for_each_imu_field(x, v); });
    samples(baro_topic_, s.baro.taken(), step_time_ns, [](auto& x, auto& v) { for_each_baro_field(x, v); });
    samples(mag_topic_, s.mag.taken(), step_time_ns, [](auto& x, auto& v) { for_each_mag_field(x, v); });
    samples(gnss_topic_, s.gnss.taken(), step_time_ns, [](auto& x, auto& v) { for_each_gnss_field(x, v); });
    samples(ext_topic_, s.ext.taken(), step_time_ns, [](auto& x, auto& v) { for_each_ext_field(x, v); });
  }

  // A logged-text message (docs/ulog.md, "Logged text") at t_us, the loop's clock as the data's;
  // one copy into the ring, never a wait.
  void text(ulog::Level level, std::uint64_t t_us, std::string_view message) {
    (void)writer_.text(level, t_us, message);
  }

  bool close(std::string& error) { return sink_->close(error); }
  [[nodiscard]] hal::posix::UlogSinkCounters sink_counters() const { return sink_->counters(); }
  [[nodiscard]] const ulog::WriterCounters& writer_counters() const { return writer_.counters(); }

 private:
  // Visitors of the column lists: the ULog field list (hal/linux/ulog_fields.hpp), and the packed row.
  using FieldList = hal::posix::UlogFieldList;
  struct Packer {
    ulog::Packer<512> packer;
    template <typename T>
    void operator()(const char*, T value) {
      packer.put(value);
    }
    template <typename T>
    void put(T value) {
      packer.put(value);
    }
    [[nodiscard]] std::span<const std::uint8_t> bytes() const { return packer.bytes(); }
  };

  // A sensor topic: the step's index, then the sample's fields.
  template <typename List, typename Sample>
  static int sensor_topic(Writer& w, const char* name, List list, const Sample& none) {
    FieldList f;
    f.add("uint32_t", "step");
    list(none, f);
    return w.add_topic(name, f.fields);
  }
  template <typename Sample, typename List>
  void samples(int topic, std::span<const Sample> taken, std::uint64_t step_time_ns, List list) {
    for (const Sample& x : taken) {
      Packer p;
      p.put(step_time_ns / 1000U);
      p.put(static_cast<std::uint32_t>(inputs_));
      list(x, p);
      (void)writer_.data(topic, p.bytes());
    }
  }

  // The loop's settings that the parameter table does not carry or that windhover-fc's command
  // line puts over it (fc_main.cpp, fly()): what windhover-replay needs besides the parameters.
  template <typename Loop>
  static bool write_replay_info(Writer& w, const Loop& loop) {
    const app::LoopConfig& c = loop.config();
    bool ok = w.info("mission", std::string_view(boards::linux_board::mission_name(loop.mission().mission())));
    const bool from_arming = c.mission_frame == app::MissionFrame::kFromArming;
    ok = w.info("mission_frame", std::string_view(from_arming ? "arming" : "absolute")) && ok;
    ok = w.info("pilot", std::string_view(c.pilot.enabled ? "rc" : "none")) && ok;
    const bool hold = c.pilot.rc_loss_action == app::RcLossAction::kHold;
    ok = w.info("rc_loss", std::string_view(hold ? "hold" : "land")) && ok;
    return w.info("rc_loss_timeout_s", c.pilot.rc_loss_timeout_s) && ok;
  }

  explicit FcUlog(std::unique_ptr<hal::posix::UlogFileSink> sink) : sink_(std::move(sink)), writer_(*sink_) {}

  std::unique_ptr<hal::posix::UlogFileSink> sink_;
  Writer writer_;
  int step_topic_{-1};
  int state_topic_{-1};
  int timing_topic_{-1};
  int input_topic_{-1};
  int imu_topic_{-1};
  int baro_topic_{-1};
  int mag_topic_{-1};
  int gnss_topic_{-1};
  int ext_topic_{-1};
  std::uint64_t inputs_{0};  // windhover_fc_input messages written: the next one's index
  std::uint64_t execution_sum_ns_{0};
};

}  // namespace windhover::fc
