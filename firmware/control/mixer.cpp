#include "firmware/control/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace windhover::control {

RotorGeometry rotor_geometry(const VehicleParams<float>& params) {
  RotorGeometry g;
  const float l = params.arm_length_m;
  if (params.frame == FrameType::kPlus) {
    g.x_m = {0.0F, -l, 0.0F, l};  // rotor 1 on +y, 2 on -x, 3 on -y, 4 on +x
    g.y_m = {l, 0.0F, -l, 0.0F};
  } else {
    const float a = l * 0.70710678F;  // plus layout turned -45 deg about z
    g.x_m = {a, -a, -a, a};           // 1 front-left, 2 back-left, 3 back-right, 4 front-right
    g.y_m = {a, a, -a, -a};
  }
  g.yaw_sign = {1.0F, -1.0F, 1.0F, -1.0F};  // rotors 1, 3 give positive yaw reaction torque
  return g;
}

void Mixer::configure(const VehicleParams<float>& params, MixerPriority priority, bool ideal_actuators) {
  const RotorGeometry g = rotor_geometry(params);
  const float ct = params.thrust_coeff_N_s2;
  const float co = params.torque_coeff_Nm_s2;
  for (int i = 0; i < kRotorCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    effectiveness_(0, i) = ct * g.y_m[k];   // roll torque = y_i * thrust_i
    effectiveness_(1, i) = -ct * g.x_m[k];  // pitch torque = -x_i * thrust_i
    effectiveness_(2, i) = co * g.yaw_sign[k];
    effectiveness_(3, i) = ct;
  }
  allocation_ = effectiveness_.inverse();  // fixed-size 4x4: closed-form cofactors, no heap
  w_min_ = params.rotor_speed_min_rad_s * params.rotor_speed_min_rad_s;
  w_max_ = params.rotor_speed_max_rad_s * params.rotor_speed_max_rad_s;
  priority_ = priority;
  ideal_ = ideal_actuators;
}

namespace {

float spread(const Vec4f& v) { return v.maxCoeff() - v.minCoeff(); }

// Largest k in [0, 1] with spread(base + k*extra) <= range, given spread(base) <= range.
// spread(base + k*extra) <= range holds iff (base_i - base_j) + k*(extra_i - extra_j) <= range
// for every ordered pair; each pair with extra_i > extra_j bounds k from above.
float largest_fitting_scale(const Vec4f& base, const Vec4f& extra, float range) {
  float k = 1.0F;
  for (int i = 0; i < kRotorCount; ++i) {
    for (int j = 0; j < kRotorCount; ++j) {
      const float slope = extra(i) - extra(j);
      if (slope > 0.0F) {
        k = std::min(k, std::max(0.0F, range - (base(i) - base(j))) / slope);
      }
    }
  }
  return k;
}

}  // namespace

MixerOutput Mixer::mix(const Wrench& demand) const {
  if (ideal_) {
    MixerOutput out;
    const Vec4f w = allocation_ * demand.as_vector();
    for (int i = 0; i < kRotorCount; ++i) {
      out.rotor_speed_rad_s[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0F, w(i)));
    }
    out.achieved = demand;
    return out;
  }
  const float range = w_max_ - w_min_;
  Vec4f roll_pitch = allocation_.col(0) * demand.roll_Nm + allocation_.col(1) * demand.pitch_Nm;
  const Vec4f yaw = allocation_.col(2) * demand.yaw_Nm;
  const float collective = allocation_(0, 3) * demand.thrust_N;  // uniform column: U4/(4*Ct)

  MixerOutput out;
  // 1. Roll and pitch first.
  float yaw_scale = 1.0F;
  const float rp_spread = spread(roll_pitch);
  if (rp_spread > range) {
    roll_pitch *= range / rp_spread;
    out.saturation.roll = demand.roll_Nm != 0.0F;
    out.saturation.pitch = demand.pitch_Nm != 0.0F;
    yaw_scale = 0.0F;
  } else {
    // 2. Then as much yaw as fits.
    yaw_scale = largest_fitting_scale(roll_pitch, yaw, range);
  }
  out.saturation.yaw = yaw_scale < 1.0F && demand.yaw_Nm != 0.0F;
  Vec4f torque_part = roll_pitch + yaw_scale * yaw;

  // 3. Thrust.
  float t = collective;
  if (priority_ == MixerPriority::kAttitudeFirst) {
    t = std::clamp(collective, w_min_ - torque_part.minCoeff(), w_max_ - torque_part.maxCoeff());
  } else {
    t = std::clamp(collective, w_min_, w_max_);
    float scale = 1.0F;
    for (int i = 0; i < kRotorCount; ++i) {
      const float d = torque_part(i);
      if (d > 0.0F) {
        scale = std::min(scale, (w_max_ - t) / d);
      } else if (d < 0.0F) {
        scale = std::min(scale, (w_min_ - t) / d);
      }
    }
    scale = std::max(scale, 0.0F);
    if (scale < 1.0F) {
      torque_part *= scale;
      out.saturation.roll = out.saturation.roll || demand.roll_Nm != 0.0F;
      out.saturation.pitch = out.saturation.pitch || demand.pitch_Nm != 0.0F;
      out.saturation.yaw = out.saturation.yaw || demand.yaw_Nm != 0.0F;
    }
  }
  out.saturation.thrust = t != collective;

  Vec4f w = (Vec4f::Constant(t) + torque_part).cwiseMax(w_min_).cwiseMin(w_max_);
  for (int i = 0; i < kRotorCount; ++i) {
    out.rotor_speed_rad_s[static_cast<std::size_t>(i)] = std::sqrt(w(i));
  }
  out.achieved = Wrench::from_vector(effectiveness_ * w);
  return out;
}

Wrench Mixer::wrench_from_rotor_speeds(const std::array<float, kRotorCount>& rotor_speed_rad_s) const {
  Vec4f w;
  for (int i = 0; i < kRotorCount; ++i) {
    const float omega = rotor_speed_rad_s[static_cast<std::size_t>(i)];
    w(i) = omega * omega;
  }
  return Wrench::from_vector(effectiveness_ * w);
}

}  // namespace windhover::control
