// Scenarios of the in-process closed loop: what is flown, on which plant, against what.
//
//   paper    eq. 35 on the nominal plant (docs/equations.md section 6) with the paper's gains, on the
//            Iris (eq. 35's 10 N upward exceeds the OS4's 6.4 N weight), at the lowest control rate
//            that meets docs/paper.md's criterion (tests/sim checks it and the rate below)
//   hover    hold a point, full fidelity, wind gusts and turbulence, 20% mass and inertia mismatch
//   step     steps in x, y, z and yaw, full fidelity, no disturbance
//   figure8  x = 2 sin(2 pi t/10), y = sin(4 pi t/10), z = 1.5 m, yaw held; full fidelity, wind
//            gusts and turbulence, 20% mass and inertia mismatch
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/control/types.hpp"
#include "sil/missions/mission.hpp"
#include "sil/plant/plant_types.hpp"

namespace windhover::sil {

enum class DisturbanceKind : std::uint8_t { kNone, kPaper, kConstant, kWind };

struct ScenarioSpec {
  std::string name;
  std::string description;
  missions::Mission mission{missions::Mission::kHold};  // what the flight code flies (sil/missions/mission.hpp)
  std::string default_airframe;
  std::string default_gains;  // "" = the airframe's tuned set (gains/<airframe>.json)
  Fidelity fidelity{Fidelity::kFull};
  double default_rate_hz{1000.0};
  double duration_s{20.0};
  double settle_s{5.0};  // metrics are taken after this time
  DisturbanceKind disturbance{DisturbanceKind::kNone};
  std::array<double, 6> constant_disturbance{};  // F1..F6 for kConstant
  double mismatch{0.0};                          // plant mass and inertias are (1 + mismatch) x nominal
  Eigen::Vector3d initial_position_m{0.0, 0.0, 1.0};
};

// All built-in scenarios, in the order --help lists them.
[[nodiscard]] const std::vector<ScenarioSpec>& scenarios();

// The named scenario; throws std::invalid_argument naming the known ones.
[[nodiscard]] const ScenarioSpec& find_scenario(const std::string& name);

}  // namespace windhover::sil
