// Synthetic flights for the estimator tests (docs/estimator.md, section 9): an analytic trajectory
// (position, velocity, acceleration as functions of time; attitude from the thrust direction and a
// yaw function, body rates from it by central differences in double precision), from which exact
// IMU, barometer, magnetometer, GNSS (with latency) and motion-capture samples are derived, plus
// seeded white noise at the densities of the parts the project flies:
//   gyro 2.8 mdps/sqrt(Hz), accel 70 ug/sqrt(Hz)  (TDK ICM-42688-P, DS-000347)
//   GNSS 1.5 m CEP horizontal (sigma = CEP / 1.1774 per axis), 2.5 m vertical, 0.05 m/s
//        (u-blox M9 class), 5 Hz
//   barometer 0.1 m, magnetometer 2 mgauss per axis.
// Nothing here allocates while stepping (the no-heap test drives the filter from it).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "firmware/estimation/atmosphere.hpp"
#include "firmware/estimation/eskf.hpp"

namespace windhover::estimation::test {

using Vec3d = Eigen::Matrix<double, 3, 1>;
using Mat3d = Eigen::Matrix<double, 3, 3>;
using Quatd = Eigen::Quaternion<double>;

inline constexpr double kGravity = 9.80665;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

enum class Path { kStatic, kCircle, kFigureEight };

struct Truth {
  Vec3d position_m{Vec3d::Zero()};
  Vec3d velocity_m_s{Vec3d::Zero()};
  Vec3d accel_m_s2{Vec3d::Zero()};
  Quatd attitude{Quatd::Identity()};
  Vec3d body_rate_rad_s{Vec3d::Zero()};
};

// The vehicle's motion. Static: a fixed (possibly tilted) attitude at the origin. Circle: radius
// 5 m at 0.4 rad/s (2 m/s), nose along the track (yaw rate 0.4 rad/s), height 2 m +- 0.3 m.
// Figure-eight: x = 6 sin(0.35 t), y = 3 sin(0.7 t) (up to 2.9 m/s, 1.5 m/s^2), yaw swinging
// +-0.6 rad. Attitude in motion: body z along the specific force (a + g), as a multirotor flies.
struct Trajectory {
  Path path{Path::kStatic};
  double static_roll_rad{0.0};
  double static_pitch_rad{0.0};
  double yaw0_rad{0.0};
  // Moving paths start at rest: the path's own time phi(t) stands still until start_s, then its
  // rate ramps smoothly (smoothstep) from 0 to 1 over ramp_s, so that acceleration is continuous.
  double start_s{0.0};
  double ramp_s{2.0};

  void phase(double t, double& phi, double& phi_dot, double& phi_ddot) const {
    const double u = (t - start_s) / ramp_s;
    if (u <= 0.0) {
      phi = phi_dot = phi_ddot = 0.0;
    } else if (u < 1.0) {
      phi = ramp_s * (u * u * u - 0.5 * u * u * u * u);
      phi_dot = 3.0 * u * u - 2.0 * u * u * u;
      phi_ddot = (6.0 * u - 6.0 * u * u) / ramp_s;
    } else {
      phi = 0.5 * ramp_s + (t - start_s - ramp_s);
      phi_dot = 1.0;
      phi_ddot = 0.0;
    }
  }

  void kinematics(double t, Vec3d& p, Vec3d& v, Vec3d& a) const {
    double phi = 0.0, phi_dot = 0.0, phi_ddot = 0.0;
    phase(t, phi, phi_dot, phi_ddot);
    Vec3d d1 = Vec3d::Zero();
    Vec3d d2 = Vec3d::Zero();
    path_at(phi, p, d1, d2);
    v = d1 * phi_dot;
    a = d2 * phi_dot * phi_dot + d1 * phi_ddot;
  }

  // Position and its first two derivatives with respect to the path's time.
  void path_at(double t, Vec3d& p, Vec3d& v, Vec3d& a) const {
    switch (path) {
      case Path::kStatic:
        p.setZero();
        v.setZero();
        a.setZero();
        return;
      case Path::kCircle: {
        const double r = 5.0, w = 0.4, wz = 0.5;
        p = {r * std::cos(w * t), r * std::sin(w * t), 2.0 + 0.3 * std::sin(wz * t)};
        v = {-r * w * std::sin(w * t), r * w * std::cos(w * t), 0.3 * wz * std::cos(wz * t)};
        a = {-r * w * w * std::cos(w * t), -r * w * w * std::sin(w * t), -0.3 * wz * wz * std::sin(wz * t)};
        return;
      }
      case Path::kFigureEight: {
        const double w = 0.35, wz = 0.3;
        p = {6.0 * std::sin(w * t), 3.0 * std::sin(2.0 * w * t), 2.0 + 0.5 * std::sin(wz * t)};
        v = {6.0 * w * std::cos(w * t), 6.0 * w * std::cos(2.0 * w * t), 0.5 * wz * std::cos(wz * t)};
        a = {-6.0 * w * w * std::sin(w * t), -12.0 * w * w * std::sin(2.0 * w * t), -0.5 * wz * wz * std::sin(wz * t)};
        return;
      }
    }
  }

  [[nodiscard]] double yaw(double t) const {
    double phi = 0.0, phi_dot = 0.0, phi_ddot = 0.0;
    phase(t, phi, phi_dot, phi_ddot);
    switch (path) {
      case Path::kStatic:
        return yaw0_rad;
      case Path::kCircle:
        return yaw0_rad + 0.4 * phi + kPi / 2.0;
      case Path::kFigureEight:
        return yaw0_rad + 0.6 * std::sin(0.25 * phi);
    }
    return 0.0;
  }

  [[nodiscard]] Quatd attitude(double t) const {
    const double psi = yaw(t);
    if (path == Path::kStatic) {
      return Quatd(Eigen::AngleAxisd(psi, Vec3d::UnitZ())) *
             Quatd(Eigen::AngleAxisd(static_pitch_rad, Vec3d::UnitY())) *
             Quatd(Eigen::AngleAxisd(static_roll_rad, Vec3d::UnitX()));
    }
    Vec3d p, v, a;
    kinematics(t, p, v, a);
    // Body z along the specific force; body x as close to the heading psi as z allows.
    const Vec3d z = (a + Vec3d(0.0, 0.0, kGravity)).normalized();
    const Vec3d heading(std::cos(psi), std::sin(psi), 0.0);
    const Vec3d y = z.cross(heading).normalized();
    const Vec3d x = y.cross(z);
    Mat3d r;
    r.col(0) = x;
    r.col(1) = y;
    r.col(2) = z;
    return Quatd(r).normalized();
  }

  [[nodiscard]] Truth at(double t) const {
    Truth s;
    kinematics(t, s.position_m, s.velocity_m_s, s.accel_m_s2);
    s.attitude = attitude(t);
    // Body rate: omega = Log(q(t-h)^-1 q(t+h)) / 2h, exact to O(h^2) (h = 1e-5 s: ~1e-10 rad/s).
    constexpr double h = 1.0e-5;
    const Quatd dq = attitude(t - h).conjugate() * attitude(t + h);
    const Eigen::AngleAxisd aa(dq.normalized());
    s.body_rate_rad_s = aa.axis() * aa.angle() / (2.0 * h);
    return s;
  }
};

struct NoiseModel {
  double gyro_density_rad_s_sqrt_hz{2.8e-3 * kDegToRad};  // 2.8 mdps/sqrt(Hz)
  double accel_density_m_s2_sqrt_hz{70e-6 * kGravity};    // 70 ug/sqrt(Hz)
  double baro_noise_m{0.1};
  double mag_noise_gauss{0.002};
  double gnss_horizontal_m{1.5 / 1.1774};  // 1.5 m CEP
  double gnss_vertical_m{2.5};
  double gnss_speed_m_s{0.05};
  double ext_position_m{0.005};
  double ext_yaw_rad{0.01};
};

struct SensorSetup {
  double imu_rate_hz{1000.0};
  double baro_rate_hz{50.0};
  double mag_rate_hz{50.0};
  double gnss_rate_hz{5.0};
  double gnss_latency_s{0.0};
  bool mag_enabled{true};
  bool baro_enabled{true};
  bool gnss_enabled{true};
  bool gnss_time_of_fix_at_arrival{false};  // report the arrival as the fix time (no compensation)
  bool ext_enabled{false};
  double ext_rate_hz{50.0};
  double ext_latency_s{0.02};
  Vec3d gyro_bias_rad_s{Vec3d::Zero()};
  Vec3d accel_bias_m_s2{Vec3d::Zero()};
  double origin_altitude_m{400.0};  // ISA height of the local origin: the true baro offset
  double declination_rad{5.0 * kDegToRad};
  double mag_horizontal_gauss{0.2};
  double mag_vertical_gauss{-0.45};    // z up: a northern-hemisphere field points down
  Vec3d gnss_offset_m{Vec3d::Zero()};  // added to GNSS positions (glitch tests change it)
};

// The filter configuration that matches NoiseModel and SensorSetup (the tests that check
// consistency need the filter to assume the noise the simulation makes).
inline EskfConfig matching_config(const SensorSetup& setup, const NoiseModel& noise) {
  EskfConfig c;
  c.gyro_noise_density_rad_s_sqrt_hz = static_cast<float>(noise.gyro_density_rad_s_sqrt_hz);
  c.accel_noise_density_m_s2_sqrt_hz = static_cast<float>(noise.accel_density_m_s2_sqrt_hz);
  c.baro_height_noise_m = static_cast<float>(noise.baro_noise_m);
  c.mag_heading_noise_rad = static_cast<float>(noise.mag_noise_gauss / setup.mag_horizontal_gauss);
  c.mag_declination_rad = static_cast<float>(setup.declination_rad);
  return c;
}

// Steps a trajectory in IMU ticks and hands each sensor's samples to the filter in arrival order.
class Flight {
 public:
  Flight(const Trajectory& trajectory, const SensorSetup& setup, const NoiseModel& noise, std::uint64_t seed)
      : trajectory_(trajectory), setup_(setup), noise_(noise), rng_(seed) {}

  [[nodiscard]] double time_s() const { return static_cast<double>(tick_) / setup_.imu_rate_hz; }
  [[nodiscard]] std::uint64_t time_us() const { return to_us(time_s()); }
  [[nodiscard]] Truth truth() const { return trajectory_.at(time_s()); }
  SensorSetup& setup() { return setup_; }
  [[nodiscard]] const SensorSetup& setup() const { return setup_; }

  // The error of the GNSS positions delivered so far (RMS of |z - p_true|), for comparison.
  [[nodiscard]] double gnss_error_rms_m() const {
    return gnss_count_ > 0 ? std::sqrt(gnss_error_sq_sum_ / static_cast<double>(gnss_count_)) : 0.0;
  }

  // The next IMU sample (interval (t - dt, t], values at mid-interval) and the other samples due
  // by then, handed to the filter in arrival order. Filter: Eskf, or anything with its add_*()
  // and aligned() (the board test's recorder wraps one).
  template <typename Filter = Eskf>
  void step(Filter& eskf) {
    ++tick_;
    const double dt = 1.0 / setup_.imu_rate_hz;
    const double t = time_s();
    const Truth mid = trajectory_.at(t - 0.5 * dt);
    hal::ImuSample imu;
    imu.timestamp_us = to_us(t);
    imu.sequence = static_cast<std::uint32_t>(tick_);
    imu.valid = true;
    imu.dt_s = static_cast<float>(dt);
    const Vec3d f = mid.attitude.conjugate() * (mid.accel_m_s2 + Vec3d(0.0, 0.0, kGravity));
    const double gyro_sigma = noise_.gyro_density_rad_s_sqrt_hz / std::sqrt(dt);
    const double accel_sigma = noise_.accel_density_m_s2_sqrt_hz / std::sqrt(dt);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      imu.gyro_rad_s[k] =
          static_cast<float>(mid.body_rate_rad_s(i) + setup_.gyro_bias_rad_s(i) + gyro_sigma * normal());
      imu.accel_m_s2[k] = static_cast<float>(f(i) + setup_.accel_bias_m_s2(i) + accel_sigma * normal());
    }
    last_imu_ = imu;
    if (imu_enabled) {
      hook(true);
      eskf.add_imu(imu);
      hook(false);
    }
    if (due(t, setup_.baro_rate_hz, next_baro_) && setup_.baro_enabled) {
      const Truth s = trajectory_.at(t);
      hal::BaroSample b;
      b.timestamp_us = to_us(t);
      b.valid = true;
      b.temperature_K = 300.0F;
      const double h = setup_.origin_altitude_m + s.position_m.z() + noise_.baro_noise_m * normal();
      b.pressure_Pa = isa_pressure_Pa(static_cast<float>(h));
      hook(true);
      eskf.add_baro(b);
      hook(false);
    }
    if (due(t, setup_.mag_rate_hz, next_mag_) && (setup_.mag_enabled || !eskf.aligned())) {
      const Truth s = trajectory_.at(t);
      const double d = setup_.declination_rad;
      const Vec3d field_world(setup_.mag_horizontal_gauss * std::cos(-d), setup_.mag_horizontal_gauss * std::sin(-d),
                              setup_.mag_vertical_gauss);
      const Vec3d body = s.attitude.conjugate() * field_world;
      hal::MagSample m;
      m.timestamp_us = to_us(t);
      m.valid = true;
      for (int i = 0; i < 3; ++i) {
        m.field_gauss[static_cast<std::size_t>(i)] = static_cast<float>(body(i) + noise_.mag_noise_gauss * normal());
      }
      hook(true);
      eskf.add_mag(m);
      hook(false);
    }
    // GNSS: measured on its own grid, delivered gnss_latency_s later.
    if (setup_.gnss_enabled) {
      const double fix_t = static_cast<double>(next_gnss_) / setup_.gnss_rate_hz;
      if (fix_t + setup_.gnss_latency_s <= t + 1e-9) {
        const Truth s = trajectory_.at(fix_t);
        hal::GnssSample g;
        g.timestamp_us = to_us(t);
        g.fix_time_us = setup_.gnss_time_of_fix_at_arrival ? g.timestamp_us : to_us(fix_t);
        g.sequence = static_cast<std::uint32_t>(next_gnss_);
        g.valid = true;
        g.fix_type = hal::GnssFixType::k3D;
        g.satellites = 14;
        const Vec3d noise_p(noise_.gnss_horizontal_m * normal(), noise_.gnss_horizontal_m * normal(),
                            noise_.gnss_vertical_m * normal());
        const Vec3d z = s.position_m + noise_p + setup_.gnss_offset_m;
        gnss_error_sq_sum_ += noise_p.squaredNorm();
        ++gnss_count_;
        for (int i = 0; i < 3; ++i) {
          const auto k = static_cast<std::size_t>(i);
          g.position_m[k] = static_cast<float>(z(i));
          g.velocity_m_s[k] = static_cast<float>(s.velocity_m_s(i) + noise_.gnss_speed_m_s * normal());
        }
        g.horizontal_accuracy_m = static_cast<float>(noise_.gnss_horizontal_m);
        g.vertical_accuracy_m = static_cast<float>(noise_.gnss_vertical_m);
        g.speed_accuracy_m_s = static_cast<float>(noise_.gnss_speed_m_s);
        hook(true);
        eskf.add_gnss(g);
        hook(false);
        ++next_gnss_;
      }
    } else {
      // Keep the grid moving so that GNSS resumes on time when re-enabled.
      while ((static_cast<double>(next_gnss_) / setup_.gnss_rate_hz) + setup_.gnss_latency_s <= t) {
        ++next_gnss_;
      }
    }
    if (setup_.ext_enabled) {
      const double meas_t = static_cast<double>(next_ext_) / setup_.ext_rate_hz;
      if (meas_t + setup_.ext_latency_s <= t + 1e-9) {
        const Truth s = trajectory_.at(meas_t);
        hal::ExtPositionSample e;
        e.timestamp_us = to_us(t);
        e.measurement_time_us = to_us(meas_t);
        e.valid = true;
        for (int i = 0; i < 3; ++i) {
          const auto k = static_cast<std::size_t>(i);
          e.position_m[k] = static_cast<float>(s.position_m(i) + noise_.ext_position_m * normal());
          e.position_std_m[k] = static_cast<float>(noise_.ext_position_m);
        }
        const Mat3d r = s.attitude.toRotationMatrix();
        e.yaw_rad = static_cast<float>(std::atan2(r(1, 0), r(0, 0)) + noise_.ext_yaw_rad * normal());
        e.yaw_std_rad = static_cast<float>(noise_.ext_yaw_rad);
        e.yaw_valid = true;
        hook(true);
        eskf.add_ext_position(e);
        hook(false);
        ++next_ext_;
      }
    }
  }

  template <typename Filter = Eskf>
  void run_for(Filter& eskf, double seconds) {
    const auto steps = static_cast<std::uint64_t>(std::llround(seconds * setup_.imu_rate_hz));
    for (std::uint64_t i = 0; i < steps; ++i) {
      step(eskf);
    }
  }

  [[nodiscard]] const hal::ImuSample& last_imu() const { return last_imu_; }
  bool imu_enabled{true};
  // Called with true before and false after every call into the filter (the no-heap test counts
  // allocations only inside them).
  void (*counting_hook)(bool){nullptr};

  static std::uint64_t to_us(double t_s) { return static_cast<std::uint64_t>(std::llround(t_s * 1e6)); }

 private:
  bool due(double t, double rate_hz, std::uint64_t& next) const {
    if (static_cast<double>(next) / rate_hz <= t + 1e-9) {
      ++next;
      return true;
    }
    return false;
  }
  double normal() { return normal_(rng_); }
  void hook(bool on) const {
    if (counting_hook != nullptr) {
      counting_hook(on);
    }
  }

  Trajectory trajectory_;
  SensorSetup setup_;
  NoiseModel noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uint64_t tick_{0};
  std::uint64_t next_baro_{0};
  std::uint64_t next_mag_{0};
  std::uint64_t next_gnss_{1};
  std::uint64_t next_ext_{1};
  double gnss_error_sq_sum_{0.0};
  std::uint64_t gnss_count_{0};
  hal::ImuSample last_imu_{};
};

// The true error state dx = x_true (-) x_estimated, in the filter's definition (local angle).
inline Eigen::Matrix<double, kErrorStateCount, 1> true_error(const Truth& truth, const SensorSetup& setup,
                                                             const NominalState& x) {
  Eigen::Matrix<double, kErrorStateCount, 1> e;
  e.segment<3>(err::kPos) = truth.position_m - x.position_m.cast<double>();
  e.segment<3>(err::kVel) = truth.velocity_m_s - x.velocity_m_s.cast<double>();
  const Quatd dq = x.attitude.cast<double>().conjugate() * truth.attitude;
  const Eigen::AngleAxisd aa(dq.normalized());
  double angle = aa.angle();
  Vec3d axis = aa.axis();
  if (angle > kPi) {
    angle -= 2.0 * kPi;
  }
  e.segment<3>(err::kTheta) = axis * angle;
  e.segment<3>(err::kGyroBias) = setup.gyro_bias_rad_s - x.gyro_bias_rad_s.cast<double>();
  e.segment<3>(err::kAccelBias) = setup.accel_bias_m_s2 - x.accel_bias_m_s2.cast<double>();
  e(err::kBaro) = setup.origin_altitude_m - static_cast<double>(x.baro_offset_m);
  return e;
}

// Euler-angle errors (estimate - truth), wrapped, in degrees.
inline Vec3d euler_error_deg(const Truth& truth, const NominalState& x) {
  const Vec3f est = euler_zyx(x.attitude);
  const Vec3f tru = euler_zyx(truth.attitude.cast<float>());
  Vec3d e;
  for (int i = 0; i < 3; ++i) {
    e(i) = static_cast<double>(wrap_pi(est(i) - tru(i))) / kDegToRad;
  }
  return e;
}

// Running RMS of attitude, velocity and position errors.
struct ErrorStats {
  double roll_sq{0}, pitch_sq{0}, yaw_sq{0}, vel_sq{0}, pos_sq{0};
  std::uint64_t n{0};
  void add(const Truth& truth, const NominalState& x) {
    const Vec3d e = euler_error_deg(truth, x);
    roll_sq += e(0) * e(0);
    pitch_sq += e(1) * e(1);
    yaw_sq += e(2) * e(2);
    vel_sq += (truth.velocity_m_s - x.velocity_m_s.cast<double>()).squaredNorm();
    pos_sq += (truth.position_m - x.position_m.cast<double>()).squaredNorm();
    ++n;
  }
  [[nodiscard]] double rms(double sq) const { return n > 0 ? std::sqrt(sq / static_cast<double>(n)) : 0.0; }
  [[nodiscard]] double roll_deg() const { return rms(roll_sq); }
  [[nodiscard]] double pitch_deg() const { return rms(pitch_sq); }
  [[nodiscard]] double yaw_deg() const { return rms(yaw_sq); }
  [[nodiscard]] double velocity_m_s() const { return rms(vel_sq); }
  [[nodiscard]] double position_m() const { return rms(pos_sq); }
};

}  // namespace windhover::estimation::test

namespace windhover::estimation::test {

// A filter configured to match the simulation, flown from power-up (alignment included).
struct Scenario {
  Trajectory trajectory{};
  SensorSetup setup{};
  NoiseModel noise{};
  std::uint64_t seed{1};
};

struct Scored {
  ErrorStats errors{};
  double gnss_error_rms_m{0.0};
  bool aligned{false};
  Health health{};
};

// Flies `duration_s`, scoring the errors every IMU step from `score_from_s` on.
inline Scored fly(const Scenario& sc, double duration_s, double score_from_s, Eskf& eskf,
                  EskfConfig config_override = EskfConfig{}, bool use_override = false) {
  const EskfConfig config = use_override ? config_override : matching_config(sc.setup, sc.noise);
  Scored out;
  if (!eskf.configure(config).ok()) {
    return out;
  }
  Flight flight(sc.trajectory, sc.setup, sc.noise, sc.seed);
  const auto steps = static_cast<std::uint64_t>(std::llround(duration_s * sc.setup.imu_rate_hz));
  for (std::uint64_t i = 0; i < steps; ++i) {
    flight.step(eskf);
    if (flight.time_s() >= score_from_s && eskf.aligned()) {
      out.errors.add(flight.truth(), eskf.state());
    }
  }
  out.gnss_error_rms_m = flight.gnss_error_rms_m();
  out.aligned = eskf.aligned();
  out.health = eskf.health(flight.time_us());
  return out;
}

}  // namespace windhover::estimation::test
