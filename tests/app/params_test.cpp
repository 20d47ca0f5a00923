// The parameter table (firmware/app/params.hpp), its stored form (param_record.hpp), staging into
// the flight loop at step boundaries, and the parameter services through FcNode on a memory CAN
// port (docs/parameters.md).
#include "firmware/app/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "firmware/app/fc_node.hpp"
#include "firmware/app/param_record.hpp"
#include "hal/memory/memory_param_storage.hpp"
#include "tests/app/inject_message.hpp"
#include "tests/app/loop_fixture.hpp"

namespace windhover::app {
namespace {

ParamSet os4_defaults() {
  ParamSet s;
  s.airframe = sil::load_airframe_by_name("os4").params.cast<float>();
  s.controller = sil::load_gains(sil::find_gains("os4")).config;
  s.loop.rate_hz = 1000.0F;
  return s;
}

std::size_t index_of(const ParamTable& t, const char* name) {
  const std::optional<std::size_t> i = t.find(name);
  EXPECT_TRUE(i.has_value()) << name;
  return i.value_or(0);
}

// Every field of each list with its key and range, for the comparison with the table.
struct ListEntry {
  std::string key;
  double min;
  double max;
  double value;
};
struct Collect {
  std::vector<ListEntry>* out;
  const char* prefix;
  template <typename Number>
  void operator()(const char* key, Number& v, double min, double max) const {
    out->push_back({std::string(prefix) + key, min, max, static_cast<double>(v)});
  }
  template <typename Enum, std::size_t N>
  void operator()(const char* key, Enum& v, const std::array<const char*, N>& /*names*/) const {
    out->push_back(
        {std::string(prefix) + key, 0.0, static_cast<double>(N - 1), static_cast<double>(static_cast<int>(v))});
  }
  void operator()(const char* key, bool& v) const {
    out->push_back({std::string(prefix) + key, 0.0, 1.0, v ? 1.0 : 0.0});
  }
};

TEST(ParamTable, EveryListFieldOnceWithTheListsRangesAndDefaults) {
  ParamSet d = os4_defaults();
  const ParamTable t(d);
  std::vector<ListEntry> lists;
  control::for_each_controller_field(d.controller, Collect{&lists, "ctrl."});
  Collect{&lists, "airframe."}("frame", d.airframe.frame, kFrameNames);
  control::for_each_vehicle_field(d.airframe, Collect{&lists, "airframe."});
  for_each_loop_field(d.loop, Collect{&lists, "loop."});
  estimation::for_each_eskf_field(d.estimator, Collect{&lists, "est."});
  ASSERT_EQ(t.overflow(), 0U);
  ASSERT_EQ(t.size(), lists.size());
  ASSERT_EQ(t.size(), count_params());
  EXPECT_EQ(t.size(), 191U);
  std::set<std::string> names;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const ParamInfo& p = t.info(i);
    EXPECT_EQ(std::string(p.name_view()), lists[i].key);
    EXPECT_LE(p.name_length, dronecan::ParamGetSetRequest::kMaxNameLength);
    EXPECT_EQ(p.min, lists[i].min) << lists[i].key;
    EXPECT_EQ(p.max, lists[i].max) << lists[i].key;
    EXPECT_EQ(p.default_value, lists[i].value) << lists[i].key;
    EXPECT_EQ(t.value(i), lists[i].value) << lists[i].key;
    EXPECT_TRUE(names.insert(lists[i].key).second) << "twice: " << lists[i].key;
    // The lists' keys as the config files spell them: dotted, lower case but for SI unit symbols
    // (airframe.battery_voltage_V, airframe.thrust_coeff_N_s2).
    for (char c : p.name_view()) {
      EXPECT_TRUE((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_')
          << p.name.data();
    }
  }
}

// The index order is part of the interface (a ground station may cache by index; a stored record
// is refused when it changes): it is checked against a list kept in the tree. A change to a
// for_each_*_field list shows up here; regenerate with WINDHOVER_WRITE_PARAM_NAMES=1.
TEST(ParamTable, IndexOrderMatchesTheCheckedInList) {
  const ParamTable t(os4_defaults());
  const std::string path = std::string(WINDHOVER_SOURCE_DIR) + "/tests/app/data/param_names.txt";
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

TEST(ParamTable, KindsAndSafetyClasses) {
  const ParamTable t(os4_defaults());
  EXPECT_EQ(t.info(index_of(t, "ctrl.roll.c1")).kind, ParamKind::kReal);
  EXPECT_EQ(t.info(index_of(t, "ctrl.roll.switching")).kind, ParamKind::kChoice);
  EXPECT_EQ(t.info(index_of(t, "ctrl.roll.switching")).max, 2.0);
  EXPECT_EQ(t.info(index_of(t, "ctrl.observer.enabled")).kind, ParamKind::kBoolean);
  EXPECT_EQ(t.info(index_of(t, "loop.telemetry_every_steps")).kind, ParamKind::kInteger);
  EXPECT_EQ(t.info(index_of(t, "airframe.frame")).kind, ParamKind::kChoice);
  EXPECT_EQ(t.info(index_of(t, "loop.limits.max_tilt_rad")).apply, ParamApply::kLive);
  EXPECT_EQ(t.info(index_of(t, "loop.telemetry_every_steps")).apply, ParamApply::kLive);
  EXPECT_EQ(t.info(index_of(t, "loop.rate_hz")).apply, ParamApply::kWhileDisarmed);
  EXPECT_EQ(t.info(index_of(t, "airframe.arm_length_m")).apply, ParamApply::kWhileDisarmed);
  EXPECT_EQ(t.info(index_of(t, "ctrl.mixer_priority")).apply, ParamApply::kWhileDisarmed);
  EXPECT_FALSE(t.find("roll.c1").has_value());
}

TEST(ParamTable, SetByIndexValidatesAsTheLoaderDoes) {
  ParamTable t(os4_defaults());
  const std::size_t c1 = index_of(t, "ctrl.roll.c1");
  EXPECT_TRUE(t.set(c1, {ParamKind::kReal, 12.5}).ok());
  EXPECT_EQ(t.value(c1), 12.5);
  EXPECT_EQ(t.active_value(c1), t.info(c1).default_value) << "staged, not yet in force";
  // Out of range: the loader's check_range, with the list's key and range; the old value stays.
  const ParamSetResult r = t.set(c1, {ParamKind::kReal, 2e4});
  EXPECT_EQ(r.status, ParamSetStatus::kOutOfRange);
  EXPECT_STREQ(r.issue.key, "roll.c1");
  EXPECT_EQ(r.issue.max, 1e4);
  EXPECT_EQ(t.value(c1), 12.5);
  EXPECT_EQ(t.set(c1, {ParamKind::kReal, std::nan("")}).status, ParamSetStatus::kOutOfRange);
  // In range but the whole configuration refuses it (theta_min_ratio > theta_max_ratio).
  const std::size_t tmin = index_of(t, "ctrl.roll.adaptation.theta_min_ratio");
  const ParamSetResult bad = t.set(tmin, {ParamKind::kReal, 5.0});
  EXPECT_EQ(bad.status, ParamSetStatus::kInvalidCombination);
  EXPECT_STREQ(bad.issue.reason, "must not exceed theta_max_ratio");
  EXPECT_EQ(t.value(tmin), t.info(tmin).default_value);
  // The airframe's relations (validate_controller_setup): min speed above max speed.
  const std::size_t wmin = index_of(t, "airframe.rotor_speed_min_rad_s");
  EXPECT_EQ(t.set(wmin, {ParamKind::kReal, 4999.0}).status, ParamSetStatus::kInvalidCombination);
  // Types: an integer for a real is a number; a real for an integer, a flag for a number are not.
  EXPECT_TRUE(t.set(c1, {ParamKind::kInteger, 14.0}).ok());
  const std::size_t tel = index_of(t, "loop.telemetry_every_steps");
  EXPECT_EQ(t.set(tel, {ParamKind::kReal, 5.0}).status, ParamSetStatus::kWrongType);
  EXPECT_EQ(t.set(c1, {ParamKind::kBoolean, 1.0}).status, ParamSetStatus::kWrongType);
  EXPECT_EQ(t.set(t.size(), {ParamKind::kReal, 1.0}).status, ParamSetStatus::kNoSuchParameter);
  // Choices by their index.
  const std::size_t sw = index_of(t, "ctrl.roll.switching");
  EXPECT_TRUE(t.set(sw, {ParamKind::kInteger, 2.0}).ok());
  EXPECT_EQ(t.staged().controller.channel[control::kRoll].switching, control::SwitchingFunction::kTanh);
  EXPECT_EQ(t.set(sw, {ParamKind::kInteger, 3.0}).status, ParamSetStatus::kOutOfRange);
}

TEST(ParamTable, UnsafeSettingsRefusedUnlessDisarmed) {
  ParamTable t(os4_defaults());
  t.set_disarmed(false);
  const std::size_t rate = index_of(t, "loop.rate_hz");
  const std::size_t arm = index_of(t, "airframe.arm_length_m");
  const std::size_t gain = index_of(t, "ctrl.z.h");
  const std::size_t est = index_of(t, "est.imu_timeout_s");
  for (std::size_t i : {rate, arm, gain, est}) {
    EXPECT_EQ(t.set(i, {ParamKind::kReal, t.value(i) * 1.1}).status, ParamSetStatus::kRefusedWhileArmed)
        << t.info(i).name.data();
    EXPECT_EQ(t.value(i), t.info(i).default_value);
  }
  EXPECT_EQ(t.pending(), 0U);
  const std::size_t tilt = index_of(t, "loop.limits.max_tilt_rad");
  EXPECT_TRUE(t.set(tilt, {ParamKind::kReal, 1.0}).ok());
  EXPECT_EQ(t.pending(), kStagedLive);
  t.set_disarmed(true);
  EXPECT_TRUE(t.set(rate, {ParamKind::kReal, 500.0}).ok());
  EXPECT_EQ(t.pending(), kStagedLive | kStagedRebuild);
}

class ParamStagingTest : public testing::LoopTest {};

// A live setting set while armed reaches the loop at the next step boundary, not inside a step;
// a rebuild waits for the loop to be disarmed.
TEST_F(ParamStagingTest, AppliedOnlyAtAStepBoundary) {
  ParamSet d;
  d.airframe = nominal_;
  d.controller = gains_;
  d.loop = config_;
  ParamTable t(d);
  arm_with_fresh_state();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  t.set_disarmed(false);
  const std::size_t tilt = index_of(t, "loop.limits.max_tilt_rad");
  ASSERT_TRUE(t.set(tilt, {ParamKind::kReal, 0.5}).ok());
  // Staged: the loop still runs on the old limit.
  step_with_fresh_state();
  EXPECT_FLOAT_EQ(loop_.config().limits.max_tilt_rad, d.loop.limits.max_tilt_rad);
  // The board's boundary: apply, commit.
  ASSERT_TRUE(loop_.apply_staged(t.staged().airframe, t.staged().controller, t.staged().loop, false).ok());
  t.commit_live();
  EXPECT_FLOAT_EQ(loop_.config().limits.max_tilt_rad, 0.5F);
  EXPECT_EQ(t.active_value(tilt), static_cast<double>(0.5F));
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed) << "a live change keeps the vehicle flying";
  // A rebuild while armed is refused by the loop itself (configure() would reset the safety monitor).
  EXPECT_FALSE(loop_.apply_staged(t.staged().airframe, t.staged().controller, t.staged().loop, true).ok());
  EXPECT_EQ(loop_.safety().mode(), FlightMode::kArmed);
  // Disarmed: the rebuild goes through, with the new rate.
  board_.arming.request(hal::ArmRequest::kDisarm);
  step_with_fresh_state();
  ASSERT_EQ(loop_.safety().mode(), FlightMode::kDisarmed);
  t.set_disarmed(true);
  const std::size_t rate = index_of(t, "loop.rate_hz");
  ASSERT_TRUE(t.set(rate, {ParamKind::kReal, 500.0}).ok());
  EXPECT_EQ(loop_.cascade().dt_s(), 1.0e-3F);
  ASSERT_TRUE(loop_.apply_staged(t.staged().airframe, t.staged().controller, t.staged().loop, true).ok());
  t.commit_all();
  EXPECT_FLOAT_EQ(loop_.cascade().dt_s(), 2.0e-3F);
  EXPECT_EQ(loop_.config().mission_frame, config_.mission_frame);
  EXPECT_EQ(loop_.mission().mission(), missions::Mission::kHold);
  EXPECT_EQ(t.pending(), 0U);
}

// ---- The stored form.

TEST(ParamRecord, RoundTrip) {
  ParamTable t(os4_defaults());
  ASSERT_TRUE(t.set(index_of(t, "ctrl.pitch.rho"), {ParamKind::kReal, 7.25}).ok());
  ASSERT_TRUE(t.set(index_of(t, "ctrl.observer.enabled"), {ParamKind::kBoolean, 0.0}).ok());
  ASSERT_TRUE(t.set(index_of(t, "loop.telemetry_every_steps"), {ParamKind::kInteger, 33.0}).ok());
  ASSERT_TRUE(t.set(index_of(t, "airframe.frame"), {ParamKind::kInteger, 1.0}).ok());
  std::array<std::uint8_t, kParamRecordMaxBytes> buf{};
  const std::size_t n = encode_param_record(t, t.staged(), buf);
  ASSERT_EQ(n, param_record_bytes(191));
  ParamTable fresh(os4_defaults());
  ParamSet out;
  const ParamRecordResult r = decode_param_record(fresh, std::span<const std::uint8_t>(buf.data(), n), out);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(ParamTable::read(out, i), t.value(i)) << t.info(i).name.data();
  }
  hal::memory::MemoryParamStorage<> storage;
  ASSERT_EQ(save_params(t, storage), hal::StorageResult::kOk);
  ParamRecordCounters counters;
  EXPECT_TRUE(load_params(fresh, storage, counters).applied());
  EXPECT_EQ(fresh.value(index_of(fresh, "ctrl.pitch.rho")), 7.25);
  EXPECT_EQ(fresh.active().airframe.frame, control::FrameType::kX);
  ASSERT_EQ(storage.erase(), hal::StorageResult::kOk);
  ParamTable after_erase(os4_defaults());
  EXPECT_EQ(load_params(after_erase, storage, counters).storage, hal::StorageResult::kEmpty);
  EXPECT_EQ(after_erase.value(index_of(after_erase, "ctrl.pitch.rho")),
            after_erase.info(index_of(after_erase, "ctrl.pitch.rho")).default_value);
}

class ParamRecordDamage : public ::testing::Test {
 protected:
  void SetUp() override { n_ = encode_param_record(table_, table_.staged(), buf_); }
  ParamRecordStatus decode_status(std::size_t size) {
    ParamSet out;
    return decode_param_record(table_, std::span<const std::uint8_t>(buf_.data(), size), out).status;
  }
  void reseal() {  // a CRC that matches again (to reach the checks behind it)
    const std::size_t body = n_ - kParamRecordCrcBytes;
    detail::put_le(buf_, body, detail::record_crc(std::span<const std::uint8_t>(buf_.data(), body)), 8);
  }
  ParamTable table_{os4_defaults()};
  std::array<std::uint8_t, kParamRecordMaxBytes + 8> buf_{};
  std::size_t n_{0};
};

TEST_F(ParamRecordDamage, EachReasonIsReportedAndCounted) {
  EXPECT_EQ(decode_status(n_), ParamRecordStatus::kOk);
  for (std::size_t cut : {std::size_t{0}, std::size_t{10}, n_ / 2, n_ - 1}) {
    EXPECT_EQ(decode_status(cut), ParamRecordStatus::kTruncated) << cut;
  }
  EXPECT_EQ(decode_status(n_ + 1), ParamRecordStatus::kOversized);
  buf_[100] ^= 0x10U;
  EXPECT_EQ(decode_status(n_), ParamRecordStatus::kCrcMismatch);
  buf_[100] ^= 0x10U;
  buf_[4] = 2;  // version 2
  EXPECT_EQ(decode_status(n_), ParamRecordStatus::kUnsupportedVersion);
  buf_[4] = 1;
  buf_[8] ^= 1U;  // names hash
  reseal();
  EXPECT_EQ(decode_status(n_), ParamRecordStatus::kNamesMismatch);
  buf_[8] ^= 1U;
  buf_[0] = 'X';
  EXPECT_EQ(decode_status(n_), ParamRecordStatus::kNotAParamRecord);
  buf_[0] = 'W';
  // A record of another build with one parameter less: its own size and CRC are right.
  detail::put_le(buf_, 6, table_.size() - 1, 2);
  const std::size_t shorter = param_record_bytes(table_.size() - 1);
  detail::put_le(buf_, shorter - kParamRecordCrcBytes,
                 detail::record_crc(std::span<const std::uint8_t>(buf_.data(), shorter - kParamRecordCrcBytes)), 8);
  EXPECT_EQ(decode_status(shorter), ParamRecordStatus::kCountMismatch);
  // A value outside its range (e.g. written by a build with a wider range).
  SetUp();
  const std::size_t c1 = index_of(table_, "ctrl.roll.c1");
  detail::put_le(buf_, kParamRecordHeaderBytes + 4 * c1, std::bit_cast<std::uint32_t>(2e4F), 4);
  reseal();
  ParamSet out;
  const ParamRecordResult r = decode_param_record(table_, std::span<const std::uint8_t>(buf_.data(), n_), out);
  EXPECT_EQ(r.status, ParamRecordStatus::kValueRejected);
  EXPECT_STREQ(r.issue.key, "roll.c1");
  // Counted by load_params, and the table keeps its defaults.
  hal::memory::MemoryParamStorage<> storage;
  ASSERT_EQ(storage.save(std::span<const std::uint8_t>(buf_.data(), n_ - 3)), hal::StorageResult::kOk);
  ParamRecordCounters counters;
  ParamTable t(os4_defaults());
  const ParamLoadResult l = load_params(t, storage, counters);
  EXPECT_FALSE(l.applied());
  EXPECT_EQ(counters.count(ParamRecordStatus::kTruncated), 1U);
  EXPECT_EQ(t.value(c1), t.info(c1).default_value);
}

// ---- The services through FcNode on a memory CAN port.

using Port = hal::memory::MemoryCanPort<>;
constexpr std::uint8_t kFc = 10;
constexpr std::uint8_t kTool = 126;

template <typename Request>
void inject_request(Port& port, const Request& m, std::uint8_t tid, std::uint8_t priority = 30) {
  std::array<std::uint8_t, Request::kMaxPayloadBytes == 0 ? 1 : Request::kMaxPayloadBytes> payload{};
  const dronecan::EncodeResult e = encode(m, std::span<std::uint8_t>(payload));
  ASSERT_TRUE(e.ok());
  dronecan::TxTransfer t;
  t.kind = dronecan::TransferKind::kServiceRequest;
  t.data_type_id = Request::kDataTypeId;
  t.data_type_signature = Request::kSignature;
  t.priority = priority;
  t.source_node_id = kTool;
  t.destination_node_id = kFc;
  t.transfer_id = tid;
  t.payload = std::span<const std::uint8_t>(payload.data(), e.payload_bytes);
  std::array<hal::CanFrame, dronecan::frame_count_for_payload(Request::kMaxPayloadBytes) + 1> frames{};
  const dronecan::TxResult r = dronecan::make_frames(t, frames);
  ASSERT_TRUE(r.ok());
  for (std::size_t i = 0; i < r.frame_count; ++i) {
    ASSERT_TRUE(port.inject(frames[i]));
  }
}

// The one response of type Response the node sent (with the request's transfer id and priority).
template <typename Response>
std::optional<Response> response_of(const Port& port, std::uint8_t tid, std::uint8_t priority = 30) {
  static constexpr std::array kTypes{dronecan::accepted_type_of<Response>()};
  dronecan::ReceiverConfig c;
  c.accepted_types = kTypes;
  c.local_node_id = kTool;
  auto rx = std::make_unique<dronecan::Receiver<4, 400>>(c);
  std::optional<Response> out;
  for (std::size_t i = 0; i < port.sent_count(); ++i) {
    const dronecan::RxResult r = rx->receive(port.sent(i), 1000 + i);
    if (r.status == dronecan::RxStatus::kDelivered && r.transfer.transfer_id == tid) {
      EXPECT_EQ(r.transfer.priority, priority);
      EXPECT_EQ(r.transfer.source_node_id, kFc);
      EXPECT_FALSE(out.has_value()) << "answered twice";
      Response m;
      EXPECT_EQ(decode(r.transfer.payload, m), dronecan::CodecError::kNone);
      out = m;
    }
  }
  return out;
}

class ParamServicesTest : public ::testing::Test {
 protected:
  void SetUp() override { node_.attach_params(table_); }
  dronecan::ParamGetSetResponse get_set(const dronecan::ParamGetSetRequest& q) {
    port_.clear_sent();
    const std::uint8_t tid = tid_++;
    inject_request(port_, q, tid);
    node_.service(now_us_ += 1000);
    const std::optional<dronecan::ParamGetSetResponse> r = response_of<dronecan::ParamGetSetResponse>(port_, tid);
    EXPECT_TRUE(r.has_value());
    return r.value_or(dronecan::ParamGetSetResponse{});
  }
  Port port_;
  ParamTable table_{os4_defaults()};
  FcNode<Port> node_{port_, FcNodeConfig{}};
  std::uint8_t tid_{3};
  std::uint64_t now_us_{1'000'000};
};

TEST_F(ParamServicesTest, GetByIndexAndByNameAndPastTheEnd) {
  const dronecan::ParamGetSetResponse first = get_set(dronecan::ParamGetSetRequest::get_by_index(0));
  EXPECT_TRUE(first.exists());
  EXPECT_EQ(first.name.view(), "ctrl.roll.c1");
  EXPECT_EQ(first.value.tag, dronecan::ParamValue::Tag::kRealValue);
  EXPECT_EQ(first.min_value, dronecan::ParamNumericValue::of_real(0.0F));
  EXPECT_EQ(first.max_value, dronecan::ParamNumericValue::of_real(1e4F));
  const dronecan::ParamGetSetResponse sw = get_set(*dronecan::ParamGetSetRequest::get_by_name("ctrl.yaw.switching"));
  EXPECT_EQ(sw.value.tag, dronecan::ParamValue::Tag::kIntegerValue);
  EXPECT_EQ(sw.max_value, dronecan::ParamNumericValue::of_integer(2));
  const dronecan::ParamGetSetResponse flag =
      get_set(*dronecan::ParamGetSetRequest::get_by_name("ctrl.ideal_actuators"));
  EXPECT_EQ(flag.value.tag, dronecan::ParamValue::Tag::kBooleanValue);
  EXPECT_TRUE(flag.min_value.is_empty());
  const auto last = static_cast<std::uint16_t>(table_.size() - 1);
  EXPECT_TRUE(get_set(dronecan::ParamGetSetRequest::get_by_index(last)).exists());
  const dronecan::ParamGetSetResponse past = get_set(dronecan::ParamGetSetRequest::get_by_index(last + 1));
  EXPECT_FALSE(past.exists());
  EXPECT_TRUE(past.value.is_empty());
  EXPECT_TRUE(past.name.empty());
  EXPECT_FALSE(get_set(*dronecan::ParamGetSetRequest::get_by_name("ctrl.nope")).exists());
}

TEST_F(ParamServicesTest, SetAnswersTheValueInForceAndKeepsTheOldOnRefusal) {
  const auto set = [&](const char* name, const dronecan::ParamValue& v) {
    return get_set(*dronecan::ParamGetSetRequest::set_by_name(name, v));
  };
  EXPECT_EQ(set("ctrl.x.h", dronecan::ParamValue::of_real(4.5F)).value, dronecan::ParamValue::of_real(4.5F));
  EXPECT_EQ(table_.value(index_of(table_, "ctrl.x.h")), 4.5);
  const dronecan::ParamGetSetResponse refused = set("ctrl.x.h", dronecan::ParamValue::of_real(1e5F));
  EXPECT_EQ(refused.value, dronecan::ParamValue::of_real(4.5F));
  EXPECT_EQ(set("ctrl.x.h", *dronecan::ParamValue::of_string("4")).value, dronecan::ParamValue::of_real(4.5F));
  EXPECT_EQ(node_.counters().param_refusals, 2U);
  // By index with a value is a set too.
  dronecan::ParamGetSetRequest by_index = dronecan::ParamGetSetRequest::get_by_index(
      static_cast<std::uint16_t>(index_of(table_, "loop.telemetry_every_steps")));
  by_index.value = dronecan::ParamValue::of_integer(20);
  EXPECT_EQ(get_set(by_index).value, dronecan::ParamValue::of_integer(20));
  // Armed: a gain is refused, a live limit is taken.
  table_.set_disarmed(false);
  EXPECT_EQ(set("ctrl.x.h", dronecan::ParamValue::of_real(6.0F)).value, dronecan::ParamValue::of_real(4.5F));
  EXPECT_EQ(set("loop.limits.max_speed_m_s", dronecan::ParamValue::of_real(30.0F)).value,
            dronecan::ParamValue::of_real(30.0F));
}

// The configuration check takes the float nearest a bound as the bound: the estimator's
// init_gyro_bias_std_rad_s field cannot hold its minimum 1e-6, only 9.99999997e-07. The next float
// below is refused, and the issue names the list's range, not the float's.
TEST(ConfigCheck, AFloatFieldAtTheFloatNearestItsBoundIsInRange) {
  estimation::EskfConfig c;
  c.init_gyro_bias_std_rad_s = 1e-6F;
  EXPECT_TRUE(estimation::validate(c).ok());
  c.init_gyro_bias_std_rad_s = std::nextafter(1e-6F, 0.0F);
  const control::ConfigIssue issue = estimation::validate(c);
  ASSERT_FALSE(issue.ok());
  EXPECT_STREQ(issue.key, "init_gyro_bias_std_rad_s");
  EXPECT_EQ(issue.min, 1e-6);
  EXPECT_EQ(issue.max, 0.5);
}

// Reals go over the bus as float32, and the configuration's real fields are floats. A bound such
// as est.init_gyro_bias_std_rad_s's minimum 1e-6 is shown as its float, 9.99999997e-07, which is
// below 1e-6: a tool that sends the shown bound back means the bound, and the float field holding
// it is in range (the loader's check takes the float nearest a bound as the bound).
TEST_F(ParamServicesTest, AShownFloat32BoundSentBackIsTheBound) {
  const auto set = [&](const char* name, float v) {
    return get_set(*dronecan::ParamGetSetRequest::set_by_name(name, dronecan::ParamValue::of_real(v)));
  };
  const char* const name = "est.init_gyro_bias_std_rad_s";
  const std::size_t bias = index_of(table_, name);
  ASSERT_EQ(table_.info(bias).min, 1e-6);
  ASSERT_LT(static_cast<double>(1e-6F), 1e-6);  // the rounding is outside the range
  ASSERT_EQ(get_set(*dronecan::ParamGetSetRequest::get_by_name(name)).min_value,
            dronecan::ParamNumericValue::of_real(1e-6F));
  EXPECT_EQ(set(name, 1e-6F).value, dronecan::ParamValue::of_real(1e-6F));
  EXPECT_EQ(table_.value(bias), static_cast<double>(1e-6F));  // the float field's nearest value
  EXPECT_EQ(node_.counters().param_refusals, 0U);
  // The next float below the shown minimum is a different number, and out of range.
  set(name, std::nextafter(1e-6F, 0.0F));
  EXPECT_EQ(node_.counters().param_refusals, 1U);
  EXPECT_EQ(table_.value(bias), static_cast<double>(1e-6F));
  // The same at the top: est.imu_dt_max_s's maximum 0.1 is shown as 0.100000001; the float above
  // that is refused.
  const std::size_t dt = index_of(table_, "est.imu_dt_max_s");
  ASSERT_EQ(table_.info(dt).max, 0.1);
  ASSERT_GT(static_cast<double>(0.1F), 0.1);
  EXPECT_EQ(set("est.imu_dt_max_s", 0.1F).value, dronecan::ParamValue::of_real(0.1F));
  EXPECT_EQ(table_.value(dt), static_cast<double>(0.1F));
  EXPECT_EQ(node_.counters().param_refusals, 1U);
  set("est.imu_dt_max_s", std::nextafter(0.1F, 1.0F));
  EXPECT_EQ(table_.value(dt), static_cast<double>(0.1F));
  EXPECT_EQ(node_.counters().param_refusals, 2U);
}

TEST_F(ParamServicesTest, OpcodesRestartAndTransportStats) {
  // SAVE is taken by the node and answered when the board has carried it out.
  dronecan::ParamExecuteOpcodeRequest save;
  save.opcode = dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
  inject_request(port_, save, 7, 12);
  node_.service(now_us_ += 1000);
  EXPECT_FALSE(response_of<dronecan::ParamExecuteOpcodeResponse>(port_, 7, 12).has_value());
  ASSERT_EQ(node_.pending_opcode(), dronecan::ParamExecuteOpcodeRequest::kOpcodeSave);
  hal::memory::MemoryParamStorage<> storage;
  node_.finish_opcode(save_params(table_, storage) == hal::StorageResult::kOk, FcNode<Port>::kOpcodeErrorStorage);
  const auto saved = response_of<dronecan::ParamExecuteOpcodeResponse>(port_, 7, 12);
  ASSERT_TRUE(saved.has_value());
  EXPECT_TRUE(saved->ok);
  EXPECT_EQ(storage.saves(), 1U);
  EXPECT_FALSE(node_.pending_opcode().has_value());
  // While armed: refused at once.
  port_.clear_sent();
  table_.set_disarmed(false);
  inject_request(port_, save, 8);
  node_.service(now_us_ += 1000);
  const auto armed = response_of<dronecan::ParamExecuteOpcodeResponse>(port_, 8);
  ASSERT_TRUE(armed.has_value());
  EXPECT_FALSE(armed->ok);
  EXPECT_EQ(armed->argument, FcNode<Port>::kOpcodeErrorNotDisarmed);
  // RestartNode: refused while armed or without the magic number, else answered ok and flagged.
  port_.clear_sent();
  inject_request(port_, dronecan::RestartNodeRequest::restart(), 9);
  node_.service(now_us_ += 1000);
  EXPECT_FALSE(response_of<dronecan::RestartNodeResponse>(port_, 9)->ok);
  table_.set_disarmed(true);
  port_.clear_sent();
  inject_request(port_, dronecan::RestartNodeRequest{}, 10);
  node_.service(now_us_ += 1000);
  EXPECT_FALSE(response_of<dronecan::RestartNodeResponse>(port_, 10)->ok);
  EXPECT_FALSE(node_.restart_requested());
  port_.clear_sent();
  inject_request(port_, dronecan::RestartNodeRequest::restart(), 11);
  node_.service(now_us_ += 1000);
  EXPECT_TRUE(response_of<dronecan::RestartNodeResponse>(port_, 11)->ok);
  EXPECT_TRUE(node_.restart_requested());
  // GetTransportStats: the node's counters and the port's.
  port_.clear_sent();
  inject_request(port_, dronecan::GetTransportStatsRequest{}, 12);
  node_.service(now_us_ += 1000);
  const auto stats = response_of<dronecan::GetTransportStatsResponse>(port_, 12);
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->transfers_rx, node_.rx_counters().delivered());
  EXPECT_GE(stats->transfers_tx, 5U);
  ASSERT_EQ(stats->can_iface_stats.size(), 1U);
  EXPECT_EQ(stats->can_iface_stats[0].frames_rx, port_.error_counters().rx_ok);
  EXPECT_GT(stats->can_iface_stats[0].frames_tx, 0U);
}

}  // namespace
}  // namespace windhover::app
