#include "sil/sim/scenario.hpp"

#include <stdexcept>

namespace windhover::sil {
namespace {

std::vector<ScenarioSpec> make_scenarios() {
  std::vector<ScenarioSpec> list;
  {
    ScenarioSpec s;
    s.name = "paper";
    s.mission = missions::Mission::kPaper;
    s.description = "eq. 35 on the nominal plant with the paper's gains (Iris; circle in x-y, altitude rise, yaw sine)";
    s.default_airframe = "iris";
    s.default_gains = "paper";
    s.fidelity = Fidelity::kNominal;
    s.default_rate_hz = 5000.0;
    s.duration_s = 20.0;
    s.settle_s = 5.0;
    s.disturbance = DisturbanceKind::kPaper;
    s.initial_position_m = {0.0, 0.0, 1.0};
    list.push_back(s);
  }
  {
    ScenarioSpec s;
    s.name = "hover";
    s.mission = missions::Mission::kHold;
    s.description = "hold (0, 0, 1.5) m in wind gusts and turbulence, 20% mass and inertia mismatch";
    s.default_airframe = "iris";
    s.duration_s = 30.0;
    s.settle_s = 5.0;
    s.disturbance = DisturbanceKind::kWind;
    s.mismatch = 0.2;
    s.initial_position_m = {0.0, 0.0, 1.5};
    list.push_back(s);
  }
  {
    ScenarioSpec s;
    s.name = "step";
    s.mission = missions::Mission::kStep;
    s.description = "1 m steps in x (t=2 s), y (6 s), z (10 s) and 0.5 rad in yaw (14 s), no disturbance";
    s.default_airframe = "iris";
    s.duration_s = 20.0;
    s.settle_s = 0.0;
    s.initial_position_m = {0.0, 0.0, 1.0};
    list.push_back(s);
  }
  {
    ScenarioSpec s;
    s.name = "figure8";
    s.mission = missions::Mission::kFigure8;
    s.description = "x = 2 sin(2 pi t/10), y = sin(4 pi t/10), z = 1.5 m, yaw 0; wind gusts, turbulence, 20% mismatch";
    s.default_airframe = "iris";
    s.duration_s = 30.0;
    s.settle_s = 5.0;
    s.disturbance = DisturbanceKind::kWind;
    s.mismatch = 0.2;
    s.initial_position_m = {0.0, 0.0, 1.5};
    list.push_back(s);
  }
  return list;
}

}  // namespace

const std::vector<ScenarioSpec>& scenarios() {
  static const std::vector<ScenarioSpec> list = make_scenarios();
  return list;
}

const ScenarioSpec& find_scenario(const std::string& name) {
  for (const ScenarioSpec& s : scenarios()) {
    if (s.name == name) {
      return s;
    }
  }
  std::string known;
  for (const ScenarioSpec& s : scenarios()) {
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("unknown scenario '" + name + "'; known scenarios: " + known);
}

}  // namespace windhover::sil
