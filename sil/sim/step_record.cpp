#include "sil/sim/step_record.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>

#include "sil/sim/closed_loop.hpp"

namespace windhover::sil {
namespace {

constexpr double kDivergedPositionError_m = 20.0;
constexpr double kDivergedTilt_rad = 1.4;  // 80 deg
constexpr double kPi = std::numbers::pi;

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) {
    a += 2.0 * kPi;
  }
  return a - kPi;
}

// One CSV row; std::to_chars gives the shortest text that reads back to the same float, several
// times faster than printf's %g.
class CsvRow {
 public:
  void add(double v) {
    if (used_ > 0) {
      buf_[used_++] = ',';
    }
    const auto r = std::to_chars(buf_.data() + used_, buf_.data() + buf_.size() - 2, static_cast<float>(v));
    used_ = static_cast<std::size_t>(r.ptr - buf_.data());
  }
  template <std::size_t N>
  void add(const std::array<double, N>& values) {
    for (double v : values) {
      add(v);
    }
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) {
      add(v(i));
    }
  }
  void add_time(double t_s) {
    const auto r = std::to_chars(buf_.data(), buf_.data() + 32, t_s, std::chars_format::fixed, 6);
    used_ = static_cast<std::size_t>(r.ptr - buf_.data());
  }
  void write(std::FILE* out) {
    buf_[used_++] = '\n';
    std::fwrite(buf_.data(), 1, used_, out);
    used_ = 0;
  }

 private:
  std::array<char, 4096> buf_{};
  std::size_t used_{0};
};

}  // namespace

std::array<double, 6> StepRecord::error() const {
  return {attitude_rad(0) - attitude_reference[0],
          attitude_rad(1) - attitude_reference[1],
          wrap_pi(attitude_rad(2) - reference[3]),
          position_m(2) - reference[2],
          position_m(0) - reference[0],
          position_m(1) - reference[1]};
}

std::array<double, 6> StepRecord::dob_error() const {
  std::array<double, 6> e{};
  for (std::size_t i = 0; i < 6; ++i) {
    e[i] = f_hat[i] - f_true[i];
  }
  return e;
}

std::string divergence_reason(const StepRecord& r) {
  const std::array<double, 6> e = r.error();
  const double pos_err = std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
  const double tilt = std::acos(std::clamp(std::cos(r.attitude_rad(0)) * std::cos(r.attitude_rad(1)), -1.0, 1.0));
  if (!std::isfinite(pos_err) || !std::isfinite(tilt) || !r.attitude_rad.allFinite()) {
    return "state is not finite";
  }
  if (pos_err > kDivergedPositionError_m) {
    return "position error above 20 m";
  }
  if (tilt > kDivergedTilt_rad) {
    return "tilt above 80 deg";
  }
  return "";
}

void Metrics::record(const StepRecord& r) {
  ++steps_seen_;
  last_seen_t_s_ = r.t_s;
  if (r.t_s < settle_s_) {
    return;
  }
  const std::array<double, 6> error = r.error();
  const std::array<double, 6> dob_error = r.dob_error();
  for (std::size_t i = 0; i < 6; ++i) {
    sum_sq_[i] += error[i] * error[i];
    max_abs_[i] = std::max(max_abs_[i], std::fabs(error[i]));
    dob_sum_sq_[i] += dob_error[i] * dob_error[i];
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (samples_ > 0) {
      total_variation_[i] += std::fabs(r.u_applied[i] - previous_u_[i]);
    }
    max_u_[i] = std::max(max_u_[i], std::fabs(r.u_applied[i]));
  }
  previous_u_ = r.u_applied;
  saturated_ += r.mixer_saturated() ? 1U : 0U;
  tilt_limited_ += r.saturation[4] ? 1U : 0U;
  if (samples_ == 0) {
    first_t_s_ = r.t_s;
  }
  last_t_s_ = r.t_s;
  ++samples_;
}

void Metrics::fill(Summary& s) const {
  s.metric_samples = samples_;
  s.last_step_t_s = steps_seen_ > 0 ? last_seen_t_s_ : std::numeric_limits<double>::quiet_NaN();
  if (samples_ == 0) {
    // Nothing was measured: NaN, never 0, so that no reader takes it for perfect tracking.
    constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
    s.rms_error.fill(kAbsent);
    s.max_abs_error.fill(kAbsent);
    s.dob_rms_error.fill(kAbsent);
    s.position_rms_m = kAbsent;
    s.control_total_variation_per_s.fill(kAbsent);
    s.max_abs_u.fill(kAbsent);
    s.saturated_fraction = kAbsent;
    s.tilt_limited_fraction = kAbsent;
    return;
  }
  const auto n = static_cast<double>(samples_);
  double pos_sq = 0.0;
  for (std::size_t i = 0; i < 6; ++i) {
    s.rms_error[i] = std::sqrt(sum_sq_[i] / n);
    s.max_abs_error[i] = max_abs_[i];
    s.dob_rms_error[i] = std::sqrt(dob_sum_sq_[i] / n);
    if (i >= 3) {
      pos_sq += sum_sq_[i] / n;
    }
  }
  s.position_rms_m = std::sqrt(pos_sq);
  const double span_s = std::max(last_t_s_ - first_t_s_, 1e-9);
  for (std::size_t i = 0; i < 4; ++i) {
    s.control_total_variation_per_s[i] = total_variation_[i] / span_s;
    s.max_abs_u[i] = max_u_[i];
  }
  s.saturated_fraction = static_cast<double>(saturated_) / n;
  s.tilt_limited_fraction = static_cast<double>(tilt_limited_) / n;
}

std::string log_header() {
  std::string h = "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,roll_rad,pitch_rad,yaw_rad,droll_rad_s,dpitch_rad_s,dyaw_rad_s";
  h += ",x_ref_m,y_ref_m,z_ref_m,roll_ref_rad,pitch_ref_rad,yaw_ref_rad";
  h += ",e_roll_rad,e_pitch_rad,e_yaw_rad,e_z_m,e_x_m,e_y_m";
  h += ",U1_Nm,U2_Nm,U3_Nm,U4_N,U1_demand_Nm,U2_demand_Nm,U3_demand_Nm,U4_demand_N";
  h += ",F1_Nm,F2_Nm,F3_Nm,F4_N,F5_N,F6_N,F1_hat_Nm,F2_hat_Nm,F3_hat_Nm,F4_hat_N,F5_hat_N,F6_hat_N";
  h += ",theta_hat_roll,theta_hat_pitch,theta_hat_yaw,m_hat_z,m_hat_x,m_hat_y";
  h += ",eta_hat_roll,eta_hat_pitch,eta_hat_yaw,eta_hat_z,eta_hat_x,eta_hat_y";
  h += ",S_roll,S_pitch,S_yaw,S_z,S_x,S_y";
  h += ",omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s";
  h += ",omega1_cmd_rad_s,omega2_cmd_rad_s,omega3_cmd_rad_s,omega4_cmd_rad_s";
  h += ",sat_roll,sat_pitch,sat_yaw,sat_thrust,tilt_limited";
  return h;
}

namespace {

// The columns of log.csv in order (log_header() names them), into any row: the CSV's text row
// and the ULog topic's packed row are filled by this one list, so the two cannot disagree.
template <typename Row>
void fill_row(Row& row, const StepRecord& r) {
  row.add_time(r.t_s);
  row.add(r.position_m);
  row.add(r.velocity_m_s);
  row.add(r.attitude_rad);
  row.add(r.euler_rate_rad_s);
  row.add(r.reference[0]);
  row.add(r.reference[1]);
  row.add(r.reference[2]);
  row.add(r.attitude_reference);
  row.add(r.reference[3]);
  row.add(r.error());
  row.add(r.u_applied);
  row.add(r.u_demand);
  row.add(r.f_true);
  row.add(r.f_hat);
  row.add(r.theta_hat);
  row.add(r.eta_hat);
  row.add(r.surface);
  row.add(r.rotor_speed_rad_s);
  row.add(r.rotor_command_rad_s);
  for (bool flag : r.saturation) {
    row.add(flag ? 1.0 : 0.0);
  }
}

// The ULog row: the time as the topic's uint64 timestamp (microseconds; the CSV prints t_s with
// 6 decimals, the same number), every other column as the float the CSV prints.
class UlogRow {
 public:
  explicit UlogRow(StepLogPacker& packer) : packer_(packer) {}
  void add_time(double t_s) { packer_.put(static_cast<std::uint64_t>(std::llround(t_s * 1e6))); }
  void add(double v) { packer_.put(static_cast<float>(v)); }
  template <std::size_t N>
  void add(const std::array<double, N>& values) {
    for (double v : values) add(v);
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) add(v(i));
  }

 private:
  StepLogPacker& packer_;
};

}  // namespace

void write_log_row(std::FILE* out, const StepRecord& r) {
  CsvRow row;
  fill_row(row, r);
  row.write(out);
}

std::string log_ulog_fields() {
  std::string fields = "uint64_t timestamp;";
  const std::string header = log_header();
  std::size_t at = header.find(',') + 1;  // t_s is the timestamp
  while (at != 0 && at <= header.size()) {
    const std::size_t end = header.find(',', at);
    fields += "float " + header.substr(at, end == std::string::npos ? std::string::npos : end - at) + ";";
    at = end == std::string::npos ? 0 : end + 1;
  }
  return fields;
}

void pack_log_row(StepLogPacker& packer, const StepRecord& r) {
  UlogRow row(packer);
  fill_row(row, r);
}

}  // namespace windhover::sil
