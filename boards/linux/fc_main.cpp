// windhover-fc: the flight firmware built for a Linux board. It flies the airframe and gains
// compiled into it (tools/gen_settings.py) with the vehicle on a SocketCAN bus: state from
// windhover.sil.VehicleState, rotor speeds from esc.Status, commands out as esc.RawCommand.
//
//   windhover-fc [--iface vcan0] [--airframe iris] [--gains NAME] [--rate-hz 400] [--esc-rate-hz 400]
//                [--mission hold|step|figure8|paper] [--lockstep] [--duration-s S] [--log FILE]
//                [--param-file PATH] [--pilot none|rc] [--rc-node-id 30] [--rc-loss land|hold]
//                [--dna-table PATH] ...
// Parameters (docs/parameters.md): the table of every setting is served over the bus; accepted
// sets are put into force between two steps (service_params()), SAVE/ERASE go to --param-file,
// and RestartNode re-executes this binary with the same arguments once the loop has stopped.
// Dynamic node ID allocation (docs/dna.md): with --dna-table the node serves Allocation requests
// from that table, which is saved between two steps after every new entry (DnaService).
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "boards/linux/fc_board.hpp"
#include "boards/linux/fc_events.hpp"
#include "boards/linux/fc_options.hpp"
#include "boards/linux/fc_step_columns.hpp"
#include "boards/linux/fc_ulog.hpp"
#include "firmware/app/dna_server.hpp"
#include "firmware/app/dna_table.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/param_record.hpp"
#include "firmware/app/params.hpp"
#include "hal/linux/file_param_storage.hpp"
#include "hal/linux/host_identity.hpp"
#include "hal/linux/realtime.hpp"
#include "sil/missions/mission_player.hpp"
#include "windhover/build_revision.hpp"
#include "windhover/compiled_settings.hpp"

namespace {

using namespace windhover;
using namespace windhover::boards::linux_board;

volatile bool g_stop = false;
extern "C" void on_signal(int /*signal*/) { g_stop = true; }

void print_record(const app::TelemetryRecord& r, std::FILE* out) {
  std::fprintf(
      out,
      "t=%.3f s step=%llu mode=%s pos=(%.3f %.3f %.3f) esc=[%d %d %d %d] rejected=%llu failsafes=%llu overruns=%llu\n",
      static_cast<double>(r.time_us) * 1e-6, static_cast<unsigned long long>(r.step), app::to_string(r.mode),
      static_cast<double>(r.position_m[0]), static_cast<double>(r.position_m[1]), static_cast<double>(r.position_m[2]),
      r.esc_raw[0], r.esc_raw[1], r.esc_raw[2], r.esc_raw[3],
      static_cast<unsigned long long>(r.safety.rejected_samples), static_cast<unsigned long long>(r.safety.failsafes),
      static_cast<unsigned long long>(r.overruns));
}

// One row per step of the controller's side of the flight, joined with the plant's log on the
// state sequence by windhover-sil-report. Its columns are fc_step_columns.hpp's list, which the
// ULog file's windhover_fc_step also takes.
class StepLog {
 public:
  template <typename Loop>
  StepLog(std::FILE* out, const Loop& loop) : out_(out) {
    if (out_ != nullptr) {
      std::setvbuf(out_, nullptr, _IOFBF, 1 << 20);
      bool first = true;
      fc::for_each_step_column(loop, 0, [&](const char* name, auto) {
        std::fprintf(out_, first ? "%s" : ",%s", name);
        first = false;
      });
      std::fputc('\n', out_);
    }
  }
  template <typename Loop>
  void row(const Loop& loop, std::uint32_t seq, bool flew) {
    if (out_ == nullptr || !flew) {
      return;
    }
    bool first = true;
    fc::for_each_step_column(loop, seq, [&](const char*, auto value) {
      if (!first) std::fputc(',', out_);
      first = false;
      print(value);
    });
    std::fputc('\n', out_);
    // Flush on a row boundary well before the 1 MiB buffer fills (a row is under 1 KiB): stdio
    // never writes half a row by itself, so a process killed outright (SIGKILL, a crash) leaves
    // every row but at most the one being written whole, and loses only the rows since the last
    // flush. SIGINT/SIGTERM end the loop instead and the log is closed whole.
    if (++rows_ % kRowsPerFlush == 0) {
      std::fflush(out_);
    }
  }
  void close() {
    if (out_ != nullptr) {
      std::fclose(out_);
      out_ = nullptr;
    }
  }

 private:
  void print(std::uint32_t v) { std::fprintf(out_, "%u", v); }
  void print(std::uint8_t v) { std::fprintf(out_, "%d", v); }
  void print(std::int16_t v) { std::fprintf(out_, "%d", v); }
  void print(float v) { std::fprintf(out_, "%.7g", static_cast<double>(v)); }

  static constexpr std::uint64_t kRowsPerFlush = 512;
  std::FILE* out_;
  std::uint64_t rows_{0};
};

// Between two steps (after one, before the next; docs/parameters.md, "Staging"): the parameters
// the node accepted into force, then SAVE/ERASE on the storage, then a restart if one was asked
// for. Doing it here rather than in the node's service() (which runs at the start of a step)
// keeps every step on one consistent set, and keeps the file's fsyncs out of the step's timing.
// The parameters put into force, a set that was not, and SAVE/ERASE go into the ULog file as logged
// text at the loop's time `now_us` (fc_events.hpp).
template <typename Loop>
void service_params(Loop& loop, app::ParamTable& params, Node& node, estimation::Eskf* filter,
                    hal::posix::FileParamStorage* storage, fc::FlightEvents& events, std::uint64_t now_us) {
  const bool disarmed = loop.safety().mode() == app::FlightMode::kDisarmed;
  const std::uint8_t pending = params.pending();
  if ((pending & app::kStagedRebuild) != 0 && disarmed) {
    const app::ParamSet& s = params.staged();
    control::ConfigIssue issue = loop.apply_staged(s.airframe, s.controller, s.loop, true);
    bool estimator_changed = false;
    for (std::size_t i = 0; i < params.size(); ++i) {
      estimator_changed = estimator_changed || (params.info(i).group == app::ParamGroup::kEstimator &&
                                                params.value(i) != params.active_value(i));
    }
    if (issue.ok() && filter != nullptr && estimator_changed) {
      issue = filter->configure(s.estimator);  // restarts the estimate (alignment): only while disarmed
    }
    if (issue.ok()) {
      events.commit_logged(params, now_us, [&] { params.commit_all(); });
    } else {
      std::fprintf(stderr, "windhover-fc: staged parameters not applied: '%s' = %g [%g, %g]%s%s\n", issue.key,
                   issue.value, issue.min, issue.max, issue.reason ? ": " : "", issue.reason ? issue.reason : "");
      events.logged(ulog::Level::kError, now_us, "staged parameters not applied: '%s' = %g [%g, %g]%s%s", issue.key,
                    issue.value, issue.min, issue.max, issue.reason ? ": " : "", issue.reason ? issue.reason : "");
      params.revert();
    }
  } else if ((pending & app::kStagedLive) != 0) {
    const app::ParamSet& s = params.staged();
    (void)loop.apply_staged(s.airframe, s.controller, s.loop, false);
    events.commit_logged(params, now_us, [&] { params.commit_live(); });
  }
  params.set_disarmed(disarmed);
  if (const std::optional<std::uint8_t> op = node.pending_opcode()) {
    if (storage == nullptr) {
      node.finish_opcode(false, Node::kOpcodeErrorNoStorage);
    } else if (!disarmed) {
      node.finish_opcode(false, Node::kOpcodeErrorNotDisarmed);
    } else {
      const bool save = *op == dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
      const hal::StorageResult r = save ? app::save_params(params, *storage) : storage->erase();
      if (r == hal::StorageResult::kOk) {
        std::fprintf(stderr, "windhover-fc: parameters %s %s\n", save ? "saved to" : "erased from",
                     storage->path().c_str());
        events.logged(ulog::Level::kInfo, now_us, "parameters %s %s", save ? "saved to" : "erased from",
                      storage->path().c_str());
      } else {
        std::fprintf(stderr, "windhover-fc: parameter %s of %s failed: %s (%s)\n", save ? "save" : "erase",
                     storage->path().c_str(), hal::to_string(r), storage->describe_error().c_str());
        events.logged(ulog::Level::kError, now_us, "parameter %s of %s failed: %s", save ? "save" : "erase",
                      storage->path().c_str(), hal::to_string(r));
      }
      node.finish_opcode(r == hal::StorageResult::kOk, Node::kOpcodeErrorStorage);
    }
  }
  if (node.restart_requested()) {
    g_stop = true;  // the loop ends after this step; main() re-executes the binary
  }
}

// "1 entry", "2 entries" (the allocator's log lines).
std::string entries(std::size_t n) { return std::to_string(n) + (n == 1 ? " entry" : " entries"); }

// The allocator's board side (docs/dna.md, "Persistence"): between two steps, as the parameters'
// SAVE (service_params()), so that the file's fsyncs never fall inside a step: a line for every
// node ID given out, and the table saved when it gained an entry. A failed save is reported and
// tried again a second later (loop time) while the table differs from the file.
class DnaService {
 public:
  DnaService(app::DnaServer* server, hal::posix::FileParamStorage* storage) : server_(server), storage_(storage) {}

  void after_step(std::uint64_t now_us) {
    if (server_ == nullptr) {
      return;
    }
    if (server_->grants() != grants_) {
      grants_ = server_->grants();
      const app::DnaGrant& g = server_->last_grant();
      std::fprintf(stderr, "windhover-fc: dna: node id %d %s unique_id %s\n", g.node_id,
                   g.known ? "given again to the known" : "allocated to",
                   hal::posix::unique_id_hex(g.unique_id).c_str());
    }
    if (!server_->table_changed() || now_us < retry_at_us_) {
      return;
    }
    const hal::StorageResult r = app::save_dna_table(server_->table(), *storage_);
    if (r == hal::StorageResult::kOk) {
      server_->mark_saved();
      std::fprintf(stderr, "windhover-fc: dna: table saved to %s (%s)\n", storage_->path().c_str(),
                   entries(server_->table().size()).c_str());
    } else {
      std::fprintf(stderr, "windhover-fc: dna: saving the table to %s failed: %s (%s); trying again in 1 s\n",
                   storage_->path().c_str(), hal::to_string(r), storage_->describe_error().c_str());
      retry_at_us_ = now_us + 1'000'000U;
    }
  }

  void report() const {
    if (server_ == nullptr) {
      return;
    }
    const app::DnaServerCounters& c = server_->counters();
    std::fprintf(stderr,
                 "  dna: %s%s; %llu requests, %llu allocated, %llu known, %llu stage timeouts, %llu unexpected "
                 "stage, %llu malformed, %llu from other allocators, %llu without a free id\n",
                 entries(server_->table().size()).c_str(), server_->table_changed() ? " (not saved)" : "",
                 static_cast<unsigned long long>(c.requests), static_cast<unsigned long long>(c.allocations),
                 static_cast<unsigned long long>(c.known), static_cast<unsigned long long>(c.stage_timeouts),
                 static_cast<unsigned long long>(c.unexpected_stage), static_cast<unsigned long long>(c.malformed),
                 static_cast<unsigned long long>(c.non_anonymous), static_cast<unsigned long long>(c.no_free_id));
  }

 private:
  app::DnaServer* server_;
  hal::posix::FileParamStorage* storage_;
  std::uint64_t grants_{0};
  std::uint64_t retry_at_us_{0};
};

// The ULog file beside --log-file (docs/ulog.md): FILE.csv gives FILE.ulg, any other name
// FILE.ulg appended. Not being able to create it ends nothing: the CSV is the log of record, and
// the message says what is missing.
inline std::string ulog_path_for(const std::string& csv) {
  const std::string ext = ".csv";
  if (csv.size() > ext.size() && csv.compare(csv.size() - ext.size(), ext.size(), ext) == 0) {
    return csv.substr(0, csv.size() - ext.size()) + ".ulg";
  }
  return csv + ".ulg";
}

template <typename Loop>
std::unique_ptr<fc::FcUlog> open_fc_ulog(const FcOptions& o, const app::ParamTable& params, const Loop& loop) {
  if (o.log_file.empty()) return nullptr;
  const std::string path = ulog_path_for(o.log_file);
  const std::vector<std::pair<std::string, std::string>> info{
      {"sys_name", "Windhover"},
      {"ver_sw", windhover::build::kVcsRevisionText},
      {"sys_toolchain", "windhover-fc"},
      {"airframe", o.airframe},
      {"gains", o.gains},
      {"interface", o.iface},
      {"state_source", o.estimate ? "estimate" : "vehicle-state"},
      {"clock", o.lockstep ? "lockstep" : "monotonic"}};
  std::string error;
  std::unique_ptr<fc::FcUlog> log = fc::FcUlog::open(path, info, params, loop, error);
  if (!log) std::fprintf(stderr, "windhover-fc: no ULog file: %s\n", error.c_str());
  return log;
}

inline void close_fc_ulog(fc::FcUlog* log) {
  if (log == nullptr) return;
  std::string error;
  if (!log->close(error)) std::fprintf(stderr, "windhover-fc: the ULog file is incomplete: %s\n", error.c_str());
  const hal::posix::UlogSinkCounters c = log->sink_counters();
  if (c.dropped_messages > 0) {
    std::fprintf(stderr, "windhover-fc: the ULog file lost %llu messages in %llu gaps (the disk did not keep up)\n",
                 static_cast<unsigned long long>(c.dropped_messages), static_cast<unsigned long long>(c.dropouts));
  }
}

template <typename Clock, typename State>
int fly(const FcOptions& o, SocketCanPort& can, Node& node, Clock clock, State state, app::ParamTable& params,
        estimation::Eskf* filter, hal::posix::FileParamStorage* storage, std::FILE* log_file, DnaService& dna) {
  const control::VehicleParams<float>& airframe = params.active().airframe;
  const control::ControllerConfig& gains = params.active().controller;
  hal::posix::StreamTelemetry<app::TelemetryRecord> telemetry(stderr, &print_record);
  using Board = FcBoard<Clock, State>;
  static_assert(hal::FlightBoard<Board, app::TelemetryRecord>);
  // With --pilot rc the automatic arming is off: the pilot's switch arms (docs/pilot.md).
  const AutoArm arming(o.arm && !o.pilot_rc, static_cast<std::uint64_t>(o.arm_after_s * 1e6));
  Board board{{clock}, {state}, NodeEsc{&node}, {arming}, telemetry, &node, {NodePilot{&node}}};
  auto loop =
      std::make_unique<app::FlightLoop<Board, missions::MissionPlayer>>(board, missions::MissionPlayer(o.mission));
  app::LoopConfig config = params.active().loop;
  config.mission_frame = o.mission_frame;
  config.pilot.enabled = o.pilot_rc;
  config.pilot.rc_loss_action = o.rc_loss;
  config.pilot.rc_loss_timeout_s = static_cast<float>(o.rc_loss_timeout_s);
  const control::ConfigIssue issue = loop->configure(airframe, gains, config);
  if (!issue.ok()) {
    std::fprintf(stderr, "windhover-fc: configuration rejected: key '%s' = %g outside [%g, %g]%s%s\n", issue.key,
                 issue.value, issue.min, issue.max, issue.reason ? ": " : "", issue.reason ? issue.reason : "");
    if (log_file != nullptr) {
      std::fclose(log_file);
      std::remove(o.log_file.c_str());  // nothing half-written: the log was created for this run
    }
    return 2;
  }
  StepLog log(log_file, *loop);
  std::unique_ptr<fc::FcUlog> ulog = open_fc_ulog(o, params, *loop);
  fc::FlightEvents events(o.pilot_rc, ulog.get());
  const std::uint64_t max_steps =
      o.duration_s > 0.0 ? static_cast<std::uint64_t>(o.duration_s * static_cast<double>(config.rate_hz) + 0.5) : 0;
  loop->run(g_stop, max_steps, [&] {
    board.armed_seen = board.armed_seen || loop->safety().mode() == app::FlightMode::kArmed;
    events.after_step(*loop, board.clock.now_ns() / 1000U, node);  // stderr with a pilot; the ULog file
    const bool flew = fc::flew(*loop);
    log.row(*loop, node.last_state_sequence(), flew);
    if (ulog) {
      if (const NodeSensors* sensors = board.state.inner.recorded()) {
        ulog->sensors(*sensors, board.recorder.start_ns);  // what the estimator took in this step
      }
      ulog->input(board.inputs());  // every step: windhover-replay feeds them back (docs/ulog.md)
      if (flew) {
        ulog->step(*loop, node.last_state_sequence(), board.clock.now_ns() / 1000U, board.state.last);
      }
    }
    service_params(*loop, params, node, filter, storage, events, board.clock.now_ns() / 1000U);
    dna.after_step(board.clock.now_ns() / 1000U);
  });
  // Stop the motors on the way out, whatever the state: one last safe command.
  node.write(hal::EscCommand{});
  log.close();
  close_fc_ulog(ulog.get());
  const NodeSensors* sensors = board.state.inner.recorded();
  if (ulog && sensors != nullptr && sensors->unrecorded() > 0) {
    std::fprintf(stderr,
                 "windhover-fc: %llu sensor samples were not logged (more in one step than the log keeps): the "
                 "ULog file does not replay the estimator\n",
                 static_cast<unsigned long long>(sensors->unrecorded()));
  }
  print_exit_report(*loop, node, can);
  dna.report();
  return 0;
}

// At start: the stored parameters, if --param-file holds a whole set of this build. A missing file
// is the first run; a corrupt one or one from another build is reported (the file and what is
// wrong) and the defaults are flown, the file left as it is for a look (SAVE replaces it): the
// defaults are the compiled-in set this binary flies without a file, and refusing to start would
// ground a vehicle over a file the operator can fix over the bus (docs/parameters.md, "Start-up").
// Only a folder that does not exist stops the start: every SAVE would fail.
bool load_param_file(app::ParamTable& params, hal::posix::FileParamStorage& storage) {
  if (::access(storage.folder().c_str(), W_OK) != 0) {
    std::fprintf(stderr, "windhover-fc: --param-file %s: cannot write to its folder %s: %s\n", storage.path().c_str(),
                 storage.folder().c_str(), std::strerror(errno));
    return false;
  }
  app::ParamRecordCounters counters;
  const app::ParamLoadResult r = app::load_params(params, storage, counters);
  const char* path = storage.path().c_str();
  if (r.storage == hal::StorageResult::kEmpty) {
    std::fprintf(stderr, "windhover-fc: parameters: %s does not exist yet, flying the defaults (SAVE writes it)\n",
                 path);
  } else if (r.storage != hal::StorageResult::kOk) {
    std::fprintf(stderr, "windhover-fc: parameters: cannot read %s (%s: %s); flying the defaults\n", path,
                 hal::to_string(r.storage), storage.describe_error().c_str());
  } else if (!r.record.ok()) {
    std::fprintf(stderr, "windhover-fc: parameters: %s is %s%s%s%s; flying the defaults (SAVE replaces the file)\n",
                 path, app::to_string(r.record.status), r.record.issue.ok() ? "" : ": '", r.record.issue.key,
                 r.record.issue.ok() ? "" : "'");
  } else {
    int differ = 0;
    for (std::size_t i = 0; i < params.size(); ++i) {
      if (params.value(i) != params.info(i).default_value) {
        if (differ++ < 8) {
          std::fprintf(stderr, "windhover-fc: parameters: %s = %.9g (default %.9g)\n", params.info(i).name.data(),
                       params.value(i), params.info(i).default_value);
        }
      }
    }
    std::fprintf(stderr, "windhover-fc: parameters loaded from %s: %zu parameters, %d differ from the defaults\n", path,
                 params.size(), differ);
  }
  return true;
}

// A stored set is the vehicle's configuration and overrides --rate-hz (docs/parameters.md,
// "Start-up"). The rest of the start-up (the lockstep ESC rate, the start-up line) must then use
// the rate the loop flies, and the operator must be told that the option was not taken.
void take_stored_rate(FcOptions& o, float stored_rate_hz, const char* path) {
  // The table holds the rate as a float: --rate-hz 333.3 is stored as 333.299988, which is the
  // option, not a stored value that overrides it.
  if (stored_rate_hz == static_cast<float>(o.rate_hz)) {
    return;
  }
  const auto rate_hz = static_cast<double>(stored_rate_hz);
  std::fprintf(stderr,
               "windhover-fc: loop.rate_hz = %g Hz stored in %s is flown, not --rate-hz %g (set loop.rate_hz over the "
               "bus, or ERASE the stored set, to change it)\n",
               rate_hz, path, o.rate_hz);
  o.rate_hz = rate_hz;
  if (o.esc_rate_hz > o.rate_hz) {
    std::fprintf(stderr, "windhover-fc: RawCommand at the loop's %g Hz, not --esc-rate-hz %g: at most once per step\n",
                 o.rate_hz, o.esc_rate_hz);
    o.esc_rate_hz = o.rate_hz;
  }
}

// At start with --dna-table (docs/dna.md, "Persistence"): the stored table, if the file holds a
// whole one. A missing file is the first run; a corrupt one is reported (the file and what is
// wrong) and the allocator starts with an empty table, the file left as it is until the next new
// entry replaces it: nodes then get their preferred IDs again, so refusing to start would only
// keep every node on the bus without one. Only a folder that cannot be written stops the start.
bool load_dna_file(app::DnaServer& server, hal::posix::FileParamStorage& storage) {
  const char* path = storage.path().c_str();
  if (::access(storage.folder().c_str(), W_OK) != 0) {
    std::fprintf(stderr, "windhover-fc: --dna-table %s: cannot write to its folder %s: %s\n", path,
                 storage.folder().c_str(), std::strerror(errno));
    return false;
  }
  struct stat st {};
  if (::stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fprintf(stderr, "windhover-fc: --dna-table %s is a folder; give the path of a file in it (e.g. %s/dna.bin)\n",
                 path, path);
    return false;
  }
  app::DnaTable table;
  const app::DnaLoadResult r = app::load_dna_table(table, storage);
  if (r.storage == hal::StorageResult::kEmpty) {
    std::fprintf(
        stderr,
        "windhover-fc: dna: %s does not exist yet, starting with an empty table (the first allocation writes it)\n",
        path);
  } else if (r.storage != hal::StorageResult::kOk) {
    std::fprintf(stderr, "windhover-fc: dna: cannot read %s (%s: %s); starting with an empty table\n", path,
                 hal::to_string(r.storage), storage.describe_error().c_str());
  } else if (r.record != app::DnaRecordStatus::kOk) {
    std::fprintf(stderr,
                 "windhover-fc: dna: %s is %s; starting with an empty table (the next allocation replaces the file)\n",
                 path, app::to_string(r.record));
  } else {
    std::fprintf(stderr, "windhover-fc: dna: table loaded from %s: %s\n", path, entries(table.size()).c_str());
  }
  server.replace_table(table);
  return true;
}

// RestartNode (docs/parameters.md, "Restart"): the loop has stopped, the motors got their safe
// command, the log is closed and the report printed; the same binary starts again with the same
// arguments, and so with the saved parameters. The CAN socket is close-on-exec.
int restart_if_asked(int status, const Node& node, char** argv) {
  if (status != 0 || !node.restart_requested()) {
    return status;
  }
  std::fprintf(stderr, "windhover-fc: restarting (uavcan.protocol.RestartNode)\n");
  std::fflush(nullptr);
  ::execv("/proc/self/exe", argv);
  std::fprintf(stderr, "windhover-fc: restart failed: execv(/proc/self/exe): %s\n", std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  FcOptions o;
  try {
    o = parse_fc_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const FcUsageError& e) {
    std::fprintf(stderr, "windhover-fc: %s\n", e.what());
    return 2;
  }
  if (o.help) {
    std::fputs(fc_usage().c_str(), stdout);
    return 0;
  }
  control::VehicleParams<float> airframe;
  control::ControllerConfig gains;
  if (!load_compiled(o, airframe, gains)) {
    return 2;
  }
  // The parameter table's defaults (shared with tools/param-reference, which documents them).
  const app::ParamSet defaults = param_defaults(o, airframe, gains);
  if (const control::ConfigIssue bad = app::validate(defaults); !bad.ok()) {
    std::fprintf(stderr, "windhover-fc: configuration rejected: key '%s' = %g outside [%g, %g]%s%s\n", bad.key,
                 bad.value, bad.min, bad.max, bad.reason ? ": " : "", bad.reason ? bad.reason : "");
    return 2;
  }
  static app::ParamTable params(defaults);
  std::optional<hal::posix::FileParamStorage> storage;
  if (!o.param_file.empty()) {
    storage.emplace(o.param_file);
    if (!load_param_file(params, *storage)) {
      return 2;
    }
    take_stored_rate(o, params.active().loop.rate_hz, storage->path().c_str());
  } else {
    std::fprintf(stderr,
                 "windhover-fc: no --param-file: parameters set over the bus last until exit (SAVE is refused)\n");
  }
  static app::DnaServer dna_server(static_cast<std::uint8_t>(o.node_id));
  std::optional<hal::posix::FileParamStorage> dna_storage;
  if (!o.dna_table.empty()) {
    dna_storage.emplace(o.dna_table);
    if (!load_dna_file(dna_server, *dna_storage)) {
      return 2;
    }
  }
  SocketCanPort can;
  hal::posix::SocketCanOptions can_options;
  can_options.can_fd = o.can_fd;
  const hal::posix::CanOpenResult opened = can.open(o.iface.c_str(), can_options);
  if (!opened.ok()) {
    std::fprintf(stderr, "windhover-fc: %s\n", hal::posix::describe(opened, o.iface).c_str());
    return 2;
  }
  // The log only once the bus is open, so that a bad interface leaves no file behind.
  std::FILE* log_file = nullptr;
  if (!o.log_file.empty()) {
    log_file = std::fopen(o.log_file.c_str(), "w");
    if (log_file == nullptr) {
      std::fprintf(stderr, "windhover-fc: cannot create the log %s: %s; check that its folder exists and is writable\n",
                   o.log_file.c_str(), std::strerror(errno));
      return 2;
    }
  }
  // SIGINT/SIGTERM end the loop after the current step; the log is then closed whole and the
  // exit report printed.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!o.lockstep) {
    const hal::posix::RealtimeResult rt = hal::posix::enter_realtime(80);
    std::fprintf(stderr, "windhover-fc: %s\n", rt.message.c_str());
  }
  app::FcNodeConfig node_config;
  node_config.identity.node_id = static_cast<std::uint8_t>(o.node_id);
  const hal::posix::HostUniqueId unique_id =
      hal::posix::host_unique_id(node_config.identity.name, node_config.identity.node_id, o.unique_id);
  node_config.identity.unique_id = unique_id.id;
  node_config.identity.vcs_commit = build::kVcsCommit;
  node_config.state_source_node_id = static_cast<std::uint8_t>(o.plant_node_id);
  node_config.esc_node_id = static_cast<std::uint8_t>(o.plant_node_id);
  node_config.esc_rate_hz = static_cast<float>(o.lockstep ? o.rate_hz : o.esc_rate_hz);
  node_config.use_frame_timestamps = !o.lockstep;
  node_config.frame_format = o.can_fd ? dronecan::FrameFormat::kFd : dronecan::FrameFormat::kClassic;
  node_config.sensor_node_id = static_cast<std::uint8_t>(o.sensor_node_id);
  node_config.gnss_delay_us = static_cast<std::uint64_t>(o.gnss_delay_ms * 1000.0);
  node_config.ext_delay_us = static_cast<std::uint64_t>(o.ext_delay_ms * 1000.0);
  if (o.pilot_rc) {
    node_config.rc_node_id = static_cast<std::uint8_t>(o.rc_node_id);
  }
  if (o.gnss_origin) {
    node_config.gnss_origin = *o.gnss_origin;
    node_config.gnss_origin_set = true;
  }
  static Node node(can, node_config);
  node.attach_params(params);
  hal::posix::FileParamStorage* store = storage ? &*storage : nullptr;
  DnaService dna(dna_storage ? &dna_server : nullptr, dna_storage ? &*dna_storage : nullptr);
  if (dna_storage) {
    node.attach_allocator(dna_server);
    std::fprintf(stderr, "windhover-fc: dynamic node ID allocator on (docs/dna.md), table %s\n",
                 dna_storage->path().c_str());
  }
  std::fprintf(stderr,
               "windhover-fc: node %d on %s, airframe %s, gains %s, %s at %.0f Hz, RawCommand at %.0f Hz, mission %s\n",
               o.node_id, o.iface.c_str(), o.airframe.c_str(), o.gains.c_str(), o.lockstep ? "lockstep" : "real time",
               o.rate_hz, static_cast<double>(node_config.esc_rate_hz), mission_name(o.mission));
  if (o.pilot_rc) {
    std::fprintf(stderr,
                 "windhover-fc: pilot on RCInput from node %d (RC loss: %s after %.2f s), mission %s on the mode "
                 "switch's high position\n",
                 o.rc_node_id, o.rc_loss == app::RcLossAction::kLand ? "land" : "hold", o.rc_loss_timeout_s,
                 mission_name(o.mission));
  }
  std::fprintf(stderr, "windhover-fc: GetNodeInfo: %.*s %d.%d, vcs_commit %s, unique_id %s (%s)\n",
               static_cast<int>(node_config.identity.name.size()), node_config.identity.name.data(),
               node_config.identity.software_major, node_config.identity.software_minor, build::kVcsRevisionText,
               hal::posix::unique_id_hex(unique_id.id).c_str(), unique_id.source.c_str());
  if (o.estimate) {
    // The on-board estimator (firmware/estimation) on the sensor node's messages. Site settings
    // a user gives: the declination and local gravity (the airframe's); the rest are the
    // estimator's defaults (docs/estimator.md, section 8).
    static estimation::Eskf filter;
    const control::ConfigIssue bad = filter.configure(params.active().estimator);
    if (!bad.ok()) {
      std::fprintf(stderr, "windhover-fc: estimator configuration rejected: key '%s' = %g outside [%g, %g]\n", bad.key,
                   bad.value, bad.min, bad.max);
      return 2;
    }
    app::FcSensorQueues& q = node.sensors();
    static NodeSensors sensors{{&q.imu}, {&q.baro}, {&q.mag}, {&q.gnss}, {&q.ext}};
    static NodeEstimator estimator(filter, sensors.imu, sensors.baro, sensors.mag, sensors.gnss, sensors.ext);
    const EstimatorState state{&node, &estimator, &sensors};
    std::fprintf(stderr, "windhover-fc: flying on the on-board estimate (sensors from node %d, GNSS origin %s)\n",
                 o.sensor_node_id, o.gnss_origin ? "given" : "the first 3-D fix");
    if (o.lockstep) {
      return restart_if_asked(fly(o, can, node, LockstepClock(&can, &node, o.plant_timeout_ms), state, params, &filter,
                                  store, log_file, dna),
                              node, argv);
    }
    return restart_if_asked(
        fly(o, can, node, hal::posix::MonotonicClock{}, state, params, &filter, store, log_file, dna), node, argv);
  }
  if (o.lockstep) {
    return restart_if_asked(fly(o, can, node, LockstepClock(&can, &node, o.plant_timeout_ms), NodeState{&node}, params,
                                nullptr, store, log_file, dna),
                            node, argv);
  }
  return restart_if_asked(
      fly(o, can, node, hal::posix::MonotonicClock{}, NodeState{&node}, params, nullptr, store, log_file, dna), node,
      argv);
}
