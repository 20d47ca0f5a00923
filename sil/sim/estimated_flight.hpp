// Flying on the firmware's own estimate in the in-process loop: the simulated raw sensors
// (sil/plant/raw_sensors.hpp) feed the on-board estimator through the same state input the
// boards use (firmware/app/estimated_state.hpp), and the controller flies on its output; the
// plant's truth is used only to score the estimate (docs/estimator.md, section 12).
//
// Before the mission starts (t = 0) the vehicle is held at its initial state for preflight_s,
// as it would stand before take-off: the filter levels and finds north from that still time
// (its alignment, docs/estimator.md section 3) and takes its first GNSS or motion-capture fix.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "firmware/app/estimated_state.hpp"
#include "firmware/control/types.hpp"
#include "firmware/estimation/eskf.hpp"
#include "sil/plant/plant_types.hpp"
#include "sil/plant/raw_sensors.hpp"

namespace windhover::sil {

enum class StateSource : std::uint8_t {
  kTruth = 0,     // the plant's state through SensorModel (noise and delay optional)
  kEstimate = 1,  // the on-board estimator on the simulated raw sensors
};

[[nodiscard]] const char* state_source_name(StateSource source);

// Estimation errors against the truth over [settle_s, end], and what the filter did.
struct EstimationSummary {
  std::string profile;
  std::array<double, 3> attitude_rms_rad{};  // roll, pitch, yaw (yaw wrapped)
  std::array<double, 3> attitude_max_rad{};
  double velocity_rms_m_s{0.0};  // RMS of the 3-D error's norm
  double horizontal_position_rms_m{0.0};
  double vertical_position_rms_m{0.0};
  double gnss_horizontal_error_rms_m{0.0};  // the receiver's own error (outdoor; NaN indoors)
  std::uint64_t samples{0};
  std::uint64_t invalid_steps{0};  // steps whose estimate was not flyable
  std::string first_invalid_reason;
  std::array<std::uint32_t, estimation::kSensorCount> accepted{};
  std::array<std::uint32_t, estimation::kSensorCount> rejected{};
  std::uint32_t align_restarts{0};
};

class EstimatedFlight {
 public:
  // Throws std::invalid_argument for a sensor parameter out of range, std::runtime_error for an
  // estimator configuration the filter refuses (naming the key).
  EstimatedFlight(const RawSensorParams& sensors, double gravity_m_s2, double rate_hz, std::uint64_t seed,
                  double settle_s, double preflight_s);
  EstimatedFlight(const EstimatedFlight&) = delete;  // the state input holds references into it
  EstimatedFlight& operator=(const EstimatedFlight&) = delete;

  // Holds the vehicle at `initial` for the preflight time, sampling the sensors every period.
  // Returns false (with the reason) if the estimate is not flyable at its end.
  bool preflight(const PlantState& initial, std::string& reason);

  // The controller's input at control step k (t = k / rate): the estimate replaces attitude,
  // rates, position and velocity of `measured` (rotor speeds stay: they are ESC telemetry).
  // Returns false when the estimate is not flyable at this step.
  bool measure(std::uint64_t k, control::VehicleState& measured);

  // After the plant advanced from `before` to `after` during step k: sample the sensors.
  void after_step(std::uint64_t k, const PlantState& before, const PlantState& after);

  // Scores the estimate of the step at t_s against the truth at that step (before it advanced).
  void score(double t_s, const PlantState& truth, std::FILE* log_csv);

  [[nodiscard]] EstimationSummary summary() const;
  // Why the first unflyable step was not flyable, and when ("" while every step was).
  [[nodiscard]] const std::string& first_invalid_reason() const { return first_invalid_reason_; }
  [[nodiscard]] const estimation::Health& health() const { return state_.health(); }
  [[nodiscard]] const estimation::Eskf& filter() const { return filter_; }
  [[nodiscard]] static std::string log_header();

 private:
  [[nodiscard]] std::uint64_t tick_time_us(std::uint64_t tick) const;
  [[nodiscard]] std::uint64_t board_time_us(std::uint64_t k) const;

  RawSensorModel sensors_;
  estimation::Eskf filter_;
  app::EstimatedState<SampleQueue<hal::ImuSample, 8>, SampleQueue<hal::BaroSample, 8>, SampleQueue<hal::MagSample, 8>,
                      SampleQueue<hal::GnssSample, 8>, SampleQueue<hal::ExtPositionSample, 16>>
      state_;
  double rate_hz_;
  double settle_s_;
  std::uint64_t preflight_steps_;

  std::array<double, 3> attitude_sum_sq_{};
  std::array<double, 3> attitude_max_{};
  double velocity_sum_sq_{0.0};
  double horizontal_sum_sq_{0.0};
  double vertical_sum_sq_{0.0};
  double gnss_sum_sq_{0.0};
  std::uint64_t gnss_samples_{0};
  std::uint64_t samples_{0};
  std::uint64_t invalid_steps_{0};
  std::string first_invalid_reason_;
};

}  // namespace windhover::sil
