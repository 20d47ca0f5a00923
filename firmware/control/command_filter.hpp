// Second-order command filter (docs/equations.md section 5): turns a raw attitude reference r into a
// smooth reference x_d with its rate and acceleration, which the attitude laws need (eq. 14, 19)
// and which numerical differentiation of r would make noisy.
//
//   d2x/dt2 = w^2*(r - x) - 2*w*dx/dt     (critically damped, bandwidth w)
//
// Discretized exactly for r held over the step (zero-order hold): with e = [x - r, v],
// e[k+1] = Phi*e[k], Phi = exp(-w*dt) * [[1 + w*dt, dt], [-w^2*dt, 1 - w*dt]]. Stable for every dt.
#pragma once

#include <cmath>

namespace windhover::control {

struct FilteredReference {
  float pos{0.0F};
  float vel{0.0F};
  float acc{0.0F};
};

class CommandFilter {
 public:
  void configure(float bandwidth_rad_s, float dt_s) {
    w_ = bandwidth_rad_s;
    const float wt = bandwidth_rad_s * dt_s;
    const float decay = std::exp(-wt);
    phi_xx_ = decay * (1.0F + wt);
    phi_xv_ = decay * dt_s;
    phi_vx_ = -decay * bandwidth_rad_s * bandwidth_rad_s * dt_s;
    phi_vv_ = decay * (1.0F - wt);
  }

  // Starts at rest on r.
  void reset(float r) {
    x_ = r;
    v_ = 0.0F;
    initialized_ = true;
  }

  // Advances one step towards r; returns the reference at the new sample.
  FilteredReference update(float r) {
    if (!initialized_) {
      reset(r);
    }
    const float ex = x_ - r;
    const float ex_next = phi_xx_ * ex + phi_xv_ * v_;
    v_ = phi_vx_ * ex + phi_vv_ * v_;
    x_ = r + ex_next;
    return current(r);
  }

  // Reference at the current sample for input r, without advancing.
  [[nodiscard]] FilteredReference current(float r) const { return {x_, v_, w_ * w_ * (r - x_) - 2.0F * w_ * v_}; }

  void invalidate() { initialized_ = false; }

 private:
  float w_{1.0F};
  float phi_xx_{1.0F};
  float phi_xv_{0.0F};
  float phi_vx_{0.0F};
  float phi_vv_{1.0F};
  float x_{0.0F};
  float v_{0.0F};
  bool initialized_{false};
};

}  // namespace windhover::control
