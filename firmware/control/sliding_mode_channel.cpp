#include "firmware/control/sliding_mode_channel.hpp"

#include <algorithm>
#include <cmath>

namespace windhover::control {
namespace {

// Projection (AdaptationConfig::projection): theta_hat to [theta_min_ratio, theta_max_ratio] x the
// nominal M, eta_hat to [eta_min, eta_max]. Why theta_hat needs it: the pure law
// dtheta_hat = -rho*q*S with the paper's rho = 20 and theta_hat(0) = 0 drives theta_hat far past M
// and flips the vehicle within a second, even at 20 kHz; bounding it removes that (docs/paper.md, "The
// controller, and how we read the paper", projection of theta_hat; the test
// PaperScenario.PureInertiaLawFromZeroDivergesEvenAtTwentyKilohertz shows the divergence). The one
// place the bounds are applied, so reset() and adapt() cannot disagree on them.
void project_estimates(const AdaptationConfig& a, float nominal_inertia, float& theta_hat, float& eta_hat) {
  if (!a.projection) {
    return;
  }
  theta_hat = std::clamp(theta_hat, a.theta_min_ratio * nominal_inertia, a.theta_max_ratio * nominal_inertia);
  eta_hat = std::clamp(eta_hat, a.eta_min, a.eta_max);
}

}  // namespace

void SlidingModeChannel::configure(const ChannelGains& gains, float nominal_inertia, float dt_s) {
  gains_ = gains;
  nominal_inertia_ = nominal_inertia;
  dt_s_ = dt_s;
  theta_initial_ = gains.theta0_ratio * nominal_inertia;
  reset();
}

void SlidingModeChannel::reset() {
  integral_ = 0.0F;
  theta_hat_ = theta_initial_;
  eta_hat_ = gains_.eta0;
  project_estimates(gains_.adaptation, nominal_inertia_, theta_hat_, eta_hat_);  // initial values too
  status_ = ChannelStatus{};
  status_.theta_hat = theta_hat_;
  status_.eta_hat = eta_hat_;
}

float SlidingModeChannel::update(float e, float de, float acc_ref, float known_force, float q_offset, bool frozen) {
  const ChannelGains& g = gains_;
  const float s = g.c2 * integral_ + de + g.c1 * e;           // eq. 11: S = c2*Int(e) + z2
  const float q = acc_ref - g.c2 * e - g.c1 * de + q_offset;  // eq. 14/19: z2 - c1*e = de
  const float w = theta_hat_ * q - known_force - g.h * s - eta_hat_ * switching(g.switching, s, g.epsilon);

  status_.error = e;
  status_.integral = integral_;
  status_.surface = s;
  status_.q = q;
  status_.theta_hat = theta_hat_;
  status_.eta_hat = eta_hat_;
  status_.output = w;
  status_.frozen = frozen;

  if (!frozen) {
    // Int(e) by forward Euler, clamped against windup while the loop is saturated elsewhere.
    integral_ = std::clamp(integral_ + e * dt_s_, -g.integral_limit, g.integral_limit);
    adapt(s, q);
  }
  return w;
}

void SlidingModeChannel::adapt(float s, float q) {
  const AdaptationConfig& a = gains_.adaptation;
  const float abs_s = std::fabs(s);
  if (abs_s <= a.dead_zone) {
    return;  // dead zone: inside it S is noise or boundary-layer residue, not model error
  }
  // eq. 16: dtheta_hat = -rho*q*S, deta_hat = gamma*|S|; leakage pulls towards the initial values.
  float dtheta = -gains_.rho * q * s;
  float deta = gains_.gamma * abs_s;
  if (a.leakage_per_s > 0.0F) {
    dtheta -= a.leakage_per_s * (theta_hat_ - theta_initial_);
    deta -= a.leakage_per_s * (eta_hat_ - gains_.eta0);
  }
  theta_hat_ += dtheta * dt_s_;
  eta_hat_ = std::max(0.0F, eta_hat_ + deta * dt_s_);  // a switching gain is never negative
  project_estimates(a, nominal_inertia_, theta_hat_, eta_hat_);
}

}  // namespace windhover::control
