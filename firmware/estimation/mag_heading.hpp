// Magnetic heading: the yaw of a body-frame field levelled with a tilt, and the linearization of
// that measurement with respect to the filter's local angle error (docs/estimator.md, 4.4).
#pragma once

#include <cmath>

#include "firmware/estimation/quaternion.hpp"

namespace windhover::estimation {

// Heading (yaw, counter-clockwise from true north) of a body-frame field, tilt-compensated with
// roll and pitch: levelled m_l = Ry(pitch) Rx(roll) m_b = Rz(yaw)^T m_world, and the world field
// points to magnetic north, at -declination in this frame's counter-clockwise yaw (y is west), so
// atan2(m_l.y, m_l.x) = -(yaw + declination).
[[nodiscard]] inline float mag_heading_rad(const Vec3f& field_body, float roll_rad, float pitch_rad,
                                           float declination_rad) {
  const Mat3f tilt =
      (Eigen::AngleAxisf(pitch_rad, Vec3f::UnitY()) * Eigen::AngleAxisf(roll_rad, Vec3f::UnitX())).toRotationMatrix();
  const Vec3f level = tilt * field_body;
  return wrap_pi(-std::atan2(level.y(), level.x()) - declination_rad);
}

// Row H_theta of the heading measurement y = psi_meas - psi with respect to the local angle error
// (q_true = q * Exp(dtheta)), when psi_meas is levelled with the estimate's own tilt. With the
// world-frame error dtheta_w = R dtheta and the world field m_w = R m_b = (Hx, Hy, V),
// H^2 = Hx^2 + Hy^2: linearizing m_l = Rz(psi)^T Exp(-dtheta_w) m_w gives
//   y = dtheta_w.z - (V / H^2) (Hx dtheta_w.x + Hy dtheta_w.y),
// so H_theta = [-V Hx / H^2, -V Hy / H^2, 1] R. The field comes from the sample itself, so no
// inclination parameter is needed. False for a (nearly) vertical field, which has no heading.
// Evaluated at the sample (noise included): for the analysis and the finite-difference test; the
// filter fuses with mag_heading_jacobian_predicted() below.
[[nodiscard]] inline bool mag_heading_jacobian(const Mat3f& R, const Vec3f& field_body, Eigen::Matrix<float, 1, 3>& H) {
  const Vec3f m_w = R * field_body;
  const float h2 = m_w.x() * m_w.x() + m_w.y() * m_w.y();
  if (h2 < 1e-4F * m_w.squaredNorm()) {
    return false;
  }
  const Eigen::Matrix<float, 1, 3> H_w(-m_w.z() * m_w.x() / h2, -m_w.z() * m_w.y() / h2, 1.0F);
  H = H_w * R;
  return true;
}

// The same row evaluated at the filter's prediction instead of at the sample (docs/estimator.md,
// 4.4): the predicted world field points to magnetic north, azimuth -declination, so
//   H_theta = [-(V/H) cos(declination), (V/H) sin(declination), 1] R,
// with only the inclination V/H taken from the sample (levelled with the estimate). This is the
// one to fuse with. The row above takes the field's azimuth from the noisy sample, so its tilt part
// turns with the same noise that moves the measured heading; the gain then correlates with the
// innovation, and K y has a non-zero mean along the rotation about the horizontal axis normal to
// the magnetic meridian, which no heading measurement can see and nothing corrects at rest: that was
// the static divergence of the exact row (about 8e-4 rad per sample at 50 Hz with the test field).
// V/H depends on the noise along the field and vertically, which does not move the heading.
// False for a (nearly) vertical field.
[[nodiscard]] inline bool mag_heading_jacobian_predicted(const Mat3f& R, const Vec3f& field_body, float declination_rad,
                                                         Eigen::Matrix<float, 1, 3>& H) {
  const Vec3f m_w = R * field_body;
  const float h2 = m_w.x() * m_w.x() + m_w.y() * m_w.y();
  if (h2 < 1e-4F * m_w.squaredNorm()) {
    return false;
  }
  const float v_over_h = m_w.z() / std::sqrt(h2);
  const Eigen::Matrix<float, 1, 3> H_w(-v_over_h * std::cos(declination_rad), v_over_h * std::sin(declination_rad),
                                       1.0F);
  H = H_w * R;
  return true;
}

}  // namespace windhover::estimation
