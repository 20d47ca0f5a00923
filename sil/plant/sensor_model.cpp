#include "sil/plant/sensor_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace windhover::sil {

SensorModel::SensorModel(const SensorNoise& noise, int delay_steps, std::uint64_t seed, Fidelity fidelity)
    : noise_(noise),
      delay_steps_(delay_steps),
      seed_(seed),
      rotor_speed_valid_(fidelity == Fidelity::kFull),
      rng_(seed, 0x73656E736F72ULL) {
  if (delay_steps < 0 || delay_steps > kMaxDelaySteps) {
    throw std::invalid_argument("SensorModel: delay_steps must be in [0, " + std::to_string(kMaxDelaySteps) + "]");
  }
  SensorNoise copy = noise;
  for_each_sensor_noise_field(copy, [](const char* key, double sigma, double /*min*/, double /*max*/) {
    if (!std::isfinite(sigma) || sigma < 0.0) {
      throw std::invalid_argument(std::string("SensorModel: noise '") + key + "' must be finite and >= 0");
    }
  });
}

void SensorModel::reset() {
  rng_.reseed(seed_, 0x73656E736F72ULL);
  head_ = 0;
  count_ = 0;
}

float SensorModel::noisy(double value, double sigma) {
  // Draw only for non-zero sigma, so an exact channel does not shift the others' noise sequence.
  return static_cast<float>(sigma > 0.0 ? value + sigma * rng_.normal() : value);
}

control::VehicleState SensorModel::measure(const PlantState& truth) {
  control::VehicleState m;
  for (int i = 0; i < 3; ++i) {
    m.attitude_rad(i) = noisy(truth.attitude_rad(i), noise_.attitude_rad);
    m.body_rate_rad_s(i) = noisy(truth.body_rate_rad_s(i), noise_.body_rate_rad_s);
    m.position_m(i) = noisy(truth.position_m(i), noise_.position_m);
    m.velocity_m_s(i) = noisy(truth.velocity_m_s(i), noise_.velocity_m_s);
  }
  for (std::size_t i = 0; i < m.rotor_speed_rad_s.size(); ++i) {
    m.rotor_speed_rad_s[i] = noisy(truth.rotor_speed_rad_s[i], noise_.rotor_speed_rad_s);
  }
  m.rotor_speed_valid = rotor_speed_valid_;

  constexpr int kSize = static_cast<int>(std::tuple_size_v<decltype(ring_)>);
  head_ = count_ == 0 ? 0 : (head_ + 1) % kSize;
  ring_[static_cast<std::size_t>(head_)] = m;
  if (count_ < kSize) {
    ++count_;
  }
  const int age = delay_steps_ < count_ ? delay_steps_ : count_ - 1;  // oldest available while filling
  return ring_[static_cast<std::size_t>((head_ - age + kSize) % kSize)];
}

}  // namespace windhover::sil
