#include "sil/compare/scenarios.hpp"

#include <stdexcept>

#include "sil/sim/closed_loop.hpp"
#include "sil/sim/scenario.hpp"

namespace windhover::sil {
namespace {

std::vector<ComparisonScenario> make_scenarios() {
  // The base scenarios' own mismatch (hover and figure8: 20 %) is folded into mass_inertia_factor so
  // that every factor the plant flies is in one MismatchSpec (campaign.cpp).
  const double hover_factor = 1.0 + find_scenario("hover").mismatch;
  const double figure8_factor = 1.0 + find_scenario("figure8").mismatch;
  std::vector<ComparisonScenario> list;
  {
    ComparisonScenario s;
    s.name = "paper";
    s.description = "eq. 35 on the nominal plant with ideal actuators (the paper's setting), Iris";
    s.base = "paper";
    s.airframes = {"iris"};  // eq. 35's 10 N upward exceeds the OS4's 6.4 N weight
    s.randomized = false;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "hover";
    s.description = "hold (0, 0, 1.5) m in gusts and light turbulence, 20% heavier";
    s.base = "hover";
    s.mass_inertia_factor = hover_factor;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "hover-storm";
    s.description = "hold (0, 0, 1.5) m in strong wind, 1.5x gusts, moderate turbulence, 20% heavier";
    s.base = "hover";
    s.wind = strong_wind();
    s.mass_inertia_factor = hover_factor;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "figure8";
    s.description = "figure eight in gusts and light turbulence, 20% heavier";
    s.base = "figure8";
    s.mass_inertia_factor = figure8_factor;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "mass-inertia";
    s.description = "figure eight in gusts, mass and inertias drawn in [0.7, 1.3] x nominal";
    s.base = "figure8";
    s.draw_mass_inertia = true;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "motor-lag";
    s.description = "figure eight in gusts, 20% heavier, rotor time constant drawn in [0.5, 2] x nominal";
    s.base = "figure8";
    s.mass_inertia_factor = figure8_factor;
    s.draw_motor_time_constant = true;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "noise-delay";
    s.description = "figure eight in gusts, 20% heavier, sensor noise and 5 ms measurement delay";
    s.base = "figure8";
    s.mass_inertia_factor = figure8_factor;
    s.noise = true;
    s.delay_s = 0.005;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "thrust-loss";
    s.description = "figure eight in gusts, thrust cut to [1.15, 1.4] x the weight (rotor saturation)";
    s.base = "figure8";
    s.draw_thrust_coeff = true;
    list.push_back(s);
  }
  {
    ComparisonScenario s;
    s.name = "step";
    s.description = "1 m steps in x, y, z and 0.5 rad in yaw, no wind (saturating reference)";
    s.base = "step";
    s.randomized = false;
    list.push_back(s);
  }
  return list;
}

}  // namespace

WindParams strong_wind() {
  WindParams w = scenario_wind();
  w.steady_m_s = {2.5, 1.0, 0.0};
  for (DiscreteGust& g : w.gusts) {
    g.amplitude_m_s *= 1.5;
  }
  w.turbulence.wind_speed_at_20ft_m_s = kW20Moderate_m_s;
  return w;
}

const std::vector<ComparisonScenario>& comparison_scenarios() {
  static const std::vector<ComparisonScenario> list = make_scenarios();
  return list;
}

const ComparisonScenario& find_comparison_scenario(const std::string& name) {
  for (const ComparisonScenario& s : comparison_scenarios()) {
    if (s.name == name) {
      return s;
    }
  }
  std::string known;
  for (const ComparisonScenario& s : comparison_scenarios()) {
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("unknown scenario '" + name + "'; allowed: " + known);
}

}  // namespace windhover::sil
