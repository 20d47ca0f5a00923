// windhover-sim's ULog file (docs/ulog.md): log.csv's columns as one topic, "windhover_sim_step",
// one message per logged row, with the flight's description as information messages and its
// controller, airframe, loop and estimator settings as parameters. Written through the file sink
// of hal/linux (a thread of its own behind a ring), so logging never holds the loop up.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/app/params.hpp"
#include "firmware/log/ulog.hpp"
#include "hal/linux/ulog_file_sink.hpp"
#include "sil/sim/step_record.hpp"

namespace windhover::sil {

class StepUlog {
 public:
  static constexpr std::string_view kTopic = "windhover_sim_step";
  // 1 MiB: 2,000 rows of 240 bytes, four seconds of the fastest log rate; the writer thread
  // empties it every 2 ms.
  static constexpr std::size_t kRingBytes = std::size_t{1} << 20;

  // Creates path and writes the header, the information (key, value) pairs, the parameters and
  // the topic's definition. nullptr and error on failure.
  static std::unique_ptr<StepUlog> open(const std::string& path,
                                        const std::vector<std::pair<std::string, std::string>>& info,
                                        const app::ParamTable& params, std::string& error);

  void row(const StepRecord& r);

  // Drains, syncs and closes; false and error when the file could not be written whole.
  bool close(std::string& error);

  [[nodiscard]] hal::posix::UlogSinkCounters sink_counters() const { return sink_->counters(); }
  [[nodiscard]] const ulog::WriterCounters& writer_counters() const { return writer_.counters(); }

 private:
  // The topic's format message is the longest: 72 fields of about 20 characters.
  using Writer = ulog::Writer<hal::posix::UlogFileSink, 4, 4096>;
  explicit StepUlog(std::unique_ptr<hal::posix::UlogFileSink> sink) : sink_(std::move(sink)), writer_(*sink_) {}

  std::unique_ptr<hal::posix::UlogFileSink> sink_;
  Writer writer_;
  int topic_{-1};
};

}  // namespace windhover::sil
