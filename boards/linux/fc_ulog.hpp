// windhover-fc's ULog file (docs/ulog.md, "What is logged"), written beside its CSV log through
// the file sink of hal/linux (a thread of its own behind a ring: logging never holds the loop up):
//   windhover_fc_step    the CSV's columns (fc_step_columns.hpp): setpoint, demand, F_hat,
//                        theta_hat, eta_hat, sliding surfaces, rotor commands, saturation, ESC
//                        commands, mission offset; one message per step the CSV logs
//   windhover_fc_state   the state that step flew on (the plant's, or the on-board estimate)
//                        and the rotor speeds of the ESC telemetry
//   windhover_fc_timing  the step's execution time, overruns and rate violations so far
// with the node's description as information and every parameter of its table.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "boards/linux/fc_step_columns.hpp"
#include "firmware/app/params.hpp"
#include "firmware/log/param_log.hpp"
#include "firmware/log/ulog.hpp"
#include "hal/linux/ulog_file_sink.hpp"

namespace windhover::fc {

class FcUlog {
 public:
  // 1 MiB: over 2 s of all three topics at 1 kHz; the writer thread empties it every 2 ms.
  static constexpr std::size_t kRingBytes = std::size_t{1} << 20;
  using Writer = ulog::Writer<hal::posix::UlogFileSink, 4, 2048>;

  // Creates path; writes the header, information, parameters and the three topics' definitions
  // (their fields from the column lists, visited on `loop`). nullptr and error on failure.
  template <typename Loop>
  static std::unique_ptr<FcUlog> open(const std::string& path,
                                      const std::vector<std::pair<std::string, std::string>>& info,
                                      const app::ParamTable& params, const Loop& loop, std::string& error) {
    auto sink = hal::posix::UlogFileSink::open(path, kRingBytes, error);
    if (!sink) return nullptr;
    std::unique_ptr<FcUlog> log(new FcUlog(std::move(sink)));
    Writer& w = log->writer_;
    bool ok = w.begin(0);
    for (const auto& [key, value] : info) ok = w.info(key, value) && ok;
    ok = ulog::write_parameters(w, params) == 0 && ok;
    FieldList step;
    for_each_step_column(loop, 0, step);
    log->step_topic_ = w.add_topic("windhover_fc_step", step.fields);
    FieldList state;
    for_each_state_column(hal::StateSample{}, state);
    log->state_topic_ = w.add_topic("windhover_fc_state", state.fields);
    log->timing_topic_ = w.add_topic(
        "windhover_fc_timing", "uint64_t timestamp;uint32_t execution_ns;uint32_t overruns;uint32_t rate_violations;");
    ok = w.begin_data() && ok;
    if (!ok || log->step_topic_ < 0 || log->state_topic_ < 0 || log->timing_topic_ < 0) {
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

  bool close(std::string& error) { return sink_->close(error); }
  [[nodiscard]] hal::posix::UlogSinkCounters sink_counters() const { return sink_->counters(); }
  [[nodiscard]] const ulog::WriterCounters& writer_counters() const { return writer_.counters(); }

 private:
  // Visitors of the column lists: the ULog field list ("float x_ref_m;"), and the packed row.
  struct FieldList {
    std::string fields{"uint64_t timestamp;"};
    void operator()(const char* name, std::uint32_t) { add("uint32_t", name); }
    void operator()(const char* name, std::uint8_t) { add("uint8_t", name); }
    void operator()(const char* name, std::int16_t) { add("int16_t", name); }
    void operator()(const char* name, float) { add("float", name); }
    void add(const char* type, const char* name) { fields += std::string(type) + " " + name + ";"; }
  };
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

  explicit FcUlog(std::unique_ptr<hal::posix::UlogFileSink> sink) : sink_(std::move(sink)), writer_(*sink_) {}

  std::unique_ptr<hal::posix::UlogFileSink> sink_;
  Writer writer_;
  int step_topic_{-1};
  int state_topic_{-1};
  int timing_topic_{-1};
  std::uint64_t execution_sum_ns_{0};
};

}  // namespace windhover::fc
