// Seeded random numbers that are the same on every platform and standard library.
//
// splitmix64 expands a seed into generator state; xoshiro256** (D. Blackman and S. Vigna,
// "Scrambled linear pseudorandom number generators", ACM TOMS 47(4), 2021; public-domain reference
// algorithm) makes the integer stream; Box-Muller turns it into normals. std::normal_distribution is
// not used: its algorithm is implementation-defined, so sequences differ between standard libraries.
// The integer stream is bit-identical everywhere; the normals depend only on sqrt/log/sin/cos.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace windhover::sil {

// One step of splitmix64 (S. Vigna, public-domain reference algorithm).
[[nodiscard]] inline std::uint64_t splitmix64(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

class Rng {
 public:
  // `stream` separates independent users of one scenario seed (turbulence, sensor noise, ...).
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) { reseed(seed, stream); }

  void reseed(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t sm = seed ^ (stream * 0xD1B54A32D192ED03ULL);
    for (auto& word : s_) {
      word = splitmix64(sm);
    }
    has_spare_ = false;
    spare_ = 0.0;
  }

  // xoshiro256**
  [[nodiscard]] std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  [[nodiscard]] double uniform() { return static_cast<double>(next_u64() >> 11U) * 0x1.0p-53; }

  // Standard normal N(0, 1) by the Box-Muller transform; the second value of each pair is kept.
  [[nodiscard]] double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(next_u64() >> 11U) + 1.0) * 0x1.0p-53;  // (0, 1]: log finite
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  [[nodiscard]] static std::uint64_t rotl(std::uint64_t x, int k) {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }

  std::array<std::uint64_t, 4> s_{};
  bool has_spare_{false};
  double spare_{0.0};
};

}  // namespace windhover::sil
