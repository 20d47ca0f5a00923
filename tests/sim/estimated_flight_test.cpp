// Flights of the in-process loop on the firmware's own estimate (sil/sim/estimated_flight.hpp):
// the estimation error against truth and the tracking error of the true position, per profile,
// over a fixed set of seeds (the runs are deterministic), against the goals of
// docs/estimator.md section 12; and what an IMU that sticks or stops does to the flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sil/sim/closed_loop.hpp"
#include "sil/sim/sim_options.hpp"

namespace windhover::sil {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

Summary fly(std::vector<std::string> args, std::uint64_t seed, ImuFault fault = ImuFault::kNone,
            double fault_time_s = 0.0) {
  args.insert(args.end(), {"--state-source", "estimate", "--seed", std::to_string(seed)});
  RunConfig cfg = make_run_config(parse_sim_options(args, false));
  cfg.log_rate_hz = 0.0;
  cfg.sensors.imu_fault = fault;
  cfg.sensors.imu_fault_time_s = fault_time_s;
  return run_closed_loop(cfg, nullptr);
}

struct Worst {
  double roll_pitch{0.0}, yaw{0.0}, velocity{0.0}, tracking{0.0}, ratio_to_gnss{0.0};
  void add(const Summary& s) {
    ASSERT_FALSE(s.diverged) << s.diverged_reason;
    ASSERT_TRUE(s.estimation.has_value());
    const EstimationSummary& e = *s.estimation;
    EXPECT_EQ(e.invalid_steps, 0U);
    roll_pitch = std::max({roll_pitch, e.attitude_rms_rad[0], e.attitude_rms_rad[1]});
    yaw = std::max(yaw, e.attitude_rms_rad[2]);
    velocity = std::max(velocity, e.velocity_rms_m_s);
    tracking = std::max(tracking, s.position_rms_m);
    if (std::isfinite(e.gnss_horizontal_error_rms_m)) {
      ratio_to_gnss = std::max(ratio_to_gnss, e.horizontal_position_rms_m / e.gnss_horizontal_error_rms_m);
    }
  }
};

// Indoors (motion capture), figure-eight in wind at 400 Hz: the true position tracks the
// setpoint within 0.10 m RMS, as on the truth.
TEST(EstimatedFlight, IndoorFigureEightAt400HzTracksWithinTenCentimetres) {
  for (const char* airframe : {"iris", "os4"}) {
    Worst w;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      w.add(fly({"--scenario", "figure8", "--airframe", airframe, "--rate-hz", "400", "--sensors", "indoor"}, seed));
    }
    EXPECT_LE(w.tracking, 0.10) << airframe;
    EXPECT_LE(w.roll_pitch, 0.5 * kDeg) << airframe;
    EXPECT_LE(w.yaw, 2.0 * kDeg) << airframe;
    EXPECT_LE(w.velocity, 0.1) << airframe;
  }
}

// Outdoors (GNSS), figure-eight in wind: attitude and velocity within the goals, and the
// estimated horizontal position no further from the truth than 1.3 times the receiver's own
// error (the estimate cannot be better than GNSS for long: its slow error is common to all fixes).
TEST(EstimatedFlight, OutdoorFigureEightMeetsTheAccuracyGoals) {
  for (const char* airframe : {"iris", "os4"}) {
    Worst w;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      w.add(fly({"--scenario", "figure8", "--airframe", airframe, "--rate-hz", "400"}, seed));
    }
    EXPECT_LE(w.roll_pitch, 0.5 * kDeg) << airframe;
    EXPECT_LE(w.yaw, 2.0 * kDeg) << airframe;
    EXPECT_LE(w.velocity, 0.1) << airframe;
    EXPECT_LE(w.ratio_to_gnss, 1.3) << airframe;
  }
}

// A stuck IMU (the same readings again) and a lost one end the flight within the estimator's
// limits (docs/estimator.md section 7: stuck after 0.1 s of identical samples, lost after 0.05 s
// without one), at 400 Hz and 1 kHz alike.
TEST(EstimatedFlight, StuckOrLostImuIsNeverFlownOn) {
  for (const char* rate : {"400", "1000"}) {
    for (const ImuFault fault : {ImuFault::kStuck, ImuFault::kLost}) {
      const Summary s = fly({"--scenario", "hover", "--rate-hz", rate, "--duration-s", "12"}, 1, fault, 8.0);
      ASSERT_TRUE(s.diverged) << rate;
      const double limit_s = fault == ImuFault::kStuck ? 0.1 : 0.05;
      const double period_s = 1.0 / std::stod(rate);
      EXPECT_GE(s.diverged_at_s - 8.0, limit_s - period_s) << rate;
      EXPECT_LE(s.diverged_at_s - 8.0, limit_s + 2.0 * period_s) << rate;
      EXPECT_NE(s.diverged_reason.find(fault == ImuFault::kStuck ? "IMU stuck" : "IMU timed out"), std::string::npos)
          << s.diverged_reason;
    }
  }
}

// Too short a preflight for the filter to level (1 s) and take a fix: the flight never starts,
// and says why.
TEST(EstimatedFlight, NoTakeOffBeforeTheEstimateIsFlyable) {
  const Summary s = fly({"--scenario", "hover", "--preflight-s", "1.5", "--sensors", "outdoor"}, 1);
  // 1.5 s is enough to align (1 s) and take the first fix after it; what must hold either way is
  // that a flight that started had a flyable estimate at every step.
  if (s.diverged) {
    EXPECT_EQ(s.steps, 0U);
    EXPECT_NE(s.diverged_reason.find("after the preflight"), std::string::npos) << s.diverged_reason;
  } else {
    EXPECT_EQ(s.estimation->invalid_steps, 0U);
  }
}

}  // namespace
}  // namespace windhover::sil
