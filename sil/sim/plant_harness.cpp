#include "sil/sim/plant_harness.hpp"

#include <algorithm>
#include <cmath>

#include "sil/plant/rotor_model.hpp"
#include "sil/plant/wind.hpp"

namespace windhover::sil {
namespace {

// RK4 on this plant is accurate far beyond what the metrics resolve at 1 ms (its fastest pole, the
// rotor's, times 1 ms is below 0.1), so the plant step is the control period or an integer part of it.
constexpr double kMaxPlantStep_s = 1.0e-3;

control::VehicleParams<double> truth_of(const RunConfig& cfg) {
  MismatchSpec mismatch = cfg.mismatch;
  const double scenario_factor = 1.0 + cfg.scenario.mismatch;
  mismatch.mass *= scenario_factor;
  mismatch.inertia_x *= scenario_factor;
  mismatch.inertia_y *= scenario_factor;
  mismatch.inertia_z *= scenario_factor;
  return apply_mismatch(cfg.airframe, mismatch);
}

std::unique_ptr<DisturbanceModel> make_disturbance(const RunConfig& cfg, const control::VehicleParams<double>& truth) {
  const ScenarioSpec& s = cfg.scenario;
  switch (s.disturbance) {
    case DisturbanceKind::kNone:
      return std::make_unique<NoDisturbance>();
    case DisturbanceKind::kPaper:
      return std::make_unique<PaperDisturbance>();
    case DisturbanceKind::kConstant: {
      const auto& c = s.constant_disturbance;
      return std::make_unique<ConstantDisturbance>(GeneralizedForces{c[0], c[1], c[2], c[3], c[4], c[5]});
    }
    case DisturbanceKind::kWind:
      return std::make_unique<WindDisturbance>(cfg.wind.value_or(scenario_wind()), truth, cfg.seed);
  }
  return nullptr;
}

}  // namespace

int default_substeps(double rate_hz) {
  return std::max(1, static_cast<int>(std::ceil(1.0 / (rate_hz * kMaxPlantStep_s) - 1e-9)));
}

PlantHarness::PlantHarness(const RunConfig& cfg)
    : nominal_(cfg.airframe),
      truth_(truth_of(cfg)),
      initial_position_m_(cfg.scenario.initial_position_m),
      disturbance_(make_disturbance(cfg, truth_)),
      plant_(std::make_unique<Plant>(truth_, cfg.scenario.fidelity,
                                     cfg.substeps > 0 ? cfg.substeps : default_substeps(cfg.rate_hz),
                                     disturbance_.get())),
      sensors_(cfg.noise, cfg.delay_steps, cfg.seed, cfg.scenario.fidelity) {
  reset();
}

void PlantHarness::reset() {
  plant_->reset(hover_state(truth_, initial_position_m_, 0.0));
  sensors_.reset();
  update_true_disturbance();
}

void PlantHarness::step_throttle(const std::array<double, 4>& throttle, double dt_s) {
  ActuatorInput in;
  in.throttle = throttle;
  plant_->step(in, dt_s);
  update_true_disturbance();
}

void PlantHarness::step_wrench(const std::array<double, 4>& wrench, double dt_s) {
  ActuatorInput in;
  in.wrench = wrench;
  plant_->step(in, dt_s);
  update_true_disturbance();
}

void PlantHarness::update_true_disturbance() {
  const std::array<double, 4> wrench = plant_->applied_wrench();
  const double gyro = nominal_.rotor_inertia_kg_m2 * gyro_speed_rad_s(plant_->state().rotor_speed_rad_s);
  const GeneralizedForces f = nominal_model_residual(nominal_, plant_->state(), plant_->euler_accel_rad_s2(),
                                                     plant_->linear_accel_m_s2(), wrench, gyro);
  f_true_ = {f.roll_Nm, f.pitch_Nm, f.yaw_Nm, f.z_N, f.x_N, f.y_N};
}

}  // namespace windhover::sil
