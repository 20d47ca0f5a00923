// windhover-replay (tools/replay, docs/ulog.md "Replay"): a flight loop on a memory board flies the
// full-fidelity plant with windhover-fc's ULog topics written through its own writer
// (boards/linux/fc_ulog.hpp) and its inputs recorded as windhover-fc records them
// (boards/linux/fc_step_inputs.hpp); the replay of that file must be bit-identical, and a file
// with one input or one parameter changed must be reported at the step the change first acts on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "boards/linux/fc_step_columns.hpp"
#include "boards/linux/fc_step_inputs.hpp"
#include "boards/linux/fc_ulog.hpp"
#include "firmware/app/estimated_state.hpp"
#include "firmware/app/flight_loop.hpp"
#include "firmware/app/params.hpp"
#include "firmware/log/ulog.hpp"
#include "hal/memory/memory_hal.hpp"
#include "sil/config/airframe.hpp"
#include "sil/missions/mission_player.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/raw_sensors.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/sim/gain_file.hpp"
#include "tools/replay/replay.hpp"
#include "tools/replay/ulog_reader.hpp"

namespace windhover::replay {
namespace {

// windhover-fc's board (boards/linux/fc_board.hpp) with memory parts: the same recording wrappers.
template <typename State>
struct RecordedBoard {
  fc::RecordingClock<hal::memory::ManualClock> clock;
  fc::RecordingState<State> state;
  hal::memory::MemoryEsc esc;
  fc::RecordingArming<hal::memory::MemoryArming> arming;
  hal::memory::MemoryTelemetry<app::TelemetryRecord> telemetry;
  fc::RecordingPilot<hal::memory::MemoryPilotInput> pilot;
  fc::InputRecorder recorder;
  void service(std::uint64_t now_us) {
    recorder.begin_step(*this);
    if constexpr (requires { state.inner.service(now_us); }) state.inner.service(now_us);
  }
};
using RecordedMemoryBoard = RecordedBoard<hal::memory::MemoryStateInput>;
using Loop = app::FlightLoop<RecordedMemoryBoard, missions::MissionPlayer>;

// The estimate source as windhover-fc's EstimatorState: the on-board estimator on the simulated
// raw sensors' queues through RecordedSensors, with the plant's rotor speeds as ESC telemetry.
using Rsm = sil::RawSensorModel;
using TestSensors = fc::RecordedSensors<decltype(Rsm::imu), decltype(Rsm::baro), decltype(Rsm::mag),
                                        decltype(Rsm::gnss), decltype(Rsm::ext)>;
using TestEstimator =
    app::EstimatedState<decltype(TestSensors::imu), decltype(TestSensors::baro), decltype(TestSensors::mag),
                        decltype(TestSensors::gnss), decltype(TestSensors::ext)>;
struct TestEstimatorState {
  TestEstimator* estimator;
  TestSensors* sensors;
  const sil::Plant* plant;
  void service(std::uint64_t now_us) {
    sensors->begin_step();
    estimator->service(now_us);
  }
  [[nodiscard]] bool latest(hal::StateSample& out) const {
    if (!estimator->latest(out)) return false;
    for (std::size_t i = 0; i < 4; ++i)
      out.rotor_speed_rad_s[i] = static_cast<float>(plant->state().rotor_speed_rad_s[i]);
    out.rotor_speed_valid = true;
    return true;
  }
};
using EstimateBoard = RecordedBoard<TestEstimatorState>;

constexpr int kSteps = 1600;      // 4 s at 400 Hz
constexpr int kArmStep = 40;      // 0.1 s on the ground, disarmed, first
constexpr int kRepeatStep = 800;  // no new state for two steps (a repeat, then a dt guard trip)

std::string temp_path(const std::string& name) {
  // Each test runs in a process of its own (gtest_discover_tests), several at once: one name each.
  return (std::filesystem::path(::testing::TempDir()) / ("windhover_replay_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Flies the step mission from arming on the iris with its tuned gains at 400 Hz, with a clock
// that jitters by up to 5.4 us a step (real time's step times are not whole microseconds).
// Writes the ULog file to `path`; returns the number of flown steps it logged.
int fly_and_log(const std::string& path) {
  const sil::Airframe airframe = sil::load_airframe_by_name("iris");
  app::ParamSet defaults;
  defaults.airframe = airframe.params.cast<float>();
  defaults.controller = sil::load_gains(sil::find_gains("iris")).config;
  defaults.loop.rate_hz = 400.0F;
  defaults.estimator.gravity_m_s2 = defaults.airframe.gravity_m_s2;
  const auto params = std::make_unique<app::ParamTable>(defaults);
  app::LoopConfig config = params->active().loop;
  config.mission_frame = app::MissionFrame::kFromArming;
  auto board = std::make_unique<RecordedMemoryBoard>();
  auto loop = std::make_unique<Loop>(*board, missions::MissionPlayer(missions::Mission::kStep));
  EXPECT_TRUE(loop->configure(params->active().airframe, params->active().controller, config).ok());
  std::string error;
  std::unique_ptr<fc::FcUlog> ulog = fc::FcUlog::open(path, {{"sys_name", "Windhover"}}, *params, *loop, error);
  EXPECT_TRUE(ulog != nullptr) << error;
  if (!ulog) return 0;

  sil::Plant plant(airframe.params, sil::Fidelity::kFull, 1, nullptr);
  plant.reset(sil::hover_state(airframe.params, {0.3, -0.2, 1.0}));  // the mission starts where it arms
  sil::SensorModel sensors(sil::SensorNoise{}, 0, 1, sil::Fidelity::kFull);
  const double dt_s = 1.0 / 400.0;
  int flown = 0;
  for (int k = 0; k < kSteps; ++k) {
    const control::VehicleState v = sensors.measure(plant.state());
    if (k != kRepeatStep && k != kRepeatStep + 1) {
      board->state.inner.publish(app::to_state_sample(v, board->clock.inner.now_ns() / 1000U));
    }
    if (k == kArmStep) board->arming.inner.request(hal::ArmRequest::kArm);
    loop->step(board->clock.inner.now_ns());
    ulog->input(board->recorder.inputs(*board));
    if (fc::flew(*loop)) {
      ulog->step(*loop, board->state.last.sequence, board->clock.inner.now_ns() / 1000U, board->state.last);
      ++flown;
    }
    if (k >= kArmStep) {  // held where it is until armed (a vehicle on a stand)
      sil::ActuatorInput in;
      for (std::size_t i = 0; i < 4; ++i) {
        in.throttle[i] = static_cast<double>(control::EscMap::throttle_from_raw(board->esc.last().raw[i]));
      }
      plant.step(in, dt_s);
    }
    board->clock.inner.advance_ns(config.period_ns() + static_cast<std::uint64_t>(k % 5) * 1'357U);
  }
  EXPECT_TRUE(ulog->close(error)) << error;
  EXPECT_EQ(ulog->sink_counters().dropped_messages, 0U);
  EXPECT_EQ(loop->safety().mode(), app::FlightMode::kArmed);
  EXPECT_GE(loop->dt_guard_trips(), 1U);  // the two steps without a new state
  // It flew the mission's first step (1 m in x at 2 s, sil/missions), from where it armed.
  EXPECT_GT(plant.state().position_m.x(), 0.3 + 0.6);
  EXPECT_NEAR(plant.state().position_m.z(), 1.0, 0.2);
  return flown;
}

// On the estimate: 3 s standing (the estimator aligns on motion capture, the loop disarmed), then
// armed for 2 s of the hold mission at 400 Hz. Returns the number of flown steps it logged.
int fly_estimate_and_log(const std::string& path) {
  const sil::Airframe airframe = sil::load_airframe_by_name("iris");
  app::ParamSet defaults;
  defaults.airframe = airframe.params.cast<float>();
  defaults.controller = sil::load_gains(sil::find_gains("iris")).config;
  defaults.loop.rate_hz = 400.0F;
  defaults.estimator.gravity_m_s2 = defaults.airframe.gravity_m_s2;
  const auto params = std::make_unique<app::ParamTable>(defaults);
  sil::RawSensorParams raw;
  raw.profile = sil::SensorProfile::kIndoor;
  auto rsm = std::make_unique<Rsm>(raw, airframe.params.gravity_m_s2, 7);
  TestSensors sensors{{&rsm->imu}, {&rsm->baro}, {&rsm->mag}, {&rsm->gnss}, {&rsm->ext}};
  auto filter = std::make_unique<estimation::Eskf>();
  EXPECT_TRUE(filter->configure(params->active().estimator).ok());
  auto estimator =
      std::make_unique<TestEstimator>(*filter, sensors.imu, sensors.baro, sensors.mag, sensors.gnss, sensors.ext);
  sil::Plant plant(airframe.params, sil::Fidelity::kFull, 1, nullptr);
  plant.reset(sil::hover_state(airframe.params, {0.0, 0.0, 1.5}));

  auto board = std::make_unique<EstimateBoard>();
  board->state.inner = TestEstimatorState{estimator.get(), &sensors, &plant};
  app::LoopConfig config = params->active().loop;
  auto loop =
      std::make_unique<app::FlightLoop<EstimateBoard, missions::MissionPlayer>>(*board, missions::MissionPlayer());
  EXPECT_TRUE(loop->configure(params->active().airframe, params->active().controller, config).ok());
  std::string error;
  std::unique_ptr<fc::FcUlog> ulog =
      fc::FcUlog::open(path, {{"sys_name", "Windhover"}, {"state_source", "estimate"}}, *params, *loop, error);
  EXPECT_TRUE(ulog != nullptr) << error;
  if (!ulog) return 0;
  const std::uint64_t period_us = config.period_ns() / 1000U;
  constexpr int kEstimateSteps = 2000;
  constexpr int kEstimateArmStep = 1200;
  int flown = 0;
  for (int k = 0; k < kEstimateSteps; ++k) {
    const std::uint64_t now_us = board->clock.inner.now_ns() / 1000U;
    if (k == kEstimateArmStep) board->arming.inner.request(hal::ArmRequest::kArm);
    loop->step(board->clock.inner.now_ns());
    ulog->sensors(sensors, board->recorder.start_ns);
    ulog->input(board->recorder.inputs(*board));
    if (fc::flew(*loop)) {
      ulog->step(*loop, board->state.last.sequence, now_us, board->state.last);
      ++flown;
    }
    const sil::PlantState before = plant.state();
    if (k >= kEstimateArmStep) {
      sil::ActuatorInput in;
      for (std::size_t i = 0; i < 4; ++i) {
        in.throttle[i] = static_cast<double>(control::EscMap::throttle_from_raw(board->esc.last().raw[i]));
      }
      plant.step(in, static_cast<double>(period_us) * 1e-6);
    }
    rsm->sample(sil::TruthInterval{before, plant.state(), now_us, now_us + period_us});
    board->clock.inner.advance_ns(config.period_ns());
  }
  EXPECT_TRUE(ulog->close(error)) << error;
  EXPECT_EQ(ulog->sink_counters().dropped_messages, 0U);
  EXPECT_EQ(sensors.unrecorded(), 0U);
  EXPECT_EQ(loop->safety().mode(), app::FlightMode::kArmed);
  EXPECT_NEAR(plant.state().position_m.z(), 1.5, 0.3);  // it held the hold mission's height on its estimate
  return flown;
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = temp_path("flight.ulg");
    flown_ = fly_and_log(path_);
  }
  static void TearDownTestSuite() { std::filesystem::remove(path_); }
  void TearDown() override {
    for (const std::string& f : made_) std::filesystem::remove(f);
  }
  static UlogFile read(const std::string& path) {
    std::string error;
    std::optional<UlogFile> f = read_ulog(path, error);
    EXPECT_TRUE(f.has_value()) << error;
    return f ? *f : UlogFile{};
  }
  // The file with the float field `field` of the `index`-th message of `topic` changed by `delta`.
  std::string altered(const std::string& name, const std::string& topic, std::size_t index, const std::string& field,
                      float delta) {
    const UlogFile log = read(path_);
    const UlogField* f = log.format(topic)->find(field);
    EXPECT_NE(f, nullptr) << field;
    std::vector<std::uint8_t> bytes = read_bytes(path_);
    const std::size_t at = log.topic(topic)->at(index).file_offset + f->offset;
    float v = 0.0F;
    std::memcpy(&v, bytes.data() + at, 4);
    v += delta;
    std::memcpy(bytes.data() + at, &v, 4);
    const std::string out = temp_path(name);
    write_bytes(out, bytes);
    made_.push_back(out);
    return out;
  }
  std::vector<std::string> made_;  // this test's files, removed after it
  static std::string path_;
  static int flown_;
};
std::string ReplayTest::path_;
int ReplayTest::flown_ = 0;

TEST_F(ReplayTest, TheReplayOfAFlightIsBitIdentical) {
  const UlogFile log = read(path_);
  ASSERT_EQ(log.topic("windhover_fc_input")->size(), static_cast<std::size_t>(kSteps));  // every step, flown or not
  ASSERT_EQ(log.topic("windhover_fc_step")->size(), static_cast<std::size_t>(flown_));
  ASSERT_GT(flown_, kSteps - kArmStep - 10);
  const std::string csv_path = temp_path("replayed.csv");
  std::FILE* csv = std::fopen(csv_path.c_str(), "w");
  ASSERT_NE(csv, nullptr);
  const ReplayReport r = replay_log(log, csv);
  std::fclose(csv);
  made_.push_back(csv_path);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.steps, static_cast<std::size_t>(kSteps));
  EXPECT_EQ(r.compared, static_cast<std::size_t>(flown_));
  EXPECT_TRUE(r.identical()) << describe(r);
  EXPECT_NE(describe(r).find("bit-identical"), std::string::npos) << describe(r);
  // --out: a header and one row per flown step.
  std::ifstream in(csv_path);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, flown_ + 1);
}

TEST_F(ReplayTest, AChangedInputIsReportedAtItsStep) {
  constexpr std::size_t kChanged = 1000;  // armed, flying the step
  const std::string path = altered("input.ulg", "windhover_fc_input", kChanged, "z_m", 0.01F);
  const ReplayReport r = replay_log(read(path), nullptr);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_FALSE(r.identical());
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->step, kChanged) << describe(r);
  EXPECT_NE(r.first->logged, r.first->replayed);
  EXPECT_EQ(r.steps, static_cast<std::size_t>(kSteps));
}

TEST_F(ReplayTest, AChangedParameterIsReportedAtTheFirstFlownStep) {
  const UlogFile log = read(path_);
  std::size_t index = 0;
  for (; index < log.parameters.size() && log.parameters[index].first != "airframe.mass_kg"; ++index) {
  }
  ASSERT_LT(index, log.parameters.size());
  std::vector<std::uint8_t> bytes = read_bytes(path_);
  const std::size_t at = log.parameters[index].second.file_offset;
  float mass = 0.0F;
  std::memcpy(&mass, bytes.data() + at, 4);
  mass *= 1.01F;
  std::memcpy(bytes.data() + at, &mass, 4);
  const std::string path = temp_path("param.ulg");
  write_bytes(path, bytes);
  made_.push_back(path);
  const ReplayReport r = replay_log(read(path), nullptr);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.first.has_value());
  EXPECT_EQ(r.first->step, static_cast<std::size_t>(kArmStep)) << describe(r);  // it armed and flew there
  EXPECT_EQ(r.first->flown_step, 0U);
}

TEST_F(ReplayTest, ATruncatedFileIsRefusedAndSaysSo) {
  std::vector<std::uint8_t> bytes = read_bytes(path_);
  bytes.resize(bytes.size() - 7);  // the last message cut off, as a killed writer leaves it
  const std::string path = temp_path("truncated.ulg");
  write_bytes(path, bytes);
  made_.push_back(path);
  std::string error;
  EXPECT_FALSE(read_ulog(path, error).has_value());
  EXPECT_NE(error.find("is truncated"), std::string::npos) << error;
}

TEST(EstimateReplay, TheEstimatorAndTheLoopReplayBitIdenticallyFromTheSensorSamples) {
  const std::string path = temp_path("estimate.ulg");
  const int flown = fly_estimate_and_log(path);
  ASSERT_GT(flown, 700);
  std::string error;
  const std::optional<UlogFile> log = read_ulog(path, error);
  ASSERT_TRUE(log.has_value()) << error;
  ASSERT_GT(log->topic("windhover_fc_imu")->size(), 1900U);  // one IMU sample a step
  ASSERT_GT(log->topic("windhover_fc_ext")->size(), 100U);
  const ReplayReport r = replay_log(*log, nullptr);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.compared, static_cast<std::size_t>(flown));
  EXPECT_TRUE(r.identical()) << describe(r);

  // One IMU sample changed: the replayed estimate differs from the logged one at that step.
  const std::size_t changed = 1500;
  const UlogField* accel = log->format("windhover_fc_imu")->find("accel_z_m_s2");
  const UlogField* step = log->format("windhover_fc_imu")->find("step");
  ASSERT_NE(accel, nullptr);
  std::vector<std::uint8_t> bytes = read_bytes(path);
  const UlogData& sample = log->topic("windhover_fc_imu")->at(changed);
  float v = 0.0F;
  std::memcpy(&v, bytes.data() + sample.file_offset + accel->offset, 4);
  v += 0.5F;
  std::memcpy(bytes.data() + sample.file_offset + accel->offset, &v, 4);
  const std::string altered = temp_path("estimate_imu.ulg");
  write_bytes(altered, bytes);
  const std::optional<UlogFile> alt = read_ulog(altered, error);
  ASSERT_TRUE(alt.has_value()) << error;
  const ReplayReport d = replay_log(*alt, nullptr);
  ASSERT_TRUE(d.first.has_value()) << describe(d);
  EXPECT_EQ(d.first->step, field_value<std::uint32_t>(sample.payload, *step)) << describe(d);
  EXPECT_EQ(d.first->field.rfind("estimate ", 0), 0U) << describe(d);
  std::filesystem::remove(path);
  std::filesystem::remove(altered);
}

TEST(ReplayErrors, AFileThatIsNotAULogIsRefused) {
  const std::string path = temp_path("not.ulg");
  write_bytes(path, {'t', 'i', 'm', 'e', ',', 'x', '\n', '0', ',', '1', '\n'});
  std::string error;
  EXPECT_FALSE(read_ulog(path, error).has_value());
  EXPECT_NE(error.find("is not a ULog file"), std::string::npos) << error;
  std::filesystem::remove(path);
}

// A file as windhover-fc wrote it before the input topics: windhover_fc_step only.
struct BufferSink {
  std::vector<std::vector<std::uint8_t>> messages;
  bool write(std::span<const std::uint8_t> b) {
    messages.emplace_back(b.begin(), b.end());
    return true;
  }
  [[nodiscard]] std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> all;
    for (const auto& m : messages) all.insert(all.end(), m.begin(), m.end());
    return all;
  }
};

TEST(ReplayErrors, ALogWithoutTheInputTopicsIsFromAnOlderWindhoverFc) {
  BufferSink sink;
  ulog::Writer<BufferSink> w(sink);
  ASSERT_TRUE(w.begin(0));
  ASSERT_EQ(w.add_topic("windhover_fc_step", "uint64_t timestamp;uint32_t seq;"), 0);
  ASSERT_TRUE(w.begin_data());
  std::string error;
  const std::optional<UlogFile> log = parse_ulog(sink.bytes(), "old.ulg", error);
  ASSERT_TRUE(log.has_value()) << error;
  const ReplayReport r = replay_log(*log, nullptr);
  EXPECT_NE(r.error.find("written by an older windhover-fc"), std::string::npos) << r.error;
  EXPECT_FALSE(r.identical());
}

}  // namespace
}  // namespace windhover::replay
