// Cost of the estimator's steps in float (firmware/estimation/eskf.hpp): one IMU prediction, one
// GNSS fusion (velocity and position, 3-D each, against the state history), one baro fusion, one
// magnetometer heading fusion. The filter is aligned and running on a figure-eight first. And the
// 1 ms step of a 1 kHz loop on a recorded synthetic flight: IMU every step, baro and magnetometer
// every 20th, GNSS every 100th (110 ms late), state_sample() for the controller.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "firmware/estimation/atmosphere.hpp"
#include "firmware/estimation/eskf.hpp"
#include "tests/estimation/synthetic.hpp"

namespace windhover::estimation {
namespace {

constexpr std::uint64_t kImuPeriodUs = 1000;

// A filter aligned at rest and then fed a gentle manoeuvre with GNSS, baro and mag, so that its
// covariance is populated as in flight.
struct Fixture {
  Eskf eskf;
  std::uint64_t t_us{0};
  hal::ImuSample imu{};

  Fixture() {
    (void)eskf.configure(EskfConfig{});
    imu.valid = true;
    imu.dt_s = 1e-3F;
    for (int i = 0; i < 3000; ++i) {
      step_imu(i < 1500 ? 0.0F : 1.0F);
      if (i % 20 == 0) {
        add_mag();
        add_baro();
      }
      if (i % 200 == 0) {
        add_gnss();
      }
    }
  }
  void step_imu(float motion) {
    t_us += kImuPeriodUs;
    const float t = static_cast<float>(t_us) * 1e-6F;
    imu.timestamp_us = t_us;
    imu.gyro_rad_s = {motion * 0.2F * std::sin(3.0F * t), motion * 0.1F * std::cos(2.0F * t), motion * 0.05F};
    imu.accel_m_s2 = {motion * 0.3F * std::sin(t), motion * 0.2F * std::cos(t), 9.80665F};
    eskf.add_imu(imu);
  }
  void add_mag() {
    hal::MagSample m;
    m.timestamp_us = t_us;
    m.valid = true;
    m.field_gauss = {0.2F, 0.01F, -0.45F};
    eskf.add_mag(m);
  }
  void add_baro() {
    hal::BaroSample b;
    b.timestamp_us = t_us;
    b.valid = true;
    b.pressure_Pa = isa_pressure_Pa(400.0F + eskf.state().position_m.z());
    eskf.add_baro(b);
  }
  void add_gnss() {
    hal::GnssSample g;
    g.timestamp_us = t_us;
    g.fix_time_us = t_us > 150'000 ? t_us - 150'000 : t_us;
    g.valid = true;
    g.fix_type = hal::GnssFixType::k3D;
    for (std::size_t i = 0; i < 3; ++i) {
      g.position_m[i] = eskf.state().position_m(static_cast<int>(i)) + 0.3F;
      g.velocity_m_s[i] = eskf.state().velocity_m_s(static_cast<int>(i)) + 0.02F;
    }
    g.horizontal_accuracy_m = 1.3F;
    g.vertical_accuracy_m = 2.5F;
    g.speed_accuracy_m_s = 0.05F;
    eskf.add_gnss(g);
  }
};

void BM_EskfImuPredict(benchmark::State& bench) {
  Fixture f;
  for (auto _ : bench) {
    f.step_imu(1.0F);
    benchmark::DoNotOptimize(f.eskf.state());
  }
}
BENCHMARK(BM_EskfImuPredict);

// Fusion benchmarks fuse the same sample again and again into one filter: the cost does not
// depend on the values, only on whether the gate accepts (a rejection skips the update), so the
// benchmark reports the fraction accepted, which must be 1 for the figure to mean a fusion.
template <typename Make, typename Fuse>
void run_fusion(benchmark::State& bench, Make&& make, Fuse&& fuse, Sensor sensor) {
  Fixture f;
  const auto sample = make(f);
  const auto index = static_cast<std::size_t>(sensor);
  const std::uint32_t accepted0 = f.eskf.health(f.t_us).accepted[index];
  std::uint64_t calls = 0;
  for (auto _ : bench) {
    fuse(f.eskf, sample);
    benchmark::DoNotOptimize(f.eskf.state());
    ++calls;
  }
  const std::uint32_t accepted = f.eskf.health(f.t_us).accepted[index] - accepted0;
  bench.counters["accepted_fraction"] = calls > 0 ? static_cast<double>(accepted) / static_cast<double>(calls) : 0.0;
}

void BM_EskfGnssFusion(benchmark::State& bench) {
  run_fusion(
      bench,
      [](Fixture& f) {
        hal::GnssSample g;
        g.timestamp_us = f.t_us;
        g.fix_time_us = f.t_us - 150'000;
        g.valid = true;
        g.fix_type = hal::GnssFixType::k3D;
        for (std::size_t i = 0; i < 3; ++i) {
          g.position_m[i] = f.eskf.state().position_m(static_cast<int>(i));
          g.velocity_m_s[i] = f.eskf.state().velocity_m_s(static_cast<int>(i));
        }
        g.horizontal_accuracy_m = 1.3F;
        g.vertical_accuracy_m = 2.5F;
        g.speed_accuracy_m_s = 0.05F;
        return g;
      },
      [](Eskf& e, const hal::GnssSample& g) { e.add_gnss(g); }, Sensor::kGnssPosition);
}
BENCHMARK(BM_EskfGnssFusion);

void BM_EskfBaroFusion(benchmark::State& bench) {
  run_fusion(
      bench,
      [](Fixture& f) {
        hal::BaroSample b;
        b.timestamp_us = f.t_us;
        b.valid = true;
        b.pressure_Pa = isa_pressure_Pa(f.eskf.state().baro_offset_m + f.eskf.state().position_m.z());
        return b;
      },
      [](Eskf& e, const hal::BaroSample& b) { e.add_baro(b); }, Sensor::kBaro);
}
BENCHMARK(BM_EskfBaroFusion);

void BM_EskfMagFusion(benchmark::State& bench) {
  run_fusion(
      bench,
      [](Fixture& f) {
        hal::MagSample m;
        m.timestamp_us = f.t_us;
        m.valid = true;
        // The field the filter's attitude predicts (no declination), so the heading agrees.
        const Vec3f body = f.eskf.state().attitude.conjugate() * Vec3f(0.2F, 0.0F, -0.45F);
        m.field_gauss = {body.x(), body.y(), body.z()};
        return m;
      },
      [](Eskf& e, const hal::MagSample& m) { e.add_mag(m); }, Sensor::kMag);
}
BENCHMARK(BM_EskfMagFusion);

// One recorded 1 ms step: the IMU sample and whatever else arrived in it.
struct RecordedStep {
  hal::ImuSample imu{};
  bool has_baro{false};
  bool has_mag{false};
  bool has_gnss{false};
  hal::BaroSample baro{};
  hal::MagSample mag{};
  hal::GnssSample gnss{};
};

// Notes what synthetic.hpp's Flight hands the filter, and passes it on.
struct RecordingFilter {
  Eskf* eskf;
  std::vector<RecordedStep>* steps;
  void add_imu(const hal::ImuSample& s) {
    steps->push_back(RecordedStep{});
    steps->back().imu = s;
    eskf->add_imu(s);
  }
  void add_baro(const hal::BaroSample& s) {
    steps->back().has_baro = true;
    steps->back().baro = s;
    eskf->add_baro(s);
  }
  void add_mag(const hal::MagSample& s) {
    steps->back().has_mag = true;
    steps->back().mag = s;
    eskf->add_mag(s);
  }
  void add_gnss(const hal::GnssSample& s) {
    steps->back().has_gnss = true;
    steps->back().gnss = s;
    eskf->add_gnss(s);
  }
  void add_ext_position(const hal::ExtPositionSample& s) { eskf->add_ext_position(s); }
  [[nodiscard]] bool aligned() const { return eskf->aligned(); }
};

// The flight of the Cortex-M7 estimator test (tests/boards/equivalence/record_estimator_stimulus):
// figure-eight from 2 s, IMU 1 kHz, baro and mag 50 Hz, GNSS 10 Hz 110 ms late, gyro and
// accelerometer biases. The filter after 6 s (aligned, converged) and the next 20 s of samples.
struct RecordedFlight {
  Eskf start{};
  std::vector<RecordedStep> steps;

  RecordedFlight() {
    test::Scenario sc;
    sc.trajectory.path = test::Path::kFigureEight;
    sc.trajectory.start_s = 2.0;
    sc.setup.gnss_rate_hz = 10.0;
    sc.setup.gnss_latency_s = 0.110;
    sc.setup.gyro_bias_rad_s = test::Vec3d(0.003, -0.002, 0.001);
    sc.setup.accel_bias_m_s2 = test::Vec3d(0.05, -0.03, 0.02);
    sc.seed = 7;
    (void)start.configure(test::matching_config(sc.setup, sc.noise));
    test::Flight flight(sc.trajectory, sc.setup, sc.noise, sc.seed);
    std::vector<RecordedStep> warm_up;
    RecordingFilter warm{&start, &warm_up};
    flight.run_for(warm, 6.0);
    Eskf running = start;
    RecordingFilter rec{&running, &steps};
    steps.reserve(20000);
    flight.run_for(rec, 20.0);
  }
};

// The whole 1 ms step on average over the recorded 20 s (the filter restarts from the 6 s state
// at the end of the recording, outside the timing).
void BM_EskfStep1ms(benchmark::State& bench) {
  static const RecordedFlight flight;
  static Eskf eskf;
  eskf = flight.start;
  std::size_t i = 0;
  std::uint64_t gnss = 0;
  for (auto _ : bench) {
    if (i == flight.steps.size()) {
      bench.PauseTiming();
      eskf = flight.start;
      i = 0;
      bench.ResumeTiming();
    }
    const RecordedStep& s = flight.steps[i++];
    eskf.add_imu(s.imu);
    if (s.has_baro) {
      eskf.add_baro(s.baro);
    }
    if (s.has_mag) {
      eskf.add_mag(s.mag);
    }
    if (s.has_gnss) {
      eskf.add_gnss(s.gnss);
      ++gnss;
    }
    benchmark::DoNotOptimize(eskf.state_sample(s.imu.timestamp_us));
  }
  bench.counters["gnss_per_step"] = static_cast<double>(gnss) / static_cast<double>(bench.iterations());
}
BENCHMARK(BM_EskfStep1ms);

}  // namespace
}  // namespace windhover::estimation
