// Disturbance observer of one channel (paper eq. 22-23, corrected in docs/equations.md section 2).
//
// Channel model: M*dv/dt = f_known(X, U) + F, with v the channel's rate or velocity, M its inertia
// (J) or mass (m), f_known the nominal forces (coupling, drag, gravity, the applied control) and F
// the generalized disturbance of eq. 6. The paper's observer with P(X) = b*v and L = b,
//     F_hat = Z + b*v,   dZ/dt = -(b/M)*F_hat - (b/M)*f_known,
// gives dF_hat/dt = (b/M)*(F - F_hat): a first-order lag of bandwidth w_d = b/M on F.
//
// Discretization (docs/equations.md section 2): forward Euler of dZ diverges once w_d*dt > 2, which
// the paper's b = 15 reaches for J ~ 1e-2 at 1 kHz. Instead the lag is discretized exactly on the
// step-average disturbance recovered from the model,
//     F_raw[k] = M*(v[k] - v[k-1])/dt - f_known over [k-1, k],
//     F_hat[k] = a*F_hat[k-1] + (1 - a)*F_raw[k],   a = exp(-w_d*dt),
// which equals the continuous observer as dt -> 0 and is stable for every dt (0 < a < 1).
// f_known must contain the input that was actually applied (after mixer saturation, or measured
// from rotor speeds), or the observer reads saturation as disturbance and winds up.
#pragma once

#include <cmath>

namespace windhover::control {

class DisturbanceObserver {
 public:
  // gain_b: the paper's b (N*s/m or N*m*s/rad); inertia: M (kg or kg*m^2); dt_s: sample period.
  void configure(float gain_b, float inertia, float dt_s) {
    inertia_ = inertia;
    inv_dt_s_ = 1.0F / dt_s;
    bandwidth_rad_s_ = gain_b / inertia;
    pole_ = std::exp(-bandwidth_rad_s_ * dt_s);
  }

  // Forgets the history; the next update() only records v.
  void reset() {
    estimate_ = 0.0F;
    raw_ = 0.0F;
    has_previous_ = false;
  }

  // Keeps the estimate but forgets v[k-1]: after a gap in the samples the difference
  // (v[k] - v[k-1])/dt would not be over one period (the flight loop's dt guard calls this).
  void restart_difference() { has_previous_ = false; }

  // One sample: v_now is v[k], known_force is f_known averaged over the last period [k-1, k]
  // (same unit as F). Returns F_hat[k].
  float update(float v_now, float known_force) {
    if (has_previous_) {
      raw_ = inertia_ * (v_now - v_previous_) * inv_dt_s_ - known_force;
      estimate_ = pole_ * estimate_ + (1.0F - pole_) * raw_;
    }
    v_previous_ = v_now;
    has_previous_ = true;
    return estimate_;
  }

  [[nodiscard]] float estimate() const { return estimate_; }
  [[nodiscard]] float raw() const { return raw_; }
  [[nodiscard]] float bandwidth_rad_s() const { return bandwidth_rad_s_; }
  [[nodiscard]] float pole() const { return pole_; }

 private:
  float inertia_{1.0F};
  float inv_dt_s_{1.0F};
  float bandwidth_rad_s_{0.0F};
  float pole_{1.0F};
  float estimate_{0.0F};
  float raw_{0.0F};
  float v_previous_{0.0F};
  bool has_previous_{false};
};

}  // namespace windhover::control
