// Z-Y-X Euler angle kinematics (first three lines of the paper's eq. 1) and the inverse map.
#pragma once

#include <cmath>
#include <numbers>

#include "firmware/control/types.hpp"

namespace windhover::control {

// Euler angle rates (dphi, dtheta, dpsi) from body rates (p, q, r), eq. 1:
//   dphi = p + q sin(phi) tan(theta) + r cos(phi) tan(theta)
//   dtheta = q cos(phi) - r sin(phi)
//   dpsi = (q sin(phi) + r cos(phi)) / cos(theta)
// Singular at theta = +-90 deg; the controller's tilt limit keeps it away from there.
[[nodiscard]] inline Vec3f euler_rates_from_body_rates(const Vec3f& attitude_rad, const Vec3f& body_rate_rad_s) {
  const float sphi = std::sin(attitude_rad(0));
  const float cphi = std::cos(attitude_rad(0));
  const float cth = std::cos(attitude_rad(1));
  const float tth = std::tan(attitude_rad(1));
  const float p = body_rate_rad_s(0);
  const float q = body_rate_rad_s(1);
  const float r = body_rate_rad_s(2);
  return {p + (q * sphi + r * cphi) * tth, q * cphi - r * sphi, (q * sphi + r * cphi) / cth};
}

// Body rates from Euler angle rates, the inverse of the above:
//   p = dphi - dpsi sin(theta), q = dtheta cos(phi) + dpsi sin(phi) cos(theta),
//   r = -dtheta sin(phi) + dpsi cos(phi) cos(theta)
[[nodiscard]] inline Vec3f body_rates_from_euler_rates(const Vec3f& attitude_rad, const Vec3f& euler_rate_rad_s) {
  const float sphi = std::sin(attitude_rad(0));
  const float cphi = std::cos(attitude_rad(0));
  const float sth = std::sin(attitude_rad(1));
  const float cth = std::cos(attitude_rad(1));
  const float dphi = euler_rate_rad_s(0);
  const float dth = euler_rate_rad_s(1);
  const float dpsi = euler_rate_rad_s(2);
  return {dphi - dpsi * sth, dth * cphi + dpsi * sphi * cth, -dth * sphi + dpsi * cphi * cth};
}

// Wraps an angle to [-pi, pi).
[[nodiscard]] inline float wrap_pi(float angle_rad) {
  constexpr float kPi = std::numbers::pi_v<float>;
  constexpr float kTwoPi = 2.0F * kPi;
  float a = std::fmod(angle_rad + kPi, kTwoPi);
  if (a < 0.0F) {
    a += kTwoPi;
  }
  return a - kPi;
}

}  // namespace windhover::control
