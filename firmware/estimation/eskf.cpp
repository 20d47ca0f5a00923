// The error-state EKF (docs/estimator.md). Equation sources: J. Sola, "Quaternion kinematics for
// the error-state Kalman filter", arXiv:1711.02508 (2017), cited as "Sola" with section and
// equation numbers of that version; PX4 EKF2 documentation ("Using the ECL EKF") for the delayed
// fusion, gating and reset behaviour.
#include "firmware/estimation/eskf.hpp"

#include <cmath>

#include "firmware/estimation/atmosphere.hpp"
#include "firmware/estimation/mag_heading.hpp"

namespace windhover::estimation {
namespace {

constexpr float kUsToS = 1.0e-6F;

[[nodiscard]] Vec3f to_vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

[[nodiscard]] float seconds_between(std::uint64_t later_us, std::uint64_t earlier_us) {
  return later_us > earlier_us ? static_cast<float>(later_us - earlier_us) * kUsToS : 0.0F;
}

[[nodiscard]] std::size_t index_of(Sensor s) { return static_cast<std::size_t>(s); }

[[nodiscard]] float square(float v) { return v * v; }

// Smallest variances kept on the diagonal (docs/estimator.md, section 4.5): far below anything
// the filter reaches in use, so they only stop float round-off from making P indefinite.
constexpr std::array<float, kErrorStateCount> kVarianceFloor{1e-6F,  1e-6F,  1e-6F,   // position m^2
                                                             1e-8F,  1e-8F,  1e-8F,   // velocity (m/s)^2
                                                             1e-10F, 1e-10F, 1e-10F,  // angle rad^2
                                                             1e-14F, 1e-14F, 1e-14F,  // gyro bias (rad/s)^2
                                                             1e-12F, 1e-12F, 1e-12F,  // accel bias (m/s^2)^2
                                                             1e-8F};                  // baro offset m^2

}  // namespace

ConfigIssue Eskf::configure(const EskfConfig& config) {
  const ConfigIssue issue = validate(config);
  if (!issue.ok()) {
    return issue;
  }
  config_ = config;
  restart();
  return issue;
}

void Eskf::restart() {
  x_ = NominalState{};
  P_.setZero();
  history_.reset(static_cast<std::uint64_t>(std::lround(config_.history_spacing_s * 1.0e6F)));
  alignment_.reset(Alignment::Limits{config_.align_duration_s, config_.align_max_rate_rad_s,
                                     config_.align_max_accel_error_m_s2, config_.gravity_m_s2});
  mode_ = Mode::kAligning;
  imu_time_us_ = 0;
  last_imu_change_us_ = 0;
  imu_count_ = 0;
  have_imu_ = false;
  last_imu_ = hal::ImuSample{};
  last_gyro_rad_s_.setZero();
  position_initialized_ = false;
  baro_initialized_ = false;
  position_reset_us_ = 0;
  stats_ = {};
  last_rejected_ = Sensor::kNone;
  too_old_ = 0;
  imu_gaps_ = 0;
}

// ---------------------------------------------------------------------------------------------
// IMU: alignment, then prediction.

void Eskf::add_imu(const hal::ImuSample& s) {
  if (mode_ == Mode::kUnconfigured || !s.valid) {
    return;  // an invalid sample is as good as none: the IMU timeout will tell
  }
  if (have_imu_ && s.timestamp_us <= imu_time_us_) {
    return;  // repeated or out-of-order: the clock is monotonic, such a sample is not new
  }
  float dt_s = s.dt_s;
  if (!(dt_s > 0.0F)) {
    dt_s = have_imu_ ? seconds_between(s.timestamp_us, imu_time_us_) : 0.0F;
  }
  if (dt_s > config_.imu_dt_max_s) {
    ++imu_gaps_;
    dt_s = config_.imu_dt_max_s;
  }
  // Stuck detection (docs/estimator.md, section 7): a live sensor's noise changes at least one of
  // the six readings between samples; a frozen register or driver repeats them bit for bit.
  const bool changed = !have_imu_ || s.gyro_rad_s != last_imu_.gyro_rad_s || s.accel_m_s2 != last_imu_.accel_m_s2;
  if (changed) {
    last_imu_change_us_ = s.timestamp_us;
  }
  have_imu_ = true;
  last_imu_ = s;
  imu_time_us_ = s.timestamp_us;
  ++imu_count_;
  const Vec3f gyro = to_vec(s.gyro_rad_s);
  const Vec3f accel = to_vec(s.accel_m_s2);
  last_gyro_rad_s_ = gyro;

  if (mode_ == Mode::kAligning) {
    alignment_.add_imu(gyro, accel, dt_s);
    if (alignment_.ready()) {
      finish_alignment();
    }
    return;
  }
  if (dt_s > 0.0F) {
    predict(gyro, accel, dt_s);
  }
  record_present();
}

void Eskf::finish_alignment() {
  const float roll = alignment_.roll_rad();
  const float pitch = alignment_.pitch_rad();
  const float yaw = alignment_.yaw_rad(config_.mag_declination_rad);
  x_ = NominalState{};
  x_.attitude = quat_from_euler_zyx(roll, pitch, yaw);
  P_.setZero();
  P_.diagonal().segment<3>(err::kPos).setConstant(square(config_.init_position_std_m));
  P_.diagonal().segment<3>(err::kVel).setConstant(square(config_.init_velocity_std_m_s));
  P_.diagonal().segment<3>(err::kGyroBias).setConstant(square(config_.init_gyro_bias_std_rad_s));
  P_(err::kBaro, err::kBaro) = square(config_.init_position_std_m);

  // Attitude and accelerometer bias, with the correlations the alignment makes (docs/estimator.md,
  // section 3). Levelling on f_m = R^T g_up + b_a makes the local tilt error
  // dtheta = [f0]x b_a / g^2 (f0 = R^T g_up, the levelled specific force; the accelerometer bias
  // error is the bias itself, the estimate starting at zero), and the heading levelled with that
  // tilt carries its leak (section 4.4): the world-z error is -(c_x dtheta_w.x + c_y dtheta_w.y) with
  // c from the mean field. So P = J Sigma_ba J^T, J = [dtheta/db_a; I], plus an independent tilt
  // (init_tilt_std_rad, also leaked into the heading) and heading (init_yaw_std_rad) part.
  const Mat3f R = x_.attitude.toRotationMatrix();
  const float g = config_.gravity_m_s2;
  const Vec3f f0 = R.transpose() * Vec3f(0.0F, 0.0F, g);
  Mat3f leak = Mat3f::Identity();  // world tilt (x, y) -> world angle error incl. heading
  leak(2, 2) = 0.0F;
  const Vec3f m_w = R * alignment_.mean_mag();
  const float h2 = m_w.x() * m_w.x() + m_w.y() * m_w.y();
  if (h2 >= 1e-4F * m_w.squaredNorm()) {
    leak(2, 0) = m_w.z() * m_w.x() / h2;
    leak(2, 1) = m_w.z() * m_w.y() / h2;
  }
  Eigen::Matrix<float, kErrorStateCount, 3> J = Eigen::Matrix<float, kErrorStateCount, 3>::Zero();
  J.block<3, 3>(err::kTheta, 0) = R.transpose() * leak * R * skew(f0) / (g * g);
  J.block<3, 3>(err::kAccelBias, 0).setIdentity();
  const Eigen::Matrix<float, kErrorStateCount, 3> J_scaled = square(config_.init_accel_bias_std_m_s2) * J;
  P_.noalias() += J_scaled.lazyProduct(J.transpose());  // coefficient-based: see fuse()
  const float tilt_var = square(config_.init_tilt_std_rad);
  Mat3f P_world = leak * Vec3f(tilt_var, tilt_var, 0.0F).asDiagonal() * leak.transpose();
  P_world(2, 2) += square(config_.init_yaw_std_rad);
  P_.block<3, 3>(err::kTheta, err::kTheta) += R.transpose() * P_world * R;
  mode_ = Mode::kRunning;
  record_present();
}

// Nominal-state integration and covariance propagation over one IMU interval
// (docs/estimator.md, section 4.1; Sola section 5.4, eqs. 260-269).
void Eskf::predict(const Vec3f& gyro_rad_s, const Vec3f& accel_m_s2, float dt_s) {
  const Vec3f omega = gyro_rad_s - x_.gyro_bias_rad_s;  // w_m - w_b
  const Vec3f f = accel_m_s2 - x_.accel_bias_m_s2;      // a_m - a_b
  const Mat3f R = x_.attitude.toRotationMatrix();
  const Vec3f gravity(0.0F, 0.0F, -config_.gravity_m_s2);  // world z up
  const Vec3f dtheta = omega * dt_s;
  const Quatf dq = quat_exp(dtheta);

  // Nominal state (Sola eq. 260): p += v dt + 1/2 (R (a_m - a_b) + g) dt^2, v += (R (a_m - a_b) + g) dt,
  // q = q * q{(w_m - w_b) dt}. The specific force is the interval's mean in the body frame; it is
  // rotated into the world with the attitude at mid-interval, R Exp(dtheta/2) f ~ R (f + dtheta/2 x f),
  // which removes Sola's first-order Euler error when the vehicle turns (docs/estimator.md, 4.1).
  const Vec3f accel_world = R * (f + 0.5F * dtheta.cross(f)) + gravity;
  x_.position_m += x_.velocity_m_s * dt_s + 0.5F * accel_world * dt_s * dt_s;
  x_.velocity_m_s += accel_world * dt_s;
  x_.attitude = (x_.attitude * dq).normalized();

  // Error-state transition F_x (Sola section 5.4.3, with the local angular error):
  //   dp' = dp + dv dt
  //   dv' = dv - R [a_m - a_b]x dtheta dt - R da_b dt
  //   dtheta' = R{(w_m - w_b) dt}^T dtheta - dw_b dt
  //   biases and baro offset: random walks.
  // P' = F_x P F_x^T + F_i Q_i F_i^T, written out by blocks: F_x is the identity except in a few
  // 3x3 blocks, and a dense 16x16 product would spend most of its time multiplying zeros.
  const Mat3f A = -R * skew(f) * dt_s;                // dv/dtheta
  const Mat3f B = -R * dt_s;                          // dv/da_b
  const Mat3f C = dq.toRotationMatrix().transpose();  // dtheta/dtheta
  const float D = -dt_s;                              // dtheta/dw_b (times I)

  // Rows: F P, in place (no 16x16 temporary: on the board this runs on the loop's stack). Only the
  // rows of p, v and theta change, each from rows that have not changed yet: p from v before v is
  // updated, v from theta before theta is.
  P_.middleRows<3>(err::kPos) += dt_s * P_.middleRows<3>(err::kVel);
  P_.middleRows<3>(err::kVel) +=
      A.lazyProduct(P_.middleRows<3>(err::kTheta)) + B.lazyProduct(P_.middleRows<3>(err::kAccelBias));
  P_.middleRows<3>(err::kTheta) =
      (C.lazyProduct(P_.middleRows<3>(err::kTheta)) + D * P_.middleRows<3>(err::kGyroBias)).eval();
  // Columns: (F P) F^T, in place in the same order.
  P_.middleCols<3>(err::kPos) += dt_s * P_.middleCols<3>(err::kVel);
  P_.middleCols<3>(err::kVel) += P_.middleCols<3>(err::kTheta).lazyProduct(A.transpose()) +
                                 P_.middleCols<3>(err::kAccelBias).lazyProduct(B.transpose());
  P_.middleCols<3>(err::kTheta) =
      (P_.middleCols<3>(err::kTheta).lazyProduct(C.transpose()) + D * P_.middleCols<3>(err::kGyroBias)).eval();

  // Process noise (Sola section 5.4.3, the random impulses V_i, Theta_i, A_i, Omega_i): for white
  // noise of density n the impulse over dt has variance n^2 dt (Sola states it as sigma^2 dt^2
  // with sigma the per-sample standard deviation, sigma = n / sqrt(dt): the same number).
  const float var_v = square(config_.accel_noise_density_m_s2_sqrt_hz) * dt_s;
  const float var_theta = square(config_.gyro_noise_density_rad_s_sqrt_hz) * dt_s;
  const float var_bg = square(config_.gyro_bias_random_walk_rad_s2_sqrt_hz) * dt_s;
  const float var_ba = square(config_.accel_bias_random_walk_m_s3_sqrt_hz) * dt_s;
  const float var_baro = square(config_.baro_offset_random_walk_m_s_sqrt_hz) * dt_s;
  for (int i = 0; i < 3; ++i) {
    P_(err::kVel + i, err::kVel + i) += var_v;
    P_(err::kTheta + i, err::kTheta + i) += var_theta;
    P_(err::kGyroBias + i, err::kGyroBias + i) += var_bg;
    P_(err::kAccelBias + i, err::kAccelBias + i) += var_ba;
  }
  P_(err::kBaro, err::kBaro) += var_baro;
  condition_covariance();
}

// Symmetrize and floor the diagonal (docs/estimator.md, section 4.5): float round-off in
// F P F^T and in the update drifts P away from symmetric; a floor on the variances keeps the
// gains finite and P positive on the diagonal when an observable state's variance collapses.
void Eskf::condition_covariance() {
  // In place, pair by pair (the same sums as 0.5 (P + P^T), without a 16x16 temporary).
  for (int i = 0; i < kErrorStateCount; ++i) {
    for (int j = i + 1; j < kErrorStateCount; ++j) {
      const float mean = 0.5F * (P_(i, j) + P_(j, i));
      P_(i, j) = mean;
      P_(j, i) = mean;
    }
  }
  for (int i = 0; i < kErrorStateCount; ++i) {
    const float floor = kVarianceFloor[static_cast<std::size_t>(i)];
    if (!(P_(i, i) >= floor)) {
      P_(i, i) = floor;
    }
  }
}

StateSnapshot Eskf::present() const {
  StateSnapshot s;
  s.time_us = imu_time_us_;
  s.position_m = x_.position_m;
  s.velocity_m_s = x_.velocity_m_s;
  s.attitude = x_.attitude;
  return s;
}

void Eskf::record_present() { history_.record(present()); }

bool Eskf::state_at(std::uint64_t time_us, StateSnapshot& out) {
  const StateSnapshot now = present();
  if (time_us >= now.time_us) {
    out = now;
    return true;
  }
  if (history_.size() > 0 && time_us >= history_.newest().time_us) {
    out = interpolate(history_.newest(), now, time_us);
    return true;
  }
  if (history_.lookup(time_us, out)) {
    return true;
  }
  ++too_old_;
  return false;
}

// ---------------------------------------------------------------------------------------------
// Fusion (docs/estimator.md, sections 4 and 6; Sola section 6).

template <int M>
bool Eskf::fuse(Sensor sensor, const Eigen::Matrix<float, M, kErrorStateCount>& H,
                const Eigen::Matrix<float, M, 1>& innovation, const Eigen::Matrix<float, M, 1>& noise_var,
                std::uint64_t arrival_us, const Mat3f* heading_only_attitude) {
  using MatM = Eigen::Matrix<float, M, M>;
  using MatKM = Eigen::Matrix<float, kErrorStateCount, M>;
  const MatKM PHt = P_.lazyProduct(H.transpose());
  MatM S = H.lazyProduct(PHt);
  S.diagonal() += noise_var;
  const MatM S_inv = S.inverse();
  const float nis = innovation.dot(S_inv * innovation);
  SensorGateStats& stats = stats_[index_of(sensor)];
  const GateResult g = gate(nis, [&] {
    switch (sensor) {
      case Sensor::kBaro:
        return config_.baro_gate_chi2;
      case Sensor::kMag:
        return config_.mag_gate_chi2;
      case Sensor::kGnssPosition:
        return config_.gnss_position_gate_chi2;
      case Sensor::kGnssVelocity:
        return config_.gnss_velocity_gate_chi2;
      case Sensor::kExtPosition:
        return config_.ext_position_gate_chi2;
      case Sensor::kExtYaw:
        return config_.ext_yaw_gate_chi2;
      case Sensor::kNone:
        break;
    }
    return 0.0F;
  }());
  stats.record(g, arrival_us);
  if (!g.accepted) {
    last_rejected_ = sensor;
    return false;
  }
  // Kalman gain and update (Sola section 6.1): K = P H^T (H P H^T + V)^-1, dx = K y, and the
  // covariance in the Joseph form P = (I - K H) P (I - K H)^T + K V K^T, which stays symmetric
  // and positive semi-definite under float round-off where (I - K H) P does not
  // (docs/estimator.md, 4.5), and which is the covariance of the updated error for any gain K, not
  // only the optimal one: that is what makes the constrained gain below consistent.
  MatKM K = PHt.lazyProduct(S_inv);
  if (heading_only_attitude != nullptr) {
    // Consider update (docs/estimator.md, 4.4): the measurement's model H is complete (it includes
    // the tilt), but the tilt and the accelerometer bias are not corrected by it. The local angle
    // correction keeps only its world-z part, R^T e_z e_z^T R dtheta, and the accelerometer bias
    // rows are zero; the other rows are the optimal gain's.
    const Mat3f& R = *heading_only_attitude;
    const Mat3f keep_heading = R.row(2).transpose() * R.row(2);
    const Eigen::Matrix<float, 3, M> k_theta = keep_heading * K.template block<3, M>(err::kTheta, 0);
    K.template block<3, M>(err::kTheta, 0) = k_theta;
    K.template block<3, M>(err::kAccelBias, 0).setZero();
  }
  const Vec16f dx = K.lazyProduct(innovation);
  Mat16f IKH = Mat16f::Identity();
  IKH.noalias() -= K.lazyProduct(H);
  // Coefficient-based products (lazyProduct) here and in every product with a 16-long side in
  // this file: Eigen's blocked GEMM, which it picks once rows + columns + depth pass 20, carries a
  // heap fallback for its packing buffers that a firmware image must not link (boards/cmake: the
  // no-heap rule; at -O2 it is folded away, at -Os it is not), brings its packing kernels into the
  // image, and at these sizes the packing does not pay anyway.
  // The second product is written straight into P_ (IKH_P no longer refers to it): two 16x16
  // temporaries on the stack, not three.
  const Mat16f IKH_P = IKH.lazyProduct(P_);
  P_.noalias() = IKH_P.lazyProduct(IKH.transpose());
  const MatKM KV = K * noise_var.asDiagonal();
  P_.noalias() += KV.lazyProduct(K.transpose());
  inject(dx);
  condition_covariance();
  return true;
}

// Injection of the observed error into the nominal state (Sola section 6.2) and the ESKF reset
// (Sola section 6.3, eqs. 284-286): dx goes back to zero, and P = G P G^T with
// G = blockdiag(I, I, I - [dtheta/2]x, I, I, 1), the Jacobian of the reset with respect to the
// local angle error. The same correction shifts the stored history, so that measurements fused
// later against past states see it too (docs/estimator.md, section 5).
void Eskf::inject(const Vec16f& dx) {
  const Vec3f dp = dx.segment<3>(err::kPos);
  const Vec3f dv = dx.segment<3>(err::kVel);
  const Vec3f dtheta = dx.segment<3>(err::kTheta);
  const Quatf q_before = x_.attitude;
  x_.position_m += dp;
  x_.velocity_m_s += dv;
  x_.attitude = (x_.attitude * quat_exp(dtheta)).normalized();
  x_.gyro_bias_rad_s += dx.segment<3>(err::kGyroBias);
  x_.accel_bias_m_s2 += dx.segment<3>(err::kAccelBias);
  x_.baro_offset_m += dx(err::kBaro);

  const Mat3f G = Mat3f::Identity() - skew(0.5F * dtheta);
  P_.middleRows<3>(err::kTheta) = G.lazyProduct(P_.middleRows<3>(err::kTheta)).eval();
  P_.middleCols<3>(err::kTheta) = P_.middleCols<3>(err::kTheta).lazyProduct(G.transpose()).eval();

  // World-frame rotation taking the old attitude to the new: q_new = dq_w * q_old.
  const Quatf dq_world = x_.attitude * q_before.conjugate();
  history_.shift(dp, dv, dq_world);
}

// Position reset to a sensor (first fix, or after consistent rejection): the position states
// take the sensor's value, their covariance the sensor's, and their correlations are dropped
// (as EKF2 does on a reset). The baro offset is shifted so that the baro's prediction of the
// height does not change: the vehicle did not move, the estimate did.
void Eskf::reset_position(const Vec3f& dp_m, const Vec3f& position_var_m2) {
  x_.position_m += dp_m;
  if (baro_initialized_) {
    x_.baro_offset_m -= dp_m.z();
  }
  P_.middleRows<3>(err::kPos).setZero();
  P_.middleCols<3>(err::kPos).setZero();
  P_.diagonal().segment<3>(err::kPos) = position_var_m2;
  if (baro_initialized_) {
    P_.row(err::kBaro).setZero();
    P_.col(err::kBaro).setZero();
    P_(err::kBaro, err::kBaro) = position_var_m2.z() + square(config_.baro_height_noise_m);
  }
  history_.shift(dp_m, Vec3f::Zero(), Quatf::Identity());
  condition_covariance();
}

void Eskf::reset_velocity(const Vec3f& dv_m_s, const Vec3f& velocity_var) {
  x_.velocity_m_s += dv_m_s;
  P_.middleRows<3>(err::kVel).setZero();
  P_.middleCols<3>(err::kVel).setZero();
  P_.diagonal().segment<3>(err::kVel) = velocity_var;
  history_.shift(Vec3f::Zero(), dv_m_s, Quatf::Identity());
  condition_covariance();
}

// Heading reset: rotate the attitude about the world z axis; the angle error's covariance is
// reset to the sensor's on the axis (the local z, close enough to world z for a reset).
void Eskf::reset_yaw(float dyaw_rad, float yaw_var_rad2) {
  const Quatf dq_world(Eigen::AngleAxisf(dyaw_rad, Vec3f::UnitZ()));
  x_.attitude = (dq_world * x_.attitude).normalized();
  x_.velocity_m_s = dq_world * x_.velocity_m_s;
  P_.row(err::kTheta + 2).setZero();
  P_.col(err::kTheta + 2).setZero();
  P_(err::kTheta + 2, err::kTheta + 2) = yaw_var_rad2;
  history_.shift(Vec3f::Zero(), Vec3f::Zero(), dq_world);
  condition_covariance();
}

void Eskf::add_baro(const hal::BaroSample& s) {
  if (mode_ != Mode::kRunning || !s.valid || !std::isfinite(s.pressure_Pa) || s.pressure_Pa <= 0.0F) {
    return;
  }
  // The offset state needs a position to be relative to: wait for the first position fix.
  if (!position_initialized_) {
    return;
  }
  StateSnapshot past;
  if (!state_at(s.timestamp_us, past)) {
    return;
  }
  const float h_m = isa_height_m(s.pressure_Pa);
  const float var = square(config_.baro_height_noise_m);
  if (!baro_initialized_) {
    // b_h = h - p_z: its error is -(baro noise) - (p_z error), hence these covariances.
    x_.baro_offset_m = h_m - past.position_m.z();
    P_.row(err::kBaro) = -P_.row(err::kPos + 2);
    P_.col(err::kBaro) = -P_.col(err::kPos + 2);
    P_(err::kBaro, err::kBaro) = P_(err::kPos + 2, err::kPos + 2) + var;
    baro_initialized_ = true;
    stats_[index_of(Sensor::kBaro)].record(GateResult{0.0F, 0.0F, true}, s.timestamp_us);
    return;
  }
  // h = p_z + b_h (docs/estimator.md, 4.3).
  Eigen::Matrix<float, 1, kErrorStateCount> H = Eigen::Matrix<float, 1, kErrorStateCount>::Zero();
  H(0, err::kPos + 2) = 1.0F;
  H(0, err::kBaro) = 1.0F;
  const Eigen::Matrix<float, 1, 1> y(h_m - (past.position_m.z() + x_.baro_offset_m));
  fuse<1>(Sensor::kBaro, H, y, Eigen::Matrix<float, 1, 1>(var), s.timestamp_us);
}

void Eskf::add_mag(const hal::MagSample& s) {
  if (mode_ == Mode::kUnconfigured || !s.valid) {
    return;
  }
  const Vec3f field = to_vec(s.field_gauss);
  if (!field.allFinite() || field.squaredNorm() < 1e-6F) {
    return;
  }
  if (mode_ == Mode::kAligning) {
    alignment_.add_mag(field);
    return;
  }
  StateSnapshot past;
  if (!state_at(s.timestamp_us, past)) {
    return;
  }
  // Heading from the field levelled with the estimate's tilt (docs/estimator.md, 4.4). The
  // levelling with the estimated tilt puts the tilt error into the measurement, (V/H) times
  // itself: y = c_w . (R dtheta) + noise, c_w = [-(V/H) cos(decl), (V/H) sin(decl), 1]. That row is
  // the model (H, S and the Joseph form use it), evaluated at the prediction (the field's azimuth
  // at -declination, not the noisy sample's: mag_heading_jacobian_predicted()), and the update is a
  // consider update: it corrects the heading, the gyro bias, velocity and position through their
  // correlations, but neither the tilt nor the accelerometer bias, so that a magnetic disturbance
  // does not tilt the attitude directly (as EKF2's heading fusion, EKF2 docs: magnetometer heading
  // fusion; the gyro bias it corrects can, slowly).
  const Vec3f euler = euler_zyx(past.attitude);
  const float yaw_measured = mag_heading_rad(field, euler.x(), euler.y(), config_.mag_declination_rad);
  const Mat3f R = past.attitude.toRotationMatrix();
  Eigen::Matrix<float, 1, 3> H_theta;
  if (!mag_heading_jacobian_predicted(R, field, config_.mag_declination_rad, H_theta)) {
    return;
  }
  Eigen::Matrix<float, 1, kErrorStateCount> H = Eigen::Matrix<float, 1, kErrorStateCount>::Zero();
  H.block<1, 3>(0, err::kTheta) = H_theta;
  const Eigen::Matrix<float, 1, 1> y(wrap_pi(yaw_measured - euler.z()));
  // The correction is applied to the present state: its attitude selects the heading axis.
  const Mat3f R_present = x_.attitude.toRotationMatrix();
  fuse<1>(Sensor::kMag, H, y, Eigen::Matrix<float, 1, 1>(square(config_.mag_heading_noise_rad)), s.timestamp_us,
          &R_present);
}

void Eskf::add_gnss(const hal::GnssSample& s) {
  if (mode_ != Mode::kRunning || !s.valid || s.fix_type < hal::GnssFixType::k3D) {
    return;
  }
  const Vec3f z_p = to_vec(s.position_m);
  const Vec3f z_v = to_vec(s.velocity_m_s);
  if (!z_p.allFinite() || !z_v.allFinite()) {
    return;
  }
  const std::uint64_t t_m = s.fix_time_us != 0 ? s.fix_time_us : s.timestamp_us;
  StateSnapshot past;
  if (!state_at(t_m, past)) {
    return;
  }
  const float h_std = std::fmax(s.horizontal_accuracy_m, config_.gnss_position_noise_min_m);
  const float v_std = std::fmax(s.vertical_accuracy_m, config_.gnss_position_noise_min_m);
  const float s_std = std::fmax(s.speed_accuracy_m_s, config_.gnss_velocity_noise_min_m_s);
  const Vec3f pos_var(square(h_std), square(h_std), square(v_std));
  const Vec3f vel_var = Vec3f::Constant(square(s_std));
  const Vec3f dp = z_p - past.position_m;
  const Vec3f dv = z_v - past.velocity_m_s;
  SensorGateStats& pos_stats = stats_[index_of(Sensor::kGnssPosition)];
  SensorGateStats& vel_stats = stats_[index_of(Sensor::kGnssVelocity)];

  if (!position_initialized_) {
    // First fix: take its position and velocity (carried to the present by the offsets from the
    // past state, which the reset applies to the present and to the history alike).
    reset_position(dp, pos_var);
    reset_velocity(dv, vel_var);
    position_initialized_ = true;
    position_reset_us_ = s.timestamp_us;
    pos_stats.record(GateResult{0.0F, 0.0F, true}, s.timestamp_us);
    vel_stats.record(GateResult{0.0F, 0.0F, true}, s.timestamp_us);
    return;
  }
  Eigen::Matrix<float, 3, kErrorStateCount> H = Eigen::Matrix<float, 3, kErrorStateCount>::Zero();
  H.block<3, 3>(0, err::kVel).setIdentity();
  const bool vel_ok = fuse<3>(Sensor::kGnssVelocity, H, dv, vel_var, s.timestamp_us);
  // The velocity update moved the past state too (the history is shifted): innovate against it.
  StateSnapshot past_after;
  if (!state_at(t_m, past_after)) {
    return;
  }
  H.setZero();
  H.block<3, 3>(0, err::kPos).setIdentity();
  const Vec3f dp_after = z_p - past_after.position_m;
  const bool pos_ok = fuse<3>(Sensor::kGnssPosition, H, dp_after, pos_var, s.timestamp_us);

  // Consistent rejection (docs/estimator.md, section 6): after gnss_reset_after_s of rejected
  // positions, the filter, not the receiver, is taken to be wrong (EKF2 resets to GNSS in the same
  // situation) and the position (and a rejected velocity) are reset to the fix.
  if (!pos_ok && pos_stats.rejecting_since_us != 0 &&
      seconds_between(s.timestamp_us, pos_stats.rejecting_since_us) >= config_.gnss_reset_after_s) {
    reset_position(dp_after, pos_var);
    pos_stats.rejecting_since_us = 0;
    pos_stats.last_accepted_us = s.timestamp_us;
    ++pos_stats.resets;
    position_reset_us_ = s.timestamp_us;
  }
  if (!vel_ok && vel_stats.rejecting_since_us != 0 &&
      seconds_between(s.timestamp_us, vel_stats.rejecting_since_us) >= config_.gnss_reset_after_s) {
    reset_velocity(dv, vel_var);
    vel_stats.rejecting_since_us = 0;
    vel_stats.last_accepted_us = s.timestamp_us;
    ++vel_stats.resets;
  }
}

void Eskf::add_ext_position(const hal::ExtPositionSample& s) {
  if (mode_ != Mode::kRunning || !s.valid) {
    return;
  }
  const Vec3f z_p = to_vec(s.position_m);
  if (!z_p.allFinite()) {
    return;
  }
  const std::uint64_t t_m = s.measurement_time_us != 0 ? s.measurement_time_us : s.timestamp_us;
  StateSnapshot past;
  if (!state_at(t_m, past)) {
    return;
  }
  Vec3f pos_var;
  for (int i = 0; i < 3; ++i) {
    pos_var(i) = square(std::fmax(s.position_std_m[static_cast<std::size_t>(i)], config_.ext_position_noise_min_m));
  }
  SensorGateStats& pos_stats = stats_[index_of(Sensor::kExtPosition)];
  SensorGateStats& yaw_stats = stats_[index_of(Sensor::kExtYaw)];
  const bool has_yaw = s.yaw_valid && std::isfinite(s.yaw_rad);
  const float yaw_var = square(std::fmax(s.yaw_std_rad, config_.ext_yaw_noise_min_rad));

  if (has_yaw) {
    const Vec3f euler = euler_zyx(past.attitude);
    const float dyaw = wrap_pi(s.yaw_rad - euler.z());
    Eigen::Matrix<float, 1, kErrorStateCount> H = Eigen::Matrix<float, 1, kErrorStateCount>::Zero();
    H.block<1, 3>(0, err::kTheta) = yaw_jacobian_local(past.attitude.toRotationMatrix()).transpose();
    const bool yaw_ok = fuse<1>(Sensor::kExtYaw, H, Eigen::Matrix<float, 1, 1>(dyaw),
                                Eigen::Matrix<float, 1, 1>(yaw_var), s.timestamp_us);
    if (!yaw_ok && yaw_stats.rejecting_since_us != 0 &&
        seconds_between(s.timestamp_us, yaw_stats.rejecting_since_us) >= config_.ext_reset_after_s) {
      reset_yaw(dyaw, yaw_var);
      yaw_stats.rejecting_since_us = 0;
      yaw_stats.last_accepted_us = s.timestamp_us;
      ++yaw_stats.resets;
    }
    if (!state_at(t_m, past)) {
      return;
    }
  }
  const Vec3f dp = z_p - past.position_m;
  if (!position_initialized_) {
    reset_position(dp, pos_var);
    position_initialized_ = true;
    position_reset_us_ = s.timestamp_us;
    pos_stats.record(GateResult{0.0F, 0.0F, true}, s.timestamp_us);
    return;
  }
  Eigen::Matrix<float, 3, kErrorStateCount> H = Eigen::Matrix<float, 3, kErrorStateCount>::Zero();
  H.block<3, 3>(0, err::kPos).setIdentity();
  const bool pos_ok = fuse<3>(Sensor::kExtPosition, H, dp, pos_var, s.timestamp_us);
  if (!pos_ok && pos_stats.rejecting_since_us != 0 &&
      seconds_between(s.timestamp_us, pos_stats.rejecting_since_us) >= config_.ext_reset_after_s) {
    reset_position(dp, pos_var);
    pos_stats.rejecting_since_us = 0;
    pos_stats.last_accepted_us = s.timestamp_us;
    ++pos_stats.resets;
    position_reset_us_ = s.timestamp_us;
  }
}

// ---------------------------------------------------------------------------------------------
// Outputs (docs/estimator.md, section 7).

Health Eskf::health(std::uint64_t now_us) const {
  Health h;
  h.mode = mode_;
  h.aligned = mode_ == Mode::kRunning;
  h.imu_timed_out = !have_imu_ || seconds_between(now_us, imu_time_us_) > config_.imu_timeout_s;
  h.imu_stuck = have_imu_ && seconds_between(imu_time_us_, last_imu_change_us_) >= config_.imu_stuck_timeout_s;
  const bool finite = x_.position_m.allFinite() && x_.velocity_m_s.allFinite() && x_.attitude.coeffs().allFinite() &&
                      P_.diagonal().allFinite();
  h.healthy = h.aligned && !h.imu_timed_out && !h.imu_stuck && finite;
  h.attitude_valid = h.healthy;

  const auto fresh = [&](Sensor s) {
    const SensorGateStats& st = stats_[index_of(s)];
    return st.ever_accepted && seconds_between(now_us, st.last_accepted_us) <= config_.position_timeout_s;
  };
  const bool position_fresh = fresh(Sensor::kGnssPosition) || fresh(Sensor::kExtPosition);
  h.position_valid = h.healthy && position_initialized_ && position_fresh;
  h.velocity_valid = h.healthy && position_initialized_ && (position_fresh || fresh(Sensor::kGnssVelocity));
  h.height_valid = h.healthy && position_initialized_ && (position_fresh || fresh(Sensor::kBaro));
  h.last_rejected = last_rejected_;
  for (std::size_t i = 0; i < kSensorCount; ++i) {
    h.test_ratio[i] = stats_[i].test_ratio;
    h.accepted[i] = stats_[i].accepted;
    h.rejected[i] = stats_[i].rejected;
    h.resets[i] = stats_[i].resets;
  }
  h.too_old = too_old_;
  h.imu_gaps = imu_gaps_;
  h.align_restarts = alignment_.restarts();
  return h;
}

hal::StateSample Eskf::state_sample(std::uint64_t now_us) const {
  hal::StateSample out;
  out.timestamp_us = imu_time_us_;
  out.sequence = imu_count_;
  out.valid = health(now_us).healthy;
  const Vec3f euler = euler_zyx(x_.attitude);
  const Vec3f rate = last_gyro_rad_s_ - x_.gyro_bias_rad_s;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.attitude_rad[k] = euler(i);
    out.body_rate_rad_s[k] = rate(i);
    out.position_m[k] = x_.position_m(i);
    out.velocity_m_s[k] = x_.velocity_m_s(i);
  }
  return out;
}

}  // namespace windhover::estimation
