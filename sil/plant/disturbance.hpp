// Disturbances injected into the plant, all reproducible (deterministic, or seeded).
//
// The plant asks its DisturbanceModel once per step (one virtual call per control step, not per
// RK4 substep) and holds the answer over the step, like the input (zero-order hold). So the
// disturbance that acted during a step is exactly Plant::injected_disturbance(). The hold costs
// O(dt) fidelity on time-varying terms: at 1 kHz, eq. 35's 5*sin(pi t) moves by at most
// 5*pi*1e-3 = 0.016 N within a step.
//
// How the plant applies a DisturbanceSample:
//   forces (F1..F6): kNominal adds them to the channels of eq. 5 exactly (Jx*ddphi = ... + F1,
//     m*ddz = ... + F4, ...). kFull adds F1..F3 to the body torques and F4..F6 (z, x, y) to the
//     world-frame force. Eq. 35 defines F1..F3 on the Euler channels; near hover (small phi, theta)
//     the Euler-rate and body-rate equations coincide to first order, so the two readings agree
//     there and differ by O(angle) elsewhere.
//   wind_m_s: world-frame air velocity; both fidelities use the drag -k_i*|v_i - w_i|*(v_i - w_i)
//     per world axis on the air-relative velocity.
#pragma once

#include "sil/plant/plant_types.hpp"

#include <Eigen/Core>
#include <vector>

namespace windhover::sil {

struct DisturbanceSample {
  GeneralizedForces forces{};
  Eigen::Vector3d wind_m_s{Eigen::Vector3d::Zero()};
};

class DisturbanceModel {
 public:
  DisturbanceModel() = default;
  DisturbanceModel(const DisturbanceModel&) = default;
  DisturbanceModel& operator=(const DisturbanceModel&) = default;
  DisturbanceModel(DisturbanceModel&&) = default;
  DisturbanceModel& operator=(DisturbanceModel&&) = default;
  virtual ~DisturbanceModel() = default;

  // Back to the state at t = 0 (reseeds random parts with their seed): a reset run repeats exactly.
  virtual void reset() = 0;

  // The disturbance at state.time_s, to be held over [t, t + dt_s]. Stateful models (turbulence)
  // advance their state by dt_s. Called once per plant step, in time order.
  virtual DisturbanceSample sample(const PlantState& state, double dt_s) = 0;
};

// Nothing at all (the same as passing no model to the plant).
class NoDisturbance final : public DisturbanceModel {
 public:
  void reset() override {}
  DisturbanceSample sample(const PlantState& /*state*/, double /*dt_s*/) override { return {}; }
};

// Six constant generalized forces.
class ConstantDisturbance final : public DisturbanceModel {
 public:
  explicit ConstantDisturbance(const GeneralizedForces& forces) : forces_(forces) {}
  void reset() override {}
  DisturbanceSample sample(const PlantState& /*state*/, double /*dt_s*/) override {
    return DisturbanceSample{forces_, Eigen::Vector3d::Zero()};
  }

 private:
  GeneralizedForces forces_;
};

// The paper's eq. 35 (docs/equations.md section 6), t in seconds, x1 = phi, x2 = dphi, x3 = theta, x5 = psi:
//   F1 = 0.2 sin(t) sin(dphi^2) cos(phi) + 5 (sin(pi t) + sin(0.1 pi t))
//   F2 = 0.3 exp(-t) cos(theta) sin(theta) + 5 (...)
//   F3 = 0.2 cos(t) sin(psi) + 5 (...)
//   F4 = F5 = F6 = 5 (...)
class PaperDisturbance final : public DisturbanceModel {
 public:
  [[nodiscard]] static GeneralizedForces evaluate(double t_s, const PlantState& state);
  void reset() override {}
  DisturbanceSample sample(const PlantState& state, double /*dt_s*/) override {
    return DisturbanceSample{evaluate(state.time_s, state), Eigen::Vector3d::Zero()};
  }
};

// The sum of several models (e.g. paper + wind). Holds references, not ownership: the parts must
// outlive the composite. Parts are added at set-up; sample() does not allocate.
class CompositeDisturbance final : public DisturbanceModel {
 public:
  CompositeDisturbance() = default;
  CompositeDisturbance& add(DisturbanceModel& part) {
    parts_.push_back(&part);
    return *this;
  }
  void reset() override;
  DisturbanceSample sample(const PlantState& state, double dt_s) override;

 private:
  std::vector<DisturbanceModel*> parts_;
};

}  // namespace windhover::sil
