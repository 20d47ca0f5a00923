// Innovation gating of GNSS (docs/estimator.md, section 6): a 20 m jump is rejected and counted;
// a jump that persists is rejected until gnss_reset_after_s (5 s) has passed, during which the
// position goes invalid after position_timeout_s (1 s), then the filter resets its position to
// GNSS (as EKF2 does) and follows the receiver again.
#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic.hpp"

namespace windhover::estimation::test {
namespace {

constexpr auto kPos = static_cast<std::size_t>(Sensor::kGnssPosition);

struct GlitchFlight {
  Scenario sc;
  Eskf eskf;
  Flight flight;
  GlitchFlight() : sc(make()), flight(sc.trajectory, sc.setup, sc.noise, 41) {
    EXPECT_TRUE(eskf.configure(matching_config(sc.setup, sc.noise)).ok());
  }
  static Scenario make() {
    Scenario s;
    s.trajectory.path = Path::kFigureEight;
    s.trajectory.start_s = 2.0;
    s.setup.gnss_latency_s = 0.15;
    return s;
  }
  double position_error_m() const {
    return (flight.truth().position_m - eskf.state().position_m.cast<double>()).norm();
  }
};

TEST(EskfGating, ShortGnssJumpIsRejectedAndCounted) {
  GlitchFlight g;
  g.flight.run_for(g.eskf, 20.0);
  const Health before = g.eskf.health(g.flight.time_us());
  ASSERT_TRUE(before.position_valid);
  EXPECT_EQ(before.rejected[kPos], 0U);
  // 20 m east-north jump for 0.6 s: three fixes at 5 Hz.
  g.flight.setup().gnss_offset_m = Vec3d(14.0, -14.0, 0.0);
  double worst_m = 0.0;
  for (int i = 0; i < 600; ++i) {
    g.flight.step(g.eskf);
    worst_m = std::max(worst_m, g.position_error_m());
    EXPECT_TRUE(g.eskf.health(g.flight.time_us()).position_valid);
  }
  const Health during = g.eskf.health(g.flight.time_us());
  g.flight.setup().gnss_offset_m.setZero();
  g.flight.run_for(g.eskf, 5.0);
  const Health after = g.eskf.health(g.flight.time_us());
  std::printf("20 m jump for 0.6 s: %u GNSS positions rejected, last test ratio %.1f, worst position error %.3f m\n",
              during.rejected[kPos], static_cast<double>(during.test_ratio[kPos]), worst_m);
  EXPECT_EQ(during.rejected[kPos], 3U);
  EXPECT_EQ(during.last_rejected, Sensor::kGnssPosition);
  EXPECT_GT(during.test_ratio[kPos], 10.0F);
  EXPECT_LT(worst_m, 1.5);
  EXPECT_EQ(after.rejected[kPos], 3U);
  EXPECT_EQ(after.resets[kPos], 0U);
  EXPECT_TRUE(after.position_valid);
}

TEST(EskfGating, PersistentJumpInvalidatesPositionThenResets) {
  GlitchFlight g;
  g.flight.run_for(g.eskf, 20.0);
  const Vec3d jump(14.0, -14.0, 0.0);
  g.flight.setup().gnss_offset_m = jump;
  double invalid_at_s = -1.0;
  double reset_at_s = -1.0;
  const double jump_at_s = g.flight.time_s();
  for (int i = 0; i < 15000; ++i) {  // 5 s of rejection, then 10 s after the reset
    g.flight.step(g.eskf);
    const Health h = g.eskf.health(g.flight.time_us());
    if (invalid_at_s < 0.0 && !h.position_valid) {
      invalid_at_s = g.flight.time_s() - jump_at_s;
      EXPECT_TRUE(h.attitude_valid);
      EXPECT_TRUE(h.healthy);
    }
    if (reset_at_s < 0.0 && h.resets[kPos] > 0) {
      reset_at_s = g.flight.time_s() - jump_at_s;
    }
  }
  const Health end = g.eskf.health(g.flight.time_us());
  // After the reset the estimate follows the (jumped) receiver: horizontally within 1 m of
  // truth + jump. (The reset takes all three axes from one fix, so the height takes that fix's
  // vertical error, 2.5 m sigma, and sheds it only as later fixes average it out.)
  const Vec3d off = g.flight.truth().position_m + jump - g.eskf.state().position_m.cast<double>();
  const double follow_m = off.head<2>().norm();
  std::printf(
      "persistent 20 m jump: position invalid after %.2f s, reset after %.2f s, %u rejected; then %.3f m horizontally "
      "from "
      "the jumped GNSS track\n",
      invalid_at_s, reset_at_s, end.rejected[kPos], follow_m);
  // Invalid 1 s after the last accepted fix (the jump's fix arrives 0.15 s after its measurement,
  // so between 1.0 and 1.4 s after the jump).
  EXPECT_GE(invalid_at_s, 0.9);
  EXPECT_LE(invalid_at_s, 1.4);
  EXPECT_GE(reset_at_s, 5.0);
  EXPECT_LE(reset_at_s, 5.5);
  EXPECT_EQ(end.resets[kPos], 1U);
  EXPECT_TRUE(end.position_valid);
  EXPECT_LT(follow_m, 1.0);
}

}  // namespace
}  // namespace windhover::estimation::test
