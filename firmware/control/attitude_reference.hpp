// Attitude references from the horizontal virtual controls (docs/equations.md section 5).
//
// Ux and Uy are the wanted values of B5 and B6 (eq. 7), the world x and y components of the
// body z axis: B5 = c(phi)s(theta)c(psi) + s(phi)s(psi), B6 = c(phi)s(theta)s(psi) - s(phi)c(psi).
// With the measured yaw psi they invert to
//   phi_d = asin(Ux*s(psi) - Uy*c(psi)),   theta_d = asin((Ux*c(psi) + Uy*s(psi)) / c(phi_d)).
// Because (B4, B5, B6) is a unit vector, |(Ux, Uy)| = sin(tilt): the tilt limit scales (Ux, Uy)
// to length sin(tilt_max), which keeps both asin arguments inside [-1, 1] and B4 away from 0.
#pragma once

#include <algorithm>
#include <cmath>

namespace windhover::control {

struct TiltDemand {
  float roll_rad{0.0F};
  float pitch_rad{0.0F};
  float ux{0.0F};            // B5 actually demanded (after the tilt limit)
  float uy{0.0F};            // B6 actually demanded
  bool tilt_limited{false};  // (Ux, Uy) was scaled down
};

[[nodiscard]] inline TiltDemand attitude_from_horizontal(float ux, float uy, float yaw_rad, float tilt_max_rad) {
  TiltDemand out;
  const float limit = std::sin(tilt_max_rad);
  const float norm = std::sqrt(ux * ux + uy * uy);
  if (norm > limit) {
    const float scale = limit / norm;
    ux *= scale;
    uy *= scale;
    out.tilt_limited = true;
  }
  const float spsi = std::sin(yaw_rad);
  const float cpsi = std::cos(yaw_rad);
  out.roll_rad = std::asin(std::clamp(ux * spsi - uy * cpsi, -1.0F, 1.0F));
  out.pitch_rad = std::asin(std::clamp((ux * cpsi + uy * spsi) / std::cos(out.roll_rad), -1.0F, 1.0F));
  out.ux = ux;
  out.uy = uy;
  return out;
}

// The forward map (eq. 7): B4, B5, B6 of an attitude, the body z axis in world coordinates.
struct ThrustDirection {
  float b4{1.0F};
  float b5{0.0F};
  float b6{0.0F};
};

[[nodiscard]] inline ThrustDirection thrust_direction(float roll_rad, float pitch_rad, float yaw_rad) {
  const float sphi = std::sin(roll_rad);
  const float cphi = std::cos(roll_rad);
  const float sth = std::sin(pitch_rad);
  const float cth = std::cos(pitch_rad);
  const float spsi = std::sin(yaw_rad);
  const float cpsi = std::cos(yaw_rad);
  return {cphi * cth, cphi * sth * cpsi + sphi * spsi, cphi * sth * spsi - sphi * cpsi};
}

}  // namespace windhover::control
