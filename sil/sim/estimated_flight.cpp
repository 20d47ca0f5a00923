#include "sil/sim/estimated_flight.hpp"

#include "sil/config/json_fields.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace windhover::sil {
namespace {

double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

estimation::EskfConfig estimator_config(const RawSensorParams& sensors, double gravity_m_s2) {
  estimation::EskfConfig c;
  // What a user sets for the site and the airframe: local gravity and the declination of the
  // world magnetic model. The noise and bias parameters stay the estimator's datasheet defaults.
  c.gravity_m_s2 = static_cast<float>(gravity_m_s2);
  c.mag_declination_rad = static_cast<float>(sensors.mag.declination_rad);
  // And what the accelerometer calibration left: the initial accel bias uncertainty is its
  // residual (the bound of the uniform draw, a generous 1-sigma), the datasheet's offset without one.
  const double residual = sensors.imu.accel_calibration_residual_max_m_s2;
  c.init_accel_bias_std_m_s2 = static_cast<float>(residual > 0.0 ? residual : sensors.imu.accel_turn_on_bias_max_m_s2);
  return c;
}

std::string unflyable_reason(const estimation::Health& h) {
  if (!h.aligned) {
    return "estimator not aligned";
  }
  if (h.imu_timed_out) {
    return "IMU timed out";
  }
  if (h.imu_stuck) {
    return "IMU stuck";
  }
  if (!h.healthy) {
    return "estimate not finite";
  }
  if (!h.position_valid) {
    return "no position fix";
  }
  if (!h.velocity_valid) {
    return "no velocity";
  }
  return "no height";
}

// Faults are given in mission time; the sensors run on board time, preflight_s ahead.
RawSensorParams with_fault_on_board_time(RawSensorParams p, double preflight_s) {
  for (SensorFault& f : p.faults) {
    f.start_s += preflight_s;
  }
  return p;
}

}  // namespace

const char* state_source_name(StateSource source) { return source == StateSource::kEstimate ? "estimate" : "truth"; }

EstimatedFlight::EstimatedFlight(const RawSensorParams& sensors, double gravity_m_s2, double rate_hz,
                                 std::uint64_t seed, double settle_s, double preflight_s)
    : sensors_(with_fault_on_board_time(sensors, preflight_s), gravity_m_s2, seed),
      state_(filter_, sensors_.imu, sensors_.baro, sensors_.mag, sensors_.gnss, sensors_.ext),
      rate_hz_(rate_hz),
      settle_s_(settle_s),
      preflight_steps_(static_cast<std::uint64_t>(std::llround(preflight_s * rate_hz))) {
  const control::ConfigIssue issue = filter_.configure(estimator_config(sensors, gravity_m_s2));
  if (!issue.ok()) {
    throw std::runtime_error(format_issue("estimator configuration", issue));
  }
}

// Board time at the start of period `tick`, counted from the preflight's start: rounded per
// period, never accumulated. Control step k is period k + preflight_steps, so the mission's
// t = 0 is board time preflight_s.
std::uint64_t EstimatedFlight::tick_time_us(std::uint64_t tick) const {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(tick) * 1e6 / rate_hz_));
}
std::uint64_t EstimatedFlight::board_time_us(std::uint64_t k) const { return tick_time_us(k + preflight_steps_); }

bool EstimatedFlight::preflight(const PlantState& initial, std::string& reason) {
  // Period i of the preflight samples the interval ending at board time i + 1 periods.
  for (std::uint64_t i = 0; i < preflight_steps_; ++i) {
    sensors_.sample(TruthInterval{initial, initial, tick_time_us(i), tick_time_us(i + 1)});
    state_.service(tick_time_us(i + 1));
  }
  if (!app::flyable(state_.health())) {
    reason = unflyable_reason(state_.health()) + " after the preflight";
    return false;
  }
  return true;
}

bool EstimatedFlight::measure(std::uint64_t k, control::VehicleState& measured) {
  state_.service(board_time_us(k));
  hal::StateSample s;
  if (!state_.latest(s) || !s.valid) {
    ++invalid_steps_;
    if (first_invalid_reason_.empty()) {
      char at[48];
      std::snprintf(at, sizeof at, " at t = %.3f s", static_cast<double>(k) / rate_hz_);
      first_invalid_reason_ = unflyable_reason(state_.health()) + at;
    }
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    const auto j = static_cast<std::size_t>(i);
    measured.attitude_rad(i) = s.attitude_rad[j];
    measured.body_rate_rad_s(i) = s.body_rate_rad_s[j];
    measured.position_m(i) = s.position_m[j];
    measured.velocity_m_s(i) = s.velocity_m_s[j];
  }
  return true;
}

void EstimatedFlight::after_step(std::uint64_t k, const PlantState& before, const PlantState& after) {
  const std::uint32_t fixes = sensors_.gnss_fixes_taken();
  sensors_.sample(TruthInterval{before, after, board_time_us(k), board_time_us(k + 1)});
  if (sensors_.gnss_fixes_taken() != fixes && static_cast<double>(k) / rate_hz_ >= settle_s_) {
    const Eigen::Vector3d& e = sensors_.gnss_error_m();
    gnss_sum_sq_ += e.x() * e.x() + e.y() * e.y();
    ++gnss_samples_;
  }
}

void EstimatedFlight::score(double t_s, const PlantState& truth, std::FILE* log_csv) {
  const estimation::NominalState& x = filter_.state();
  const Eigen::Vector3f euler = estimation::euler_zyx(x.attitude);
  const std::array<double, 3> att_err{wrap_pi(static_cast<double>(euler.x()) - truth.attitude_rad.x()),
                                      wrap_pi(static_cast<double>(euler.y()) - truth.attitude_rad.y()),
                                      wrap_pi(static_cast<double>(euler.z()) - truth.attitude_rad.z())};
  const Eigen::Vector3d dv = x.velocity_m_s.cast<double>() - truth.velocity_m_s;
  const Eigen::Vector3d dp = x.position_m.cast<double>() - truth.position_m;
  if (log_csv != nullptr) {
    const estimation::Health& h = state_.health();
    std::fprintf(log_csv, "%.6f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%u\n", t_s,
                 att_err[0], att_err[1], att_err[2], dv.x(), dv.y(), dv.z(), dp.x(), dp.y(), dp.z(),
                 static_cast<double>(x.gyro_bias_rad_s.z()), static_cast<double>(x.accel_bias_m_s2.z()),
                 static_cast<double>(x.baro_offset_m), h.healthy ? 1 : 0, app::flyable(h) ? 1 : 0,
                 static_cast<unsigned>(h.last_rejected));
  }
  if (t_s < settle_s_) {
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    attitude_sum_sq_[i] += att_err[i] * att_err[i];
    attitude_max_[i] = std::fmax(attitude_max_[i], std::abs(att_err[i]));
  }
  velocity_sum_sq_ += dv.squaredNorm();
  horizontal_sum_sq_ += dp.x() * dp.x() + dp.y() * dp.y();
  vertical_sum_sq_ += dp.z() * dp.z();
  ++samples_;
}

EstimationSummary EstimatedFlight::summary() const {
  EstimationSummary s;
  s.profile = profile_name(sensors_.params().profile);
  const double nan = std::nan("");
  const auto rms = [&](double sum_sq, std::uint64_t n) {
    return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : nan;
  };
  for (std::size_t i = 0; i < 3; ++i) {
    s.attitude_rms_rad[i] = rms(attitude_sum_sq_[i], samples_);
    s.attitude_max_rad[i] = samples_ > 0 ? attitude_max_[i] : nan;
  }
  s.velocity_rms_m_s = rms(velocity_sum_sq_, samples_);
  s.horizontal_position_rms_m = rms(horizontal_sum_sq_, samples_);
  s.vertical_position_rms_m = rms(vertical_sum_sq_, samples_);
  s.gnss_horizontal_error_rms_m = rms(gnss_sum_sq_, gnss_samples_);
  s.samples = samples_;
  s.invalid_steps = invalid_steps_;
  s.first_invalid_reason = first_invalid_reason_;
  const estimation::Health& h = state_.health();
  s.accepted = h.accepted;
  s.rejected = h.rejected;
  s.align_restarts = h.align_restarts;
  return s;
}

std::string EstimatedFlight::log_header() {
  return "t_s,e_roll_rad,e_pitch_rad,e_yaw_rad,e_vx_m_s,e_vy_m_s,e_vz_m_s,e_x_m,e_y_m,e_z_m,gyro_bias_z_rad_s,"
         "accel_bias_z_m_s2,baro_offset_m,healthy,flyable,last_rejected";
}

}  // namespace windhover::sil
