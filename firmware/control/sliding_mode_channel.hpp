// One adaptive sliding-mode channel (paper eq. 10-16 for roll; 19-21 pitch and yaw; 24-30
// altitude; 32-34 horizontal), written once for all six with the errata of docs/equations.md 3-5.
//
// Channel model: M*dv/dt = N(X) + u + F, with e = x - x_d, de = v - v_d and
//   z2 = de + c1*e,  S = c2*Int(e) + z2                  (eq. 10, 11; the paper's k1 is c2)
//   q  = a_d - c2*e - c1*(z2 - c1*e) + q_offset          (eq. 14 with the sign of eq. 19; eq. 27 adds g)
//   w  = theta_hat*q - N - h*S - eta_hat*sw(S)           (eq. 15, 20, 29, 33 before division)
//   dtheta_hat = -rho*q*S,   deta_hat = gamma*|S|        (eq. 16, 21, 30, 34)
// Then M*dS = (theta_hat - M)*q - h*S - eta_hat*sw(S) + F_tilde, and
// V = M*S^2/2 + (theta_hat - M)^2/(2*rho) + (eta_hat - eta*)^2/(2*gamma) gives dV <= -h*S^2 for
// sw = sgn and |F_tilde| <= eta* (docs/equations.md section 3). theta_hat estimates M.
//
// The cascade turns w into the physical input: attitude U = w - F_hat; altitude
// U4 = (w - F_hat4)/B4 with q_offset = g; horizontal Ux = (w - F_hat5)/U4.
#pragma once

#include "firmware/control/switching.hpp"

namespace windhover::control {

// How theta_hat and eta_hat adapt. All options off is the paper's pure law.
struct AdaptationConfig {
  float dead_zone{0.0F};        // |S| <= dead_zone adapts nothing (unit of S); 0 = off
  bool projection{false};       // clamp theta_hat and eta_hat to the bounds below
  float theta_min_ratio{0.5F};  // theta_hat bounds as multiples of the nominal M (docs/equations.md 7)
  float theta_max_ratio{2.0F};
  float eta_min{0.0F};  // eta_hat bounds (unit of force)
  float eta_max{1000.0F};
  float leakage_per_s{0.0F};  // sigma-modification towards the initial values; 0 = off
};

struct ChannelGains {
  float c1{15.0F};           // 1/s: z2 = de + c1*e
  float c2{15.0F};           // 1/s^2: integral weight in S
  float h{20.0F};            // reaching gain: force per unit of S
  float rho{20.0F};          // theta_hat adaptation gain (rho_i; lambda_1; lambda_x, lambda_y)
  float gamma{20.0F};        // eta_hat adaptation gain (gamma_i)
  float eta0{5.0F};          // eta_hat(0): the paper's eta_i = 5.0
  float theta0_ratio{0.0F};  // theta_hat(0) / M: the paper starts its estimates at 0
  float epsilon{0.01F};      // boundary layer width (unit of S)
  SwitchingFunction switching{SwitchingFunction::kSaturation};
  float integral_limit{1.0e3F};  // anti-windup clamp on |Int(e)| (unit of e times s)
  AdaptationConfig adaptation{};
};

struct ChannelStatus {
  float error{0.0F};      // e
  float integral{0.0F};   // Int(e)
  float surface{0.0F};    // S
  float q{0.0F};          // q of eq. 14/27
  float theta_hat{0.0F};  // estimate of M (inertia or mass)
  float eta_hat{0.0F};    // switching gain
  float output{0.0F};     // w
  bool frozen{false};     // integral and adaptation held this step (saturation)
};

class SlidingModeChannel {
 public:
  // nominal_inertia: M of the channel (kg*m^2 or kg); dt_s: control period.
  void configure(const ChannelGains& gains, float nominal_inertia, float dt_s);

  // Integral to 0, estimates to their initial values (done on arming).
  void reset();

  // One control step. known_force: N(X) of the channel model; q_offset: g for altitude, else 0.
  // frozen: the mixer saturated this axis, so Int(e), theta_hat and eta_hat are held.
  // Returns w (see the header comment).
  float update(float e, float de, float acc_ref, float known_force, float q_offset, bool frozen);

  [[nodiscard]] const ChannelStatus& status() const { return status_; }
  [[nodiscard]] const ChannelGains& gains() const { return gains_; }

 private:
  void adapt(float s, float q);

  ChannelGains gains_{};
  float nominal_inertia_{1.0F};
  float dt_s_{1.0e-3F};
  float theta_initial_{0.0F};
  float theta_hat_{0.0F};
  float eta_hat_{0.0F};
  float integral_{0.0F};
  ChannelStatus status_{};
};

}  // namespace windhover::control
