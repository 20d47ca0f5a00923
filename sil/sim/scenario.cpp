#include "sil/sim/scenario.hpp"

#include <cmath>
#include <stdexcept>

namespace windhover::sil {
namespace {

constexpr double kPi = 3.14159265358979323846;

control::AxisReference axis(double pos, double vel, double acc) {
  return {static_cast<float>(pos), static_cast<float>(vel), static_cast<float>(acc)};
}

// A step of `height` at `at_s`: the raw step, with zero reference derivatives.
double step_at(double t_s, double at_s, double height) { return t_s >= at_s ? height : 0.0; }

std::vector<ScenarioSpec> make_scenarios() {
  std::vector<ScenarioSpec> list;
  {
    ScenarioSpec s;
    s.name = "paper";
    s.trajectory = Trajectory::kPaper;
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
    s.trajectory = Trajectory::kHover;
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
    s.trajectory = Trajectory::kStep;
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
    s.trajectory = Trajectory::kFigure8;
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

control::Setpoint trajectory_setpoint(Trajectory trajectory, double t) {
  control::Setpoint sp;
  switch (trajectory) {
    case Trajectory::kPaper: {
      // Circle of radius 1 m at 0.5 rad/s through the start point, altitude rising smoothly from
      // 1 m to 2 m and back, yaw swinging by 0.3 rad.
      constexpr double kW = 0.5;
      sp.x = axis(std::sin(kW * t), kW * std::cos(kW * t), -kW * kW * std::sin(kW * t));
      sp.y = axis(1.0 - std::cos(kW * t), kW * std::sin(kW * t), kW * kW * std::cos(kW * t));
      sp.z = axis(1.0 + 0.5 * (1.0 - std::cos(kW * t)), 0.5 * kW * std::sin(kW * t), 0.5 * kW * kW * std::cos(kW * t));
      sp.yaw = axis(0.3 * std::sin(kW * t), 0.3 * kW * std::cos(kW * t), -0.3 * kW * kW * std::sin(kW * t));
      break;
    }
    case Trajectory::kHover:
      sp.z = axis(1.5, 0.0, 0.0);
      break;
    case Trajectory::kStep:
      sp.x = axis(step_at(t, 2.0, 1.0), 0.0, 0.0);
      sp.y = axis(step_at(t, 6.0, 1.0), 0.0, 0.0);
      sp.z = axis(1.0 + step_at(t, 10.0, 1.0), 0.0, 0.0);
      sp.yaw = axis(step_at(t, 14.0, 0.5), 0.0, 0.0);
      break;
    case Trajectory::kFigure8: {
      constexpr double kWx = 2.0 * kPi / 10.0;
      constexpr double kWy = 4.0 * kPi / 10.0;
      sp.x = axis(2.0 * std::sin(kWx * t), 2.0 * kWx * std::cos(kWx * t), -2.0 * kWx * kWx * std::sin(kWx * t));
      sp.y = axis(std::sin(kWy * t), kWy * std::cos(kWy * t), -kWy * kWy * std::sin(kWy * t));
      sp.z = axis(1.5, 0.0, 0.0);
      break;
    }
  }
  return sp;
}

}  // namespace windhover::sil
