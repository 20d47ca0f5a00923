// Rotation helpers for the estimator, float only (docs/estimator.md, section 2).
// Quaternions are Hamilton, q = [w, x, y, z], and q rotates body vectors into the world:
// v_world = q * v_body * q^-1 = R(q) v_body (Sola 2017, "Quaternion kinematics for the error-state
// Kalman filter", arXiv:1711.02508, section 1.2 and 2: the Hamilton convention, local-to-global).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace windhover::estimation {

using Vec3f = Eigen::Matrix<float, 3, 1>;
using Mat3f = Eigen::Matrix<float, 3, 3>;
using Quatf = Eigen::Quaternion<float>;

// [v]x: the skew-symmetric matrix with [v]x u = v x u (Sola section 1.2.2).
[[nodiscard]] inline Mat3f skew(const Vec3f& v) {
  Mat3f m;
  m << 0.0F, -v.z(), v.y(), v.z(), 0.0F, -v.x(), -v.y(), v.x(), 0.0F;
  return m;
}

// q{theta} = Exp(theta): the rotation of angle |theta| about theta/|theta| (Sola section 2.4,
// the quaternion exponential map). Below 1e-4 rad the Taylor form keeps full float precision.
[[nodiscard]] inline Quatf quat_exp(const Vec3f& theta) {
  const float angle = theta.norm();
  if (angle < 1.0e-4F) {
    const Vec3f half = 0.5F * theta;
    Quatf q(1.0F - 0.125F * angle * angle, half.x(), half.y(), half.z());
    q.normalize();
    return q;
  }
  const float s = std::sin(0.5F * angle) / angle;
  return {std::cos(0.5F * angle), s * theta.x(), s * theta.y(), s * theta.z()};
}

// theta = Log(q), the inverse of quat_exp, with the shortest rotation (w >= 0) (Sola section 2.4).
[[nodiscard]] inline Vec3f quat_log(const Quatf& q_in) {
  Quatf q = q_in;
  if (q.w() < 0.0F) {
    q.coeffs() = -q.coeffs();
  }
  const Vec3f v = q.vec();
  const float n = v.norm();
  if (n < 1.0e-6F) {
    return 2.0F * v;
  }
  return (2.0F * std::atan2(n, q.w()) / n) * v;
}

// Z-Y-X Euler angles (roll phi, pitch theta, yaw psi) of R = Rz(psi) Ry(theta) Rx(phi), the
// convention of firmware/control/types.hpp.
[[nodiscard]] inline Vec3f euler_zyx(const Quatf& q) {
  const Mat3f r = q.toRotationMatrix();
  const float pitch = std::asin(std::fmax(-1.0F, std::fmin(1.0F, -r(2, 0))));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

[[nodiscard]] inline Quatf quat_from_euler_zyx(float roll_rad, float pitch_rad, float yaw_rad) {
  return Quatf(Eigen::AngleAxisf(yaw_rad, Vec3f::UnitZ())) * Quatf(Eigen::AngleAxisf(pitch_rad, Vec3f::UnitY())) *
         Quatf(Eigen::AngleAxisf(roll_rad, Vec3f::UnitX()));
}

// An angle wrapped to [-pi, pi].
[[nodiscard]] inline float wrap_pi(float angle_rad) {
  constexpr float kPi = std::numbers::pi_v<float>;
  constexpr float kTwoPi = 2.0F * kPi;
  angle_rad = std::fmod(angle_rad + kPi, kTwoPi);
  if (angle_rad < 0.0F) {
    angle_rad += kTwoPi;
  }
  return angle_rad - kPi;
}

// Yaw of R(q) and its derivative with respect to the local (body-frame) angle error dtheta of
// q_true = q * Exp(dtheta), for the external yaw (docs/estimator.md, section 4.4). With
// psi = atan2(R10, R00) and
// R_true = R (I + [dtheta]x): dR00 = R01 dth_z - R02 dth_y and dR10 = R11 dth_z - R12 dth_y, so
// dpsi = (R00 dR10 - R10 dR00) / (R00^2 + R10^2).
[[nodiscard]] inline Vec3f yaw_jacobian_local(const Mat3f& r) {
  const float x = r(0, 0);
  const float y = r(1, 0);
  const float d = std::fmax(x * x + y * y, 1.0e-6F);
  return {0.0F, (-x * r(1, 2) + y * r(0, 2)) / d, (x * r(1, 1) - y * r(0, 1)) / d};
}

}  // namespace windhover::estimation
