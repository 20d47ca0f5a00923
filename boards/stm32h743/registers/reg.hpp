// Register access helpers for the STM32H743 register blocks. Each block is a struct of 32-bit
// registers laid out as in ST's RM0433 (STM32H742/743/753/750 reference manual, rev. 8), with the
// offsets checked by static_assert; the drivers take a reference to a block, so the host tests
// hand them a block in RAM (tests/boards/stm32h743).
#pragma once

#include <cstdint>

namespace windhover::boards::stm32h743 {

using Reg32 = volatile std::uint32_t;

// A bit field: `width` bits at `shift`.
struct Field {
  unsigned shift;
  unsigned width;
  [[nodiscard]] constexpr std::uint32_t mask() const {
    return (width >= 32U ? 0xFFFFFFFFU : ((1U << width) - 1U)) << shift;
  }
  [[nodiscard]] constexpr std::uint32_t operator()(std::uint32_t value) const { return (value << shift) & mask(); }
  [[nodiscard]] constexpr std::uint32_t get(std::uint32_t reg) const { return (reg & mask()) >> shift; }
};

[[nodiscard]] constexpr std::uint32_t bit(unsigned n) { return 1U << n; }

// Read-modify-write of the bits in `mask`.
inline void modify(Reg32& reg, std::uint32_t mask, std::uint32_t value) { reg = (reg & ~mask) | (value & mask); }

}  // namespace windhover::boards::stm32h743
