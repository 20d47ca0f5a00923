#include "sil/compare/controllers.hpp"

#include <algorithm>
#include <stdexcept>

#include "sil/compare/campaign.hpp"

namespace windhover::sil {
namespace {

// eq. 35: |5 (sin(pi t) + sin(0.1 pi t))| <= 10 plus the state-dependent terms (at most 0.3 on F2).
constexpr float kPaperDisturbanceBound = 10.3F;
constexpr float kPaperSwitchingGain = 10.5F;
static_assert(kPaperSwitchingGain > kPaperDisturbanceBound);

// The campaign's worst cases behind the full-fidelity bounds (scenarios.hpp, campaign.hpp):
constexpr double kAttitudeGainPerInertia = 20.0;      // eta = 20 x J: the tuned sets' eta_max (gains/*.json)
constexpr double kVerticalGustShareOfWeight = 0.1;    // drag of a vertical gust, about 0.1 x m*g
constexpr double kDesignWind_m_s = 9.0;               // hover-storm: 2.7 m/s steady + 6 m/s gust
constexpr double kMassError = kMassInertiaMax - 1.0;  // mass-inertia's range
constexpr double kReferenceAccel_m_s2 = 1.6;          // figure8's peak, 1 m * (4 pi/10 rad/s)^2

}  // namespace

const char* controller_name(ControllerKind kind) { return kControllerNames[static_cast<std::size_t>(kind)]; }

const char* controller_description(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kAsmcDob:
      return "adaptive sliding mode with the disturbance observer (paper gains on paper, tuned sets elsewhere)";
    case ControllerKind::kAsmc:
      return "the same adaptive sliding mode, observer compensation off";
    case ControllerKind::kSmc:
      return "classic sliding mode: fixed eta above the disturbance bound, no adaptation, no observer";
    case ControllerKind::kSmcBoundaryLayer:
      return "the same classic sliding mode with its boundary layer widened by eta/eta0 (same gain inside it)";
    case ControllerKind::kPid:
      return "PX4-style cascade: position P, velocity PID, quaternion attitude P, body-rate PID";
  }
  return "";
}

ControllerKind parse_controller(const std::string& name) {
  for (const ControllerKind kind : kAllControllers) {
    if (name == controller_name(kind)) {
      return kind;
    }
  }
  std::string allowed;
  for (const char* n : kControllerNames) {
    allowed += (allowed.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("unknown controller '" + name + "'; allowed: " + allowed);
}

control::ControllerConfig without_observer(const control::ControllerConfig& base) {
  control::ControllerConfig c = base;
  c.observer.enabled = false;
  return c;
}

std::array<float, 6> smc_switching_gains(const control::VehicleParams<double>& p, bool paper_scenario) {
  if (paper_scenario) {
    std::array<float, 6> eta{};
    eta.fill(kPaperSwitchingGain);
    return eta;
  }
  // Attitude: 20 x J, the worst-case gain the tuned sets let eta_hat adapt to; it covers +-30 % of
  // inertia times 20 rad/s^2, the wind's torque about the centre of pressure (2 cm x the drag) and
  // the rotor-reaction torque Jr*dOmega_r/dt.
  // Vertical: the larger of a 30 % mass error and thrust-loss's largest thrust deficit (full thrust
  // cut to kThrustMarginMin x the weight: a fraction 1 - kThrustMarginMin*m*g/(4*Ct*Omega_max^2) of
  // the hover thrust goes missing), plus 0.1 x m*g for the drag of a vertical gust.
  // Horizontal: the drag k*V^2 of the design wind V = 9 m/s plus a 30 % mass error times the
  // figure eight's 1.6 m/s^2.
  const double m = p.mass_kg;
  const double weight_N = m * p.gravity_m_s2;
  const double thrust_deficit = 1.0 - thrust_coeff_factor_for_margin(p, kThrustMarginMin);
  const double vertical = (std::max(kMassError, thrust_deficit) + kVerticalGustShareOfWeight) * weight_N;
  const double wind2 = kDesignWind_m_s * kDesignWind_m_s;
  const double inertial = kMassError * m * kReferenceAccel_m_s2;
  return {static_cast<float>(kAttitudeGainPerInertia * p.inertia_x_kg_m2),
          static_cast<float>(kAttitudeGainPerInertia * p.inertia_y_kg_m2),
          static_cast<float>(kAttitudeGainPerInertia * p.inertia_z_kg_m2),
          static_cast<float>(vertical),
          static_cast<float>(p.drag_x_N_s2_m2 * wind2 + inertial),
          static_cast<float>(p.drag_y_N_s2_m2 * wind2 + inertial)};
}

control::ControllerConfig classic_smc(const control::ControllerConfig& base, const std::array<float, 6>& eta,
                                      bool widen_boundary_layer) {
  control::ControllerConfig c = base;
  c.observer.enabled = false;
  for (std::size_t i = 0; i < control::kAxisCount; ++i) {
    control::ChannelGains& g = c.channel[i];
    g.rho = 0.0F;           // no adaptation of theta_hat ...
    g.gamma = 0.0F;         // ... nor of eta_hat
    g.theta0_ratio = 1.0F;  // the nominal model's inertia (the paper's theta_hat(0) = 0 would stay 0)
    if (widen_boundary_layer && g.eta0 > 0.0F) {
      g.epsilon *= eta[i] / g.eta0;  // keeps eta/epsilon, the switching term's gain inside the layer
    }
    g.eta0 = eta[i];
    g.adaptation.projection = false;
    g.adaptation.dead_zone = 0.0F;
    g.adaptation.leakage_per_s = 0.0F;
  }
  return c;
}

}  // namespace windhover::sil
