// The flight loop's state input made from the board's own sensors: it drains the IMU, barometer,
// magnetometer, GNSS and external-position inputs (hal/sensor_input.hpp) into the on-board
// estimator (firmware/estimation, docs/estimator.md) and hands out its estimate as a
// hal::StateSample, so that FlightLoop reads it exactly as it reads any other state input
// (hal/state_input.hpp) and checks it the same way (age, sequence, range).
//
// The flight loop's controller holds position, so an estimate is valid to fly on only when the
// estimator is healthy and has position, velocity and height; anything less is marked invalid,
// which the safety monitor treats as a rejected sample (docs/estimator.md, section 7).
// No heap, no virtual calls: the inputs are template parameters, one instance per binary.
#pragma once

#include <cstdint>

#include "firmware/estimation/eskf.hpp"
#include "hal/sensor_input.hpp"
#include "hal/state_input.hpp"

namespace windhover::app {

// How much of the estimate the controller needs.
[[nodiscard]] inline bool flyable(const estimation::Health& h) {
  return h.healthy && h.position_valid && h.velocity_valid && h.height_valid;
}

template <hal::ImuInput Imu, hal::BaroInput Baro, hal::MagInput Mag, hal::GnssInput Gnss, hal::ExtPositionInput Ext>
class EstimatedState {
 public:
  EstimatedState(estimation::Eskf& filter, Imu& imu, Baro& baro, Mag& mag, Gnss& gnss, Ext& ext)
      : filter_(filter), imu_(imu), baro_(baro), mag_(mag), gnss_(gnss), ext_(ext) {}

  // Drains every input into the filter; call once per loop period, before latest(). The IMU goes
  // first, so that the filter's state history covers the other sensors' measurement times; each
  // of those is then fused against the state at its own time (docs/estimator.md, section 5).
  void service(std::uint64_t now_us) {
    hal::ImuSample imu;
    while (imu_.next(imu)) {
      filter_.add_imu(imu);
    }
    hal::BaroSample baro;
    while (baro_.next(baro)) {
      filter_.add_baro(baro);
    }
    hal::MagSample mag;
    while (mag_.next(mag)) {
      filter_.add_mag(mag);
    }
    hal::GnssSample gnss;
    while (gnss_.next(gnss)) {
      filter_.add_gnss(gnss);
    }
    hal::ExtPositionSample ext;
    while (ext_.next(ext)) {
      filter_.add_ext_position(ext);
    }
    now_us_ = now_us;
    health_ = filter_.health(now_us);
  }

  // hal::StateInput: the estimate at the last IMU sample; false until the filter has aligned.
  bool latest(hal::StateSample& out) const {
    if (!filter_.aligned()) {
      return false;
    }
    out = filter_.state_sample(now_us_);
    out.valid = flyable(health_);
    return true;
  }

  [[nodiscard]] const estimation::Health& health() const { return health_; }
  [[nodiscard]] const estimation::Eskf& filter() const { return filter_; }

 private:
  estimation::Eskf& filter_;
  Imu& imu_;
  Baro& baro_;
  Mag& mag_;
  Gnss& gnss_;
  Ext& ext_;
  std::uint64_t now_us_{0};
  estimation::Health health_{};
};

}  // namespace windhover::app
