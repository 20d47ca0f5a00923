#include "sil/plant/disturbance.hpp"

#include <cmath>
#include <numbers>

namespace windhover::sil {

GeneralizedForces PaperDisturbance::evaluate(double t_s, const PlantState& state) {
  constexpr double kPi = std::numbers::pi;
  const double phi = state.attitude_rad.x();
  const double theta = state.attitude_rad.y();
  const double psi = state.attitude_rad.z();
  const double dphi = state.euler_rate_rad_s.x();
  const double common = 5.0 * (std::sin(kPi * t_s) + std::sin(0.1 * kPi * t_s));  // eq. 35, every channel
  GeneralizedForces f;
  f.roll_Nm = 0.2 * std::sin(t_s) * std::sin(dphi * dphi) * std::cos(phi) + common;  // eq. 35 F1
  f.pitch_Nm = 0.3 * std::exp(-t_s) * std::cos(theta) * std::sin(theta) + common;    // eq. 35 F2
  f.yaw_Nm = 0.2 * std::cos(t_s) * std::sin(psi) + common;                           // eq. 35 F3
  f.z_N = common;                                                                    // eq. 35 F4
  f.x_N = common;                                                                    // eq. 35 F5
  f.y_N = common;                                                                    // eq. 35 F6
  return f;
}

void CompositeDisturbance::reset() {
  for (DisturbanceModel* part : parts_) {
    part->reset();
  }
}

DisturbanceSample CompositeDisturbance::sample(const PlantState& state, double dt_s) {
  DisturbanceSample sum;
  for (DisturbanceModel* part : parts_) {
    const DisturbanceSample s = part->sample(state, dt_s);
    sum.forces += s.forces;
    sum.wind_m_s += s.wind_m_s;
  }
  return sum;
}

}  // namespace windhover::sil
