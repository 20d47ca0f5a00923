// Command line of windhover-fc, and the exit report. Parsing is separate so that every bad input
// is tested (each error names the option, the value and what is allowed).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "boards/linux/fc_board.hpp"
#include "firmware/app/gnss_local.hpp"
#include "firmware/app/node_unique_id.hpp"
#include "firmware/app/params.hpp"
#include "firmware/app/pilot.hpp"
#include "firmware/app/setpoint_source.hpp"
#include "firmware/control/controller_config.hpp"
#include "firmware/control/vehicle_params.hpp"
#include "sil/missions/mission.hpp"

namespace windhover::boards::linux_board {

class FcUsageError : public std::runtime_error {
 public:
  explicit FcUsageError(const std::string& m) : std::runtime_error(m) {}
};

struct FcOptions {
  bool help{false};
  std::string iface{"vcan0"};
  std::string airframe{"iris"};
  std::string gains;  // default: the airframe's tuned set
  double rate_hz{400.0};
  double esc_rate_hz{400.0};
  missions::Mission mission{missions::Mission::kHold};
  app::MissionFrame mission_frame{app::MissionFrame::kAbsolute};
  bool lockstep{false};
  bool can_fd{false};      // --can-fd: DroneCAN over CAN FD (docs/canfd.md); the plant must agree
  double duration_s{0.0};  // 0: until SIGINT or SIGTERM
  std::string log_file;
  int node_id{10};
  int plant_node_id{20};
  std::optional<app::UniqueId> unique_id;  // --unique-id; unset: from the host (hal/linux/host_identity.hpp)
  bool arm{true};
  double arm_after_s{0.0};
  std::uint32_t telemetry_every_steps{400};
  std::int64_t plant_timeout_ms{1000};
  double stale_limit_periods{3.0};
  // What the loop flies on: the plant's windhover.sil.VehicleState, or the on-board estimator on
  // the sensor messages of the sensor node (firmware/app/sensor_messages.hpp).
  bool estimate{false};
  int sensor_node_id{20};
  std::optional<app::GeodeticOrigin> gnss_origin;  // unset: the first 3-D fix
  double gnss_delay_ms{110.0};
  double ext_delay_ms{10.0};
  double mag_declination_deg{0.0};
  // --param-file: where SAVE writes the parameters and where they are loaded from at start;
  // empty (the default): nothing is persisted, SAVE and ERASE are refused (docs/parameters.md).
  std::string param_file;
  // --dna-table: runs the dynamic node ID allocator (docs/dna.md) with its table in this file
  // (loaded at start, saved after each new entry); empty (the default): no allocator.
  std::string dna_table;
  // Flying with a pilot (docs/pilot.md): --pilot rc takes RCInput from --rc-node-id, arms by its
  // switch and flies what its mode switch selects; the default (none) arms by itself (AutoArm)
  // and flies --mission, as every SIL run without a pilot does.
  bool pilot_rc{false};
  int rc_node_id{30};
  app::RcLossAction rc_loss{app::RcLossAction::kLand};
  double rc_loss_timeout_s{0.5};
  bool arm_given{false};  // --no-arm or --arm-after-s given (they belong to the automatic arming)
};

[[nodiscard]] FcOptions parse_fc_options(const std::vector<std::string>& args);
[[nodiscard]] std::string fc_usage();
[[nodiscard]] const char* mission_name(missions::Mission m);

// Looks the airframe and gains up in the compiled-in sets; prints what is wrong and false if not.
[[nodiscard]] bool load_compiled(FcOptions& o, control::VehicleParams<float>& airframe,
                                 control::ControllerConfig& gains);

// The parameter table's defaults (docs/parameters.md, "Table"): the compiled-in airframe and gains,
// the command line's loop settings, the estimator's defaults with the site's gravity and
// declination. windhover-fc starts from them; tools/param-reference documents them.
[[nodiscard]] app::ParamSet param_defaults(const FcOptions& o, const control::VehicleParams<float>& airframe,
                                           const control::ControllerConfig& gains);

// The exit report on stderr: safety counters, loop timing, bus counters.
template <typename Loop>
void print_exit_report(const Loop& loop, const Node& node, const SocketCanPort& can);

}  // namespace windhover::boards::linux_board

#include "boards/linux/fc_report.hpp"
