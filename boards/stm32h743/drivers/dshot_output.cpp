#include "boards/stm32h743/drivers/dshot_output.hpp"

#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::stm32h743 {

namespace cm = boards::cortex_m;

// The first DSB orders the table's stores (and, as a compiler barrier, keeps them) before the
// clean; the last one makes the lines reach memory before the stream is enabled.
void CortexM7DataCache::clean(const volatile void* address, std::size_t bytes) const {
  constexpr std::uintptr_t kLine = 32;
  cm::ScbRegisters& scb = cm::at<cm::ScbRegisters>(cm::kScbAddress);
  const auto start = reinterpret_cast<std::uintptr_t>(address);
  cm::dsb();
  for (std::uintptr_t a = start & ~(kLine - 1U); a < start + bytes; a += kLine) {
    scb.DCCMVAC = static_cast<std::uint32_t>(a);
  }
  cm::dsb();
}

// The one instantiation the image links.
template class BasicDshotOutput<CortexM7DataCache>;

}  // namespace windhover::boards::stm32h743
