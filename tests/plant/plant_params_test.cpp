// The plant node's parameter table (sil/can/plant_params.hpp): one entry per field of the plant's
// config lists with their keys and ranges, sets checked as the loaders check them, the two
// classes (live, on restart), the stored form, and the services through a NodeCore on a memory
// CAN port (docs/parameters.md, "The plant node's parameters").
#include "sil/can/plant_params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "firmware/protocol/messages/message_tx.hpp"
#include "hal/memory/memory_hal.hpp"
#include "hal/memory/memory_param_storage.hpp"
#include "test_vehicles.hpp"

namespace windhover::sil {
namespace {

using app::ParamKind;
using app::ParamSetStatus;

std::size_t index_of(const PlantParamTable& t, const char* name) {
  const std::optional<std::size_t> i = t.find(name);
  EXPECT_TRUE(i.has_value()) << name;
  return i.value_or(0);
}

struct ListEntry {
  std::string key;
  double min;
  double max;
  double value;
  bool integer;
};
struct Collect {
  std::vector<ListEntry>* out;
  const char* prefix;
  template <typename Number>
  void operator()(const char* key, Number& v, double min, double max) const {
    out->push_back({std::string(prefix) + key, min, max, static_cast<double>(v), std::is_integral_v<Number>});
  }
};

TEST(PlantParamTable, EveryListFieldOnceWithTheListsRangesAndDefaults) {
  PlantParamSet d;
  d.esc.command_timeout_us = 250'000;  // a --esc-timeout-ms of 250
  const PlantParamTable t(d);
  std::vector<ListEntry> lists;
  for_each_raw_sensor_field(d.sensors, Collect{&lists, "sensor."});
  for_each_sensor_noise_field(d.state_noise, Collect{&lists, "state_noise."});
  for_each_esc_field(d.esc, Collect{&lists, "esc."});
  for_each_mismatch_field(d.mismatch, Collect{&lists, "mismatch."});
  ASSERT_EQ(t.overflow(), 0U);
  ASSERT_EQ(t.size(), lists.size());
  EXPECT_EQ(t.size(), 48U);
  std::set<std::string> names;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const PlantParamInfo& p = t.info(i);
    EXPECT_EQ(std::string(p.name_view()), lists[i].key);
    EXPECT_LE(p.name_length, dronecan::ParamGetSetRequest::kMaxNameLength);
    EXPECT_EQ(p.min, lists[i].min) << lists[i].key;
    EXPECT_EQ(p.max, lists[i].max) << lists[i].key;
    EXPECT_EQ(p.default_value, lists[i].value) << lists[i].key;
    EXPECT_EQ(p.kind, lists[i].integer ? ParamKind::kInteger : ParamKind::kReal) << lists[i].key;
    EXPECT_TRUE(names.insert(lists[i].key).second) << "twice: " << lists[i].key;
    for (char c : p.name_view()) {
      EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_')
          << p.name.data();
    }
  }
  EXPECT_EQ(t.value(index_of(t, "esc.command_timeout_us")), 250'000.0);
  // The ESC list's ranges are windhover-plant's options': --esc-timeout-ms 1 to 10000,
  // --esc-status-hz 1 to 1000.
  EXPECT_EQ(t.info(index_of(t, "esc.command_timeout_us")).min, 1'000.0);
  EXPECT_EQ(t.info(index_of(t, "esc.command_timeout_us")).max, 10'000'000.0);
  EXPECT_EQ(t.info(index_of(t, "esc.status_rate_hz")).min, 1.0);
  EXPECT_EQ(t.info(index_of(t, "esc.status_rate_hz")).max, 1000.0);
}

// The index order is part of the interface (as the flight controller's): checked against a list
// kept in the tree; regenerate with WINDHOVER_WRITE_PARAM_NAMES=1.
TEST(PlantParamTable, IndexOrderMatchesTheCheckedInList) {
  const PlantParamTable t{PlantParamSet{}};
  const std::string path = std::string(WINDHOVER_SOURCE_DIR) + "/tests/plant/plant_params_names.txt";
  if (std::getenv("WINDHOVER_WRITE_PARAM_NAMES") != nullptr) {
    std::ofstream out(path);
    for (std::size_t i = 0; i < t.size(); ++i) {
      out << t.info(i).name.data() << '\n';
    }
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    names.push_back(line);
  }
  ASSERT_EQ(names.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(names[i], t.info(i).name.data()) << "index " << i;
  }
}

TEST(PlantParamTable, ClassesLiveAndOnRestart) {
  const PlantParamTable t{PlantParamSet{}};
  for (const char* live :
       {"sensor.imu.gyro_noise_density_rad_s_sqrt_hz", "sensor.baro.noise_Pa", "sensor.gnss.horizontal_sigma_m",
        "sensor.ext.position_sigma_m", "esc.command_timeout_us", "esc.ambient_K", "esc.status_rate_hz"}) {
    EXPECT_EQ(t.info(index_of(t, live)).apply, PlantParamApply::kLive) << live;
  }
  for (const char* restart :
       {"sensor.baro.rate_hz", "sensor.gnss.rate_hz", "sensor.gnss.latency_s", "sensor.ext.latency_s",
        "sensor.imu.gyro_turn_on_bias_max_rad_s", "sensor.imu.accel_turn_on_bias_max_m_s2",
        "sensor.imu.accel_calibration_residual_max_m_s2", "sensor.mag.declination_rad", "state_noise.position_m",
        "mismatch.mass"}) {
    EXPECT_EQ(t.info(index_of(t, restart)).apply, PlantParamApply::kOnRestart) << restart;
  }
  EXPECT_FALSE(t.find("baro.noise_Pa").has_value()) << "names carry the group";
}

TEST(PlantParamTable, SetValidatesAsTheLoadersDoAndKeepsTheOldValueOnRefusal) {
  PlantParamTable t{PlantParamSet{}};
  const std::size_t noise = index_of(t, "sensor.baro.noise_Pa");
  EXPECT_TRUE(t.set(noise, {ParamKind::kReal, 3.5}).ok());
  EXPECT_EQ(t.value(noise), 3.5);
  EXPECT_EQ(t.active_value(noise), 1.2) << "live: in force at the next step boundary, not before";
  EXPECT_TRUE(t.live_pending());
  t.commit_live();
  EXPECT_EQ(t.active().sensors.baro.noise_Pa, 3.5);
  // Out of range: the loader's check_range on the list's key and range; the old value stays.
  const app::ParamSetResult r = t.set(noise, {ParamKind::kReal, 100.5});
  EXPECT_EQ(r.status, ParamSetStatus::kOutOfRange);
  EXPECT_STREQ(r.issue.key, "baro.noise_Pa");
  EXPECT_EQ(r.issue.max, 100.0);
  EXPECT_EQ(t.value(noise), 3.5);
  EXPECT_EQ(t.set(noise, {ParamKind::kReal, std::nan("")}).status, ParamSetStatus::kOutOfRange);
  EXPECT_EQ(t.set(noise, {ParamKind::kReal, -0.1}).status, ParamSetStatus::kOutOfRange);
  EXPECT_EQ(t.set(noise, {ParamKind::kBoolean, 1.0}).status, ParamSetStatus::kWrongType);
  // A real may be given as an integer; an integer must be given as one.
  EXPECT_TRUE(t.set(noise, {ParamKind::kInteger, 2.0}).ok());
  const std::size_t timeout = index_of(t, "esc.command_timeout_us");
  EXPECT_EQ(t.set(timeout, {ParamKind::kReal, 5000.0}).status, ParamSetStatus::kWrongType);
  EXPECT_EQ(t.set(timeout, {ParamKind::kInteger, 999.0}).status, ParamSetStatus::kOutOfRange);
  EXPECT_TRUE(t.set(timeout, {ParamKind::kInteger, 20'000.0}).ok());
  EXPECT_EQ(t.staged().esc.command_timeout_us, 20'000U);
  // The thermal time constant divides: 0 is refused.
  EXPECT_EQ(t.set(index_of(t, "esc.thermal_time_constant_s"), {ParamKind::kReal, 0.0}).status,
            ParamSetStatus::kOutOfRange);
  EXPECT_EQ(t.set(t.size(), {ParamKind::kReal, 1.0}).status, ParamSetStatus::kNoSuchParameter);
  // Every key the RawSensorModel's constructor refuses, the table refuses (the same list).
  PlantParamSet bad;
  bad.sensors.gnss.rate_hz = 30.0;
  EXPECT_THROW(RawSensorModel(bad.sensors, 9.81, 1), std::invalid_argument);
  EXPECT_FALSE(validate(bad).ok());
  EXPECT_STREQ(validate(bad).key, "gnss.rate_hz");
}

TEST(PlantParamTable, OnRestartValuesAreStagedAndNeverPutIntoForceLive) {
  PlantParamTable t{PlantParamSet{}};
  const std::size_t rate = index_of(t, "sensor.gnss.rate_hz");
  const std::size_t noise = index_of(t, "sensor.gnss.white_position_noise_m");
  ASSERT_TRUE(t.set(rate, {ParamKind::kReal, 5.0}).ok());
  EXPECT_FALSE(t.live_pending());
  ASSERT_TRUE(t.set(noise, {ParamKind::kReal, 0.5}).ok());
  t.commit_live();
  EXPECT_EQ(t.active().sensors.gnss.rate_hz, 10.0) << "a rate takes effect on restart only";
  EXPECT_EQ(t.active().sensors.gnss.white_position_noise_m, 0.5);
  EXPECT_EQ(t.value(rate), 5.0) << "a get shows the value the restart will use";
}

TEST(PlantParamRecord, SaveLoadRoundTripAndEveryDamageRefused) {
  PlantParamSet d;
  d.sensors.profile = SensorProfile::kIndoor;
  PlantParamTable t(d);
  ASSERT_TRUE(t.set(index_of(t, "esc.ambient_K"), {ParamKind::kReal, 310.0}).ok());
  ASSERT_TRUE(t.set(index_of(t, "sensor.gnss.rate_hz"), {ParamKind::kReal, 5.0}).ok());
  ASSERT_TRUE(t.set(index_of(t, "esc.status_rate_hz"), {ParamKind::kInteger, 20.0}).ok());
  hal::memory::MemoryParamStorage<> storage;
  ASSERT_EQ(save_plant_params(t, storage), hal::StorageResult::kOk);
  PlantParamTable fresh(d);
  const app::ParamLoadResult r = load_plant_params(fresh, storage);
  ASSERT_TRUE(r.applied()) << app::to_string(r.record.status);
  EXPECT_EQ(fresh.active().esc.ambient_K, 310.0);
  EXPECT_EQ(fresh.active().sensors.gnss.rate_hz, 5.0) << "in force from the start";
  EXPECT_EQ(fresh.active().esc.status_rate_hz, 20U);
  EXPECT_EQ(fresh.active().sensors.profile, SensorProfile::kIndoor) << "the command line's, not stored";
  // Values not set come back as their defaults exactly (doubles that floats do not hold).
  int differ = 0;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    differ += fresh.value(i) != fresh.info(i).default_value ? 1 : 0;
  }
  EXPECT_EQ(differ, 3);
  EXPECT_EQ(fresh.active().sensors.imu.gyro_noise_density_rad_s_sqrt_hz, 4.887e-5);

  std::array<std::uint8_t, app::param_record_bytes(PlantParamTable::kCapacity)> rec{};
  const std::size_t n = encode_plant_params(t, rec);
  ASSERT_EQ(n, app::param_record_bytes(48));
  auto status_of = [&](std::span<const std::uint8_t> bytes) {
    PlantParamSet out = d;
    return decode_plant_params(fresh, bytes, out).status;
  };
  const std::span<const std::uint8_t> whole(rec.data(), n);
  EXPECT_EQ(status_of(whole), app::ParamRecordStatus::kOk);
  EXPECT_EQ(status_of(whole.first(n - 1)), app::ParamRecordStatus::kTruncated);
  EXPECT_EQ(status_of(std::span<const std::uint8_t>(rec.data(), n + 1)), app::ParamRecordStatus::kOversized);
  auto damaged = rec;
  damaged[20] ^= 0x01U;
  EXPECT_EQ(status_of(std::span<const std::uint8_t>(damaged.data(), n)), app::ParamRecordStatus::kCrcMismatch);
  damaged = rec;
  damaged[0] = 'X';
  EXPECT_EQ(status_of(std::span<const std::uint8_t>(damaged.data(), n)), app::ParamRecordStatus::kNotAParamRecord);
  // The flight controller's file is refused whole (another count of parameters).
  const app::ParamTable fc{app::ParamSet{}};
  std::array<std::uint8_t, app::kParamRecordMaxBytes> fc_rec{};
  const std::size_t fc_n = app::encode_param_record(fc, fc.staged(), fc_rec);
  EXPECT_EQ(status_of(std::span<const std::uint8_t>(fc_rec.data(), fc_n)), app::ParamRecordStatus::kCountMismatch);
}

// The atomic file of the flight controller, on disk: a missing file is the first run, a save is
// loaded by the next start.
TEST(PlantParamRecord, FileRoundTrip) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "windhover_plant_params_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plant.bin").string();
  std::filesystem::remove(path);
  hal::posix::FileParamStorage storage(path);
  PlantParamTable t{PlantParamSet{}};
  ASSERT_TRUE(load_plant_param_file(t, storage));
  ASSERT_TRUE(t.set(index_of(t, "sensor.mag.noise_gauss"), {ParamKind::kReal, 0.002}).ok());
  ASSERT_EQ(save_plant_params(t, storage), hal::StorageResult::kOk);
  PlantParamTable next{PlantParamSet{}};
  ASSERT_TRUE(load_plant_param_file(next, storage));
  EXPECT_EQ(next.active().sensors.mag.noise_gauss, static_cast<double>(0.002F));
  hal::posix::FileParamStorage nowhere("/nonexistent-windhover-dir/p.bin");
  EXPECT_FALSE(load_plant_param_file(next, nowhere));
  std::filesystem::remove_all(dir);
}

// ---- The services, through a NodeCore on a memory CAN port.

using Port = hal::memory::MemoryCanPort<>;
constexpr std::uint8_t kPlant = 20;
constexpr std::uint8_t kTool = 126;

template <typename Request>
dronecan::RxTransfer request(const Request& m, std::vector<std::uint8_t>& payload, std::uint8_t tid) {
  payload.assign(Request::kMaxPayloadBytes == 0 ? 1 : Request::kMaxPayloadBytes, 0);
  const dronecan::EncodeResult e = encode(m, std::span<std::uint8_t>(payload));
  EXPECT_TRUE(e.ok());
  dronecan::RxTransfer t;
  t.kind = dronecan::TransferKind::kServiceRequest;
  t.data_type_id = Request::kDataTypeId;
  t.priority = 30;
  t.source_node_id = kTool;
  t.destination_node_id = kPlant;
  t.transfer_id = tid;
  t.payload = std::span<const std::uint8_t>(payload.data(), e.payload_bytes);
  return t;
}

template <typename Response>
std::optional<Response> response_of(const Port& port, std::uint8_t tid) {
  static constexpr std::array kTypes{dronecan::accepted_type_of<Response>()};
  dronecan::ReceiverConfig c;
  c.accepted_types = kTypes;
  c.local_node_id = kTool;
  auto rx = std::make_unique<dronecan::Receiver<4, 400>>(c);
  std::optional<Response> out;
  for (std::size_t i = 0; i < port.sent_count(); ++i) {
    const dronecan::RxResult r = rx->receive(port.sent(i), 1000 + i);
    if (r.status == dronecan::RxStatus::kDelivered && r.transfer.transfer_id == tid) {
      EXPECT_EQ(r.transfer.source_node_id, kPlant);
      EXPECT_EQ(r.transfer.priority, 30);
      EXPECT_FALSE(out.has_value()) << "answered twice";
      Response m;
      EXPECT_EQ(decode(r.transfer.payload, m), dronecan::CodecError::kNone);
      out = m;
    }
  }
  return out;
}

class PlantParamServicesTest : public ::testing::Test {
 protected:
  template <typename Request>
  bool handle(const Request& q, bool armed = false) {
    port_.clear_sent();
    std::vector<std::uint8_t> payload;
    return server_.handle(request(q, payload, ++tid_), core_, port_, rx_, armed);
  }
  dronecan::ParamGetSetResponse get_set(const dronecan::ParamGetSetRequest& q) {
    EXPECT_TRUE(handle(q));
    return response_of<dronecan::ParamGetSetResponse>(port_, tid_).value_or(dronecan::ParamGetSetResponse{});
  }
  Port port_;
  app::NodeCore<Port> core_{port_, app::NodeIdentity{kPlant, "org.windhover.sil.plant"}};
  dronecan::RxCounters rx_{};
  PlantParamTable table_{PlantParamSet{}};
  hal::posix::FileParamStorage* no_storage_{nullptr};
  PlantParamServer server_{table_, no_storage_};
  EscEmulator escs_{test::os4_params(), EscEmulatorConfig{}};
  std::uint8_t tid_{0};
};

TEST_F(PlantParamServicesTest, GetSetByIndexAndNameAndRefusalKeepsTheOldValue) {
  const dronecan::ParamGetSetResponse first = get_set(dronecan::ParamGetSetRequest::get_by_index(0));
  EXPECT_EQ(std::string(first.name.view()), "sensor.imu.gyro_noise_density_rad_s_sqrt_hz");
  EXPECT_EQ(first.value, dronecan::ParamValue::of_real(4.887e-5F));
  EXPECT_EQ(first.max_value, dronecan::ParamNumericValue::of_real(0.1F));
  EXPECT_FALSE(get_set(dronecan::ParamGetSetRequest::get_by_index(48)).exists());
  EXPECT_FALSE(get_set(*dronecan::ParamGetSetRequest::get_by_name("esc.nope")).exists());
  const dronecan::ParamGetSetResponse timeout =
      get_set(*dronecan::ParamGetSetRequest::get_by_name("esc.command_timeout_us"));
  EXPECT_EQ(timeout.value, dronecan::ParamValue::of_integer(100'000));
  EXPECT_EQ(timeout.min_value, dronecan::ParamNumericValue::of_integer(1'000));
  const auto set =
      get_set(*dronecan::ParamGetSetRequest::set_by_name("esc.ambient_K", dronecan::ParamValue::of_real(310.0F)));
  EXPECT_EQ(set.value, dronecan::ParamValue::of_real(310.0F));
  const auto refused =
      get_set(*dronecan::ParamGetSetRequest::set_by_name("esc.ambient_K", dronecan::ParamValue::of_real(500.0F)));
  EXPECT_EQ(refused.value, dronecan::ParamValue::of_real(310.0F)) << "the answer carries the old value";
  EXPECT_EQ(server_.refusals(), 1U);
  // The live value reaches the ESCs at the step boundary, not before.
  EXPECT_EQ(escs_.config().ambient_K, 298.15);
  server_.between_steps(core_, escs_, nullptr, false);
  EXPECT_EQ(escs_.config().ambient_K, static_cast<double>(310.0F));
  // A message, or a request to another node, is not a service of this node.
  std::vector<std::uint8_t> payload;
  dronecan::RxTransfer other = request(dronecan::ParamGetSetRequest::get_by_index(0), payload, 9);
  other.destination_node_id = 21;
  EXPECT_FALSE(server_.handle(other, core_, port_, rx_, false));
  // A malformed request is counted and dropped.
  dronecan::RxTransfer bad = request(dronecan::ParamGetSetRequest::get_by_index(0), payload, 10);
  const std::array<std::uint8_t, 1> junk{0xFF};
  bad.payload = junk;
  port_.clear_sent();
  EXPECT_TRUE(server_.handle(bad, core_, port_, rx_, false));
  EXPECT_EQ(server_.undecodable(), 1U);
  EXPECT_EQ(port_.sent_count(), 0U);
}

// The plant's settings are doubles, shown over the bus as float32: the shown value, default or
// bound sent back means that double, to the last bit (the value does not creep by its rounding),
// and any other float is taken as it is.
TEST_F(PlantParamServicesTest, AShownFloat32ValueOrBoundSentBackIsThatDouble) {
  const char* const name = "sensor.imu.gyro_noise_density_rad_s_sqrt_hz";
  const std::size_t i = *table_.find(name);
  const auto set = [&](float v) {
    return get_set(*dronecan::ParamGetSetRequest::set_by_name(name, dronecan::ParamValue::of_real(v)));
  };
  ASSERT_NE(static_cast<double>(4.887e-5F), 4.887e-5);
  EXPECT_EQ(set(4.887e-5F).value, dronecan::ParamValue::of_real(4.887e-5F));
  EXPECT_EQ(table_.value(i), 4.887e-5);
  ASSERT_GT(static_cast<double>(0.1F), 0.1);  // the maximum's rounding is above the range
  EXPECT_EQ(set(0.1F).value, dronecan::ParamValue::of_real(0.1F));
  EXPECT_EQ(table_.value(i), 0.1);
  EXPECT_EQ(server_.refusals(), 0U);
  set(std::nextafter(0.1F, 1.0F));
  EXPECT_EQ(server_.refusals(), 1U);
  set(2e-5F);
  EXPECT_EQ(table_.value(i), static_cast<double>(2e-5F));
}

TEST_F(PlantParamServicesTest, OpcodesAndRestartRefusedWhileArmedOrWithoutStorage) {
  dronecan::ParamExecuteOpcodeRequest save;
  save.opcode = dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
  handle(save);
  const auto none = response_of<dronecan::ParamExecuteOpcodeResponse>(port_, tid_);
  ASSERT_TRUE(none.has_value());
  EXPECT_FALSE(none->ok);
  EXPECT_EQ(none->argument, PlantParamServer::kOpcodeErrorNoStorage);
  handle(dronecan::RestartNodeRequest::restart(), true);
  EXPECT_FALSE(response_of<dronecan::RestartNodeResponse>(port_, tid_)->ok);
  handle(dronecan::RestartNodeRequest{}, false);
  EXPECT_FALSE(response_of<dronecan::RestartNodeResponse>(port_, tid_)->ok) << "no magic number";
  EXPECT_FALSE(server_.restart_requested());
  handle(dronecan::RestartNodeRequest::restart(), false);
  EXPECT_TRUE(response_of<dronecan::RestartNodeResponse>(port_, tid_)->ok);
  EXPECT_TRUE(server_.restart_requested());
  handle(dronecan::GetTransportStatsRequest{});
  const auto stats = response_of<dronecan::GetTransportStatsResponse>(port_, tid_);
  ASSERT_TRUE(stats.has_value());
  ASSERT_EQ(stats->can_iface_stats.size(), 1U);
  EXPECT_GT(stats->transfers_tx, 3U);
}

TEST(PlantParamServices, SaveIsCarriedOutAtTheStepBoundaryAndRefusedWhileArmed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "windhover_plant_params_server_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plant.bin").string();
  std::filesystem::remove(path);
  hal::posix::FileParamStorage storage(path);
  Port port;
  app::NodeCore<Port> core{port, app::NodeIdentity{kPlant, "org.windhover.sil.plant"}};
  dronecan::RxCounters rx{};
  PlantParamTable table{PlantParamSet{}};
  PlantParamServer server(table, &storage);
  EscEmulator escs{test::os4_params(), EscEmulatorConfig{}};
  dronecan::ParamExecuteOpcodeRequest save;
  save.opcode = dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
  std::vector<std::uint8_t> payload;
  ASSERT_TRUE(server.handle(request(save, payload, 1), core, port, rx, true));
  EXPECT_EQ(response_of<dronecan::ParamExecuteOpcodeResponse>(port, 1)->argument, PlantParamServer::kOpcodeErrorArmed);
  port.clear_sent();
  ASSERT_TRUE(server.handle(request(save, payload, 2), core, port, rx, false));
  EXPECT_FALSE(response_of<dronecan::ParamExecuteOpcodeResponse>(port, 2).has_value()) << "answered after the step";
  EXPECT_FALSE(std::filesystem::exists(path));
  server.between_steps(core, escs, nullptr, false);
  EXPECT_TRUE(response_of<dronecan::ParamExecuteOpcodeResponse>(port, 2)->ok);
  EXPECT_EQ(std::filesystem::file_size(path), app::param_record_bytes(48));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace windhover::sil
