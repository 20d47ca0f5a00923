// windhover-pilot: a simulated RC receiver node for SIL (docs/pilot.md, "The SIL pilot"). Plays a
// script of channel values (pilot_script.hpp) as dronecan.sensors.rc.RCInput at 50 Hz, as an
// AP_Periph-class receiver node would, with NodeStatus at 1 Hz and GetNodeInfo answered.
//
// Time: real time (the wall clock from the start), or --lockstep: the plant's simulated time,
// counted from its windhover.sil.VehicleState stream (one state per plant step at --state-rate-hz;
// windhover-fc's lockstep clock counts the same states), so that a script's times are the
// flight's in both modes. The flight controller stamps RCInput on arrival with its own clock.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/app/dronecan_node.hpp"
#include "firmware/protocol/messages/rc_input.hpp"
#include "firmware/protocol/messages/standard_types.hpp"
#include "firmware/protocol/messages/vehicle_state.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/linux/host_identity.hpp"
#include "hal/linux/option_values.hpp"
#include "hal/linux/posix_clock.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "tools/pilot/pilot_script.hpp"
#include "windhover/build_revision.hpp"

namespace {

using namespace windhover;
using tools::pilot::ScriptError;
using tools::pilot::ScriptStep;
using tools::pilot::StepKind;

volatile bool g_stop = false;
extern "C" void on_signal(int /*signal*/) { g_stop = true; }

struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

struct Options {
  std::string iface{"vcan0"};
  std::string script;
  int node_id{30};
  double rate_hz{50.0};
  bool lockstep{false};
  int plant_node_id{20};
  double state_rate_hz{400.0};
  double plant_timeout_s{2.0};
  std::optional<app::UniqueId> unique_id;
};

std::string usage() {
  return "usage: windhover-pilot --script FILE [options]\n"
         "\n"
         "A simulated RC receiver on a SocketCAN bus: plays FILE's channel values as\n"
         "dronecan.sensors.rc.RCInput (docs/pilot.md). A script line is: TIME_S CH1 CH2 ... (microseconds),\n"
         "or TIME_S failsafe | silent | end; '#' starts a comment.\n"
         "\n"
         "options:\n"
         "  --script FILE         the script (required)\n"
         "  --iface NAME          CAN interface (default vcan0)\n"
         "  --node-id N           this node's id, 1 to 127 (default 30: windhover-fc --rc-node-id)\n"
         "  --rate-hz HZ          RCInput rate, 1 to 500 (default 50)\n"
         "  --lockstep            the plant's simulated time: one --state-rate-hz period per\n"
         "                        VehicleState of --plant-node-id (windhover-plant --lockstep)\n"
         "  --plant-node-id N     lockstep: the plant (default 20)\n"
         "  --state-rate-hz HZ    lockstep: the plant's step rate, 100 to 8000 (default 400)\n"
         "  --plant-timeout-s S   lockstep: exit when the plant has been silent this long, 0.1 to 600 (default 2)\n" +
         hal::posix::unique_id_option_help() + "  --help                this text\n";
}

double number(const std::string& option, const std::string& text, double min, double max) {
  return hal::posix::option_number<UsageError>(option, text, min, max);
}

int whole(const std::string& option, const std::string& text, int min, int max) {
  return hal::posix::option_whole<UsageError>(option, text, min, max);
}

Options parse(const std::vector<std::string>& args, bool& help) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        throw UsageError(a + " needs a value; see --help");
      }
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      help = true;
    } else if (a == "--script") {
      o.script = value();
    } else if (a == "--iface") {
      o.iface = value();
    } else if (a == "--node-id") {
      o.node_id = whole(a, value(), 1, 127);
    } else if (a == "--rate-hz") {
      o.rate_hz = number(a, value(), 1.0, 500.0);
    } else if (a == "--lockstep") {
      o.lockstep = true;
    } else if (a == "--plant-node-id") {
      o.plant_node_id = whole(a, value(), 1, 127);
    } else if (a == "--state-rate-hz") {
      o.state_rate_hz = number(a, value(), 100.0, 8000.0);
    } else if (a == "--plant-timeout-s") {
      o.plant_timeout_s = number(a, value(), 0.1, 600.0);
    } else if (a == "--unique-id") {
      const hal::posix::UniqueIdOption id = hal::posix::parse_unique_id_option(a, value());
      if (!id.id) {
        throw UsageError(id.error);
      }
      o.unique_id = id.id;
    } else {
      throw UsageError("unknown option '" + a + "'; see --help");
    }
  }
  if (help) {
    return o;
  }
  if (o.script.empty()) {
    throw UsageError("--script FILE is required; see --help");
  }
  if (o.lockstep && o.node_id == o.plant_node_id) {
    throw UsageError("--node-id and --plant-node-id must differ (both " + std::to_string(o.node_id) + ")");
  }
  return o;
}

using Can = hal::posix::SocketCanPort;

class PilotNode {
 public:
  static constexpr std::string_view kName = "org.windhover.sil.pilot";
  static constexpr std::array kAccepted{dronecan::accepted_type_of<dronecan::VehicleState>(),
                                        dronecan::accepted_type_of<dronecan::GetNodeInfoRequest>(),
                                        dronecan::accepted_type_of<dronecan::NodeStatus>()};

  PilotNode(Can& can, const app::NodeIdentity& id, std::uint8_t plant_node_id)
      : core_(can, id), receiver_(receiver_config(id.node_id)), can_(can), plant_(plant_node_id) {}

  // Takes what is queued; true when a new plant state (sequence) arrived.
  bool service(std::uint64_t now_us) {
    bool fresh = false;
    hal::CanFrame frame;
    std::size_t taken = 0;
    while (taken < app::kMaxFramesPerService && can_.receive(frame)) {
      ++taken;
      const dronecan::RxResult r = receiver_.receive(frame, now_us);
      if (r.status != dronecan::RxStatus::kDelivered || core_.handle_get_node_info(r.transfer)) {
        continue;
      }
      const dronecan::RxTransfer& t = r.transfer;
      if (t.data_type_id == dronecan::VehicleState::kDataTypeId && t.source_node_id == plant_) {
        dronecan::VehicleState m;
        if (decode(t.payload, m) == dronecan::CodecError::kNone && (!has_state_ || m.sequence != sequence_)) {
          has_state_ = true;
          sequence_ = m.sequence;
          ++states_;
          fresh = true;
        }
      }
    }
    (void)receiver_.expire(now_us);
    core_.maybe_publish_node_status(now_us, dronecan::NodeStatus::kHealthOk, 0);
    return fresh;
  }

  void send(const ScriptStep& step) {
    dronecan::RcInput m;
    m.status = step.kind == StepKind::kFailsafe ? dronecan::RcInput::kStatusFailsafe : std::uint16_t{0};
    m.quality = step.kind == StepKind::kFailsafe ? std::uint8_t{0} : std::uint8_t{255};
    m.status = static_cast<std::uint16_t>(m.status | dronecan::RcInput::kStatusQualityValid);  // RSSI type (0)
    for (std::uint16_t c : step.channels) {
      (void)m.rcin.push_back(c);
    }
    (void)core_.publish(m, app::kPriorityStatus);
    ++sent_;
  }

  [[nodiscard]] std::uint64_t states() const { return states_; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }

 private:
  static dronecan::ReceiverConfig receiver_config(std::uint8_t node_id) {
    dronecan::ReceiverConfig r;
    r.accepted_types = kAccepted;
    r.local_node_id = node_id;
    return r;
  }

  app::NodeCore<Can, dronecan::max_frame_count_of<dronecan::RcInput>(), 4> core_;
  dronecan::Receiver<8, dronecan::VehicleState::kMaxPayloadBytes> receiver_;
  Can& can_;
  std::uint8_t plant_;
  bool has_state_{false};
  std::uint32_t sequence_{0};
  std::uint64_t states_{0};
  std::uint64_t sent_{0};
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<ScriptStep> script;
  try {
    bool help = false;
    o = parse(std::vector<std::string>(argv + 1, argv + argc), help);
    if (help) {
      std::fputs(usage().c_str(), stdout);
      return 0;
    }
    script = tools::pilot::load_script(o.script);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "windhover-pilot: %s\n", e.what());
    return 2;
  } catch (const ScriptError& e) {
    std::fprintf(stderr, "windhover-pilot: %s\n", e.what());
    return 2;
  }
  Can can;
  const hal::posix::CanOpenResult opened = can.open(o.iface.c_str());
  if (!opened.ok()) {
    std::fprintf(stderr, "windhover-pilot: %s\n", hal::posix::describe(opened, o.iface).c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  app::NodeIdentity id;
  id.node_id = static_cast<std::uint8_t>(o.node_id);
  id.name = PilotNode::kName;
  id.vcs_commit = build::kVcsCommit;
  const hal::posix::HostUniqueId uid = hal::posix::host_unique_id(PilotNode::kName, id.node_id, o.unique_id);
  id.unique_id = uid.id;
  auto node = std::make_unique<PilotNode>(can, id, static_cast<std::uint8_t>(o.plant_node_id));
  std::fprintf(stderr, "windhover-pilot: node %d on %s, %zu script lines from %s, RCInput at %.0f Hz, %s\n", o.node_id,
               o.iface.c_str(), script.size(), o.script.c_str(), o.rate_hz,
               o.lockstep ? "lockstep (the plant's VehicleState counts time)" : "real time");

  hal::posix::MonotonicClock wall;
  const std::uint64_t start_ns = wall.now_ns();
  const double send_period_s = 1.0 / o.rate_hz;
  double next_send_s = 0.0;
  const ScriptStep* shown = nullptr;
  int status = 0;
  double idle_s = 0.0;
  while (!g_stop) {
    double t_s = 0.0;
    if (o.lockstep) {
      // Time is the count of plant states; wait for the next one (10 ms idle waits, as the plant).
      const std::uint64_t before = node->states();
      (void)node->service(wall.now_ns() / 1000U);
      if (node->states() == before) {
        if (!can.wait_readable(10'000)) {
          idle_s += 0.01;
          if (node->states() > 0 && idle_s >= o.plant_timeout_s) {
            std::fprintf(stderr, "windhover-pilot: the plant has been silent for %.1f s: done\n", idle_s);
            break;
          }
          if (node->states() == 0 && idle_s >= 600.0) {
            std::fprintf(stderr, "windhover-pilot: no VehicleState from node %d in 600 s\n", o.plant_node_id);
            status = 1;
            break;
          }
        }
        continue;
      }
      idle_s = 0.0;
      t_s = static_cast<double>(node->states() - 1U) / o.state_rate_hz;
    } else {
      const std::uint64_t due_ns = start_ns + static_cast<std::uint64_t>(next_send_s * 1e9);
      wall.sleep_until_ns(due_ns);
      (void)node->service(wall.now_ns() / 1000U);
      t_s = static_cast<double>(wall.now_ns() - start_ns) * 1e-9;
    }
    const ScriptStep& step = tools::pilot::step_at(script, t_s);
    if (&step != shown) {
      std::fprintf(stderr, "windhover-pilot: t=%.3f s script line %d (%s)\n", t_s, step.line,
                   step.kind == StepKind::kChannels   ? "channels"
                   : step.kind == StepKind::kFailsafe ? "failsafe"
                   : step.kind == StepKind::kSilent   ? "silent"
                                                      : "end");
      shown = &step;
    }
    if (step.kind == StepKind::kEnd) {
      break;
    }
    if (t_s + 1e-9 >= next_send_s) {
      if (step.kind != StepKind::kSilent) {
        node->send(step);
      }
      next_send_s += send_period_s;
      if (next_send_s < t_s) {
        next_send_s = t_s + send_period_s;  // behind (a stall): no burst of catch-up frames
      }
    }
  }
  std::fprintf(stderr, "windhover-pilot: %llu RCInput sent%s\n", static_cast<unsigned long long>(node->sent()),
               o.lockstep ? (", " + std::to_string(node->states()) + " plant states seen").c_str() : "");
  return status;
}
