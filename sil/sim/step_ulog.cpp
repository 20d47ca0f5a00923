#include "sil/sim/step_ulog.hpp"

#include "firmware/log/param_log.hpp"

namespace windhover::sil {

std::unique_ptr<StepUlog> StepUlog::open(const std::string& path,
                                         const std::vector<std::pair<std::string, std::string>>& info,
                                         const app::ParamTable& params, std::string& error) {
  auto sink = hal::posix::UlogFileSink::open(path, kRingBytes, error);
  if (!sink) return nullptr;
  std::unique_ptr<StepUlog> log(new StepUlog(std::move(sink)));
  Writer& w = log->writer_;
  // The ring is empty and larger than the whole definitions section: none of these is refused
  // unless a message is malformed, which the checks below report.
  bool ok = ulog::write_head(w, info, params);
  log->topic_ = w.add_topic(kTopic, log_ulog_fields());
  ok = w.begin_data() && ok;
  if (!ok || log->topic_ < 0) {
    error = "cannot write the definitions of " + path + " (" + std::to_string(w.counters().malformed) +
            " malformed messages, " + std::to_string(w.counters().refused_by_sink) + " refused)";
    std::string ignored;
    log->close(ignored);
    return nullptr;
  }
  return log;
}

void StepUlog::row(const StepRecord& r) {
  StepLogPacker packer;
  pack_log_row(packer, r);
  // A row the ring has no room for is dropped and counted by the sink; the file gets a dropout.
  (void)writer_.data(topic_, packer.bytes());
}

bool StepUlog::close(std::string& error) { return sink_->close(error); }

}  // namespace windhover::sil
