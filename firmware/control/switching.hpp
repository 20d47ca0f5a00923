// The switching term sw(S) of the sliding-mode laws (eq. 15, 20, 29, 33).
// The paper writes sgn(S) and lists epsilon = 0.01 among its gains: docs/equations.md section 3 reads
// that epsilon as a boundary layer, sw(S) = sat(S/epsilon). All three are selectable.
#pragma once

#include <cmath>
#include <cstdint>

namespace windhover::control {

enum class SwitchingFunction : std::uint8_t {
  kSign = 0,        // sgn(S): the paper's law as written; chatters at the sample rate
  kSaturation = 1,  // sat(S/epsilon): linear inside |S| < epsilon, +-1 outside
  kTanh = 2,        // tanh(S/epsilon): smooth boundary layer
};

// Returns sw(S) in [-1, 1]. epsilon (same unit as S) is ignored by kSign.
[[nodiscard]] inline float switching(SwitchingFunction kind, float s, float epsilon) {
  switch (kind) {
    case SwitchingFunction::kSign:
      return s > 0.0F ? 1.0F : (s < 0.0F ? -1.0F : 0.0F);
    case SwitchingFunction::kSaturation: {
      const float r = s / epsilon;
      return r > 1.0F ? 1.0F : (r < -1.0F ? -1.0F : r);
    }
    case SwitchingFunction::kTanh:
      return std::tanh(s / epsilon);
  }
  return 0.0F;
}

}  // namespace windhover::control
