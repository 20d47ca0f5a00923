// windhover-record-estimator-stimulus: flies a synthetic flight (tests/estimation/synthetic.hpp:
// analytic figure-eight, exact sensor models plus seeded noise at the ICM-42688-P, baro, mag and
// u-blox M9 densities) through the host build of estimation::Eskf and records, per 1 ms step, the
// samples the filter was given, the truth and the host's estimate after the step
// (estimator_stimulus.hpp). The Cortex-M7 image replays it in qemu (tests/boards/qemu/
// estimator_main.cpp) and the host replays it in estimator_replay_test.cpp.
//
//   windhover-record-estimator-stimulus --out estimator_stimulus.bin [--duration 20] [--seed 7]
//
// The flight: 2 s at rest (alignment, 1 s), a 2 s smooth start, then the figure-eight
// (x = 6 sin(0.35 t), y = 3 sin(0.7 t), z 2 m +- 0.5 m, yaw swinging +-0.6 rad, up to 2.9 m/s);
// IMU at 1 kHz with a gyro and accelerometer bias, barometer and magnetometer at 50 Hz, GNSS
// position and velocity at 10 Hz arriving 110 ms after the fix (fused from the state history).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "tests/boards/equivalence/estimator_stimulus.hpp"
#include "tests/estimation/synthetic.hpp"

namespace {

namespace eq = windhover::boards::equivalence;
namespace est = windhover::estimation;
namespace hal = windhover::hal;

// The host's filter, noting every sample it is given in the current step's record.
class RecordingFilter {
 public:
  explicit RecordingFilter(est::Eskf& eskf) : eskf_(eskf) {}
  void add_imu(const hal::ImuSample& s) {
    record = eq::EstimatorRecord{};
    record.imu = s;
    eskf_.add_imu(s);
  }
  void add_baro(const hal::BaroSample& s) {
    record.has_baro = true;
    record.baro = s;
    eskf_.add_baro(s);
  }
  void add_mag(const hal::MagSample& s) {
    record.has_mag = true;
    record.mag = s;
    eskf_.add_mag(s);
  }
  void add_gnss(const hal::GnssSample& s) {
    record.has_gnss = true;
    record.gnss = s;
    eskf_.add_gnss(s);
  }
  void add_ext_position(const hal::ExtPositionSample& /*s*/) {
    std::fprintf(stderr, "record-estimator-stimulus: external position is not part of the stimulus\n");
    std::exit(1);
  }
  [[nodiscard]] bool aligned() const { return eskf_.aligned(); }

  eq::EstimatorRecord record{};

 private:
  est::Eskf& eskf_;
};

int usage() {
  std::fprintf(stderr, "usage: windhover-record-estimator-stimulus --out FILE [--duration SECONDS] [--seed N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  double duration_s = 20.0;
  unsigned long seed = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      return usage();
    }
    if (arg == "--out") {
      out = argv[++i];
    } else if (arg == "--duration") {
      duration_s = std::strtod(argv[++i], nullptr);
    } else if (arg == "--seed") {
      seed = std::strtoul(argv[++i], nullptr, 10);
    } else {
      return usage();
    }
  }
  if (out.empty() || !(duration_s > 0.0 && duration_s <= 600.0)) {
    return usage();
  }

  namespace t = windhover::estimation::test;
  t::Scenario sc;
  sc.trajectory.path = t::Path::kFigureEight;
  sc.trajectory.start_s = 2.0;
  sc.setup.imu_rate_hz = 1000.0;
  sc.setup.baro_rate_hz = 50.0;
  sc.setup.mag_rate_hz = 50.0;
  sc.setup.gnss_rate_hz = 10.0;
  sc.setup.gnss_latency_s = 0.110;
  sc.setup.gyro_bias_rad_s = t::Vec3d(0.003, -0.002, 0.001);
  sc.setup.accel_bias_m_s2 = t::Vec3d(0.05, -0.03, 0.02);
  sc.seed = seed;

  static est::Eskf eskf;
  est::EskfConfig config = t::matching_config(sc.setup, sc.noise);
  if (!eskf.configure(config).ok()) {
    std::fprintf(stderr, "record-estimator-stimulus: configuration rejected\n");
    return 1;
  }
  RecordingFilter filter(eskf);
  t::Flight flight(sc.trajectory, sc.setup, sc.noise, sc.seed);

  const auto steps = static_cast<std::uint32_t>(std::llround(duration_s * sc.setup.imu_rate_hz));
  std::vector<std::uint32_t> words;
  words.reserve(static_cast<std::size_t>(steps) * eq::kEstimatorRecordWords + 64U);
  eq::EstimatorStimulusHeader header;
  header.record_count = steps;
  header.config_field_count = eq::eskf_config_field_count();
  header.imu_rate_hz = 1000U;
  header.seed = static_cast<std::uint32_t>(seed);
  eq::for_each_config_value(config, [&](float& v) { words.push_back(std::bit_cast<std::uint32_t>(v)); });

  t::ErrorStats errors;
  std::uint32_t gnss = 0, baro = 0, mag = 0;
  for (std::uint32_t i = 0; i < steps; ++i) {
    flight.step(filter);
    eq::EstimatorRecord& r = filter.record;
    const t::Truth truth = flight.truth();
    for (int k = 0; k < 3; ++k) {
      r.truth.position_m[static_cast<std::size_t>(k)] = static_cast<float>(truth.position_m(k));
    }
    r.truth.attitude_wxyz = {static_cast<float>(truth.attitude.w()), static_cast<float>(truth.attitude.x()),
                             static_cast<float>(truth.attitude.y()), static_cast<float>(truth.attitude.z())};
    r.host = eq::estimate_values(eskf);
    gnss += r.has_gnss ? 1U : 0U;
    baro += r.has_baro ? 1U : 0U;
    mag += r.has_mag ? 1U : 0U;
    if (flight.time_s() >= 6.0 && eskf.aligned()) {
      errors.add(truth, eskf.state());
    }
    const std::size_t at = words.size();
    words.resize(at + eq::kEstimatorRecordWords);
    eq::WordCursor cursor(std::span<std::uint32_t>(words.data() + at, eq::kEstimatorRecordWords));
    eq::code_record<true>(r, cursor);
    if (!cursor.ok() || cursor.used() != eq::kEstimatorRecordWords) {
      std::fprintf(stderr, "record-estimator-stimulus: record layout mismatch (%zu words)\n", cursor.used());
      return 1;
    }
  }

  std::FILE* f = std::fopen(out.c_str(), "wb");
  if (f == nullptr) {
    std::fprintf(stderr, "record-estimator-stimulus: cannot write %s\n", out.c_str());
    return 1;
  }
  const bool ok = std::fwrite(&header, sizeof header, 1, f) == 1 &&
                  std::fwrite(words.data(), sizeof(std::uint32_t), words.size(), f) == words.size();
  if (std::fclose(f) != 0 || !ok) {
    std::fprintf(stderr, "record-estimator-stimulus: write failed\n");
    return 1;
  }
  const est::Health h = eskf.health(flight.time_us());
  std::printf(
      "record-estimator-stimulus: %u steps (%u GNSS, %u baro, %u mag) to %s; host errors from 6 s: "
      "position %.3f m, velocity %.3f m/s RMS, roll/pitch/yaw %.3f/%.3f/%.3f deg RMS; accepted gnss_pos %u, "
      "rejected %u\n",
      steps, gnss, baro, mag, out.c_str(), errors.position_m(), errors.velocity_m_s(), errors.roll_deg(),
      errors.pitch_deg(), errors.yaw_deg(), h.accepted[static_cast<std::size_t>(est::Sensor::kGnssPosition)],
      h.rejected[static_cast<std::size_t>(est::Sensor::kGnssPosition)]);
  return 0;
}
