// The parameters on the stm32h743 board (docs/parameters.md): the table loaded from the flash
// sector pair at boot, GetSet through the node as on Linux, accepted values put into force between
// two steps, SAVE/ERASE as a flash job the loop polls (drivers/flash_param_storage.hpp), answered
// through FcNode::finish_opcode() when the job ends. The Linux flight controller does the same in
// boards/linux/fc_main.cpp (service_params), with a file written in one call.
//
// What differs from Linux, and why:
//   * SAVE/ERASE never wait: erasing a sector takes up to ~2 s. start_save_with() encodes the
//     staged set into the driver's buffer and returns; after_step() polls the job once per loop
//     period (one status read, or one flash word) and answers the opcode when it ends. A second
//     opcode meanwhile is answered busy by the node (code 3).
//   * Refused unless disarmed when the opcode is taken (code 1), as on Linux. A job started while
//     disarmed runs on if the vehicle arms during it: bank 2 is not the code's bank, so the loop's
//     timing does not change, and a power loss keeps the last good set either way.
//   * Templated on the loop, the node, the storage and the estimator hook, so that the host tests
//     run it on the flash controller model (tests/boards/stm32h743/flash_param_storage_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>

#include "boards/stm32h743/board.hpp"
#include "firmware/app/param_record.hpp"
#include "firmware/app/params.hpp"
#include "firmware/app/safety.hpp"
#include "firmware/protocol/messages/param_execute_opcode.hpp"
#include "hal/param_storage.hpp"

namespace windhover::boards::stm32h743 {

// The table's defaults: the compiled-in airframe and gains, the board's loop settings, the
// estimator's defaults with the airframe's gravity and the site's declination (what the board flew
// before it had parameters).
[[nodiscard]] inline app::ParamSet board_param_defaults(const control::VehicleParams<float>& airframe,
                                                        const control::ControllerConfig& gains,
                                                        const app::LoopConfig& loop) {
  app::ParamSet d;
  d.airframe = airframe;
  d.controller = gains;
  d.loop = loop;
  d.estimator.gravity_m_s2 = airframe.gravity_m_s2;
  d.estimator.mag_declination_rad = Board::kMagDeclinationDeg * std::numbers::pi_v<float> / 180.0F;
  return d;
}

// What the boot found (the board's status: BoardParamStatus::boot).
enum class ParamBoot : std::uint8_t {
  kLoaded = 0,     // a stored set of this build: in force
  kEmpty,          // nothing stored (never saved, or erased): the compiled-in defaults
  kRecordRefused,  // a stored record the checks refuse (record_status says why): the defaults
  kStorageError,   // the flash could not be read: the defaults
};

[[nodiscard]] inline const char* to_string(ParamBoot b) {
  switch (b) {
    case ParamBoot::kLoaded:
      return "stored parameters loaded";
    case ParamBoot::kEmpty:
      return "nothing stored: flying the defaults";
    case ParamBoot::kRecordRefused:
      return "stored record refused: flying the defaults";
    case ParamBoot::kStorageError:
      return "parameter storage unreadable: flying the defaults";
  }
  return "?";
}

// The board's parameter status: what a debugger reads (g_param_status in app/main.cpp).
struct BoardParamStatus {
  ParamBoot boot{ParamBoot::kEmpty};
  app::ParamRecordStatus record_status{app::ParamRecordStatus::kOk};  // kRecordRefused: why
  std::uint32_t differ_from_defaults{0};                              // kLoaded: values not the default
  std::uint32_t saves{0};                                             // SAVE jobs finished ok
  std::uint32_t erases{0};                                            // ERASE jobs finished ok
  std::uint32_t job_failures{0};    // jobs that ended with kIoError (the driver's fault() says why)
  std::uint32_t refused_armed{0};   // opcodes refused because the loop was not disarmed
  std::uint32_t staged_refused{0};  // staged sets the loop refused (reverted)
};

// At boot: the stored set into the table when it is whole and for this build; else the defaults,
// and the status says which.
template <hal::ParamStorage Storage>
BoardParamStatus load_board_params(app::ParamTable& table, Storage& storage) {
  BoardParamStatus status;
  app::ParamRecordCounters counters;
  const app::ParamLoadResult r = app::load_params(table, storage, counters);
  if (r.storage == hal::StorageResult::kEmpty) {
    status.boot = ParamBoot::kEmpty;
  } else if (r.storage != hal::StorageResult::kOk) {
    status.boot = ParamBoot::kStorageError;
  } else if (!r.record.ok()) {
    status.boot = ParamBoot::kRecordRefused;
    status.record_status = r.record.status;
  } else {
    status.boot = ParamBoot::kLoaded;
    for (std::size_t i = 0; i < table.size(); ++i) {
      status.differ_from_defaults += table.value(i) != table.info(i).default_value ? 1U : 0U;
    }
  }
  return status;
}

// Between two steps (the loop's after_step): staged values into force, then the storage job.
// `configure_estimator(const estimation::EskfConfig&) -> control::ConfigIssue` re-configures the
// board's estimator when an est. value changed (a no-op when the board flies on VehicleState).
template <typename Storage>
class BoardParamService {
 public:
  BoardParamService(app::ParamTable& table, Storage& storage, BoardParamStatus& status)
      : table_(table), storage_(storage), status_(status) {}

  template <typename Loop, typename Node, typename ConfigureEstimator>
  void after_step(Loop& loop, Node& node, std::uint64_t now_us, ConfigureEstimator&& configure_estimator) {
    const bool disarmed = loop.safety().mode() == app::FlightMode::kDisarmed;
    apply_staged(loop, disarmed, configure_estimator);
    table_.set_disarmed(disarmed);
    if (storage_.busy()) {
      if (!storage_.poll(now_us)) {
        finish(node, storage_.result());
      }
      return;
    }
    const std::optional<std::uint8_t> op = node.pending_opcode();
    if (!op) {
      return;
    }
    if (!disarmed) {
      ++status_.refused_armed;
      node.finish_opcode(false, Node::kOpcodeErrorNotDisarmed);
      return;
    }
    saving_ = *op == dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
    const hal::StorageResult started = saving_ ? storage_.start_save_with([this](std::span<std::uint8_t> out) {
      return app::encode_param_record(table_, table_.staged(), out);
    })
                                               : storage_.start_erase();
    if (started != hal::StorageResult::kOk) {
      finish(node, started);
    }
  }

 private:
  template <typename Loop, typename ConfigureEstimator>
  void apply_staged(Loop& loop, bool disarmed, ConfigureEstimator& configure_estimator) {
    const std::uint8_t pending = table_.pending();
    const app::ParamSet& s = table_.staged();
    if ((pending & app::kStagedRebuild) != 0 && disarmed) {
      control::ConfigIssue issue = loop.apply_staged(s.airframe, s.controller, s.loop, true);
      bool estimator_changed = false;
      for (std::size_t i = 0; i < table_.size() && !estimator_changed; ++i) {
        estimator_changed =
            table_.info(i).group == app::ParamGroup::kEstimator && table_.value(i) != table_.active_value(i);
      }
      if (issue.ok() && estimator_changed) {
        issue = configure_estimator(s.estimator);  // restarts the estimate: only while disarmed
      }
      if (issue.ok()) {
        table_.commit_all();
      } else {
        ++status_.staged_refused;
        table_.revert();
      }
    } else if ((pending & app::kStagedLive) != 0) {
      (void)loop.apply_staged(s.airframe, s.controller, s.loop, false);
      table_.commit_live();
    }
  }

  template <typename Node>
  void finish(Node& node, hal::StorageResult r) {
    const bool ok = r == hal::StorageResult::kOk;
    if (ok) {
      ++(saving_ ? status_.saves : status_.erases);
    } else {
      ++status_.job_failures;
    }
    node.finish_opcode(ok, Node::kOpcodeErrorStorage);
  }

  app::ParamTable& table_;
  Storage& storage_;
  BoardParamStatus& status_;
  bool saving_{false};
};

}  // namespace windhover::boards::stm32h743
