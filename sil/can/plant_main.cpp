// windhover-plant: the vehicle on the CAN bus. It flies the simulated plant of windhover-sim
// (scenarios, airframes, disturbances) and plays what the flight controller talks to: four ESCs
// (uavcan.equipment.esc.RawCommand in, esc.Status out, motors stopped when commands stop) and the
// state sensors (windhover.sil.VehicleState out). Real time, or lockstep (one plant step per
// RawCommand: deterministic, as fast as the bus allows). Its sensor and ESC settings are DroneCAN
// parameters (sil/can/plant_params.hpp, docs/parameters.md): GetSet, SAVE/ERASE to --param-file,
// and RestartNode, which re-executes this binary with the same arguments.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "firmware/app/dronecan_node.hpp"
#include "firmware/app/sensor_messages.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/linux/geodetic_option.hpp"
#include "hal/linux/host_identity.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "sil/can/esc_emulator.hpp"
#include "sil/can/plant_dna.hpp"
#include "sil/can/plant_params.hpp"
#include "sil/can/plant_ulog.hpp"
#include "sil/config/json_fields.hpp"
#include "sil/plant/raw_sensors.hpp"
#include "sil/sim/plant_harness.hpp"
#include "sil/sim/sim_options.hpp"
#include "windhover/build_revision.hpp"

namespace {

using namespace windhover;
using namespace windhover::sil;

volatile bool g_stop = false;
extern "C" void on_signal(int /*signal*/) { g_stop = true; }

struct PlantOptions {
  SimOptions sim;
  std::string iface{"vcan0"};
  int node_id{20};
  bool node_id_auto{false};  // --node-id auto[:N]: node_id is the preferred one (sil/can/plant_dna.hpp)
  int fc_node_id{10};
  std::optional<app::UniqueId> unique_id;  // --unique-id; unset: from the host (hal/linux/host_identity.hpp)
  bool lockstep{false};
  bool can_fd{false};  // --can-fd: DroneCAN over CAN FD (docs/canfd.md); the controller must agree
  // The ESC emulator's defaults (EscEmulatorConfig, which the parameter reference reads). The
  // status rate is per ESC in real time; lockstep sends every step.
  double esc_status_hz{static_cast<double>(EscEmulatorConfig{}.status_rate_hz)};
  double esc_timeout_ms{static_cast<double>(EscEmulatorConfig{}.command_timeout_us) / 1000.0};
  std::string log_file;
  std::string param_file;      // --param-file: the plant's parameters, loaded at start, SAVE writes them
  double fc_timeout_s{2.0};    // lockstep: give up when the controller is silent this long
  double arm_timeout_s{60.0};  // real time: give up when the controller has not armed after this long
  bool ground{false};          // --ground-at-start: a flat ground at the start height
  // --state-source estimate: the raw sensors' messages too; the world origin's geodetic position.
  app::GeodeticOrigin gnss_origin{47.397742, 8.545594, 488.0};
};

std::string plant_usage() {
  return "usage: windhover-plant [options]\n"
         "\n"
         "The simulated vehicle as a DroneCAN node (id 20 by default): four ESCs and the state sensors of\n"
         "windhover-sim's plant, on a SocketCAN interface. Pair it with windhover-fc (tools/sil-flight).\n"
         "\n"
         "CAN options:\n"
         "  --iface NAME          CAN interface (default vcan0)\n"
         "  --node-id N           this node's id, 1 to 127 (default 20); auto or auto:N: asks the bus's\n"
         "                        allocator for one, preferring N (default 20), for up to --arm-timeout-s "
         "(docs/dna.md)\n"
         "  --fc-node-id N        the flight controller whose RawCommand and ArmingStatus are obeyed (default 10)\n" +
         hal::posix::unique_id_option_help() +
         "  --lockstep            one plant step per RawCommand (windhover-fc --lockstep)\n"
         "  --can-fd              DroneCAN over CAN FD (the interface needs MTU 72: sudo ip link set vcan0\n"
         "                        mtu 72; windhover-fc --can-fd too; docs/canfd.md)\n"
         "  --esc-status-hz HZ    esc.Status rate per ESC in real time, 1 to 1000 (default " +
         std::to_string(EscEmulatorConfig{}.status_rate_hz) +
         ")\n"
         "  --esc-timeout-ms MS   a motor stops when no RawCommand came for this long (default " +
         std::to_string(EscEmulatorConfig{}.command_timeout_us / 1000U) +
         ")\n"
         "  --fc-timeout-s S      lockstep: stop when the controller is silent this long (default 2)\n"
         "  --arm-timeout-s S     real time: stop when the controller has not armed after S s (default 60);\n"
         "                        until it arms the vehicle is held at its start point. Lockstep: how long\n"
         "                        to wait for its first command (the first state is sent again every 0.1 s)\n"
         "  --log FILE            one CSV row per plant step (for windhover-sil-report); FILE.ulg beside it\n"
         "                        (FILE.csv gives FILE.ulg): the plant's side as a ULog file (docs/ulog.md)\n"
         "  --param-file PATH     the sensor and ESC parameters (docs/parameters.md): loaded at start,\n"
         "                        written by a SAVE over the bus (windhover-param --node 20 save)\n"
         "  --ground-at-start     a flat ground at the start height: the vehicle stands on it, can take off\n"
         "                        from it and land on it (flights with a pilot: docs/pilot.md)\n"
         "  --gnss-origin LAT,LON,ALT  with --state-source estimate: where the world origin is\n"
         "                        (default 47.397742,8.545594,488)\n"
         "\n"
         "With --state-source estimate the node also sends what a DroneCAN IMU, GNSS/compass/baro module\n"
         "or motion-capture bridge would (--sensors outdoor|indoor): RawIMU once per plant step,\n"
         "StaticPressure and StaticTemperature at 50 Hz, MagneticFieldStrength2 at 50 Hz, and Fix2 at\n"
         "10 Hz or ExternalPose at 100 Hz when their latency has passed; VehicleState stays on the bus as\n"
         "the truth (windhover-fc --state-source estimate flies on the sensors).\n"
         "\n"
         "plant options (as windhover-sim; --rate-hz is the plant step and state rate, default 400):\n" +
         sim_usage().substr(sim_usage().find("  --scenario"));
}

PlantOptions parse_plant_options(const std::vector<std::string>& args) {
  PlantOptions o;
  std::vector<std::string> rest;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        throw UsageError(a + " needs a value; see --help");
      }
      return args[++i];
    };
    auto whole = [&](int min, int max) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < min || n > max) {
        throw UsageError(a + " = '" + v + "' is not a whole number in [" + std::to_string(min) + ", " +
                         std::to_string(max) + "]");
      }
      return static_cast<int>(n);
    };
    if (a == "--iface") {
      o.iface = value();
    } else if (a == "--node-id") {
      const PlantNodeIdOption id = parse_plant_node_id(a, value());
      o.node_id = id.node_id;
      o.node_id_auto = id.automatic;
    } else if (a == "--fc-node-id") {
      o.fc_node_id = whole(1, 127);
    } else if (a == "--unique-id") {
      const hal::posix::UniqueIdOption id = hal::posix::parse_unique_id_option(a, value());
      if (!id.id) {
        throw UsageError(id.error);
      }
      o.unique_id = id.id;
    } else if (a == "--lockstep") {
      o.lockstep = true;
    } else if (a == "--can-fd") {
      o.can_fd = true;
    } else if (a == "--ground-at-start") {
      o.ground = true;
    } else if (a == "--esc-status-hz") {
      o.esc_status_hz = whole(1, 1000);
    } else if (a == "--esc-timeout-ms") {
      o.esc_timeout_ms = whole(1, 10000);
    } else if (a == "--fc-timeout-s") {
      o.fc_timeout_s = whole(1, 600);
    } else if (a == "--arm-timeout-s") {
      o.arm_timeout_s = whole(1, 3600);
    } else if (a == "--log") {
      o.log_file = value();
    } else if (a == "--param-file") {
      o.param_file = value();
      if (o.param_file.empty()) {
        throw UsageError("--param-file needs a path, got ''");
      }
    } else if (a == "--gnss-origin") {
      const hal::posix::GeodeticOriginOption g = hal::posix::parse_geodetic_origin(a, value());
      if (!g.origin) {
        throw UsageError(g.error);
      }
      o.gnss_origin = *g.origin;
    } else {
      rest.push_back(a);
    }
  }
  o.sim = parse_sim_options(rest, false);
  if (!o.sim.rate_hz) {
    o.sim.rate_hz = 400.0;
  }
  if (o.node_id == o.fc_node_id) {
    throw UsageError("--node-id and --fc-node-id must differ (both " + std::to_string(o.node_id) + ")");
  }
  return o;
}

using Can = hal::posix::SocketCanPort;

class PlantNode {
 public:
  static constexpr std::array kAccepted{dronecan::accepted_type_of<dronecan::EscRawCommand>(),
                                        dronecan::accepted_type_of<dronecan::ArmingStatus>(),
                                        dronecan::accepted_type_of<dronecan::GetNodeInfoRequest>(),
                                        dronecan::accepted_type_of<dronecan::NodeStatus>(),
                                        PlantParamServer::kAcceptedTypes[0],
                                        PlantParamServer::kAcceptedTypes[1],
                                        PlantParamServer::kAcceptedTypes[2],
                                        PlantParamServer::kAcceptedTypes[3]};

  static constexpr std::string_view kName = "org.windhover.sil.plant";

  PlantNode(Can& can, const PlantOptions& o, const app::UniqueId& unique_id,
            const control::VehicleParams<double>& truth)
      : can_(can),
        fc_node_id_(static_cast<std::uint8_t>(o.fc_node_id)),
        core_(can, make_identity(o, unique_id)),
        receiver_(receiver_config(static_cast<std::uint8_t>(o.node_id))),
        escs_(truth, EscEmulatorConfig{static_cast<std::uint64_t>(o.esc_timeout_ms * 1000.0)}) {
    core_.set_frame_format(o.can_fd ? dronecan::FrameFormat::kFd : dronecan::FrameFormat::kClassic);
  }

  // Takes what the queue holds, at most app::kMaxFramesPerService frames a call (a babbling node
  // must not hold a step; dronecan_node.hpp); true if a RawCommand from the controller arrived.
  bool service(std::uint64_t now_us) {
    bool command = false;
    hal::CanFrame frame;
    std::size_t taken = 0;
    while (taken < app::kMaxFramesPerService && can_.receive(frame)) {
      ++taken;
      const dronecan::RxResult r = receiver_.receive(frame, now_us);
      if (r.status != dronecan::RxStatus::kDelivered) {
        continue;
      }
      const dronecan::RxTransfer& t = r.transfer;
      if (core_.handle_get_node_info(t) ||
          (params_ != nullptr && params_->handle(t, core_, can_, receiver_.counters(), escs_.armed()))) {
        continue;
      }
      if (t.kind != dronecan::TransferKind::kMessage) {
        continue;
      }
      if (t.data_type_id == dronecan::EscRawCommand::kDataTypeId) {
        if (t.source_node_id != fc_node_id_) {
          ++untrusted_;
          continue;
        }
        if (escs_.on_raw_command_payload(t.payload, now_us, t.format)) {
          command = true;
        } else {
          ++undecodable_;
        }
      } else if (t.data_type_id == dronecan::ArmingStatus::kDataTypeId) {
        if (t.source_node_id != fc_node_id_) {
          ++untrusted_;
          continue;
        }
        dronecan::ArmingStatus a;
        if (decode(t.payload, a) == dronecan::CodecError::kNone) {
          escs_.on_arming_status(a.status == dronecan::ArmingStatus::kStatusFullyArmed, now_us);
        } else {
          ++undecodable_;
        }
      }
    }
    (void)receiver_.expire(now_us);
    core_.maybe_publish_node_status(now_us, dronecan::NodeStatus::kHealthOk, 0);
    return command;
  }

  void publish_state(const control::VehicleState& v, std::uint32_t sequence) {
    dronecan::VehicleState m;
    m.sequence = sequence;
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      m.position_m[k] = v.position_m(i);
      m.velocity_m_s[k] = v.velocity_m_s(i);
      m.attitude_rad[k] = v.attitude_rad(i);
      m.body_rate_rad_s[k] = v.body_rate_rad_s(i);
    }
    m.flags = dronecan::VehicleState::kFlagValid;
    (void)core_.publish(m, app::kPriorityState);
  }

  void publish_esc_status(const std::array<double, 4>& rotor_speed_rad_s, double dt_s) {
    for (std::size_t i = 0; i < 4; ++i) {
      last_esc_status_[i] = escs_.status(i, rotor_speed_rad_s[i], dt_s);
      (void)core_.publish(last_esc_status_[i], app::kPriorityStatus);
    }
  }
  [[nodiscard]] const std::array<dronecan::EscStatus, 4>& last_esc_status() const { return last_esc_status_; }

  // The raw sensors' samples of one step as their DroneCAN messages (firmware/app/sensor_messages.hpp),
  // each into the ULog file too when there is one.
  void publish_sensors(RawSensorModel& sensors, const app::LocalTangentPlane& plane, PlantUlog* log) {
    const auto logged = [log](const auto& sample) {
      if (log != nullptr) log->sample(sample);
    };
    hal::ImuSample imu;
    while (sensors.imu.next(imu)) {
      logged(imu);
      (void)core_.publish(app::to_raw_imu(imu), app::kPriorityState);
    }
    hal::BaroSample baro;
    while (sensors.baro.next(baro)) {
      logged(baro);
      (void)core_.publish(app::to_static_temperature(baro), app::kPriorityStatus);
      (void)core_.publish(app::to_static_pressure(baro, static_cast<float>(sensors.params().baro.noise_Pa)),
                          app::kPriorityStatus);
    }
    hal::MagSample mag;
    while (sensors.mag.next(mag)) {
      logged(mag);
      (void)core_.publish(app::to_magnetic_field(mag), app::kPriorityStatus);
    }
    hal::GnssSample fix;
    while (sensors.gnss.next(fix)) {
      logged(fix);
      (void)core_.publish(app::to_fix2(fix, plane), app::kPriorityStatus);
    }
    hal::ExtPositionSample pose;
    while (sensors.ext.next(pose)) {
      logged(pose);
      (void)core_.publish(app::to_external_pose(pose), app::kPriorityState);
    }
  }

  // The parameter services (sil/can/plant_params.hpp); between_steps() at every step boundary.
  void attach_params(PlantParamServer& params) { params_ = &params; }
  void between_steps(RawSensorModel* sensors) {
    if (params_ != nullptr) {
      params_->between_steps(core_, escs_, sensors, escs_.armed());
    }
  }

  EscEmulator& escs() { return escs_; }
  [[nodiscard]] std::uint64_t untrusted() const { return untrusted_; }
  [[nodiscard]] std::uint64_t undecodable() const { return undecodable_; }
  [[nodiscard]] const dronecan::RxCounters& rx_counters() const { return receiver_.counters(); }
  [[nodiscard]] const app::NodeTxCounters& tx_counters() const { return core_.tx_counters(); }
  [[nodiscard]] const app::NodeIdentity& identity() const { return core_.identity(); }

 private:
  static app::NodeIdentity make_identity(const PlantOptions& o, const app::UniqueId& unique_id) {
    app::NodeIdentity id;
    id.node_id = static_cast<std::uint8_t>(o.node_id);
    id.name = kName;
    id.unique_id = unique_id;
    id.vcs_commit = build::kVcsCommit;
    return id;
  }

  static dronecan::ReceiverConfig receiver_config(std::uint8_t node_id) {
    dronecan::ReceiverConfig r;
    r.accepted_types = kAccepted;
    r.local_node_id = node_id;
    return r;
  }

  Can& can_;
  std::uint8_t fc_node_id_;
  // Fix2 with its covariance is 8 frames, at most 32; ten message types with their transfer IDs.
  app::NodeCore<Can, dronecan::max_frame_count_of<dronecan::GnssFix2>(), 16> core_;
  dronecan::Receiver<8, PlantParamServer::kMaxRequestBytes> receiver_;
  EscEmulator escs_;
  std::array<dronecan::EscStatus, 4> last_esc_status_{};
  PlantParamServer* params_{nullptr};
  std::uint64_t untrusted_{0};
  std::uint64_t undecodable_{0};
};

// The command line and the run configuration it names; std::nullopt with the exit status when
// the program is done (--help, or an error it printed).
std::optional<std::pair<PlantOptions, RunConfig>> parse_command_line(int argc, char** argv, int& status) {
  try {
    const std::vector<std::string> args(argv + 1, argv + argc);
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        std::fputs(plant_usage().c_str(), stdout);
        status = 0;
        return std::nullopt;
      }
    }
    PlantOptions o = parse_plant_options(args);
    RunConfig cfg = make_run_config(o.sim);
    if (cfg.scenario.fidelity != Fidelity::kFull) {
      std::fprintf(stderr,
                   "windhover-plant: scenario '%s' uses the nominal plant (U applied directly), which cannot be driven "
                   "through ESC commands; fly it with windhover-sim, or add --fidelity full\n",
                   cfg.scenario.name.c_str());
      status = 2;
      return std::nullopt;
    }
    return std::make_pair(std::move(o), std::move(cfg));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "windhover-plant: %s\n", e.what());
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "windhover-plant: %s\n", e.what());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "windhover-plant: %s\n", e.what());
  }
  status = 2;
  return std::nullopt;
}

// --log FILE, opened with its header; nullptr without --log. Only once the bus is open, so that
// a bad interface leaves no file behind. Sets `failed` (and says why) when it cannot be created.
std::FILE* open_log(const std::string& path, bool& failed) {
  failed = false;
  if (path.empty()) {
    return nullptr;
  }
  std::FILE* log = std::fopen(path.c_str(), "w");
  if (log == nullptr) {
    std::fprintf(stderr,
                 "windhover-plant: cannot create the log %s: %s; check that its folder exists and is writable\n",
                 path.c_str(), std::strerror(errno));
    failed = true;
    return nullptr;
  }
  std::setvbuf(log, nullptr, _IOFBF, 1 << 20);
  write_plant_csv_header(log);
  return log;
}

// --log FILE.csv: FILE.ulg beside it (plant_ulog.hpp). Not being able to create it ends nothing:
// the CSV is the log of record, and the message says what is missing.
std::unique_ptr<PlantUlog> open_ulog(const PlantOptions& o, const RunConfig& cfg, const PlantParamTable& params) {
  if (o.log_file.empty()) return nullptr;
  const std::vector<std::pair<std::string, std::string>> info{
      {"sys_name", "Windhover"},
      {"ver_sw", build::kVcsRevisionText},
      {"sys_toolchain", "windhover-plant"},
      {"scenario", cfg.scenario.name},
      {"airframe", cfg.airframe_name},
      {"state_source", o.sim.state_source},
      {"sensors", o.sim.state_source == "estimate" ? o.sim.sensors : "none"},
      {"seed", std::to_string(o.sim.seed)},
      {"interface", o.iface},
      {"node_id", std::to_string(o.node_id)},
      {"fc_node_id", std::to_string(o.fc_node_id)},
      {"clock", o.lockstep ? "lockstep" : "monotonic"},
      {"ground", o.ground ? "flat" : "none"}};
  return open_plant_ulog(o.log_file, info, params);
}

// One flight: the plant stepped by the controller's commands, lockstep or on the wall clock.
class Flight {
 public:
  Flight(const PlantOptions& o, const RunConfig& cfg, Can& can, PlantNode& node, PlantHarness& vehicle,
         const PlantParamTable& params, PlantParamServer& param_server, std::FILE* log)
      : o_(o),
        cfg_(cfg),
        can_(can),
        node_(node),
        vehicle_(vehicle),
        params_(params),
        param_server_(param_server),
        log_(log),
        dt_s_(1.0 / cfg.rate_hz),
        period_ns_(static_cast<std::uint64_t>(1e9 / cfg.rate_hz)),
        steps_(static_cast<std::uint64_t>(std::llround(cfg.duration_s * cfg.rate_hz))),
        hold_limit_(static_cast<std::uint64_t>(o.arm_timeout_s * cfg.rate_hz)),
        plane_(o.gnss_origin) {
    // --state-source estimate: the raw sensors, on the plant's own time base (one period per loop
    // turn, held or flying), their fixes placed about the world origin's geodetic position.
    if (cfg.state_source == StateSource::kEstimate) {
      sensors_ = std::make_unique<RawSensorModel>(cfg.sensors, vehicle.truth().gravity_m_s2, cfg.seed);
    }
  }

  // Flies until the scenario's end, a stop signal or RestartNode, or until the controller is lost
  // or never arms.
  void run() {
    deadline_ns_ = wall_.now_ns();
    log_row();
    can_.hold();
    send_esc_status(dt_s_);
    first_state_ = vehicle_.measure();
    ground_z_m_ = vehicle_.state().position_m(2);
    node_.publish_state(first_state_, 0);
    can_.flush();
    last_end_ns_ = ulog_ != nullptr ? wall_.now_ns() : 0;
    // The scenario's clock starts when the controller arms the ESCs: until then the vehicle is
    // held at its start point (a vehicle on a stand) and its state keeps going out, so that the
    // controller has a fresh state to arm on. In lockstep the controller arms on its first step.
    while (k_ < steps_ && !g_stop) {
      if (o_.lockstep) {
        if (!wait_for_command()) {
          fc_lost_ = !g_stop;
          break;
        }
      } else {
        deadline_ns_ += period_ns_;
        wall_.sleep_until_ns(deadline_ns_);
        (void)node_.service(bus_time_us(k_));
      }
      const std::uint64_t step_start_ns = ulog_ != nullptr ? wall_.now_ns() : 0;
      node_.between_steps(sensors_.get());                   // the step boundary: accepted parameters, SAVE/ERASE
      g_stop = g_stop || param_server_.restart_requested();  // RestartNode: this step, then re-execute
      started_ = started_ || node_.escs().armed();
      if (!started_) {
        if (++held_steps_ > hold_limit_) {
          never_armed_ = true;
          break;
        }
        hold_step();
      } else {
        fly_step();
      }
      log_timing(step_start_ns, !started_);
    }
  }

  // windhover-plant's ULog file (plant_ulog.hpp), nullptr for none: every logged row, every
  // esc.Status and sensor sample sent, every step's timing.
  void attach_ulog(PlantUlog* ulog) { ulog_ = ulog; }

  [[nodiscard]] std::uint64_t steps_flown() const { return k_; }
  [[nodiscard]] double dt_s() const { return dt_s_; }
  [[nodiscard]] bool fc_lost() const { return fc_lost_; }
  [[nodiscard]] bool never_armed() const { return never_armed_; }

 private:
  // Time on the bus side: sim time in lockstep (deterministic), the wall clock in real time.
  [[nodiscard]] std::uint64_t bus_time_us(std::uint64_t k) {
    return o_.lockstep ? static_cast<std::uint64_t>(static_cast<double>(k) * dt_s_ * 1e6) + 1'000'000U
                       : wall_.now_ns() / 1000U;
  }

  [[nodiscard]] std::uint64_t esc_every() const {  // esc.status_rate_hz is a live parameter
    const double hz = params_.active().esc.status_rate_hz;
    return o_.lockstep ? 1ULL : std::max<std::uint64_t>(1, static_cast<std::uint64_t>(cfg_.rate_hz / hz));
  }

  [[nodiscard]] std::uint64_t sensor_time_us(std::uint64_t tick) const {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(tick) * 1e6 / cfg_.rate_hz));
  }

  // The ULog file's clock: the plant's own time base, one period per loop turn held or flying
  // (the raw sensors' too), so that it never stands still while the vehicle is held.
  [[nodiscard]] std::uint64_t ulog_time_us() const { return sensor_time_us(turns_); }

  // This turn's CSV row and ULog step.
  void log_row() {
    if (log_ == nullptr && ulog_ == nullptr) {
      return;
    }
    const PlantRow row = plant_row(seq_, vehicle_, throttle_);
    if (log_ != nullptr) {
      write_plant_csv_row(log_, row);
    }
    if (ulog_ != nullptr) {
      ulog_->step(ulog_time_us(), row, node_.escs());
    }
  }

  void send_esc_status(double dt_s) {
    node_.publish_esc_status(vehicle_.state().rotor_speed_rad_s, dt_s);
    if (ulog_ != nullptr) {
      ulog_->esc_status(ulog_time_us(), node_.last_esc_status());
    }
  }

  // The wall time from the end of the last turn to this one's start (waiting for the command, or
  // for the deadline), and this turn's.
  void log_timing(std::uint64_t start_ns, bool held) {
    if (ulog_ == nullptr) {
      return;
    }
    const std::uint64_t end_ns = wall_.now_ns();
    const std::uint64_t wait_ns = last_end_ns_ == 0 ? 0 : start_ns - last_end_ns_;
    ulog_->timing(ulog_time_us(), wait_ns, end_ns - start_ns, held);
    last_end_ns_ = end_ns;
  }

  void sample_sensors(const PlantState& before, const PlantState& after) {
    if (sensors_) {
      sensors_->sample(TruthInterval{before, after, sensor_time_us(sensor_ticks_), sensor_time_us(sensor_ticks_ + 1)});
      ++sensor_ticks_;
      node_.publish_sensors(*sensors_, plane_, ulog_);
    }
  }

  // Lockstep: waits for the controller's command for this step; false when it did not come.
  // The timeout counts idle 10 ms waits: no clock reads, which cost a system call each inside
  // user-mode Linux. Frames that wake the wait but are not a command (other nodes' traffic, a
  // babbling node) must not hold the timeout off: from the first such wake-up on, the clock
  // measures it. Until the controller's first command the two may have started in either order,
  // and a controller that opened its socket after the first state went out never saw it: the
  // plant sends that same state (and the ESC telemetry before it) again every 100 ms (the same
  // sample and sequence, so the controller takes it once and the flight stays deterministic) and
  // waits up to --arm-timeout-s for it, as in real time. Measured without this: a controller
  // started 1 to 2 s late inside user-mode Linux found no state, and the plant gave up after
  // --fc-timeout-s.
  bool wait_for_command() {
    const bool first_command = k_ == 0;
    const double timeout_s = first_command ? std::max(o_.fc_timeout_s, o_.arm_timeout_s) : o_.fc_timeout_s;
    bool got = node_.service(bus_time_us(k_));
    std::uint64_t busy_since_ns = 0;
    double resend_at_s = 0.1;
    double waited_s = 0.0;  // idle waits, plus the wall clock once frames keep waking the wait
    for (double idle_s = 0.0; !got && !g_stop && idle_s < timeout_s;) {
      if (!can_.wait_readable(10'000)) {
        idle_s += 0.01;
        waited_s += 0.01;
      } else {
        const std::uint64_t now_ns = wall_.now_ns();
        busy_since_ns = busy_since_ns == 0 ? now_ns : busy_since_ns;
        waited_s = idle_s + static_cast<double>(now_ns - busy_since_ns) * 1e-9;
        if (waited_s >= timeout_s) {
          break;
        }
      }
      got = node_.service(bus_time_us(k_));
      if (!got && first_command && waited_s >= resend_at_s) {
        can_.hold();
        // The first ESC telemetry too: a controller that missed it would fly its first steps
        // without rotor speeds, a different flight (measured: 4 esc.Status short, yaw RMS 9 %
        // off). dt 0: the same status again, the ESCs' thermal model not advanced.
        send_esc_status(0.0);
        node_.publish_state(first_state_, 0);
        can_.flush();
        resend_at_s = waited_s + 0.1;
      }
    }
    return got;
  }

  // Not armed yet: the vehicle stands still and its state goes out again.
  void hold_step() {
    ++seq_;
    ++turns_;
    log_row();
    can_.hold();
    sample_sensors(vehicle_.state(), vehicle_.state());
    node_.publish_state(vehicle_.measure(), seq_);
    can_.flush();
  }

  // One plant step on the ESCs' throttle, then this step's telemetry, sensors and state.
  void fly_step() {
    throttle_ = node_.escs().throttle(bus_time_us(k_));
    const PlantState before = vehicle_.state();
    vehicle_.step_throttle(throttle_, dt_s_);
    if (o_.ground) {
      (void)vehicle_.rest_on_ground(ground_z_m_);
    }
    ++k_;
    ++seq_;
    ++turns_;
    log_row();
    can_.hold();  // this step's ESC telemetry, sensor messages and state leave in one system call
    if (k_ % esc_every() == 0) {
      send_esc_status(dt_s_ * static_cast<double>(esc_every()));
    }
    sample_sensors(before, vehicle_.state());
    node_.publish_state(vehicle_.measure(), seq_);  // last: in lockstep it tells the controller the step is complete
    can_.flush();
  }

  const PlantOptions& o_;
  const RunConfig& cfg_;
  Can& can_;
  PlantNode& node_;
  PlantHarness& vehicle_;
  const PlantParamTable& params_;
  PlantParamServer& param_server_;
  std::FILE* log_;
  PlantUlog* ulog_{nullptr};
  const double dt_s_;
  const std::uint64_t period_ns_;
  const std::uint64_t steps_;
  const std::uint64_t hold_limit_;
  const app::LocalTangentPlane plane_;
  std::unique_ptr<RawSensorModel> sensors_;
  hal::posix::MonotonicClock wall_;
  std::uint64_t deadline_ns_{0};
  std::uint64_t k_{0};
  std::uint32_t seq_{0};
  std::uint64_t sensor_ticks_{0};
  std::uint64_t turns_{0};        // loop turns, held or flying: the ULog file's clock
  std::uint64_t last_end_ns_{0};  // the wall clock at the end of the last turn (0: none yet)
  std::uint64_t held_steps_{0};
  std::array<double, 4> throttle_{};
  control::VehicleState first_state_{};
  double ground_z_m_{0.0};
  bool started_{false};
  bool fc_lost_{false};
  bool never_armed_{false};
};

void print_exit_line(const Flight& flight, PlantNode& node) {
  const EscCounters& e = node.escs().counters();
  std::fprintf(
      stderr,
      "windhover-plant: %llu steps (%.2f s)%s; RawCommand %llu (%llu short, %llu negative), command timeouts %llu, "
      "untrusted %llu, undecodable %llu; frames sent %llu, dropped %llu; dronecan rx delivered %u, rejected %u\n",
      static_cast<unsigned long long>(flight.steps_flown()), static_cast<double>(flight.steps_flown()) * flight.dt_s(),
      flight.fc_lost()       ? ", stopped: no RawCommand from the controller"
      : flight.never_armed() ? ", stopped: the controller never armed the ESCs"
                             : "",
      static_cast<unsigned long long>(e.commands), static_cast<unsigned long long>(e.short_commands),
      static_cast<unsigned long long>(e.negative_commands), static_cast<unsigned long long>(e.timeouts),
      static_cast<unsigned long long>(node.untrusted()), static_cast<unsigned long long>(node.undecodable()),
      static_cast<unsigned long long>(node.tx_counters().frames),
      static_cast<unsigned long long>(node.tx_counters().dropped_frames), node.rx_counters().delivered(),
      node.rx_counters().total_rejections());
}

// RestartNode (docs/parameters.md): the log is closed and the exit line printed; the same binary
// starts again with the same arguments, and so with the saved parameters. The CAN socket is
// close-on-exec. Returns only if the exec failed.
int restart(char** argv) {
  std::fprintf(stderr, "windhover-plant: restarting (uavcan.protocol.RestartNode)\n");
  std::fflush(nullptr);
  ::execv("/proc/self/exe", argv);
  std::fprintf(stderr, "windhover-plant: restart failed: execv(/proc/self/exe): %s\n", std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  int status = 0;
  auto parsed = parse_command_line(argc, argv, status);
  if (!parsed) {
    return status;
  }
  PlantOptions& o = parsed->first;
  RunConfig& cfg = parsed->second;
  // The parameters' defaults: the command line and the models' own; a stored set overrides them
  // (before the bus opens, so that a bad --param-file is reported on any machine).
  PlantParamSet defaults{cfg.sensors, cfg.noise, EscEmulatorConfig{}, cfg.mismatch};
  defaults.esc.command_timeout_us = static_cast<std::uint64_t>(o.esc_timeout_ms * 1000.0);
  defaults.esc.status_rate_hz = static_cast<std::uint32_t>(o.esc_status_hz);
  PlantParamTable params(defaults);
  std::optional<hal::posix::FileParamStorage> param_storage;
  if (!o.param_file.empty()) {
    param_storage.emplace(o.param_file);
    if (!load_plant_param_file(params, *param_storage)) {
      return 2;
    }
  }
  cfg.sensors = params.active().sensors;
  cfg.noise = params.active().state_noise;
  cfg.mismatch = params.active().mismatch;
  PlantParamServer param_server(params, param_storage ? &*param_storage : nullptr);
  Can can;
  hal::posix::SocketCanOptions can_options;
  can_options.can_fd = o.can_fd;
  const hal::posix::CanOpenResult opened = can.open(o.iface.c_str(), can_options);
  if (!opened.ok()) {
    std::fprintf(stderr, "windhover-plant: %s\n", hal::posix::describe(opened, o.iface).c_str());
    return 2;
  }
  bool log_failed = false;
  std::FILE* log = open_log(o.log_file, log_failed);
  if (log_failed) {
    return 2;
  }
  // SIGINT/SIGTERM end the loop after the current step; the log is then closed whole and the
  // exit line printed.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  PlantHarness vehicle(cfg);
  // With an allocated id the unique_id cannot depend on it: it is hashed with node id 0 (docs/dna.md).
  const hal::posix::HostUniqueId unique_id = hal::posix::host_unique_id(
      PlantNode::kName, static_cast<std::uint8_t>(o.node_id_auto ? 0 : o.node_id), o.unique_id);
  if (o.node_id_auto) {
    const std::optional<std::uint8_t> id =
        allocate_plant_node_id(can, unique_id.id, static_cast<std::uint8_t>(o.node_id), o.arm_timeout_s, g_stop);
    if (!id) {
      return 1;
    }
    o.node_id = *id;
  }
  auto node = std::make_unique<PlantNode>(can, o, unique_id.id, vehicle.truth());
  node->escs() = EscEmulator(vehicle.truth(), params.active().esc);  // the parameters' ESC settings
  node->attach_params(param_server);
  std::fprintf(stderr, "windhover-plant: node %d on %s, scenario %s, airframe %s, %s at %.0f Hz for %.1f s\n",
               o.node_id, o.iface.c_str(), cfg.scenario.name.c_str(), cfg.airframe_name.c_str(),
               o.lockstep ? "lockstep" : "real time", cfg.rate_hz, cfg.duration_s);
  const app::NodeIdentity& identity = node->identity();
  std::fprintf(stderr, "windhover-plant: GetNodeInfo: %.*s %d.%d, vcs_commit %s, unique_id %s (%s)\n",
               static_cast<int>(identity.name.size()), identity.name.data(), identity.software_major,
               identity.software_minor, build::kVcsRevisionText, hal::posix::unique_id_hex(identity.unique_id).c_str(),
               unique_id.source.c_str());

  Flight flight(o, cfg, can, *node, vehicle, params, param_server, log);
  const std::unique_ptr<PlantUlog> ulog = open_ulog(o, cfg, params);
  flight.attach_ulog(ulog.get());
  flight.run();
  if (log != nullptr) {
    std::fclose(log);
  }
  close_plant_ulog(ulog.get());
  print_exit_line(flight, *node);
  if (param_server.restart_requested()) {
    return restart(argv);
  }
  return flight.fc_lost() || flight.never_armed() ? 1 : 0;
}
