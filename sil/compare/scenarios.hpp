// The comparison's scenarios: a built-in closed-loop scenario (sil/sim/scenario.hpp) with what this
// comparison changes on top of it (wind, mismatch, sensors), and which Monte Carlo draws it uses.
//
//   paper         eq. 35 on the nominal plant (ideal actuators), Iris only; deterministic
//   hover         hold a point in sil::scenario_wind() (gusts, light turbulence), 20 % heavier
//   hover-storm   the same in strong_wind(): stronger steady wind and gusts, moderate turbulence
//   figure8       the figure eight in sil::scenario_wind(), 20 % heavier
//   mass-inertia  figure8 with mass and each inertia drawn in [0.7, 1.3] x nominal
//   motor-lag     figure8 with the rotor time constant drawn in [0.5, 2.0] x nominal
//   noise-delay   figure8 with sensor noise and a 5 ms measurement delay
//   thrust-loss   figure8 (no mass mismatch) with the thrust coefficient cut so that full thrust is
//                 only [1.15, 1.4] x the weight (drawn): the rotors saturate (actuator saturation)
//   step          1 m steps in x, y, z and 0.5 rad in yaw: a reference that saturates the rotors;
//                 deterministic
// The ranges of the draws are in RunDraw (campaign.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sil/plant/mismatch.hpp"
#include "sil/plant/sensor_model.hpp"
#include "sil/plant/wind.hpp"

namespace windhover::sil {

struct ComparisonScenario {
  std::string name;
  std::string description;
  std::string base;                 // a scenario of sil::scenarios()
  std::optional<WindParams> wind;   // replaces scenario_wind() for the base's wind
  double mass_inertia_factor{1.0};  // fixed factor on mass and inertias (the base's mismatch folded in)
  bool draw_mass_inertia{false};    // mass and inertias from the run's draw instead
  bool draw_motor_time_constant{false};
  bool draw_thrust_coeff{false};       // from the run's thrust margin draw (campaign.hpp)
  bool noise{false};                   // kSensorNoise on every measurement
  double delay_s{0.0};                 // measurement delay, rounded to whole control periods
  std::vector<std::string> airframes;  // the airframes it is flown on; empty: all
  bool randomized{true};               // false: nothing in it is random, only run 0 is flown
};

// The sensor noise of noise-delay (the same levels as windhover-sim --noise): 0.002 rad, 0.01 rad/s,
// 0.01 m, 0.02 m/s and 5 rad/s of rotor speed, one sigma.
inline constexpr SensorNoise kSensorNoise{0.002, 0.01, 0.01, 0.02, 5.0};

// The stronger wind of hover-storm: steady (2.5, 1, 0) m/s, the three gusts of scenario_wind() at
// 1.5 x their amplitude (4.5, 4.5 and 6 m/s), moderate Dryden turbulence (W20 = 30 kt).
[[nodiscard]] WindParams strong_wind();

// All comparison scenarios, in the order tables and plots list them.
[[nodiscard]] const std::vector<ComparisonScenario>& comparison_scenarios();

// Throws std::invalid_argument naming the known scenarios.
[[nodiscard]] const ComparisonScenario& find_comparison_scenario(const std::string& name);

}  // namespace windhover::sil
