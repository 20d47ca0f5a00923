// The simulated vehicle of a run: the truth parameters (nominal with the mismatch applied), the
// disturbance, the plant, the sensor model, and the true generalized disturbance after each
// step. windhover-sim drives it in process; windhover-plant drives it from the CAN bus.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "firmware/control/types.hpp"
#include "sil/plant/disturbance.hpp"
#include "sil/plant/plant.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/sim/closed_loop.hpp"

namespace windhover::sil {

class PlantHarness {
 public:
  // Throws std::invalid_argument for parameters the plant cannot use.
  explicit PlantHarness(const RunConfig& config);

  // Back to the scenario's initial state (hovering at its start point) and time 0.
  void reset();

  // What the controller reads now (sensor noise and delay applied).
  [[nodiscard]] control::VehicleState measure() { return sensors_.measure(plant_->state()); }

  // One control period with the input held. Full fidelity takes ESC throttles, nominal fidelity
  // the wrench U (ideal actuators, paper eq. 5).
  void step_throttle(const std::array<double, 4>& throttle, double dt_s);
  void step_wrench(const std::array<double, 4>& wrench, double dt_s);
  // Plant::rest_on_ground after a step (windhover-plant --ground-at-start).
  bool rest_on_ground(double ground_z_m) { return plant_->rest_on_ground(ground_z_m); }

  [[nodiscard]] const PlantState& state() const { return plant_->state(); }
  [[nodiscard]] const Plant& plant() const { return *plant_; }
  [[nodiscard]] const control::VehicleParams<double>& truth() const { return truth_; }
  [[nodiscard]] Fidelity fidelity() const { return plant_->fidelity(); }
  [[nodiscard]] int substeps() const { return plant_->substeps(); }
  // F1..F6 of eq. 6 that the controller's nominal model misses, at the current state.
  [[nodiscard]] const std::array<double, 6>& true_disturbance() const { return f_true_; }
  // The wrench the actuators produce now.
  [[nodiscard]] std::array<double, 4> applied_wrench() const { return plant_->applied_wrench(); }

 private:
  void update_true_disturbance();

  control::VehicleParams<double> nominal_;
  control::VehicleParams<double> truth_;
  Eigen::Vector3d initial_position_m_;
  std::unique_ptr<DisturbanceModel> disturbance_;
  std::unique_ptr<Plant> plant_;
  SensorModel sensors_;
  std::array<double, 6> f_true_{};
};

}  // namespace windhover::sil
