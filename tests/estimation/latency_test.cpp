// GNSS latency compensation (docs/estimator.md, section 5): with the receiver's fix 100 to 200 ms
// late, fusing each fix against the state at its measurement time beats fusing it as if it had
// been measured when it arrived. Same flight, same noise (same seed); only the fix time differs.
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

class EskfLatency : public ::testing::TestWithParam<double> {};

TEST_P(EskfLatency, FusingAtMeasurementTimeBeatsArrivalTime) {
  const double latency_s = GetParam();
  Scenario sc;
  sc.trajectory.path = Path::kFigureEight;
  sc.trajectory.start_s = 2.0;
  sc.setup.gnss_latency_s = latency_s;
  sc.setup.gnss_rate_hz = 10.0;
  sc.seed = 31;
  Eskf compensated;
  const Scored a = fly(sc, 60.0, 10.0, compensated);
  sc.setup.gnss_time_of_fix_at_arrival = true;
  Eskf naive;
  const Scored b = fly(sc, 60.0, 10.0, naive);
  std::printf(
      "latency %.0f ms: at measurement time: velocity %.4f m/s, position %.3f m, roll %.3f pitch %.3f deg RMS; "
      "as if at arrival: velocity %.4f m/s, position %.3f m, roll %.3f pitch %.3f deg RMS; GNSS rejected %u vs %u\n",
      latency_s * 1e3, a.errors.velocity_m_s(), a.errors.position_m(), a.errors.roll_deg(), a.errors.pitch_deg(),
      b.errors.velocity_m_s(), b.errors.position_m(), b.errors.roll_deg(), b.errors.pitch_deg(),
      a.health.rejected[static_cast<std::size_t>(Sensor::kGnssVelocity)] +
          a.health.rejected[static_cast<std::size_t>(Sensor::kGnssPosition)],
      b.health.rejected[static_cast<std::size_t>(Sensor::kGnssVelocity)] +
          b.health.rejected[static_cast<std::size_t>(Sensor::kGnssPosition)]);
  ASSERT_TRUE(a.aligned);
  ASSERT_TRUE(b.aligned);
  EXPECT_LE(a.errors.velocity_m_s(), 0.1);
  // Measurably better: at most 60 % of the uncompensated velocity error, and a smaller position error.
  EXPECT_LT(a.errors.velocity_m_s(), 0.6 * b.errors.velocity_m_s());
  EXPECT_LT(a.errors.position_m(), b.errors.position_m());
}

INSTANTIATE_TEST_SUITE_P(GnssLatency, EskfLatency, ::testing::Values(0.1, 0.2));

}  // namespace
}  // namespace windhover::estimation::test
