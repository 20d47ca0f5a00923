#include "sil/plant/raw_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace windhover::sil {
namespace {

constexpr double kUsPerS = 1e6;

// Streams of the scenario seed (random.hpp): the turn-on biases, then one per sensor.
constexpr std::uint64_t kStreamBias = 101;
constexpr std::uint64_t kStreamImu = 102;
constexpr std::uint64_t kStreamBaro = 103;
constexpr std::uint64_t kStreamMag = 104;
constexpr std::uint64_t kStreamGnss = 105;
constexpr std::uint64_t kStreamExt = 106;

std::uint64_t period_us(double rate_hz) { return static_cast<std::uint64_t>(std::llround(kUsPerS / rate_hz)); }

std::array<float, 3> to_float3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// ISA troposphere pressure at a height above mean sea level (ISO 2533; the estimator's inverse is
// firmware/estimation/atmosphere.hpp), in double so that the sensor's own noise dominates.
double isa_pressure_Pa(double height_m) {
  constexpr double kT0OverL_m = 288.15 / 0.0065;
  constexpr double kP0_Pa = 101325.0;
  constexpr double kExponent = 0.190263;
  return kP0_Pa * std::pow(1.0 - height_m / kT0OverL_m, 1.0 / kExponent);
}

// The mean of cos(phi) over an interval in which phi moves linearly from a to b (exact; the
// rotor's speed is taken as constant over one IMU interval).
double mean_cos(double a, double b) {
  const double d = b - a;
  return std::abs(d) < 1e-9 ? std::cos(a) : (std::sin(b) - std::sin(a)) / d;
}
double mean_sin(double a, double b) {
  const double d = b - a;
  return std::abs(d) < 1e-9 ? std::sin(a) : (std::cos(a) - std::cos(b)) / d;
}

}  // namespace

const char* fault_sensor_name(FaultSensor sensor) {
  switch (sensor) {
    case FaultSensor::kBaro:
      return "baro";
    case FaultSensor::kMag:
      return "mag";
    case FaultSensor::kGnss:
      return "gnss";
    case FaultSensor::kExt:
      return "ext";
    case FaultSensor::kImu:
      break;
  }
  return "imu";
}

const char* fault_kind_name(FaultKind kind) {
  switch (kind) {
    case FaultKind::kStuck:
      return "stuck";
    case FaultKind::kLost:
      return "lost";
    case FaultKind::kOffset:
      return "offset";
    case FaultKind::kNoise:
      return "noise";
    case FaultKind::kNone:
      break;
  }
  return "none";
}

const SensorFault* RawSensorModel::fault_at(FaultSensor sensor, std::uint64_t t_us) const {
  const double t_s = static_cast<double>(t_us) / kUsPerS;
  for (const SensorFault& f : params_.faults) {
    if (f.kind != FaultKind::kNone && f.sensor == sensor && t_s >= f.start_s &&
        (f.duration_s == 0.0 || t_s < f.start_s + f.duration_s)) {
      return &f;
    }
  }
  return nullptr;
}

double RawSensorModel::noise_scale(const SensorFault* f) {
  return f != nullptr && f->kind == FaultKind::kNoise ? f->magnitude : 1.0;
}

namespace {
void add_offset(hal::ImuSample& s, double m) { s.gyro_rad_s[0] += static_cast<float>(m); }
void add_offset(hal::BaroSample& s, double m) { s.pressure_Pa += static_cast<float>(m); }
void add_offset(hal::MagSample& s, double m) { s.field_gauss[0] += static_cast<float>(m); }
void add_offset(hal::GnssSample& s, double m) { s.position_m[0] += static_cast<float>(m); }
void add_offset(hal::ExtPositionSample& s, double m) { s.position_m[0] += static_cast<float>(m); }

// A stuck sensor repeats its readings; its time, sequence and (for the late sensors) the
// measurement time stay those of the new sample.
void keep_readings(hal::ImuSample& s, const hal::ImuSample& good) {
  s.gyro_rad_s = good.gyro_rad_s;
  s.accel_m_s2 = good.accel_m_s2;
}
void keep_readings(hal::BaroSample& s, const hal::BaroSample& good) {
  s.pressure_Pa = good.pressure_Pa;
  s.temperature_K = good.temperature_K;
}
void keep_readings(hal::MagSample& s, const hal::MagSample& good) { s.field_gauss = good.field_gauss; }
void keep_readings(hal::GnssSample& s, const hal::GnssSample& good) {
  s.position_m = good.position_m;
  s.velocity_m_s = good.velocity_m_s;
}
void keep_readings(hal::ExtPositionSample& s, const hal::ExtPositionSample& good) {
  s.position_m = good.position_m;
  s.yaw_rad = good.yaw_rad;
}
}  // namespace

template <typename Sample>
bool RawSensorModel::apply_fault(const SensorFault* f, Sample& sample, Sample& last_good, bool& have_good) {
  const FaultKind kind = f != nullptr ? f->kind : FaultKind::kNone;
  if (kind == FaultKind::kLost) {
    return false;
  }
  if (kind == FaultKind::kStuck && have_good) {
    keep_readings(sample, last_good);
    return true;
  }
  if (kind == FaultKind::kOffset) {
    add_offset(sample, f->magnitude);
    return true;
  }
  last_good = sample;
  have_good = true;
  return true;
}

const char* profile_name(SensorProfile profile) { return profile == SensorProfile::kIndoor ? "indoor" : "outdoor"; }

Eigen::Quaterniond attitude_quaternion(const Eigen::Vector3d& euler_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(euler_rad.z(), Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(euler_rad.y(), Eigen::Vector3d::UnitY())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(euler_rad.x(), Eigen::Vector3d::UnitX()));
}

RawSensorModel::RawSensorModel(const RawSensorParams& params, double gravity_m_s2, std::uint64_t seed)
    : params_(params), gravity_m_s2_(gravity_m_s2), seed_(seed) {
  for_each_raw_sensor_field(params_, [](const char* key, const double& v, double min, double max) {
    if (!std::isfinite(v) || v < min || v > max) {
      throw std::invalid_argument(std::string("sensor parameter '") + key + "' = " + std::to_string(v) +
                                  " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
  });
  for (const SensorFault& f : params_.faults) {
    if (f.kind == FaultKind::kNone) {
      continue;
    }
    const std::string name = std::string("sensor fault ") + fault_sensor_name(f.sensor) + ":" + fault_kind_name(f.kind);
    if (!std::isfinite(f.start_s) || f.start_s < 0.0 || !std::isfinite(f.duration_s) || f.duration_s < 0.0) {
      throw std::invalid_argument(name + ": start and duration must be times >= 0 s");
    }
    if (!std::isfinite(f.magnitude) || (f.kind == FaultKind::kNoise && f.magnitude < 0.0)) {
      throw std::invalid_argument(name + ": the magnitude must be finite (a noise factor >= 0)");
    }
  }
  if (!(gravity_m_s2 > 0.0)) {
    throw std::invalid_argument("sensor model: gravity must be positive");
  }
  // World field: horizontal part toward magnetic north, declination east of true north (east is
  // -y here), dipping below the horizon by the inclination (down is -z).
  const MagModelParams& m = params_.mag;
  const double h = m.field_strength_gauss * std::cos(m.inclination_rad);
  field_world_ = {h * std::cos(m.declination_rad), -h * std::sin(m.declination_rad),
                  -m.field_strength_gauss * std::sin(m.inclination_rad)};
  reset();
}

Eigen::Vector3d RawSensorModel::normal3(Rng& rng, double sigma) {
  const double x = rng.normal();
  const double y = rng.normal();
  const double z = rng.normal();
  return {sigma * x, sigma * y, sigma * z};  // drawn in x, y, z order on every compiler
}

void RawSensorModel::reset() {
  // Turn-on biases: uniform within the datasheet's offset limits, one draw per axis; the
  // accelerometer's within its calibration residual when it has been calibrated.
  Rng bias(seed_, kStreamBias);
  const double accel_max = params_.imu.accel_calibration_residual_max_m_s2 > 0.0
                               ? params_.imu.accel_calibration_residual_max_m_s2
                               : params_.imu.accel_turn_on_bias_max_m_s2;
  for (int i = 0; i < 3; ++i) {
    gyro_bias_(i) = params_.imu.gyro_turn_on_bias_max_rad_s * (2.0 * bias.uniform() - 1.0);
    accel_bias_(i) = accel_max * (2.0 * bias.uniform() - 1.0);
  }
  for (double& phase : rotor_phase_rad_) {
    phase = 2.0 * std::numbers::pi * bias.uniform();
  }
  imu_rng_.reseed(seed_, kStreamImu);
  baro_rng_.reseed(seed_, kStreamBaro);
  mag_rng_.reseed(seed_, kStreamMag);
  gnss_rng_.reseed(seed_, kStreamGnss);
  ext_rng_.reseed(seed_, kStreamExt);
  // The GNSS receiver's slow error starts from its stationary distribution.
  const Eigen::Vector3d e0 = normal3(gnss_rng_, 1.0);
  gnss_slow_error_m_ = {params_.gnss.horizontal_sigma_m * e0.x(), params_.gnss.horizontal_sigma_m * e0.y(),
                        params_.gnss.vertical_sigma_m * e0.z()};
  gnss_error_m_.setZero();
  baro_drift_Pa_ = 0.0;
  next_baro_us_ = next_mag_us_ = next_gnss_us_ = next_ext_us_ = 0;
  last_gnss_us_ = 0;
  imu_seq_ = baro_seq_ = mag_seq_ = gnss_seq_ = ext_seq_ = 0;
  have_imu_ = have_baro_ = have_mag_ = have_gnss_ = have_ext_ = false;
  imu.clear();
  baro.clear();
  mag.clear();
  gnss.clear();
  ext.clear();
  gnss_pending_.clear();
  ext_pending_.clear();
}

void RawSensorModel::sample(const TruthInterval& in) {
  if (in.end_us <= in.start_us) {
    return;
  }
  sample_imu(in);
  // The slower sensors sample the state at the end of the interval in which their time falls;
  // with one interval per control period (<= 2.5 ms) that is within a period of their schedule,
  // and their timestamps are the interval's end, so that time and value agree.
  const PlantState& x = in.end;
  while (next_baro_us_ <= in.end_us) {
    sample_baro(x, in.end_us);
    next_baro_us_ += period_us(params_.baro.rate_hz);
  }
  while (next_mag_us_ <= in.end_us) {
    sample_mag(x, in.end_us);
    next_mag_us_ += period_us(params_.mag.rate_hz);
  }
  if (params_.profile == SensorProfile::kOutdoor) {
    while (next_gnss_us_ <= in.end_us) {
      sample_gnss(x, in.end_us);
      next_gnss_us_ += period_us(params_.gnss.rate_hz);
    }
  } else {
    while (next_ext_us_ <= in.end_us) {
      sample_ext(x, in.end_us);
      next_ext_us_ += period_us(params_.ext.rate_hz);
    }
  }
  deliver_pending(in.end_us);
}

// The IMU reports the interval's mean rate and mean specific force, as a delta-angle /
// delta-velocity IMU does (hal::ImuSample): the rotation from the start to the end attitude over
// dt, and the change of world velocity over dt minus gravity, rotated into the body at
// mid-interval (the same discretisation the estimator's prediction assumes, docs/estimator.md
// section 4.1). Noise of density n over dt has standard deviation n / sqrt(dt).
void RawSensorModel::sample_imu(const TruthInterval& in) {
  const double dt = static_cast<double>(in.end_us - in.start_us) / kUsPerS;
  const Eigen::Quaterniond q0 = attitude_quaternion(in.start.attitude_rad);
  const Eigen::Quaterniond q1 = attitude_quaternion(in.end.attitude_rad);
  const Eigen::AngleAxisd delta(q0.conjugate() * q1);
  Eigen::Vector3d gyro = delta.axis() * (delta.angle() / dt);
  if (!gyro.allFinite()) {
    gyro.setZero();
  }
  const Eigen::Quaterniond q_mid = q0.slerp(0.5, q1);
  const Eigen::Vector3d accel_world = (in.end.velocity_m_s - in.start.velocity_m_s) / dt;
  Eigen::Vector3d accel = q_mid.conjugate() * (accel_world + Eigen::Vector3d(0.0, 0.0, gravity_m_s2_));

  // Rotor imbalance: a force rotating with rotor i in the body x-y plane (sense alternating with
  // the rotor index, as the layouts of firmware/control/vehicle_params.hpp spin), plus a frame
  // response along z at half its amplitude; the gyro sees the matching rocking about x and y.
  const ImuModelParams& p = params_.imu;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kRotors); ++i) {
    const double w = 0.5 * (in.start.rotor_speed_rad_s[i] + in.end.rotor_speed_rad_s[i]);
    const double scale = (w / 1000.0) * (w / 1000.0);
    const double a = rotor_phase_rad_[i];
    const double b = a + w * dt;
    const double sense = (i % 2 == 0) ? 1.0 : -1.0;
    const double c = mean_cos(a, b);
    const double s = sense * mean_sin(a, b);
    accel += scale * p.vibration_accel_m_s2_at_1000_rad_s * Eigen::Vector3d(c, s, 0.5 * c);
    gyro += scale * p.vibration_gyro_rad_s_at_1000_rad_s * Eigen::Vector3d(s, c, 0.0);
    rotor_phase_rad_[i] = std::fmod(b, 2.0 * std::numbers::pi);
  }

  // Bias instability as a random walk; white noise on top.
  gyro_bias_ += normal3(imu_rng_, p.gyro_bias_random_walk_rad_s2_sqrt_hz * std::sqrt(dt));
  accel_bias_ += normal3(imu_rng_, p.accel_bias_random_walk_m_s3_sqrt_hz * std::sqrt(dt));
  const SensorFault* fault = fault_at(FaultSensor::kImu, in.end_us);
  const double k = noise_scale(fault);
  gyro += gyro_bias_ + normal3(imu_rng_, k * p.gyro_noise_density_rad_s_sqrt_hz / std::sqrt(dt));
  accel += accel_bias_ + normal3(imu_rng_, k * p.accel_noise_density_m_s2_sqrt_hz / std::sqrt(dt));

  hal::ImuSample s;
  s.timestamp_us = in.end_us;
  s.sequence = imu_seq_++;
  s.valid = true;
  s.gyro_rad_s = to_float3(gyro);
  s.accel_m_s2 = to_float3(accel);
  s.dt_s = static_cast<float>(dt);
  if (apply_fault(fault, s, last_imu_, have_imu_)) {
    imu.push(s);
  }
}

void RawSensorModel::sample_baro(const PlantState& x, std::uint64_t t_us) {
  const BaroModelParams& p = params_.baro;
  baro_drift_Pa_ += p.drift_Pa_sqrt_s * std::sqrt(1.0 / p.rate_hz) * baro_rng_.normal();
  hal::BaroSample s;
  s.timestamp_us = t_us;
  s.sequence = baro_seq_++;
  s.valid = true;
  const SensorFault* fault = fault_at(FaultSensor::kBaro, t_us);
  const double noise_Pa = noise_scale(fault) * p.noise_Pa * baro_rng_.normal();
  s.pressure_Pa =
      static_cast<float>(isa_pressure_Pa(p.origin_altitude_m + x.position_m.z()) + baro_drift_Pa_ + noise_Pa);
  s.temperature_K = static_cast<float>(p.die_temperature_K);
  if (apply_fault(fault, s, last_baro_, have_baro_)) {
    baro.push(s);
  }
}

void RawSensorModel::sample_mag(const PlantState& x, std::uint64_t t_us) {
  const MagModelParams& p = params_.mag;
  const Eigen::Quaterniond q = attitude_quaternion(x.attitude_rad);
  const Eigen::Vector3d hard_iron(p.hard_iron_residual_gauss[0], p.hard_iron_residual_gauss[1],
                                  p.hard_iron_residual_gauss[2]);
  const SensorFault* fault = fault_at(FaultSensor::kMag, t_us);
  const Eigen::Vector3d body =
      q.conjugate() * field_world_ + hard_iron + normal3(mag_rng_, noise_scale(fault) * p.noise_gauss);
  hal::MagSample s;
  s.timestamp_us = t_us;
  s.sequence = mag_seq_++;
  s.valid = true;
  s.field_gauss = to_float3(body);
  if (apply_fault(fault, s, last_mag_, have_mag_)) {
    mag.push(s);
  }
}

// Receiver error: a first-order Gauss-Markov process per axis (stationary sigma as configured,
// correlation time tau: a bounded random walk, which is what makes a receiver's fixes wander over
// seconds), plus white jitter. The fix is taken now and arrives latency_s later.
void RawSensorModel::sample_gnss(const PlantState& x, std::uint64_t t_us) {
  const GnssModelParams& p = params_.gnss;
  const double dt = last_gnss_us_ == 0 ? 1.0 / p.rate_hz : static_cast<double>(t_us - last_gnss_us_) / kUsPerS;
  last_gnss_us_ = t_us;
  const double phi = std::exp(-dt / p.error_correlation_time_s);
  const double drive = std::sqrt(1.0 - phi * phi);
  const Eigen::Vector3d sigma(p.horizontal_sigma_m, p.horizontal_sigma_m, p.vertical_sigma_m);
  for (int i = 0; i < 3; ++i) {
    gnss_slow_error_m_(i) = phi * gnss_slow_error_m_(i) + drive * sigma(i) * gnss_rng_.normal();
  }
  const SensorFault* fault = fault_at(FaultSensor::kGnss, t_us);
  const double k = noise_scale(fault);
  gnss_error_m_ = gnss_slow_error_m_ + normal3(gnss_rng_, k * p.white_position_noise_m);
  const Eigen::Vector3d position = x.position_m + gnss_error_m_;
  const Eigen::Vector3d velocity = x.velocity_m_s + normal3(gnss_rng_, k * p.velocity_sigma_m_s);

  hal::GnssSample s;
  s.fix_time_us = t_us;
  s.timestamp_us = t_us + static_cast<std::uint64_t>(std::llround(p.latency_s * kUsPerS));
  s.sequence = gnss_seq_++;
  s.valid = true;
  s.fix_type = hal::GnssFixType::k3D;
  s.satellites = p.satellites;
  s.position_m = to_float3(position);
  s.velocity_m_s = to_float3(velocity);
  s.horizontal_accuracy_m = static_cast<float>(std::hypot(p.horizontal_sigma_m, p.white_position_noise_m));
  s.vertical_accuracy_m = static_cast<float>(std::hypot(p.vertical_sigma_m, p.white_position_noise_m));
  s.speed_accuracy_m_s = static_cast<float>(p.velocity_sigma_m_s);
  if (apply_fault(fault, s, last_gnss_, have_gnss_)) {
    gnss_pending_.push(s);
  }
}

void RawSensorModel::sample_ext(const PlantState& x, std::uint64_t t_us) {
  const ExtPoseModelParams& p = params_.ext;
  hal::ExtPositionSample s;
  s.measurement_time_us = t_us;
  s.timestamp_us = t_us + static_cast<std::uint64_t>(std::llround(p.latency_s * kUsPerS));
  s.sequence = ext_seq_++;
  s.valid = true;
  const SensorFault* fault = fault_at(FaultSensor::kExt, t_us);
  s.position_m = to_float3(x.position_m + normal3(ext_rng_, noise_scale(fault) * p.position_sigma_m));
  s.position_std_m = {static_cast<float>(p.position_sigma_m), static_cast<float>(p.position_sigma_m),
                      static_cast<float>(p.position_sigma_m)};
  // Yaw of the attitude as Z-Y-X Euler angles, wrapped to [-pi, pi] as a tracker reports it.
  const double yaw = std::remainder(x.attitude_rad.z() + p.yaw_sigma_rad * ext_rng_.normal(), 2.0 * std::numbers::pi);
  s.yaw_rad = static_cast<float>(yaw);
  s.yaw_std_rad = static_cast<float>(p.yaw_sigma_rad);
  s.yaw_valid = true;
  if (apply_fault(fault, s, last_ext_, have_ext_)) {
    ext_pending_.push(s);
  }
}

void RawSensorModel::deliver_pending(std::uint64_t up_to_us) {
  // Both pending queues are in time order (constant latency), so only their heads need checking.
  hal::GnssSample g;
  while (gnss_pending_.front() != nullptr && gnss_pending_.front()->timestamp_us <= up_to_us) {
    (void)gnss_pending_.next(g);
    gnss.push(g);
  }
  hal::ExtPositionSample e;
  while (ext_pending_.front() != nullptr && ext_pending_.front()->timestamp_us <= up_to_us) {
    (void)ext_pending_.next(e);
    ext.push(e);
  }
}

}  // namespace windhover::sil
