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

#include <array>
#include <cstdint>
#include <cstring>

#include "firmware/estimation/eskf.hpp"
#include "hal/sensor_input.hpp"
#include "hal/state_input.hpp"

namespace windhover::app {

// How much of the estimate the controller needs.
[[nodiscard]] inline bool flyable(const estimation::Health& h) {
  return h.healthy && h.position_valid && h.velocity_valid && h.height_valid;
}

// A frozen sensor: a driver or a receiver that keeps handing out its last reading with fresh
// timestamps. Every live sensor's noise changes its readings from one sample to the next (a
// receiver's fix moves by millimetres, a magnetometer by its noise, a barometer by a fraction of
// a pascal in float), so readings that stay bit-identical for stuck_time_us are taken as frozen:
// they are not fused (a frozen GNSS pulls the estimate to a point the vehicle has left), and
// fusing starts again with the first reading that differs. The estimator itself checks the IMU
// the same way (docs/estimator.md, section 7).
template <typename Readings>
class FreezeDetector {
 public:
  explicit FreezeDetector(std::uint64_t stuck_time_us) : stuck_time_us_(stuck_time_us) {}

  // True if the sample may be fused.
  bool accept(const Readings& readings, std::uint64_t t_us) {
    // Bit-identical is the point (above): -0 against +0 or two NaNs of one payload compare as they are.
    if (have_ &&
        std::memcmp(&readings, &last_, sizeof(Readings)) == 0) {  // NOLINT(bugprone-suspicious-memory-comparison)
      if (t_us - changed_us_ >= stuck_time_us_) {
        if (!frozen_) {
          ++freezes_;
        }
        frozen_ = true;
      }
    } else {
      last_ = readings;
      changed_us_ = t_us;
      have_ = true;
      frozen_ = false;
    }
    if (frozen_) {
      ++dropped_;
    }
    return !frozen_;
  }
  [[nodiscard]] bool frozen() const { return frozen_; }
  [[nodiscard]] std::uint32_t freezes() const { return freezes_; }
  [[nodiscard]] std::uint32_t dropped() const { return dropped_; }

 private:
  std::uint64_t stuck_time_us_;
  Readings last_{};
  std::uint64_t changed_us_{0};
  bool have_{false};
  bool frozen_{false};
  std::uint32_t freezes_{0};
  std::uint32_t dropped_{0};
};

// The readings that a frozen sensor repeats (no timestamps, sequences or flags).
struct BaroReadings {
  float pressure_Pa;
};
struct MagReadings {
  std::array<float, 3> field_gauss;
};
struct GnssReadings {
  std::array<float, 3> position_m;
  std::array<float, 3> velocity_m_s;
};
struct ExtReadings {
  std::array<float, 3> position_m;
  float yaw_rad;
};

// How long readings may stay bit-identical before the sensor counts as frozen: a few samples of
// each at its usual rate (GNSS 5-10 Hz, motion capture 50-200 Hz, barometer and magnetometer
// 50 Hz), long enough that no live sensor's noise repeats a reading that often.
struct FreezeLimits {
  std::uint64_t baro_us{200'000};
  std::uint64_t mag_us{200'000};
  std::uint64_t gnss_us{500'000};
  std::uint64_t ext_us{100'000};
};

template <hal::ImuInput Imu, hal::BaroInput Baro, hal::MagInput Mag, hal::GnssInput Gnss, hal::ExtPositionInput Ext>
class EstimatedState {
 public:
  EstimatedState(estimation::Eskf& filter, Imu& imu, Baro& baro, Mag& mag, Gnss& gnss, Ext& ext,
                 const FreezeLimits& limits = {})
      : filter_(filter),
        imu_(imu),
        baro_(baro),
        mag_(mag),
        gnss_(gnss),
        ext_(ext),
        baro_freeze_(limits.baro_us),
        mag_freeze_(limits.mag_us),
        gnss_freeze_(limits.gnss_us),
        ext_freeze_(limits.ext_us) {}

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
      if (!baro.valid || baro_freeze_.accept(BaroReadings{baro.pressure_Pa}, baro.timestamp_us)) {
        filter_.add_baro(baro);  // the filter ignores invalid samples itself
      }
    }
    hal::MagSample mag;
    while (mag_.next(mag)) {
      if (!mag.valid || mag_freeze_.accept(MagReadings{mag.field_gauss}, mag.timestamp_us)) {
        filter_.add_mag(mag);
      }
    }
    hal::GnssSample gnss;
    while (gnss_.next(gnss)) {
      if (!gnss.valid || gnss_freeze_.accept(GnssReadings{gnss.position_m, gnss.velocity_m_s}, gnss.timestamp_us)) {
        filter_.add_gnss(gnss);
      }
    }
    hal::ExtPositionSample ext;
    while (ext_.next(ext)) {
      if (!ext.valid || ext_freeze_.accept(ExtReadings{ext.position_m, ext.yaw_rad}, ext.timestamp_us)) {
        filter_.add_ext_position(ext);
      }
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
  [[nodiscard]] const FreezeDetector<BaroReadings>& baro_freeze() const { return baro_freeze_; }
  [[nodiscard]] const FreezeDetector<MagReadings>& mag_freeze() const { return mag_freeze_; }
  [[nodiscard]] const FreezeDetector<GnssReadings>& gnss_freeze() const { return gnss_freeze_; }
  [[nodiscard]] const FreezeDetector<ExtReadings>& ext_freeze() const { return ext_freeze_; }

 private:
  estimation::Eskf& filter_;
  Imu& imu_;
  Baro& baro_;
  Mag& mag_;
  Gnss& gnss_;
  Ext& ext_;
  FreezeDetector<BaroReadings> baro_freeze_;
  FreezeDetector<MagReadings> mag_freeze_;
  FreezeDetector<GnssReadings> gnss_freeze_;
  FreezeDetector<ExtReadings> ext_freeze_;
  std::uint64_t now_us_{0};
  estimation::Health health_{};
};

}  // namespace windhover::app
