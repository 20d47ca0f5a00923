// Consistency (docs/estimator.md, section 9): Monte Carlo over seeds on the figure-eight, with the
// IMU biases of each run drawn from the filter's own initial bias covariance. The 16-dof normalized
// estimation error squared NEES = e^T P^-1 e (e the true error state) of a consistent filter is
// chi-square with 16 dof; its two-sided 95 % interval is [6.908, 28.845]. Goal: at least 90 % of
// the (run, time) samples inside it. Also per block (position, velocity, attitude: 3 dof,
// [0.216, 9.348]).
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

struct Fraction {
  std::uint64_t inside{0};
  std::uint64_t total{0};
  double sum{0.0};
  void add(double nees, double lo, double hi) {
    inside += (nees >= lo && nees <= hi) ? 1U : 0U;
    ++total;
    sum += nees;
  }
  [[nodiscard]] double fraction() const {
    return total > 0 ? static_cast<double>(inside) / static_cast<double>(total) : 0.0;
  }
  [[nodiscard]] double mean() const { return total > 0 ? sum / static_cast<double>(total) : 0.0; }
};

double block_nees(const Eigen::Matrix<double, kErrorStateCount, 1>& e, const Eigen::Matrix<double, 16, 16>& P, int at) {
  const Vec3d eb = e.segment<3>(at);
  const Mat3d Pb = P.block<3, 3>(at, at);
  return eb.dot(Pb.ldlt().solve(eb));
}

struct NeesResult {
  Fraction all, pos, vel, att, gyro_bias, accel_bias, baro;
};

// 30 runs of 20 s, NEES every 0.1 s from 5 s on; computed once.
const NeesResult& monte_carlo() {
  static const NeesResult result = [] {
    constexpr int kRuns = 30;
    NeesResult r;
    Fraction& all = r.all;
    Fraction& pos = r.pos;
    Fraction& vel = r.vel;
    Fraction& att = r.att;
    std::mt19937_64 bias_rng(2026);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int run = 0; run < kRuns; ++run) {
      Scenario sc;
      sc.trajectory.path = Path::kFigureEight;
      sc.trajectory.start_s = 2.0;
      sc.setup.gnss_latency_s = 0.1;
      sc.seed = 1000U + static_cast<std::uint64_t>(run);
      const EskfConfig config = matching_config(sc.setup, sc.noise);
      for (int i = 0; i < 3; ++i) {
        sc.setup.gyro_bias_rad_s(i) = static_cast<double>(config.init_gyro_bias_std_rad_s) * n01(bias_rng);
        sc.setup.accel_bias_m_s2(i) = static_cast<double>(config.init_accel_bias_std_m_s2) * n01(bias_rng);
      }
      Eskf eskf;
      if (!eskf.configure(config).ok()) {
        ADD_FAILURE() << "configuration rejected";
        return r;
      }
      Flight flight(sc.trajectory, sc.setup, sc.noise, sc.seed);
      for (int k = 1; k <= 20000; ++k) {
        flight.step(eskf);
        if (k >= 5000 && k % 100 == 0) {
          EXPECT_TRUE(eskf.aligned());
          const auto e = true_error(flight.truth(), sc.setup, eskf.state());
          const Eigen::Matrix<double, 16, 16> P = eskf.covariance().cast<double>();
          all.add(e.dot(P.ldlt().solve(e)), 6.908, 28.845);
          pos.add(block_nees(e, P, err::kPos), 0.216, 9.348);
          vel.add(block_nees(e, P, err::kVel), 0.216, 9.348);
          att.add(block_nees(e, P, err::kTheta), 0.216, 9.348);
          r.gyro_bias.add(block_nees(e, P, err::kGyroBias), 0.216, 9.348);
          r.accel_bias.add(block_nees(e, P, err::kAccelBias), 0.216, 9.348);
          r.baro.add(e(err::kBaro) * e(err::kBaro) / P(err::kBaro, err::kBaro), 0.00098, 5.024);
        }
      }
    }
    std::printf(
        "NEES over %d runs x %llu samples: 16-dof inside [6.908, 28.845] %.2f %% (mean %.2f, expected 16); "
        "position %.2f %% (mean %.2f), velocity %.2f %% (mean %.2f), attitude %.2f %% (mean %.2f) inside "
        "[0.216, 9.348] (expected mean 3)\n",
        kRuns, static_cast<unsigned long long>(all.total / kRuns), 100.0 * all.fraction(), all.mean(),
        100.0 * pos.fraction(), pos.mean(), 100.0 * vel.fraction(), vel.mean(), 100.0 * att.fraction(), att.mean());
    std::printf(
        "NEES, not asserted: gyro bias %.2f %% (mean %.2f), accel bias %.2f %% (mean %.2f) inside [0.216, 9.348]; "
        "baro offset %.2f %% (mean %.2f, expected 1) inside [0.00098, 5.024]\n",
        100.0 * r.gyro_bias.fraction(), r.gyro_bias.mean(), 100.0 * r.accel_bias.fraction(), r.accel_bias.mean(),
        100.0 * r.baro.fraction(), r.baro.mean());
    return r;
  }();
  return result;
}

// The project's goal: at least 90 % of the samples of each block, and of the 16-dof NEES, inside
// their 95 % bounds (docs/estimator.md, section 9). The floors are one point below the lower of
// the fractions measured with gcc (Release) and with clang under the sanitizers, whose float code
// differs (gcc: 93.44 / 94.79 / 95.65 / 94.83 %, clang: 93.66 / 96.14 / 95.61 / 94.70 %), so that
// a change that makes the filter less consistent shows and a compiler's rounding does not.
TEST(EskfConsistency, NeesInsideBoundsMonteCarlo) {
  const NeesResult& r = monte_carlo();
  ASSERT_GT(r.all.total, 4000U);
  EXPECT_GE(r.all.fraction(), 0.924);
  EXPECT_GE(r.pos.fraction(), 0.937);
  EXPECT_GE(r.vel.fraction(), 0.946);
  EXPECT_GE(r.att.fraction(), 0.937);
  // Means near their dof (16 and 3): neither overconfident nor much too cautious.
  EXPECT_LT(r.all.mean(), 20.0);
  EXPECT_LT(r.att.mean(), 4.0);
  EXPECT_GT(r.att.mean(), 2.0);
}

}  // namespace
}  // namespace windhover::estimation::test
