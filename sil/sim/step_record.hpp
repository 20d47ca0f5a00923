// One control step as the run reports it: the truth, the references, the controller's view and
// the applied input. windhover-sim fills it in process; windhover-sil-report rebuilds it from the
// two nodes' logs of a flight over CAN. Both then use the same metrics (Metrics) and the same
// log.csv columns (write_log_header, write_log_row), so their summary.json mean the same thing.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include <Eigen/Core>

#include "firmware/log/ulog.hpp"

namespace windhover::sil {

struct Summary;

struct StepRecord {
  double t_s{0.0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_m_s{Eigen::Vector3d::Zero()};
  Eigen::Vector3d attitude_rad{Eigen::Vector3d::Zero()};
  Eigen::Vector3d euler_rate_rad_s{Eigen::Vector3d::Zero()};
  std::array<double, 4> reference{};            // x, y, z (m), yaw (rad) of the setpoint flown
  std::array<double, 2> attitude_reference{};   // roll, pitch from the controller (filtered)
  std::array<double, 4> u_applied{};            // U1..U3 (N m), U4 (N) actually produced
  std::array<double, 4> u_demand{};             // after compensation, before the mixer
  std::array<double, 6> f_true{};               // F1..F6 the nominal model misses (eq. 6)
  std::array<double, 6> f_hat{};                // the observers' estimates
  std::array<double, 6> theta_hat{};            // inertia and mass estimates
  std::array<double, 6> eta_hat{};              // switching gains
  std::array<double, 6> surface{};              // S of each channel
  std::array<double, 4> rotor_speed_rad_s{};    // truth
  std::array<double, 4> rotor_command_rad_s{};  // mixer output
  std::array<bool, 5> saturation{};             // roll, pitch, yaw, thrust, tilt limited

  // Tracking errors: roll, pitch against the controller's references, yaw (wrapped) and the
  // position against the setpoint.
  [[nodiscard]] std::array<double, 6> error() const;
  [[nodiscard]] std::array<double, 6> dob_error() const;
  [[nodiscard]] bool mixer_saturated() const {
    return saturation[0] || saturation[1] || saturation[2] || saturation[3];
  }
};

// Why a run counts as diverged at this step ("" if it does not).
[[nodiscard]] std::string divergence_reason(const StepRecord& r);

// Accumulates the metrics of summary.json over [settle_s, end]. A flight that ends (or diverges)
// before settle_s has no sample in that window: its window metrics are NaN, reported as absent
// (null), because an RMS or a maximum over no samples is not zero.
class Metrics {
 public:
  explicit Metrics(double settle_s) : settle_s_(settle_s) {}
  void record(const StepRecord& r);
  void fill(Summary& s) const;

 private:
  double settle_s_;
  std::array<double, 6> sum_sq_{};
  std::array<double, 6> max_abs_{};
  std::array<double, 6> dob_sum_sq_{};
  std::array<double, 4> total_variation_{};
  std::array<double, 4> max_u_{};
  std::array<double, 4> previous_u_{};
  std::uint64_t saturated_{0};
  std::uint64_t tilt_limited_{0};
  std::uint64_t samples_{0};
  std::uint64_t steps_seen_{0};  // before settle_s too: says how far a flight without metrics got
  double last_seen_t_s_{0.0};
  double first_t_s_{0.0};
  double last_t_s_{0.0};
};

// Column names of log.csv, in order (tools/plot_figures.py reads them by name).
[[nodiscard]] std::string log_header();
void write_log_row(std::FILE* out, const StepRecord& r);

// The same columns as one ULog topic (docs/ulog.md, "Topics"): the format's fields
// ("uint64_t timestamp;float x_m;..."), and a row packed in that order.
using StepLogPacker = ulog::Packer<512>;
[[nodiscard]] std::string log_ulog_fields();
void pack_log_row(StepLogPacker& packer, const StepRecord& r);

}  // namespace windhover::sil
