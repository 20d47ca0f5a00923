// The plant node's parameters (docs/parameters.md, "The plant node's parameters"): the simulated
// sensors' and ESCs' settings of windhover-plant as DroneCAN parameters, served as windhover-fc
// serves its own (GetSet, ExecuteOpcode SAVE/ERASE, RestartNode, GetTransportStats).
//
// One list of keys and ranges, as for the flight controller: the plant's config field lists.
// The table walks for_each_raw_sensor_field (prefix "sensor."), for_each_sensor_noise_field
// ("state_noise."), for_each_esc_field ("esc.") and for_each_mismatch_field ("mismatch.": the
// plant's physics against the controller's model), in that order; the position in that walk is
// the index. A set is checked as the loaders check: control::check_range with the list's key and
// range (RawSensorModel's and SensorModel's constructors, windhover-plant's --esc-* options).
// A refused value leaves the old one and GetSet answers with it.
//
// When a change takes effect (PlantParamApply): the settings the simulation reads afresh at every
// step (noise, drift, ESC timeouts and thermal model, the status rate) are put into force at the
// next step boundary, flying or not. The ones fixed when the models are built (the sensors' rates
// and latencies, which set their schedule and pending queues; the turn-on biases and the magnetic
// field, drawn once; the state noise and the mismatch, which windhover-sim's harness takes at
// construction, the mismatch into the plant's and the ESCs' truth parameters) are
// accepted and stored, and take effect when the node starts again (RestartNode, or a new start
// on the same --param-file): restarting is what rebuilding means for a simulated vehicle.
//
// The stored form is the flight controller's (firmware/app/param_record.hpp: magic WHPR, version,
// count, names hash, one 4-byte word a value, CRC-64-WE) in the same atomic file
// (hal/linux/file_param_storage.hpp); the names hash keeps the two nodes' files apart.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "firmware/app/dronecan_node.hpp"
#include "firmware/app/param_record.hpp"
#include "firmware/app/params.hpp"
#include "firmware/control/config_check.hpp"
#include "firmware/protocol/messages/get_transport_stats.hpp"
#include "firmware/protocol/messages/param_execute_opcode.hpp"
#include "firmware/protocol/messages/param_get_set.hpp"
#include "firmware/protocol/messages/restart_node.hpp"
#include "firmware/protocol/receiver.hpp"
#include "hal/can.hpp"
#include "hal/linux/file_param_storage.hpp"
#include "sil/can/esc_emulator.hpp"
#include "sil/plant/mismatch.hpp"
#include "sil/plant/raw_sensors.hpp"
#include "sil/plant/sensor_model.hpp"

namespace windhover::sil {

// Everything the plant's table holds.
struct PlantParamSet {
  RawSensorParams sensors{};  // the profile and the injected faults ride along (command line only)
  SensorNoise state_noise{};
  EscEmulatorConfig esc{};
  MismatchSpec mismatch{};  // on top of the scenario's mass and inertia mismatch
};

enum class PlantParamGroup : std::uint8_t { kSensor = 0, kStateNoise = 1, kEsc = 2, kMismatch = 3 };
inline constexpr std::array<const char*, 4> kPlantParamGroupPrefixes{"sensor.", "state_noise.", "esc.", "mismatch."};

enum class PlantParamApply : std::uint8_t {
  kLive = 0,      // read afresh every step: in force from the next step boundary
  kOnRestart = 1  // fixed when the models are built: stored, in force after a restart
};

struct PlantParamInfo {
  std::array<char, app::kParamNameCapacity + 1> name{};
  std::uint8_t name_length{0};
  std::uint8_t key_offset{0};  // where the list's key starts in name (after the group prefix)
  PlantParamGroup group{PlantParamGroup::kSensor};
  app::ParamKind kind{app::ParamKind::kReal};
  PlantParamApply apply{PlantParamApply::kLive};
  double min{0.0};
  double max{0.0};
  double default_value{0.0};

  [[nodiscard]] std::string_view name_view() const { return {name.data(), name_length}; }
  [[nodiscard]] const char* key() const { return name.data() + key_offset; }
};

// Walks every field of a PlantParamSet in the table's order: f(group, key, field, min, max).
template <typename Set, typename F>
void for_each_plant_param_field(Set& s, F&& f) {
  auto in = [&f](PlantParamGroup g) {
    return [&f, g](const char* key, auto& field, double min, double max) { f(g, key, field, min, max); };
  };
  for_each_raw_sensor_field(s.sensors, in(PlantParamGroup::kSensor));
  for_each_sensor_noise_field(s.state_noise, in(PlantParamGroup::kStateNoise));
  for_each_esc_field(s.esc, in(PlantParamGroup::kEsc));
  for_each_mismatch_field(s.mismatch, in(PlantParamGroup::kMismatch));
}

// Which class a field is in (the header's comment says why).
[[nodiscard]] PlantParamApply plant_param_apply(PlantParamGroup group, std::string_view key);

// The whole-set check a value must pass: every list's range check (the plant's loaders have no
// cross-field checks).
[[nodiscard]] control::ConfigIssue validate(const PlantParamSet& s);

class PlantParamTable {
 public:
  static constexpr std::size_t kCapacity = 64;

  // `defaults`: what windhover-plant starts from without a stored set (its command line and the
  // models' defaults); it must pass validate().
  explicit PlantParamTable(const PlantParamSet& defaults);

  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] const PlantParamInfo& info(std::size_t index) const { return info_[index]; }
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;

  // The value a get answers: the last accepted one (a kOnRestart one is in force after a restart).
  [[nodiscard]] double value(std::size_t index) const { return read(staged_, index); }
  [[nodiscard]] double active_value(std::size_t index) const { return read(active_, index); }

  // Sets one parameter; on any refusal nothing changes (kRefusedWhileArmed is never answered:
  // nothing here is refused for the flight, kOnRestart settings wait for the restart instead).
  app::ParamSetResult set(std::size_t index, app::ParamNumber number);

  // Accepted live values not yet in force (the node puts them in at the next step boundary).
  [[nodiscard]] bool live_pending() const { return live_pending_; }
  // The live values into force: active() takes them, kOnRestart ones stay as started.
  void commit_live();

  [[nodiscard]] const PlantParamSet& staged() const { return staged_; }
  [[nodiscard]] const PlantParamSet& active() const { return active_; }
  [[nodiscard]] const PlantParamSet& defaults() const { return defaults_; }

  // A stored set, already checked, replaces the values at start-up (before the models are built).
  void replace_at_start(const PlantParamSet& s);

  // CRC-64-WE over every name and kind in index order (a stored set carries it).
  [[nodiscard]] std::uint64_t names_hash() const { return names_hash_; }
  [[nodiscard]] std::size_t overflow() const { return overflow_; }

  [[nodiscard]] static double read(const PlantParamSet& s, std::size_t index);
  static void write(PlantParamSet& s, std::size_t index, double value);

 private:
  void add(PlantParamGroup g, const char* key, app::ParamKind kind, double min, double max, double def);

  PlantParamSet defaults_;
  PlantParamSet active_;
  PlantParamSet staged_;
  std::array<PlantParamInfo, kCapacity> info_{};
  std::size_t count_{0};
  std::size_t overflow_{0};
  std::uint64_t names_hash_{0};
  bool live_pending_{false};
};

// ---- The stored form (firmware/app/param_record.hpp's layout and checks, for this table).

// Serialises the values a get shows; returns the record's size, 0 if `out` is too small.
[[nodiscard]] std::size_t encode_plant_params(const PlantParamTable& table, std::span<std::uint8_t> out);
// Decodes and checks a record; on success `out` holds the set (else it is untouched). A stored
// real equal to its default at float precision (the record's and the bus's) is the default's
// double exactly, so that a file round trip leaves an unchanged setting unchanged.
[[nodiscard]] app::ParamRecordResult decode_plant_params(const PlantParamTable& table, std::span<const std::uint8_t> in,
                                                         PlantParamSet& out);

template <hal::ParamStorage Storage>
[[nodiscard]] hal::StorageResult save_plant_params(const PlantParamTable& table, Storage& storage) {
  std::array<std::uint8_t, app::param_record_bytes(PlantParamTable::kCapacity)> buffer{};
  const std::size_t n = encode_plant_params(table, buffer);
  if (n == 0) {
    return hal::StorageResult::kTooLarge;
  }
  return storage.save(std::span<const std::uint8_t>(buffer.data(), n));
}

template <hal::ParamStorage Storage>
app::ParamLoadResult load_plant_params(PlantParamTable& table, Storage& storage) {
  app::ParamLoadResult r;
  std::array<std::uint8_t, app::param_record_bytes(PlantParamTable::kCapacity) + 1> buffer{};
  std::size_t size = 0;
  r.storage = storage.load(buffer, size);
  if (r.storage != hal::StorageResult::kOk) {
    return r;
  }
  PlantParamSet set = table.defaults();
  r.record = decode_plant_params(table, std::span<const std::uint8_t>(buffer.data(), size), set);
  if (r.record.ok()) {
    table.replace_at_start(set);
  }
  return r;
}

// windhover-plant --param-file at start (the flight controller's rules, docs/parameters.md
// "Start-up"): a missing file is the first run, a corrupt one or one of another build is reported
// and the defaults are used; a folder that cannot be written stops the start (false). Prints what
// it did and the values that differ from the defaults.
[[nodiscard]] bool load_plant_param_file(PlantParamTable& table, hal::posix::FileParamStorage& storage);

// ---- The services, for the plant's node (sil/can/plant_main.cpp). GetSet is answered at once,
// from the table; SAVE/ERASE are carried out at the next step boundary (the fsyncs stay out of
// the service call) and answered then; RestartNode is answered, and the node restarts after the
// step. SAVE, ERASE and RestartNode are refused while the ESCs are armed (a flight runs).
class PlantParamServer {
 public:
  // ExecuteOpcode's error codes, as windhover-fc's (firmware/app/fc_node.hpp; windhover-param
  // prints them).
  static constexpr std::int64_t kOpcodeErrorArmed = 1;
  static constexpr std::int64_t kOpcodeErrorUnknownOpcode = 2;
  static constexpr std::int64_t kOpcodeErrorBusy = 3;
  static constexpr std::int64_t kOpcodeErrorStorage = 4;
  static constexpr std::int64_t kOpcodeErrorNoStorage = 5;

  // The request types the node's receiver must accept, and the largest of their payloads.
  static constexpr std::array kAcceptedTypes{dronecan::accepted_type_of<dronecan::ParamGetSetRequest>(),
                                             dronecan::accepted_type_of<dronecan::ParamExecuteOpcodeRequest>(),
                                             dronecan::accepted_type_of<dronecan::RestartNodeRequest>(),
                                             dronecan::accepted_type_of<dronecan::GetTransportStatsRequest>()};
  static constexpr std::size_t kMaxRequestBytes = dronecan::ParamGetSetRequest::kMaxPayloadBytes;

  // `storage` null: nothing is persisted (no --param-file; SAVE and ERASE answer code 5).
  PlantParamServer(PlantParamTable& table, hal::posix::FileParamStorage* storage) : table_(table), storage_(storage) {}

  // One delivered transfer: true if it was one of the services (answered or taken).
  template <typename Core, typename Can>
  bool handle(const dronecan::RxTransfer& t, Core& core, Can& can, const dronecan::RxCounters& rx, bool armed) {
    if (t.kind != dronecan::TransferKind::kServiceRequest || t.destination_node_id != core.identity().node_id) {
      return false;
    }
    const app::ServiceRequestHeader from = app::ServiceRequestHeader::of(t);
    switch (t.data_type_id) {
      case dronecan::ParamGetSetRequest::kDataTypeId: {
        dronecan::ParamGetSetRequest m;
        if (decoded(t, m)) {
          (void)core.respond(from, get_set(m));
        }
        return true;
      }
      case dronecan::ParamExecuteOpcodeRequest::kDataTypeId: {
        dronecan::ParamExecuteOpcodeRequest m;
        if (decoded(t, m)) {
          take_opcode(core, from, m.opcode, armed);
        }
        return true;
      }
      case dronecan::RestartNodeRequest::kDataTypeId: {
        dronecan::RestartNodeRequest m;
        if (decoded(t, m)) {
          dronecan::RestartNodeResponse r;
          r.ok = m.magic_number_valid() && !armed;
          refusals_ += r.ok ? 0U : 1U;
          (void)core.respond(from, r);
          restart_requested_ = restart_requested_ || r.ok;
        }
        return true;
      }
      case dronecan::GetTransportStatsRequest::kDataTypeId: {
        ++requests_;
        (void)core.respond(from, transport_stats(core.tx_counters(), rx, can.error_counters()));
        return true;
      }
      default:
        return false;
    }
  }

  // At a step boundary (before the step): accepted live values into force on the models, then
  // a taken SAVE/ERASE on the storage and its answer. `sensors` null: no raw sensors this flight.
  template <typename Core>
  void between_steps(Core& core, EscEmulator& escs, RawSensorModel* sensors, bool armed) {
    if (table_.live_pending()) {
      table_.commit_live();
      escs.configure(table_.active().esc);
      if (sensors != nullptr) {
        sensors->retune(table_.active().sensors);
      }
    }
    if (opcode_pending_) {
      opcode_pending_ = false;
      answer_opcode(core, opcode_from_, run_opcode(armed));
    }
  }

  // A RestartNode request was accepted and answered: the node stops after this step and starts
  // again (windhover-plant re-executes itself).
  [[nodiscard]] bool restart_requested() const { return restart_requested_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint64_t refusals() const { return refusals_; }
  [[nodiscard]] std::uint64_t undecodable() const { return undecodable_; }

 private:
  template <typename Message>
  bool decoded(const dronecan::RxTransfer& t, Message& m) {
    if (decode(t.payload, m, dronecan::tail_arrays_for(t.format)) != dronecan::CodecError::kNone) {
      ++undecodable_;  // counted and dropped, as every malformed transfer
      return false;
    }
    ++requests_;
    return true;
  }

  template <typename Core>
  void take_opcode(Core& core, const app::ServiceRequestHeader& from, std::uint8_t opcode, bool armed) {
    const bool known = opcode == dronecan::ParamExecuteOpcodeRequest::kOpcodeSave ||
                       opcode == dronecan::ParamExecuteOpcodeRequest::kOpcodeErase;
    const std::int64_t refusal = !known                ? kOpcodeErrorUnknownOpcode
                                 : storage_ == nullptr ? kOpcodeErrorNoStorage
                                 : opcode_pending_     ? kOpcodeErrorBusy
                                 : armed               ? kOpcodeErrorArmed
                                                       : 0;
    if (refusal != 0) {
      answer_opcode(core, from, refusal);
      return;
    }
    opcode_pending_ = true;
    opcode_ = opcode;
    opcode_from_ = from;
  }

  template <typename Core>
  void answer_opcode(Core& core, const app::ServiceRequestHeader& to, std::int64_t error_code) {
    dronecan::ParamExecuteOpcodeResponse r;
    r.ok = error_code == 0;
    r.argument = error_code;
    refusals_ += r.ok ? 0U : 1U;
    (void)core.respond(to, r);
  }

  // SAVE or ERASE on the storage; 0 or the error code. Logs the outcome.
  std::int64_t run_opcode(bool armed);
  dronecan::ParamGetSetResponse get_set(const dronecan::ParamGetSetRequest& m);
  static dronecan::GetTransportStatsResponse transport_stats(const app::NodeTxCounters& tx,
                                                             const dronecan::RxCounters& rx,
                                                             const hal::CanErrorCounters& can);

  PlantParamTable& table_;
  hal::posix::FileParamStorage* storage_;
  bool opcode_pending_{false};
  std::uint8_t opcode_{0};
  app::ServiceRequestHeader opcode_from_{};
  bool restart_requested_{false};
  std::uint64_t requests_{0};
  std::uint64_t refusals_{0};
  std::uint64_t undecodable_{0};
};

}  // namespace windhover::sil
