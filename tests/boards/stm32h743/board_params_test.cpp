// The stm32h743 board's parameters (boards/stm32h743/board_params.hpp) on the flash controller
// model: the boot's choice (stored set, nothing stored, a refused record), SAVE and ERASE taken
// from the node's pending opcode and answered only when the flash job ends, refused while armed,
// staged values put into force between steps. The loop and the node are small fakes with the
// members the service uses (FlightLoop's safety()/apply_staged(), FcNode's opcode interface).
#include "boards/stm32h743/board_params.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "firmware/app/settings.hpp"
#include "tests/boards/stm32h743/flash_controller_model.hpp"
#include "windhover/compiled_settings.hpp"

namespace {

namespace h7 = windhover::boards::stm32h743;
namespace app = windhover::app;
using h7::testing::FlashControllerModel;
using h7::testing::FlashModelBus;
using h7::testing::ModelFlashStorage;
using windhover::hal::StorageResult;

struct FakeSafety {
  app::FlightMode m{app::FlightMode::kDisarmed};
  [[nodiscard]] app::FlightMode mode() const { return m; }
};
struct FakeLoop {
  FakeSafety s;
  std::uint32_t rebuilds{0};
  std::uint32_t live_applies{0};
  [[nodiscard]] const FakeSafety& safety() const { return s; }
  windhover::control::ConfigIssue apply_staged(const windhover::control::VehicleParams<float>& /*a*/,
                                               const windhover::control::ControllerConfig& /*g*/,
                                               const app::LoopConfig& /*l*/, bool rebuild) {
    ++(rebuild ? rebuilds : live_applies);
    return {};
  }
};
struct FakeNode {
  static constexpr std::int64_t kOpcodeErrorNotDisarmed = 1;
  static constexpr std::int64_t kOpcodeErrorStorage = 4;
  std::optional<std::uint8_t> op;
  std::vector<std::pair<bool, std::int64_t>> answers;
  [[nodiscard]] std::optional<std::uint8_t> pending_opcode() const { return op; }
  void finish_opcode(bool ok, std::int64_t code) {
    answers.emplace_back(ok, ok ? 0 : code);
    op.reset();
  }
};

constexpr std::uint8_t kSave = windhover::dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
constexpr std::uint8_t kErase = windhover::dronecan::ParamExecuteOpcodeRequest::kOpcodeErase;

const app::SettingSet* find_set(std::span<const app::SettingSet> sets, std::string_view name) {
  for (const app::SettingSet& s : sets) {
    if (name == s.name) {
      return &s;
    }
  }
  return nullptr;
}

// The board's defaults, as app/main.cpp builds them.
app::ParamSet board_defaults() {
  windhover::control::VehicleParams<float> airframe{};
  windhover::control::ControllerConfig gains{};
  const app::SettingSet* a = find_set(app::compiled::kAirframeSets, h7::Board::kAirframe);
  const app::SettingSet* g = find_set(app::compiled::kGainsSets, h7::Board::kGains);
  EXPECT_TRUE(a != nullptr && g != nullptr);
  EXPECT_TRUE(app::apply_airframe(a->settings, airframe).ok());
  EXPECT_TRUE(app::apply_gains(g->settings, gains).ok());
  app::LoopConfig loop;
  loop.rate_hz = h7::Board::kLoopRateHz;
  loop.pilot.enabled = true;
  return h7::board_param_defaults(airframe, gains, loop);
}

// One boot of the board: a fresh table on the defaults, the flash as the model left it.
struct Boot {
  explicit Boot(FlashControllerModel& m) : storage(FlashModelBus{&m}, h7::FlashPairLayout{}), table(defaults()) {
    m.power_on();
    status = h7::load_board_params(table, storage);
  }
  static const app::ParamSet& defaults() {
    static const app::ParamSet d = board_defaults();
    return d;
  }
  ModelFlashStorage storage;
  app::ParamTable table;
  h7::BoardParamStatus status;
};

// Steps the service at 1 kHz until the node has its answer (or a bound on the steps).
std::uint32_t steps_until_answered(h7::BoardParamService<ModelFlashStorage>& service, FakeLoop& loop, FakeNode& node,
                                   std::uint64_t& t_us) {
  std::uint32_t steps = 0;
  const std::size_t before = node.answers.size();
  while (node.answers.size() == before && steps < 100'000U) {
    service.after_step(loop, node, t_us,
                       [](const windhover::estimation::EskfConfig&) { return windhover::control::ConfigIssue{}; });
    t_us += 1000U;
    ++steps;
  }
  return steps;
}

std::size_t index_of(const app::ParamTable& t, const char* name) {
  const std::optional<std::size_t> i = t.find(name);
  EXPECT_TRUE(i.has_value()) << name;
  return i.value_or(0);
}

TEST(Stm32BoardParams, DefaultsAreFlyableAndTheRecordFitsTheDriver) {
  EXPECT_TRUE(app::validate(Boot::defaults()).ok());
  static_assert(app::kParamRecordMaxBytes <= h7::kFlashMaxRecordBytes);
}

TEST(Stm32BoardParams, BlankFlashBootsOnTheDefaultsAndSaysSo) {
  FlashControllerModel m;
  static Boot boot(m);
  EXPECT_EQ(boot.status.boot, h7::ParamBoot::kEmpty);
  EXPECT_STREQ(h7::to_string(boot.status.boot), "nothing stored: flying the defaults");
}

TEST(Stm32BoardParams, SaveThroughTheOpcodeIsAnsweredWhenTheJobEndsAndLoadsOnTheNextBoot) {
  FlashControllerModel::Config c;
  c.erase_polls = 500;  // the erase keeps the bank busy 500 loop periods
  FlashControllerModel m(c);
  const double tilt = [&] {
    static Boot boot(m);
    const std::size_t i = index_of(boot.table, "loop.limits.max_tilt_rad");
    const double v = boot.table.value(i) * 0.5;
    EXPECT_TRUE(boot.table.set(i, {app::ParamKind::kReal, v}).ok());
    FakeLoop loop;
    FakeNode node;
    h7::BoardParamService<ModelFlashStorage> service(boot.table, boot.storage, boot.status);
    node.op = kSave;
    std::uint64_t t_us = 0;
    const std::uint32_t steps = steps_until_answered(service, loop, node, t_us);
    EXPECT_EQ(node.answers.size(), 1U);
    EXPECT_TRUE(node.answers[0].first) << "SAVE answered ok";
    EXPECT_GE(steps, 500U) << "not answered before the erase ended: the job ran across the steps";
    EXPECT_LE(steps, 500U + 26U * c.program_polls + 8U);
    EXPECT_EQ(loop.live_applies, 1U) << "the live limit was put into force between steps";
    EXPECT_EQ(boot.status.saves, 1U);
    return v;
  }();
  static Boot next(m);
  EXPECT_EQ(next.status.boot, h7::ParamBoot::kLoaded);
  EXPECT_EQ(next.status.differ_from_defaults, 1U);
  EXPECT_FLOAT_EQ(static_cast<float>(next.table.value(index_of(next.table, "loop.limits.max_tilt_rad"))),
                  static_cast<float>(tilt));
  EXPECT_EQ(m.violations().total(), 0U);
}

TEST(Stm32BoardParams, SaveAndEraseRefusedWhileArmedTouchNothing) {
  FlashControllerModel m;
  static Boot boot(m);
  FakeLoop loop;
  loop.s.m = app::FlightMode::kArmed;
  FakeNode node;
  h7::BoardParamService<ModelFlashStorage> service(boot.table, boot.storage, boot.status);
  std::uint64_t t_us = 0;
  for (const std::uint8_t op : {kSave, kErase}) {
    node.op = op;
    EXPECT_EQ(steps_until_answered(service, loop, node, t_us), 1U);
    EXPECT_FALSE(node.answers.back().first);
    EXPECT_EQ(node.answers.back().second, FakeNode::kOpcodeErrorNotDisarmed);
  }
  loop.s.m = app::FlightMode::kFailsafe;  // a failsafe is not disarmed
  node.op = kSave;
  (void)steps_until_answered(service, loop, node, t_us);
  EXPECT_EQ(node.answers.back().second, FakeNode::kOpcodeErrorNotDisarmed);
  EXPECT_EQ(boot.status.refused_armed, 3U);
  EXPECT_EQ(m.operations_completed(), 0U);
}

TEST(Stm32BoardParams, EraseThroughTheOpcodeBootsTheDefaultsNext) {
  FlashControllerModel m;
  {
    static Boot boot(m);
    const std::size_t i = index_of(boot.table, "loop.limits.max_tilt_rad");
    ASSERT_TRUE(boot.table.set(i, {app::ParamKind::kReal, boot.table.value(i) * 0.5}).ok());
    ASSERT_EQ(app::save_params(boot.table, boot.storage), StorageResult::kOk);
  }
  {
    static Boot boot(m);
    ASSERT_EQ(boot.status.boot, h7::ParamBoot::kLoaded);
    FakeLoop loop;
    FakeNode node;
    h7::BoardParamService<ModelFlashStorage> service(boot.table, boot.storage, boot.status);
    node.op = kErase;
    std::uint64_t t_us = 0;
    (void)steps_until_answered(service, loop, node, t_us);
    ASSERT_EQ(node.answers.size(), 1U);
    EXPECT_TRUE(node.answers[0].first);
    EXPECT_EQ(boot.status.erases, 1U);
    const std::size_t i = index_of(boot.table, "loop.limits.max_tilt_rad");
    EXPECT_NE(boot.table.value(i), boot.table.info(i).default_value) << "ERASE leaves the running values";
  }
  static Boot next(m);
  EXPECT_EQ(next.status.boot, h7::ParamBoot::kEmpty);
}

TEST(Stm32BoardParams, StoredRecordTheChecksRefuseBootsTheDefaultsAndSaysWhy) {
  FlashControllerModel m;
  {
    ModelFlashStorage s(FlashModelBus{&m}, h7::FlashPairLayout{});
    const std::vector<std::uint8_t> not_a_record(100, 0x5AU);  // whole in flash, not a parameter record
    ASSERT_EQ(s.save(not_a_record), StorageResult::kOk);
  }
  static Boot boot(m);
  EXPECT_EQ(boot.status.boot, h7::ParamBoot::kRecordRefused);
  EXPECT_EQ(boot.status.record_status, app::ParamRecordStatus::kNotAParamRecord);
  const std::size_t i = index_of(boot.table, "loop.limits.max_tilt_rad");
  EXPECT_EQ(boot.table.value(i), boot.table.info(i).default_value);
}

}  // namespace
