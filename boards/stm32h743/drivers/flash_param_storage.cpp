#include "boards/stm32h743/drivers/flash_param_storage.hpp"

#include "boards/common/cortex_m/core_registers.hpp"

namespace windhover::boards::stm32h743 {

namespace cm = boards::cortex_m;

void FlashMmio::write_control(std::uint32_t v) {
  bank_->CR = v;
  cm::dsb();
}

// A 32-bit store into the write buffer; the DSB makes the stores reach the controller in order
// (the eighth one fills the buffer and starts the programming, QW).
void FlashMmio::store(std::uintptr_t address, std::uint32_t value) {
  *reinterpret_cast<volatile std::uint32_t*>(address) = value;  // NOLINT: the flash array
  cm::dsb();
}

// Invalidates the data cache lines of [address, address + size) (DCIMVAC, 32-byte lines; the
// region is write-through, so nothing is lost), then copies the bytes.
void FlashMmio::read(std::uintptr_t address, std::span<std::uint8_t> out) const {
  constexpr std::uintptr_t kLine = 32;
  cm::ScbRegisters& scb = cm::at<cm::ScbRegisters>(cm::kScbAddress);
  cm::dsb();
  for (std::uintptr_t a = address & ~(kLine - 1U); a < address + out.size(); a += kLine) {
    scb.DCIMVAC = static_cast<std::uint32_t>(a);
  }
  cm::dsb();
  cm::isb();
  const auto* src = reinterpret_cast<const volatile std::uint8_t*>(address);  // NOLINT: the flash array
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = src[i];
  }
}

// The one instantiation the image links.
template class BasicFlashParamStorage<FlashMmio>;

static_assert(hal::ParamStorage<FlashParamStorage>);

}  // namespace windhover::boards::stm32h743
