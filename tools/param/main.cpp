// windhover-param: reads and writes a DroneCAN node's parameters over SocketCAN (the flight
// controller's table, firmware/app/params.hpp; docs/parameters.md).
//
//   windhover-param [--iface vcan0] [--node N] [--own-node-id N] [--timeout-ms MS]
//                   list | get NAME | set NAME VALUE | save | erase | restart | stats
//
// Exit status: 0 done, 1 the node refused or did not answer, 2 bad usage or no bus.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/socket.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/protocol/messages/get_transport_stats.hpp"
#include "firmware/protocol/messages/message_tx.hpp"
#include "firmware/protocol/messages/param_execute_opcode.hpp"
#include "firmware/protocol/messages/param_get_set.hpp"
#include "firmware/protocol/messages/restart_node.hpp"
#include "firmware/protocol/receiver.hpp"
#include "firmware/protocol/transfer.hpp"
#include "hal/linux/option_values.hpp"
#include "hal/linux/socketcan_port.hpp"

namespace {

using namespace windhover;

class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

struct Options {
  std::string iface{"vcan0"};
  int node{10};
  // 126: not the flight controller (10), the plant (20) or 127 (DroneCAN GUI Tool's default).
  int own_node_id{126};
  int timeout_ms{500};
  std::vector<std::string> command;
};

std::string usage() {
  return "usage: windhover-param [options] COMMAND\n"
         "\n"
         "Reads and writes the parameters of a DroneCAN node (uavcan.protocol.param.GetSet,\n"
         "ExecuteOpcode, RestartNode, GetTransportStats), e.g. windhover-fc's.\n"
         "\n"
         "commands:\n"
         "  list                  every parameter: index, name, value, default, range\n"
         "  get NAME              one parameter\n"
         "  set NAME VALUE        a new value (a number; true/false for a flag); the answer is the\n"
         "                        value in force: a refused value shows the old one\n"
         "  save                  write the node's current values to its storage (on the next boot)\n"
         "  erase                 remove the stored values: the defaults apply on the next boot\n"
         "  restart               restart the node (RestartNode with its magic number)\n"
         "  stats                 the node's transfer and CAN frame counters\n"
         "\n"
         "options:\n"
         "  --iface NAME          CAN interface (default vcan0)\n"
         "  --node N              the node to talk to, 1 to 127 (default 10, windhover-fc)\n"
         "  --own-node-id N       this tool's node id, 1 to 127 (default 126)\n"
         "  --timeout-ms MS       wait this long for each answer, 10 to 60000 (default 500; one retry)\n"
         "  --help                this text\n";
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
    } else if (a == "--iface") {
      o.iface = value();
    } else if (a == "--node") {
      o.node = whole(a, value(), 1, 127);
    } else if (a == "--own-node-id") {
      o.own_node_id = whole(a, value(), 1, 127);
    } else if (a == "--timeout-ms") {
      o.timeout_ms = whole(a, value(), 10, 60000);
    } else if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
      throw UsageError("unknown option '" + a + "'; see --help");
    } else {
      o.command.push_back(a);
    }
  }
  if (help) {
    return o;
  }
  if (o.command.empty()) {
    throw UsageError("a command is needed: list, get NAME, set NAME VALUE, save, erase, restart or stats; see --help");
  }
  const std::string& c = o.command[0];
  const std::size_t want = c == "get" ? 2 : c == "set" ? 3 : 1;
  if (c != "list" && c != "get" && c != "set" && c != "save" && c != "erase" && c != "restart" && c != "stats") {
    throw UsageError("unknown command '" + c +
                     "'; commands: list, get NAME, set NAME VALUE, save, erase, restart, stats");
  }
  if (o.command.size() != want) {
    throw UsageError(c == "get"   ? "get needs one NAME"
                     : c == "set" ? "set needs NAME and VALUE"
                                  : c + " takes no arguments");
  }
  if (c != "list" && c != "save" && c != "erase" && c != "restart" && c != "stats" &&
      o.command[1].size() > dronecan::ParamGetSetRequest::kMaxNameLength) {
    throw UsageError("NAME is longer than 92 bytes (DroneCAN's limit): '" + o.command[1] + "'");
  }
  if (o.own_node_id == o.node) {
    throw UsageError("--own-node-id and --node must differ (both " + std::to_string(o.node) + ")");
  }
  return o;
}

constexpr std::array kResponseTypes{dronecan::accepted_type_of<dronecan::ParamGetSetResponse>(),
                                    dronecan::accepted_type_of<dronecan::ParamExecuteOpcodeResponse>(),
                                    dronecan::accepted_type_of<dronecan::RestartNodeResponse>(),
                                    dronecan::accepted_type_of<dronecan::GetTransportStatsResponse>()};

std::uint64_t monotonic_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
}

class Client {
 public:
  explicit Client(const Options& o) : o_(o), receiver_(config(o)) {
    // Transfer ids from the clock in 63 ms slots: 32 slots span 2.016 s, longer than the 2 s in
    // which a receiver takes a repeated id of a multi-frame transfer for a duplicate, so two runs
    // of this tool differ unless they start within one slot (the retry covers that).
    timespec ts{};
    ::clock_gettime(CLOCK_REALTIME, &ts);
    tid_ = static_cast<std::uint8_t>(
        (static_cast<std::uint64_t>(ts.tv_sec) * 1000U + static_cast<std::uint64_t>(ts.tv_nsec) / 1'000'000U) / 63U %
        32U);
  }
  hal::posix::CanOpenResult open() {
    const hal::posix::CanOpenResult r = can_.open(o_.iface.c_str());
    if (r.ok()) {
      take_only_responses_to_us();
    }
    return r;
  }

  // Sends the request and waits for the node's answer (one retry with the next transfer id).
  template <typename Request, typename Response>
  bool call(const Request& request, Response& response) {
    for (int attempt = 0; attempt < 2; ++attempt) {
      const std::uint8_t tid = tid_;
      tid_ = static_cast<std::uint8_t>((tid_ + 1U) % 32U);
      std::array<std::uint8_t, Request::kMaxPayloadBytes == 0 ? 1 : Request::kMaxPayloadBytes> payload{};
      const dronecan::EncodeResult e = encode(request, std::span<std::uint8_t>(payload));
      if (!e.ok()) {
        return false;
      }
      dronecan::TxTransfer t;
      t.kind = dronecan::TransferKind::kServiceRequest;
      t.data_type_id = Request::kDataTypeId;
      t.data_type_signature = Request::kSignature;
      t.priority = 30;  // the operator's traffic below everything the vehicle sends
      t.source_node_id = static_cast<std::uint8_t>(o_.own_node_id);
      t.destination_node_id = static_cast<std::uint8_t>(o_.node);
      t.transfer_id = tid;
      t.payload = std::span<const std::uint8_t>(payload.data(), e.payload_bytes);
      std::array<hal::CanFrame, dronecan::frame_count_for_payload(Request::kMaxPayloadBytes)> frames{};
      const dronecan::TxResult r = dronecan::make_frames(t, frames);
      for (std::size_t i = 0; r.ok() && i < r.frame_count; ++i) {
        (void)can_.send(frames[i]);
      }
      const std::uint64_t until = monotonic_us() + static_cast<std::uint64_t>(o_.timeout_ms) * 1000U;
      for (std::uint64_t now = monotonic_us(); now < until; now = monotonic_us()) {
        hal::CanFrame f;
        if (!can_.receive(f)) {
          (void)can_.wait_readable(static_cast<std::int64_t>(until - now));
          continue;
        }
        const dronecan::RxResult rx = receiver_.receive(f, now);
        if (rx.status != dronecan::RxStatus::kDelivered || rx.transfer.data_type_id != Response::kDataTypeId ||
            rx.transfer.kind != dronecan::TransferKind::kServiceResponse || rx.transfer.source_node_id != o_.node ||
            rx.transfer.transfer_id != tid) {
          continue;
        }
        return decode(rx.transfer.payload, response) == dronecan::CodecError::kNone;
      }
    }
    return false;
  }

 private:
  // The kernel passes this socket only service responses addressed to this tool (DroneCAN's
  // 29-bit id: bit 7 service, bit 15 request (0: response), bits 8 to 14 the destination). On a
  // bus the plant fills with its 400 Hz state (2,800 frames/s) the socket's queue otherwise
  // overflowed while the tool was not scheduled inside an emulated kernel, and an answer went
  // with it (seen: a GetSet answer in a list of the plant's 48 lost on both tries). A
  // refused filter only costs that protection.
  void take_only_responses_to_us() {
    can_filter f{};
    f.can_id = CAN_EFF_FLAG | (static_cast<canid_t>(o_.own_node_id) << 8U) | 0x80U;
    f.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | 0xFF80U;
    (void)::setsockopt(can_.socket().fd(), SOL_CAN_RAW, CAN_RAW_FILTER, &f, sizeof f);
  }
  static dronecan::ReceiverConfig config(const Options& o) {
    dronecan::ReceiverConfig c;
    c.accepted_types = kResponseTypes;
    c.local_node_id = static_cast<std::uint8_t>(o.own_node_id);
    return c;
  }
  Options o_;
  hal::posix::SocketCanPort can_;
  dronecan::Receiver<4, dronecan::ParamGetSetResponse::kMaxPayloadBytes> receiver_;
  std::uint8_t tid_{0};
};

std::string text_of(const dronecan::ParamValue& v) {
  char b[64];
  switch (v.tag) {
    case dronecan::ParamValue::Tag::kIntegerValue:
      std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v.integer_value));
      return b;
    case dronecan::ParamValue::Tag::kRealValue:
      std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v.real_value));
      return b;
    case dronecan::ParamValue::Tag::kBooleanValue:
      return v.boolean_value != 0 ? "true" : "false";
    case dronecan::ParamValue::Tag::kStringValue: {
      std::string quoted(1, '"');
      quoted.append(v.string_value.view());
      quoted.push_back('"');
      return quoted;
    }
    default:
      return "(empty)";
  }
}
std::string text_of(const dronecan::ParamNumericValue& v) {
  char b[64];
  switch (v.tag) {
    case dronecan::ParamNumericValue::Tag::kIntegerValue:
      std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v.integer_value));
      return b;
    case dronecan::ParamNumericValue::Tag::kRealValue:
      std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v.real_value));
      return b;
    default:
      return "";
  }
}
std::string range_of(const dronecan::ParamGetSetResponse& r) {
  if (r.min_value.is_empty() && r.max_value.is_empty()) {
    return r.value.tag == dronecan::ParamValue::Tag::kBooleanValue ? "true/false" : "-";
  }
  std::string range(1, '[');
  range.append(text_of(r.min_value));
  range.append(", ");
  range.append(text_of(r.max_value));
  range.push_back(']');
  return range;
}
void print(const dronecan::ParamGetSetResponse& r) {
  std::printf("%s = %s (default %s, range %s)\n", std::string(r.name.view()).c_str(), text_of(r.value).c_str(),
              text_of(r.default_value).c_str(), range_of(r).c_str());
}

// VALUE as the parameter's type (from a get): a number for real and integer, true/false for a flag.
std::optional<dronecan::ParamValue> parse_value(const std::string& text, dronecan::ParamValue::Tag tag,
                                                std::string& why) {
  if (tag == dronecan::ParamValue::Tag::kBooleanValue) {
    if (text == "true" || text == "1") return dronecan::ParamValue::of_boolean(true);
    if (text == "false" || text == "0") return dronecan::ParamValue::of_boolean(false);
    why = "expects true or false";
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  if (tag == dronecan::ParamValue::Tag::kIntegerValue) {
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE) {
      why = "expects a whole number";
      return std::nullopt;
    }
    return dronecan::ParamValue::of_integer(v);
  }
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    why = "expects a number";
    return std::nullopt;
  }
  return dronecan::ParamValue::of_real(static_cast<float>(v));
}

int no_answer(const Options& o, const char* what) {
  std::fprintf(stderr,
               "windhover-param: no answer from node %d on %s to %s within %d ms (2 requests, %d ms each); is the "
               "node up, and is --node right?\n",
               o.node, o.iface.c_str(), what, 2 * o.timeout_ms, o.timeout_ms);
  return 1;
}

int run(const Options& o, Client& c) {
  const std::string& cmd = o.command[0];
  if (cmd == "list") {
    for (std::uint16_t i = 0; i <= dronecan::ParamGetSetRequest::kMaxIndex; ++i) {
      dronecan::ParamGetSetResponse r;
      if (!c.call(dronecan::ParamGetSetRequest::get_by_index(i), r)) {
        return no_answer(o, "GetSet");
      }
      if (!r.exists()) {
        std::fprintf(stderr, "windhover-param: node %d has %u parameters\n", o.node, static_cast<unsigned>(i));
        return 0;
      }
      std::printf("%4u ", static_cast<unsigned>(i));
      print(r);
    }
    return 0;
  }
  if (cmd == "get" || cmd == "set") {
    const std::string& name = o.command[1];
    dronecan::ParamGetSetResponse r;
    if (!c.call(*dronecan::ParamGetSetRequest::get_by_name(name), r)) {
      return no_answer(o, "GetSet");
    }
    if (!r.exists()) {
      std::fprintf(stderr, "windhover-param: node %d has no parameter '%s' (windhover-param list shows them)\n", o.node,
                   name.c_str());
      return 1;
    }
    if (cmd == "get") {
      print(r);
      return 0;
    }
    std::string why;
    const std::optional<dronecan::ParamValue> v = parse_value(o.command[2], r.value.tag, why);
    if (!v) {
      std::fprintf(stderr, "windhover-param: VALUE '%s' for %s %s (range %s)\n", o.command[2].c_str(), name.c_str(),
                   why.c_str(), range_of(r).c_str());
      return 2;
    }
    dronecan::ParamGetSetResponse after;
    if (!c.call(*dronecan::ParamGetSetRequest::set_by_name(name, *v), after)) {
      return no_answer(o, "GetSet");
    }
    print(after);
    if (!(after.value == *v)) {
      std::fprintf(stderr,
                   "windhover-param: node %d refused %s = %s: it keeps %s (allowed range %s; out of range, not "
                   "valid with the other settings, or not changeable while armed)\n",
                   o.node, name.c_str(), o.command[2].c_str(), text_of(after.value).c_str(), range_of(after).c_str());
      return 1;
    }
    return 0;
  }
  if (cmd == "save" || cmd == "erase") {
    dronecan::ParamExecuteOpcodeRequest q;
    q.opcode = cmd == "save" ? dronecan::ParamExecuteOpcodeRequest::kOpcodeSave
                             : dronecan::ParamExecuteOpcodeRequest::kOpcodeErase;
    dronecan::ParamExecuteOpcodeResponse r;
    if (!c.call(q, r)) {
      return no_answer(o, "ExecuteOpcode");
    }
    if (!r.ok) {
      static constexpr const char* kWhy[] = {"",
                                             "the vehicle is not disarmed",
                                             "unknown opcode",
                                             "another save or erase is in progress",
                                             "the storage failed (the node's log says why)",
                                             "the node persists nothing (started without --param-file)"};
      const char* why = r.argument >= 1 && r.argument <= 5 ? kWhy[r.argument] : "error";
      std::fprintf(stderr, "windhover-param: node %d refused %s: %s (code %lld)\n", o.node, cmd.c_str(), why,
                   static_cast<long long>(r.argument));
      return 1;
    }
    std::printf("%s: ok\n", cmd.c_str());
    return 0;
  }
  if (cmd == "restart") {
    dronecan::RestartNodeResponse r;
    if (!c.call(dronecan::RestartNodeRequest::restart(), r)) {
      return no_answer(o, "RestartNode");
    }
    if (!r.ok) {
      std::fprintf(stderr, "windhover-param: node %d refused to restart (it is not disarmed)\n", o.node);
      return 1;
    }
    std::printf("restart: ok\n");
    return 0;
  }
  dronecan::GetTransportStatsResponse r;
  if (!c.call(dronecan::GetTransportStatsRequest{}, r)) {
    return no_answer(o, "GetTransportStats");
  }
  std::printf("transfers tx %llu rx %llu errors %llu\n", static_cast<unsigned long long>(r.transfers_tx),
              static_cast<unsigned long long>(r.transfers_rx), static_cast<unsigned long long>(r.transfer_errors));
  for (std::size_t i = 0; i < r.can_iface_stats.size(); ++i) {
    const dronecan::CanIfaceStats& s = r.can_iface_stats[i];
    std::printf("can%zu frames tx %llu rx %llu errors %llu\n", i, static_cast<unsigned long long>(s.frames_tx),
                static_cast<unsigned long long>(s.frames_rx), static_cast<unsigned long long>(s.errors));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool help = false;
  try {
    o = parse(std::vector<std::string>(argv + 1, argv + argc), help);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "windhover-param: %s\n", e.what());
    return 2;
  }
  if (help) {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  Client client(o);
  const hal::posix::CanOpenResult opened = client.open();
  if (!opened.ok()) {
    std::fprintf(stderr, "windhover-param: %s\n", hal::posix::describe(opened, o.iface).c_str());
    return 2;
  }
  return run(o, client);
}
