// Mixer: the inverse of eq. 2 with per-rotor speed limits and a stated priority when saturated.
//
// eq. 2 maps squared rotor speeds w_i = Omega_i^2 to the wrench U = B*w. For the plus frame
//   U1 = l*Ct*(w1 - w3), U2 = l*Ct*(w2 - w4), U3 = Co*(w1 - w2 + w3 - w4), U4 = Ct*(w1+w2+w3+w4);
// for the X frame the torque rows follow from the rotor positions (vehicle_params.hpp). The mixer
// computes w = B^-1 * U, written as w = t*1 + d with t = U4/(4*Ct) the collective and d the
// torque part, and fits it into [Omega_min^2, Omega_max^2] in this order of priority:
//   1. roll and pitch: if their spread alone exceeds the range they are scaled down together;
//   2. yaw: scaled down (as little as needed) until roll + pitch + yaw fit in the range;
//   3. thrust: kAttitudeFirst moves the collective t up or down until every rotor is in range
//      (airmode-like: at idle it adds thrust to keep attitude authority); kThrustFirst keeps t and
//      scales the whole torque part down instead.
// Every axis whose achieved value differs from the demand is reported saturated, and the
// achieved wrench is B*w of the clamped speeds: the input that will actually be applied.
// With ideal actuators (the paper's own setting, docs/equations.md section 1: U applied directly) the
// mixer clamps nothing, reports nothing and achieves the demand; rotor speeds are then only
// indicative (sqrt of max(0, w)).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/types.hpp"
#include "firmware/control/vehicle_params.hpp"

namespace windhover::control {

enum class MixerPriority : std::uint8_t { kAttitudeFirst = 0, kThrustFirst = 1 };

struct AxisSaturation {
  bool roll{false};
  bool pitch{false};
  bool yaw{false};
  bool thrust{false};

  [[nodiscard]] bool any() const { return roll || pitch || yaw || thrust; }
};

struct MixerOutput {
  std::array<float, kRotorCount> rotor_speed_rad_s{};
  Wrench achieved{};  // B*w of the rotor speeds above
  AxisSaturation saturation{};
};

class Mixer {
 public:
  void configure(const VehicleParams<float>& params, MixerPriority priority, bool ideal_actuators = false);

  [[nodiscard]] MixerOutput mix(const Wrench& demand) const;

  // eq. 2: the wrench produced by the given rotor speeds.
  [[nodiscard]] Wrench wrench_from_rotor_speeds(const std::array<float, kRotorCount>& rotor_speed_rad_s) const;

  [[nodiscard]] const Mat4f& effectiveness() const { return effectiveness_; }  // B
  [[nodiscard]] const Mat4f& allocation() const { return allocation_; }        // B^-1

 private:
  Mat4f effectiveness_{Mat4f::Identity()};
  Mat4f allocation_{Mat4f::Identity()};
  float w_min_{0.0F};  // Omega_min^2
  float w_max_{1.0F};  // Omega_max^2
  MixerPriority priority_{MixerPriority::kAttitudeFirst};
  bool ideal_{false};
};

// Rotor positions (x_i, y_i) in the body frame and yaw signs s_i (vehicle_params.hpp layouts).
struct RotorGeometry {
  std::array<float, kRotorCount> x_m{};
  std::array<float, kRotorCount> y_m{};
  std::array<float, kRotorCount> yaw_sign{};
};

[[nodiscard]] RotorGeometry rotor_geometry(const VehicleParams<float>& params);

// Omega_r = Omega1 - Omega2 + Omega3 - Omega4 (docs/equations.md section 1), for the gyroscopic term.
[[nodiscard]] inline float net_rotor_speed_rad_s(const std::array<float, kRotorCount>& rotor_speed_rad_s) {
  return rotor_speed_rad_s[0] - rotor_speed_rad_s[1] + rotor_speed_rad_s[2] - rotor_speed_rad_s[3];
}

}  // namespace windhover::control
