#include "sil/sim/closed_loop.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "firmware/control/esc_map.hpp"
#include "firmware/control/euler_kinematics.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/rotor_model.hpp"
#include "sil/plant/wind.hpp"

namespace windhover::sil {
namespace {

// RK4 on this plant is accurate far beyond what the metrics resolve at 1 ms (its fastest pole, the
// rotor's, times 1 ms is below 0.1), so the plant step is the control period or an integer part of it.
constexpr double kMaxPlantStep_s = 1.0e-3;
constexpr double kDivergedPositionError_m = 20.0;
constexpr double kDivergedTilt_rad = 1.4;  // 80 deg

}  // namespace

WindParams scenario_wind() {
  WindParams w;
  w.steady_m_s = {1.5, 0.5, 0.0};
  DiscreteGust g1;
  g1.start_time_s = 6.0;
  g1.length_m = 3.0;
  g1.amplitude_m_s = 3.0;
  g1.direction = {1.0, 0.0, 0.0};
  g1.hold_length_m = 2.0;
  DiscreteGust g2;
  g2.start_time_s = 14.0;
  g2.length_m = 2.0;
  g2.amplitude_m_s = 3.0;
  g2.direction = {0.0, 1.0, 0.2};
  DiscreteGust g3;
  g3.start_time_s = 22.0;
  g3.length_m = 3.0;
  g3.amplitude_m_s = 4.0;
  g3.direction = {-1.0, 1.0, 0.0};
  g3.hold_length_m = 1.0;
  w.gusts = {g1, g2, g3};
  w.turbulence.wind_speed_at_20ft_m_s = kW20Light_m_s;
  w.turbulence.altitude_m = 10.0;
  w.center_of_pressure_body_m = {0.0, 0.0, 0.02};
  return w;
}

namespace {

std::unique_ptr<DisturbanceModel> make_disturbance(const ScenarioSpec& s, const std::optional<WindParams>& wind,
                                                   const control::VehicleParams<double>& truth, std::uint64_t seed) {
  switch (s.disturbance) {
    case DisturbanceKind::kNone:
      return std::make_unique<NoDisturbance>();
    case DisturbanceKind::kPaper:
      return std::make_unique<PaperDisturbance>();
    case DisturbanceKind::kConstant: {
      const auto& c = s.constant_disturbance;
      return std::make_unique<ConstantDisturbance>(GeneralizedForces{c[0], c[1], c[2], c[3], c[4], c[5]});
    }
    case DisturbanceKind::kWind:
      return std::make_unique<WindDisturbance>(wind.value_or(scenario_wind()), truth, seed);
  }
  return nullptr;
}

control::VehicleParams<float> controller_model(const control::VehicleParams<double>& p) { return p.cast<float>(); }

// Accumulates the metrics of summary.json over [settle_s, end].
class Metrics {
 public:
  explicit Metrics(double settle_s) : settle_s_(settle_s) {}

  void record(double t_s, const std::array<double, 6>& error, const std::array<double, 6>& dob_error,
              const std::array<double, 4>& u, bool saturated, bool tilt_limited) {
    if (t_s < settle_s_) {
      return;
    }
    for (std::size_t i = 0; i < 6; ++i) {
      sum_sq_[i] += error[i] * error[i];
      max_abs_[i] = std::max(max_abs_[i], std::fabs(error[i]));
      dob_sum_sq_[i] += dob_error[i] * dob_error[i];
    }
    for (std::size_t i = 0; i < 4; ++i) {
      if (samples_ > 0) {
        total_variation_[i] += std::fabs(u[i] - previous_u_[i]);
      }
      max_u_[i] = std::max(max_u_[i], std::fabs(u[i]));
    }
    previous_u_ = u;
    saturated_ += saturated ? 1U : 0U;
    tilt_limited_ += tilt_limited ? 1U : 0U;
    if (samples_ == 0) {
      first_t_s_ = t_s;
    }
    last_t_s_ = t_s;
    ++samples_;
  }

  void fill(Summary& s) const {
    const double n = std::max<double>(1.0, static_cast<double>(samples_));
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
  double first_t_s_{0.0};
  double last_t_s_{0.0};
};

// The true generalized disturbance F1..F6 (eq. 6) that the controller's nominal model misses, at
// the plant's current state: computed from the true accelerations and the wrench actually applied.
std::array<double, 6> true_disturbance(const Plant& plant, const control::VehicleParams<double>& nominal) {
  const std::array<double, 4> wrench = plant.applied_wrench();
  const double gyro = nominal.rotor_inertia_kg_m2 * gyro_speed_rad_s(plant.state().rotor_speed_rad_s);
  const GeneralizedForces f = nominal_model_residual(nominal, plant.state(), plant.euler_accel_rad_s2(),
                                                     plant.linear_accel_m_s2(), wrench, gyro);
  return {f.roll_Nm, f.pitch_Nm, f.yaw_Nm, f.z_N, f.x_N, f.y_N};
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

void write_log_row(std::FILE* out, double t, const PlantState& x, const control::Setpoint& sp,
                   const control::CascadeStatus& st, const control::CascadeOutput& cmd,
                   const std::array<double, 4>& u_applied, const std::array<double, 6>& f_true,
                   const std::array<double, 6>& error) {
  CsvRow row;
  row.add_time(t);
  for (int i = 0; i < 3; ++i) row.add(x.position_m(i));
  for (int i = 0; i < 3; ++i) row.add(x.velocity_m_s(i));
  for (int i = 0; i < 3; ++i) row.add(x.attitude_rad(i));
  for (int i = 0; i < 3; ++i) row.add(x.euler_rate_rad_s(i));
  row.add(static_cast<double>(sp.x.pos));
  row.add(static_cast<double>(sp.y.pos));
  row.add(static_cast<double>(sp.z.pos));
  for (int i = 0; i < 3; ++i) row.add(static_cast<double>(st.attitude_ref_rad(i)));
  for (double e : error) row.add(e);
  for (double u : u_applied) row.add(u);
  row.add(static_cast<double>(cmd.demand.roll_Nm));
  row.add(static_cast<double>(cmd.demand.pitch_Nm));
  row.add(static_cast<double>(cmd.demand.yaw_Nm));
  row.add(static_cast<double>(cmd.demand.thrust_N));
  for (double f : f_true) row.add(f);
  for (float f : st.disturbance_estimate) row.add(static_cast<double>(f));
  for (const auto& ch : st.channel) row.add(static_cast<double>(ch.theta_hat));
  for (const auto& ch : st.channel) row.add(static_cast<double>(ch.eta_hat));
  for (const auto& ch : st.channel) row.add(static_cast<double>(ch.surface));
  for (double w : x.rotor_speed_rad_s) row.add(w);
  for (float w : cmd.mixer.rotor_speed_rad_s) row.add(static_cast<double>(w));
  const auto& s = cmd.mixer.saturation;
  for (bool flag : {s.roll, s.pitch, s.yaw, s.thrust, st.tilt_limited}) row.add(flag ? 1.0 : 0.0);
  row.write(out);
}

}  // namespace

int default_substeps(double rate_hz) {
  return std::max(1, static_cast<int>(std::ceil(1.0 / (rate_hz * kMaxPlantStep_s) - 1e-9)));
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

Summary run_closed_loop(const RunConfig& cfg, std::FILE* log_csv) {
  const ScenarioSpec& sc = cfg.scenario;
  MismatchSpec mismatch = cfg.mismatch;
  const double scenario_factor = 1.0 + sc.mismatch;
  mismatch.mass *= scenario_factor;
  mismatch.inertia_x *= scenario_factor;
  mismatch.inertia_y *= scenario_factor;
  mismatch.inertia_z *= scenario_factor;
  const control::VehicleParams<double> truth = apply_mismatch(cfg.airframe, mismatch);

  const control::VehicleParams<float> model = controller_model(cfg.airframe);
  const auto rate = static_cast<float>(cfg.rate_hz);
  const std::unique_ptr<FlightController> controller =
      cfg.make_controller ? cfg.make_controller(model, rate) : std::make_unique<CascadeController>(model, cfg.gains, rate);

  const int substeps = cfg.substeps > 0 ? cfg.substeps : default_substeps(cfg.rate_hz);
  const std::unique_ptr<DisturbanceModel> disturbance = make_disturbance(sc, cfg.wind, truth, cfg.seed);
  Plant plant(truth, sc.fidelity, substeps, disturbance.get());
  plant.reset(hover_state(truth, sc.initial_position_m, 0.0));
  SensorModel sensors(cfg.noise, cfg.delay_steps, cfg.seed, sc.fidelity);

  Summary summary;
  summary.scenario = sc.name;
  summary.airframe = cfg.airframe_name;
  summary.gains = cfg.gains_name;
  summary.fidelity = sc.fidelity == Fidelity::kNominal ? "nominal" : "full";
  summary.control_rate_hz = cfg.rate_hz;
  summary.plant_substeps = substeps;
  summary.duration_s = cfg.duration_s;
  summary.settle_s = std::min(sc.settle_s, cfg.duration_s);
  summary.seed = cfg.seed;

  Metrics metrics(summary.settle_s);
  const double dt_s = 1.0 / cfg.rate_hz;
  const auto steps = static_cast<std::uint64_t>(std::llround(cfg.duration_s * cfg.rate_hz));
  const std::uint64_t log_every =
      cfg.log_rate_hz > 0.0 ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(cfg.rate_hz / cfg.log_rate_hz)))
                            : 0;
  if (log_csv != nullptr && log_every > 0) {
    std::fprintf(log_csv, "%s\n", log_header().c_str());
  }
  std::array<double, 6> f_true = true_disturbance(plant, cfg.airframe);

  const auto start = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  for (; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    const PlantState& x = plant.state();
    const control::Setpoint sp = app::mission_setpoint(sc.mission, static_cast<float>(t));
    const control::CascadeOutput& out = controller->step(sensors.measure(x), sp);
    const control::CascadeStatus& st = controller->status();

    ActuatorInput input;
    if (sc.fidelity == Fidelity::kNominal) {
      const control::Wrench& u = out.mixer.achieved;
      input.wrench = {static_cast<double>(u.roll_Nm), static_cast<double>(u.pitch_Nm),
                      static_cast<double>(u.yaw_Nm), static_cast<double>(u.thrust_N)};
    } else {
      for (std::size_t i = 0; i < 4; ++i) {
        input.throttle[i] = static_cast<double>(control::EscMap::throttle_from_raw(out.esc_raw[i]));
      }
    }

    // Tracking errors against the truth: attitude against the cascade's (filtered) references.
    const std::array<double, 6> error{
        x.attitude_rad(0) - static_cast<double>(st.attitude_ref_rad(0)),
        x.attitude_rad(1) - static_cast<double>(st.attitude_ref_rad(1)),
        static_cast<double>(control::wrap_pi(static_cast<float>(x.attitude_rad(2) - static_cast<double>(sp.yaw.pos)))),
        x.position_m(2) - static_cast<double>(sp.z.pos),
        x.position_m(0) - static_cast<double>(sp.x.pos),
        x.position_m(1) - static_cast<double>(sp.y.pos)};
    std::array<double, 6> dob_error{};
    for (std::size_t i = 0; i < 6; ++i) {
      dob_error[i] = static_cast<double>(st.disturbance_estimate[i]) - f_true[i];
    }
    const std::array<double, 4> u_applied = plant.fidelity() == Fidelity::kNominal
                                                ? input.wrench
                                                : plant.applied_wrench();
    metrics.record(t, error, dob_error, u_applied, out.mixer.saturation.any(), st.tilt_limited);
    if (log_csv != nullptr && log_every > 0 && k % log_every == 0) {
      write_log_row(log_csv, t, x, sp, st, out, u_applied, f_true, error);
    }

    // Divergence: non-finite state, far from the reference, or tilted beyond recovery.
    const double pos_err = std::sqrt(error[3] * error[3] + error[4] * error[4] + error[5] * error[5]);
    const double tilt = std::acos(std::clamp(std::cos(x.attitude_rad(0)) * std::cos(x.attitude_rad(1)), -1.0, 1.0));
    if (!std::isfinite(pos_err) || !std::isfinite(tilt) || !x.attitude_rad.allFinite()) {
      summary.diverged_reason = "state is not finite";
    } else if (pos_err > kDivergedPositionError_m) {
      summary.diverged_reason = "position error above 20 m";
    } else if (tilt > kDivergedTilt_rad) {
      summary.diverged_reason = "tilt above 80 deg";
    }
    if (!summary.diverged_reason.empty()) {
      summary.diverged = true;
      summary.diverged_at_s = t;
      break;
    }

    plant.step(input, dt_s);
    f_true = true_disturbance(plant, cfg.airframe);
  }
  const auto stop = std::chrono::steady_clock::now();

  metrics.fill(summary);
  for (std::size_t i = 0; i < 6; ++i) {
    summary.eta_hat_final[i] = static_cast<double>(controller->status().channel[i].eta_hat);
    summary.theta_hat_final[i] = static_cast<double>(controller->status().channel[i].theta_hat);
  }
  summary.steps = k;
  summary.wall_time_s = std::chrono::duration<double>(stop - start).count();
  const double simulated_s = static_cast<double>(k) * dt_s;
  summary.realtime_factor = summary.wall_time_s > 0.0 ? simulated_s / summary.wall_time_s : 0.0;
  return summary;
}

}  // namespace windhover::sil
