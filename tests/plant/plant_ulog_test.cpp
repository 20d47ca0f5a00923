// windhover-plant's logs (sil/can/plant_ulog.hpp, docs/ulog.md "The plant's file"): the CSV keeps
// the columns windhover-sil-report and the fault tests read, and the ULog file written beside it
// reads back (tools/replay's reader) with those columns, the same values bit for bit, the other
// topics, the information and every parameter of the plant's table. windhover-plant needs a CAN
// bus; the lockstep bus test (sil.vcan.lockstep) checks a real flight's files with Foxglove's reader.
#include "sil/can/plant_ulog.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sil/sim/sim_options.hpp"
#include "tools/replay/ulog_reader.hpp"

namespace windhover::sil {
namespace {

RunConfig hover_config() {
  return make_run_config(parse_sim_options({"--scenario", "hover", "--fidelity", "full", "--rate-hz", "400"}, false));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(PlantUlog, CsvHeaderKeepsTheColumnsItsReadersUse) {
  const std::string path = testing::TempDir() + "plant_header.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  write_plant_csv_header(f);
  std::fclose(f);
  EXPECT_EQ(read_text(path),
            "seq,t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,roll_rad,pitch_rad,yaw_rad,droll_rad_s,dpitch_rad_s,dyaw_rad_s,"
            "U1_Nm,U2_Nm,U3_Nm,U4_N,F1_Nm,F2_Nm,F3_Nm,F4_N,F5_N,F6_N,omega1,omega2,omega3,omega4,"
            "throttle1,throttle2,throttle3,throttle4\n");
}

TEST(PlantUlog, FileReadsBackAsTheCsvRowsWithTheOtherTopics) {
  const RunConfig cfg = hover_config();
  PlantHarness vehicle(cfg);
  const PlantParamTable params(PlantParamSet{cfg.sensors, cfg.noise, EscEmulatorConfig{}, cfg.mismatch});
  EscEmulator escs(vehicle.truth(), EscEmulatorConfig{});
  const std::string path = testing::TempDir() + "plant_log.ulg";
  std::string error;
  std::unique_ptr<PlantUlog> log = PlantUlog::open(
      path, {{"sys_name", "Windhover"}, {"sys_toolchain", "windhover-plant"}, {"scenario", "hover"}}, params, error);
  ASSERT_NE(log, nullptr) << error;

  constexpr int kSteps = 400;
  const std::array<double, 4> throttle{0.55, 0.56, 0.55, 0.56};
  std::vector<PlantRow> rows;
  for (int k = 0; k < kSteps; ++k) {
    vehicle.step_throttle(throttle, 1.0 / 400.0);
    const std::uint64_t t_us = static_cast<std::uint64_t>(k + 1) * 2500U;
    rows.push_back(plant_row(static_cast<std::uint32_t>(k + 1), vehicle, throttle));
    log->step(t_us, rows.back(), escs);
    std::array<dronecan::EscStatus, 4> sent{};
    for (std::size_t i = 0; i < 4; ++i) sent[i] = escs.status(i, vehicle.state().rotor_speed_rad_s[i], 0.0025);
    log->esc_status(t_us, sent);
    log->timing(t_us, 1000, 2000, false);
    hal::ImuSample imu;
    imu.timestamp_us = t_us;
    imu.sequence = static_cast<std::uint32_t>(k);
    imu.gyro_rad_s = {0.1F, 0.2F, static_cast<float>(k)};
    log->sample(imu);
  }
  ASSERT_TRUE(log->close(error)) << error;
  EXPECT_EQ(log->sink_counters().dropped_messages, 0U);

  const std::optional<replay::UlogFile> file = replay::read_ulog(path, error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->info.at("sys_toolchain").text(), "windhover-plant");
  ASSERT_EQ(file->parameters.size(), params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    EXPECT_EQ(file->parameters[i].first, params.info(i).name_view());
    const double want = params.info(i).kind == app::ParamKind::kReal
                            ? static_cast<double>(static_cast<float>(params.value(i)))
                            : static_cast<double>(std::lround(params.value(i)));
    EXPECT_EQ(file->parameters[i].second.number(), want) << file->parameters[i].first;
  }

  // The step topic's fields are the CSV's columns, in order, after the timestamp.
  const replay::UlogFormat* step = file->format("windhover_plant_step");
  ASSERT_NE(step, nullptr);
  std::vector<std::string> columns{"timestamp"};
  for_each_plant_column(PlantRow{}, [&](const char* name, auto) { columns.emplace_back(name); });
  ASSERT_EQ(step->fields.size(), columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) EXPECT_EQ(step->fields[i].name, columns[i]);

  const std::vector<replay::UlogData>& data = *file->topic("windhover_plant_step");
  ASSERT_EQ(data.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::vector<std::uint8_t>& p = data[k].payload;
    EXPECT_EQ(replay::field_value<std::uint64_t>(p, *step->find("timestamp")), (k + 1) * 2500U);
    EXPECT_EQ(replay::field_value<std::uint32_t>(p, *step->find("seq")), rows[k].seq);
    EXPECT_EQ(replay::field_value<double>(p, *step->find("t_s")), rows[k].state.time_s);
    EXPECT_EQ(replay::field_value<double>(p, *step->find("z_m")), rows[k].state.position_m(2));
    EXPECT_EQ(replay::field_value<double>(p, *step->find("U4_N")), rows[k].wrench[3]);
    EXPECT_EQ(replay::field_value<double>(p, *step->find("omega3")), rows[k].state.rotor_speed_rad_s[2]);
    EXPECT_EQ(replay::field_value<double>(p, *step->find("throttle2")), throttle[1]);
  }
  // The hover throttle lifts the vehicle: the rows are a flight, not zeros.
  EXPECT_GT(rows.back().state.rotor_speed_rad_s[0], 100.0);

  const replay::UlogFormat* rate = file->format("windhover_plant_body_rate");
  ASSERT_NE(rate, nullptr);
  const std::vector<replay::UlogData>& rates = *file->topic("windhover_plant_body_rate");
  ASSERT_EQ(rates.size(), rows.size());
  EXPECT_EQ(replay::field_value<double>(rates.back().payload, *rate->find("r_rad_s")),
            rows.back().state.body_rate_rad_s(2));
  EXPECT_EQ(file->topic("windhover_plant_esc")->size(), rows.size());
  EXPECT_EQ(file->topic("windhover_plant_esc_status")->size(), 4 * rows.size());
  EXPECT_EQ(file->topic("windhover_plant_timing")->size(), rows.size());
  const replay::UlogFormat* imu = file->format("windhover_plant_imu");
  ASSERT_NE(imu, nullptr);
  const std::vector<replay::UlogData>& imus = *file->topic("windhover_plant_imu");
  ASSERT_EQ(imus.size(), rows.size());
  EXPECT_EQ(replay::field_value<float>(imus.back().payload, *imu->find("gyro_z_rad_s"), 0),
            static_cast<float>(kSteps - 1));
  EXPECT_EQ(file->dropouts, 0U);
}

}  // namespace
}  // namespace windhover::sil
