// A one-axis plant M*dv/dt = u + F(t), x' = v, integrated exactly for u held over each period
// (zero-order hold) and F taken at the start of the period: the smallest closed loop on which a
// sliding-mode channel and its observer can be checked against their equations.
#pragma once

#include <cmath>

namespace windhover::control::testing {

struct ScalarPlant {
  double mass{1.0};
  double x{0.0};
  double v{0.0};

  void step(double u, double disturbance, double dt_s) {
    const double a = (u + disturbance) / mass;
    x += v * dt_s + 0.5 * a * dt_s * dt_s;
    v += a * dt_s;
  }
};

}  // namespace windhover::control::testing
