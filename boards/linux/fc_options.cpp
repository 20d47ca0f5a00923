#include "boards/linux/fc_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>

#include "firmware/app/settings.hpp"
#include "hal/linux/geodetic_option.hpp"
#include "hal/linux/host_identity.hpp"
#include "hal/linux/option_values.hpp"
#include "windhover/compiled_settings.hpp"

namespace windhover::boards::linux_board {
namespace {

double number(const std::string& option, const std::string& text, double min, double max) {
  return hal::posix::option_number<FcUsageError>(option, text, min, max);
}

int whole(const std::string& option, const std::string& text, int min, int max) {
  return hal::posix::option_whole<FcUsageError>(option, text, min, max);
}

template <typename Sets>
std::string names_of(const Sets& sets) {
  std::string s;
  for (const app::SettingSet& set : sets) {
    s += (s.empty() ? "" : ", ") + std::string(set.name);
  }
  return s;
}

template <typename Sets>
const app::SettingSet* find(const Sets& sets, const std::string& name) {
  for (const app::SettingSet& set : sets) {
    if (name == set.name) {
      return &set;
    }
  }
  return nullptr;
}

}  // namespace

const char* mission_name(missions::Mission m) {
  switch (m) {
    case missions::Mission::kPaper:
      return "paper";
    case missions::Mission::kHold:
      return "hold";
    case missions::Mission::kStep:
      return "step";
    case missions::Mission::kFigure8:
      return "figure8";
  }
  return "?";
}

std::string fc_usage() {
  return "usage: windhover-fc [options]\n"
         "\n"
         "The Windhover flight firmware for a Linux board: flies the vehicle on a SocketCAN bus\n"
         "(state: windhover.sil.VehicleState, rotor speeds: esc.Status; commands: esc.RawCommand,\n"
         "ArmingStatus, NodeStatus; answers GetNodeInfo and the parameter services GetSet, ExecuteOpcode,\n"
         "RestartNode, GetTransportStats: tools/param/windhover-param). Airframes and gains are compiled in.\n"
         "\n"
         "options:\n"
         "  --iface NAME          CAN interface (default vcan0; can0 on a flight computer)\n"
         "  --airframe NAME       compiled-in airframe (default iris)\n"
         "  --gains NAME          compiled-in gain set (default: the airframe's)\n"
         "  --rate-hz HZ          control rate, 100 to 8000 (default 400)\n"
         "  --esc-rate-hz HZ      RawCommand rate, 50 to the control rate (default 400)\n"
         "  --mission NAME        hold, step, figure8 or paper (default hold)\n"
         "  --mission-frame F     absolute (the mission in the state's frame, default) or arming (moved\n"
         "                        so that it starts where the vehicle is when it arms: for a GNSS\n"
         "                        estimate, whose frame is off by the receiver's error)\n"
         "  --lockstep            one step per state the plant sends (deterministic; plant in --lockstep too)\n"
         "  --can-fd              DroneCAN over CAN FD (the interface needs MTU 72: sudo ip link set vcan0\n"
         "                        mtu 72; windhover-plant --can-fd too; docs/canfd.md)\n"
         "  --duration-s S        stop after S seconds of flight time (default: until SIGINT/SIGTERM)\n"
         "  --log FILE            one CSV row per flown step (for windhover-sil-report)\n"
         "  --node-id N           this node's id, 1 to 127 (default 10)\n"
         "  --plant-node-id N     the node whose state and ESC telemetry are believed (default 20)\n" +
         hal::posix::unique_id_option_help() +
         "  --no-arm              never request arming (the motors stay stopped)\n"
         "  --arm-after-s S       request arming only after S seconds (default 0)\n"
         "  --pilot P             none (default: arm by itself, fly --mission) or rc (a pilot on\n"
         "                        dronecan.sensors.rc.RCInput: arm switch, sticks, mode switch;\n"
         "                        docs/pilot.md)\n"
         "  --rc-node-id N        rc: the RC receiver node whose RCInput is flown on (default 30)\n"
         "  --rc-loss A           rc: land (default) or hold when RC is lost\n"
         "  --rc-loss-timeout-s S rc: no usable RCInput this long is RC loss, 0.05 to 10 (default 0.5)\n"
         "  --telemetry-every N   one telemetry line every N steps on stderr, 0 for none (default 400)\n"
         "  --plant-timeout-ms MS lockstep: how long to wait for the plant's next state (default 1000)\n"
         "  --stale-limit-periods N  a state older than N periods is stale (default 3)\n"
         "  --state-source S      vehicle-state (the plant's windhover.sil.VehicleState, default) or\n"
         "                        estimate (the on-board estimator on RawIMU, StaticPressure,\n"
         "                        MagneticFieldStrength2, Fix2 or ExternalPose from the sensor node)\n"
         "  --sensor-node-id N    estimate: the node whose sensor messages are taken (default 20)\n"
         "  --gnss-origin LAT,LON,ALT  estimate: the local frame's origin (default: the first 3-D fix)\n"
         "  --gnss-delay-ms MS    estimate: a fix was measured this long before it arrived, 0 to 300\n"
         "                        (default 110)\n"
         "  --ext-delay-ms MS     estimate: the same for ExternalPose, 0 to 300 (default 10)\n"
         "  --mag-declination-deg D  estimate: magnetic north east of true north, -180 to 180 (default 0)\n"
         "  --param-file PATH     parameters: loaded at start (a stored set overrides the compiled-in\n"
         "                        airframe and gains and --rate-hz, --stale-limit-periods), written by\n"
         "                        SAVE, removed by ERASE (default: none, nothing is persisted and SAVE\n"
         "                        is refused); its folder must exist\n"
         "  --dna-table PATH      run the dynamic node ID allocator (uavcan.protocol.dynamic_node_id,\n"
         "                        docs/dna.md) with its unique_id -> node ID table in PATH: loaded at\n"
         "                        start, saved after every new entry (default: none, no allocator);\n"
         "                        its folder must exist\n"
         "  --help                this text\n";
}

FcOptions parse_fc_options(const std::vector<std::string>& args) {
  FcOptions o;
  bool esc_rate_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        throw FcUsageError(a + " needs a value; see --help");
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--iface") {
      o.iface = value();
    } else if (a == "--airframe") {
      o.airframe = value();
    } else if (a == "--gains") {
      o.gains = value();
    } else if (a == "--rate-hz") {
      o.rate_hz = number(a, value(), 100.0, 8000.0);
    } else if (a == "--esc-rate-hz") {
      o.esc_rate_hz = number(a, value(), 50.0, 8000.0);
      esc_rate_given = true;
    } else if (a == "--mission") {
      const std::string m = value();
      if (m == "hold")
        o.mission = missions::Mission::kHold;
      else if (m == "step")
        o.mission = missions::Mission::kStep;
      else if (m == "figure8")
        o.mission = missions::Mission::kFigure8;
      else if (m == "paper")
        o.mission = missions::Mission::kPaper;
      else
        throw FcUsageError("--mission = '" + m + "' is not one of: hold, step, figure8, paper");
    } else if (a == "--mission-frame") {
      const std::string f = value();
      if (f == "absolute")
        o.mission_frame = app::MissionFrame::kAbsolute;
      else if (f == "arming")
        o.mission_frame = app::MissionFrame::kFromArming;
      else
        throw FcUsageError("--mission-frame = '" + f + "' is not one of: absolute, arming");
    } else if (a == "--lockstep") {
      o.lockstep = true;
    } else if (a == "--can-fd") {
      o.can_fd = true;
    } else if (a == "--duration-s") {
      o.duration_s = number(a, value(), 0.01, 86400.0);
    } else if (a == "--log") {
      o.log_file = value();
    } else if (a == "--node-id") {
      o.node_id = whole(a, value(), 1, 127);
    } else if (a == "--plant-node-id") {
      o.plant_node_id = whole(a, value(), 1, 127);
    } else if (a == "--state-source") {
      const std::string v = value();
      if (v != "vehicle-state" && v != "estimate") {
        throw FcUsageError("--state-source = '" + v + "' is not one of: vehicle-state, estimate");
      }
      o.estimate = v == "estimate";
    } else if (a == "--sensor-node-id") {
      o.sensor_node_id = whole(a, value(), 1, 127);
    } else if (a == "--gnss-origin") {
      const hal::posix::GeodeticOriginOption g = hal::posix::parse_geodetic_origin(a, value());
      if (!g.origin) {
        throw FcUsageError(g.error);
      }
      o.gnss_origin = g.origin;
    } else if (a == "--gnss-delay-ms") {
      o.gnss_delay_ms = number(a, value(), 0.0, 300.0);
    } else if (a == "--ext-delay-ms") {
      o.ext_delay_ms = number(a, value(), 0.0, 300.0);
    } else if (a == "--mag-declination-deg") {
      o.mag_declination_deg = number(a, value(), -180.0, 180.0);
    } else if (a == "--unique-id") {
      const hal::posix::UniqueIdOption id = hal::posix::parse_unique_id_option(a, value());
      if (!id.id) {
        throw FcUsageError(id.error);
      }
      o.unique_id = id.id;
    } else if (a == "--param-file") {
      o.param_file = value();
      if (o.param_file.empty()) {
        throw FcUsageError("--param-file needs a path, got ''");
      }
    } else if (a == "--dna-table") {
      o.dna_table = value();
      if (o.dna_table.empty()) {
        throw FcUsageError("--dna-table needs a path, got ''");
      }
    } else if (a == "--no-arm") {
      o.arm = false;
      o.arm_given = true;
    } else if (a == "--arm-after-s") {
      o.arm_after_s = number(a, value(), 0.0, 3600.0);
      o.arm_given = true;
    } else if (a == "--pilot") {
      const std::string v = value();
      if (v != "none" && v != "rc") {
        throw FcUsageError("--pilot = '" + v + "' is not one of: none, rc");
      }
      o.pilot_rc = v == "rc";
    } else if (a == "--rc-node-id") {
      o.rc_node_id = whole(a, value(), 1, 127);
    } else if (a == "--rc-loss") {
      const std::string v = value();
      if (v == "land")
        o.rc_loss = app::RcLossAction::kLand;
      else if (v == "hold")
        o.rc_loss = app::RcLossAction::kHold;
      else
        throw FcUsageError("--rc-loss = '" + v + "' is not one of: land, hold");
    } else if (a == "--rc-loss-timeout-s") {
      o.rc_loss_timeout_s = number(a, value(), 0.05, 10.0);
    } else if (a == "--telemetry-every") {
      o.telemetry_every_steps = static_cast<std::uint32_t>(whole(a, value(), 0, 1000000));
    } else if (a == "--stale-limit-periods") {
      o.stale_limit_periods = number(a, value(), 1.0, 1000.0);
    } else if (a == "--plant-timeout-ms") {
      o.plant_timeout_ms = whole(a, value(), 10, 600000);
    } else {
      throw FcUsageError("unknown option '" + a + "'; see --help");
    }
  }
  if (!esc_rate_given) {
    o.esc_rate_hz = std::min(o.esc_rate_hz, o.rate_hz);
  }
  if (o.esc_rate_hz > o.rate_hz) {
    char rates[96];
    std::snprintf(rates, sizeof rates, "(%g Hz > %g Hz)", o.esc_rate_hz, o.rate_hz);
    throw FcUsageError(std::string("--esc-rate-hz must not exceed --rate-hz ") + rates +
                       ": RawCommand goes out at most once per control step");
  }
  if (o.node_id == o.plant_node_id) {
    throw FcUsageError("--node-id and --plant-node-id must differ (both " + std::to_string(o.node_id) + ")");
  }
  if (o.node_id == o.sensor_node_id) {
    throw FcUsageError("--node-id and --sensor-node-id must differ (both " + std::to_string(o.node_id) + ")");
  }
  if (!o.dna_table.empty() && o.dna_table == o.param_file) {
    throw FcUsageError("--dna-table and --param-file must name different files (both " + o.dna_table + ")");
  }
  if (o.pilot_rc && o.arm_given) {
    throw FcUsageError(
        "--no-arm and --arm-after-s belong to the automatic arming; with --pilot rc the pilot's "
        "switch arms");
  }
  if (o.pilot_rc && (o.rc_node_id == o.node_id || o.rc_node_id == o.plant_node_id)) {
    throw FcUsageError("--rc-node-id " + std::to_string(o.rc_node_id) +
                       " must differ from --node-id and --plant-node-id");
  }
  return o;
}

bool load_compiled(FcOptions& o, control::VehicleParams<float>& airframe, control::ControllerConfig& gains) {
  if (o.gains.empty()) {
    o.gains = o.airframe;
  }
  const app::SettingSet* a = find(app::compiled::kAirframeSets, o.airframe);
  if (a == nullptr) {
    std::fprintf(stderr, "windhover-fc: no airframe '%s' compiled in; compiled-in airframes: %s\n", o.airframe.c_str(),
                 names_of(app::compiled::kAirframeSets).c_str());
    return false;
  }
  const app::SettingSet* g = find(app::compiled::kGainsSets, o.gains);
  if (g == nullptr) {
    std::fprintf(stderr, "windhover-fc: no gain set '%s' compiled in; compiled-in gain sets: %s\n", o.gains.c_str(),
                 names_of(app::compiled::kGainsSets).c_str());
    return false;
  }
  control::ConfigIssue issue = app::apply_airframe(a->settings, airframe);
  if (issue.ok()) {
    issue = app::apply_gains(g->settings, gains);
  }
  if (!issue.ok()) {
    std::fprintf(stderr, "windhover-fc: compiled-in setting '%s' = %g rejected: allowed [%g, %g]%s%s\n", issue.key,
                 issue.value, issue.min, issue.max, issue.reason ? ", " : "", issue.reason ? issue.reason : "");
    return false;
  }
  return true;
}

app::ParamSet param_defaults(const FcOptions& o, const control::VehicleParams<float>& airframe,
                             const control::ControllerConfig& gains) {
  app::ParamSet defaults;
  defaults.airframe = airframe;
  defaults.controller = gains;
  defaults.loop.rate_hz = static_cast<float>(o.rate_hz);
  defaults.loop.telemetry_every_steps = o.telemetry_every_steps;
  defaults.loop.stale_limit_periods = static_cast<float>(o.stale_limit_periods);
  defaults.estimator.gravity_m_s2 = airframe.gravity_m_s2;
  defaults.estimator.mag_declination_rad = static_cast<float>(o.mag_declination_deg * std::numbers::pi / 180.0);
  return defaults;
}

}  // namespace windhover::boards::linux_board
