// windhover-plant's logs (docs/ulog.md, "The plant's file"): --log FILE.csv, one row per plant
// step, and FILE.ulg beside it, written through the file sink of hal/linux (a thread of its own
// behind a ring: logging never holds a step up). One column list (for_each_plant_column) writes
// both the CSV's rows and the ULog topic windhover_plant_step, so the two files cannot disagree.
//   windhover_plant_step        the CSV's columns: seq, t_s, the true position, velocity, attitude
//                               and Euler rates, the applied wrench, the true disturbance F1..F6,
//                               the rotor speeds and the ESCs' throttle; one message per CSV row
//   windhover_plant_body_rate   the true body rates p, q, r of that step
//   windhover_plant_esc         the RawCommand the ESCs hold, the controller's arming, the counters
//   windhover_plant_esc_status  every esc.Status sent, its fields as on the bus
//   windhover_plant_timing      the wall time the step waited for its command and took
//   windhover_plant_imu, _baro, _mag, _gnss, _ext
//                               with --state-source estimate: every sensor sample sent
// with the run as information and every parameter of the plant's table (plant_params.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "firmware/log/ulog.hpp"
#include "firmware/protocol/messages/esc_status.hpp"
#include "hal/linux/ulog_file_sink.hpp"
#include "hal/sensor_fields.hpp"
#include "sil/can/esc_emulator.hpp"
#include "sil/can/plant_params.hpp"
#include "sil/sim/plant_harness.hpp"

namespace windhover::sil {

// The CSV's t_s (the scenario's time, printed to the microsecond; a double field in the ULog).
struct PlantSeconds {
  double value{0.0};
};

// One row of plant_log.csv and windhover_plant_step: the state after the step and what drove it.
struct PlantRow {
  std::uint32_t seq{0};
  PlantState state{};
  std::array<double, 4> wrench{};       // applied U1, U2, U3 (N m), U4 (N)
  std::array<double, 6> disturbance{};  // the true F1..F6 (docs/equations.md)
  std::array<double, 4> throttle{};     // the ESCs' throttle this step flew on
};

[[nodiscard]] inline PlantRow plant_row(std::uint32_t seq, const PlantHarness& h,
                                        const std::array<double, 4>& throttle) {
  return PlantRow{seq, h.state(), h.applied_wrench(), h.true_disturbance(), throttle};
}

// (name, value) per column of plant_log.csv and windhover_plant_step, in their order; value a
// std::uint32_t, PlantSeconds or double.
template <typename Visitor>
void for_each_plant_column(const PlantRow& r, Visitor&& v) {
  static constexpr std::array<std::array<const char*, 3>, 4> kState{{{"x_m", "y_m", "z_m"},
                                                                     {"vx_m_s", "vy_m_s", "vz_m_s"},
                                                                     {"roll_rad", "pitch_rad", "yaw_rad"},
                                                                     {"droll_rad_s", "dpitch_rad_s", "dyaw_rad_s"}}};
  static constexpr std::array<const char*, 4> kWrench{"U1_Nm", "U2_Nm", "U3_Nm", "U4_N"};
  static constexpr std::array<const char*, 6> kF{"F1_Nm", "F2_Nm", "F3_Nm", "F4_N", "F5_N", "F6_N"};
  static constexpr std::array<const char*, 4> kOmega{"omega1", "omega2", "omega3", "omega4"};
  static constexpr std::array<const char*, 4> kThrottle{"throttle1", "throttle2", "throttle3", "throttle4"};
  const PlantState& x = r.state;
  v("seq", r.seq);
  v("t_s", PlantSeconds{x.time_s});
  const std::array<const Eigen::Vector3d*, 4> state{&x.position_m, &x.velocity_m_s, &x.attitude_rad,
                                                    &x.euler_rate_rad_s};
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t i = 0; i < 3; ++i) v(kState[j][i], (*state[j])(static_cast<Eigen::Index>(i)));
  }
  for (std::size_t i = 0; i < 4; ++i) v(kWrench[i], r.wrench[i]);
  for (std::size_t i = 0; i < 6; ++i) v(kF[i], r.disturbance[i]);
  for (std::size_t i = 0; i < 4; ++i) v(kOmega[i], x.rotor_speed_rad_s[i]);
  for (std::size_t i = 0; i < 4; ++i) v(kThrottle[i], r.throttle[i]);
}

// plant_log.csv: the header, and one row per step (flushed on a row boundary every 512 rows).
void write_plant_csv_header(std::FILE* f);
void write_plant_csv_row(std::FILE* f, const PlantRow& row);

// The ULog file beside the CSV: FILE.csv gives FILE.ulg, any other name FILE.ulg appended (as
// windhover-fc's).
[[nodiscard]] std::string plant_ulog_path(const std::string& csv);

class PlantUlog;
// windhover-plant's file beside `csv` (plant_ulog_path()). Not being able to create it ends
// nothing: the CSV is the log of record; nullptr, and stderr says why.
[[nodiscard]] std::unique_ptr<PlantUlog> open_plant_ulog(const std::string& csv,
                                                         const std::vector<std::pair<std::string, std::string>>& info,
                                                         const PlantParamTable& params);
// Drains and closes it (nullptr: nothing), and says on stderr what it lost, if anything.
void close_plant_ulog(PlantUlog* log);

class PlantUlog {
 public:
  // 1 MiB: over 2 s of the topics at 400 Hz with the estimate source's sensors (some 400 bytes a
  // step); the sink's thread empties it every 2 ms.
  static constexpr std::size_t kRingBytes = std::size_t{1} << 20;
  using Writer = ulog::Writer<hal::posix::UlogFileSink, 16, 1024>;

  // Creates path and writes the definitions: the information, every parameter of `params` (real
  // ones as float, the others as int32_t) and the topics. nullptr and `error` on failure.
  static std::unique_ptr<PlantUlog> open(const std::string& path,
                                         const std::vector<std::pair<std::string, std::string>>& info,
                                         const PlantParamTable& params, std::string& error);

  // One logged plant step at t_us: its CSV row, the body rates and the ESCs' inputs.
  void step(std::uint64_t t_us, const PlantRow& row, const EscEmulator& escs);
  // The esc.Status messages just sent.
  void esc_status(std::uint64_t t_us, std::span<const dronecan::EscStatus> sent);
  // The step's wall time: waiting for its command (lockstep) or its deadline, and the step itself.
  void timing(std::uint64_t t_us, std::uint64_t wait_ns, std::uint64_t step_ns, bool held);
  // The sensor samples sent, stamped with their own timestamp_us.
  void sample(const hal::ImuSample& s) {
    sensor(imu_topic_, s, [](auto& x, auto& v) { hal::for_each_imu_field(x, v); });
  }
  void sample(const hal::BaroSample& s) {
    sensor(baro_topic_, s, [](auto& x, auto& v) { hal::for_each_baro_field(x, v); });
  }
  void sample(const hal::MagSample& s) {
    sensor(mag_topic_, s, [](auto& x, auto& v) { hal::for_each_mag_field(x, v); });
  }
  void sample(const hal::GnssSample& s) {
    sensor(gnss_topic_, s, [](auto& x, auto& v) { hal::for_each_gnss_field(x, v); });
  }
  void sample(const hal::ExtPositionSample& s) {
    sensor(ext_topic_, s, [](auto& x, auto& v) { hal::for_each_ext_field(x, v); });
  }

  bool close(std::string& error) { return sink_->close(error); }
  [[nodiscard]] hal::posix::UlogSinkCounters sink_counters() const { return sink_->counters(); }

  // The packed message of a topic (the timestamp first, then the fields in order).
  struct Packer {
    ulog::Packer<512> packer;
    template <typename T>
    void operator()(const char*, T value) {
      packer.put(value);
    }
    void operator()(const char*, PlantSeconds t) { packer.put(t.value); }
    template <typename T>
    void put(T value) {
      packer.put(value);
    }
    [[nodiscard]] std::span<const std::uint8_t> bytes() const { return packer.bytes(); }
  };

 private:
  explicit PlantUlog(std::unique_ptr<hal::posix::UlogFileSink> sink) : sink_(std::move(sink)), writer_(*sink_) {}

  template <typename Sample, typename List>
  void sensor(int topic, const Sample& s, List list) {
    Packer p;
    p.put(s.timestamp_us);
    list(s, p);
    (void)writer_.data(topic, p.bytes());  // a message the ring has no room for: the sink counts it
  }

  std::unique_ptr<hal::posix::UlogFileSink> sink_;
  Writer writer_;
  int step_topic_{-1};
  int rate_topic_{-1};
  int esc_topic_{-1};
  int status_topic_{-1};
  int timing_topic_{-1};
  int imu_topic_{-1};
  int baro_topic_{-1};
  int mag_topic_{-1};
  int gnss_topic_{-1};
  int ext_topic_{-1};
};

}  // namespace windhover::sil
