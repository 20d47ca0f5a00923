// Power control (PWR, RM0433 section 6.8, base 0x58024800), the system configuration controller's
// power register (SYSCFG_PWRCR, RM0433 12.3.7, SYSCFG base 0x58000400) and the embedded flash
// access control register (FLASH_ACR, RM0433 4.9.1, base 0x52002000).
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct PwrRegisters {
  Reg32 CR1;    // 0x00
  Reg32 CSR1;   // 0x04 ACTVOSRDY bit 13
  Reg32 CR2;    // 0x08
  Reg32 CR3;    // 0x0C supply configuration: BYPASS bit 0, LDOEN bit 1, SCUEN bit 2
  Reg32 CPUCR;  // 0x10
  Reg32 reserved0;  // 0x14
  Reg32 D3CR;   // 0x18 VOS bits 15:14, VOSRDY bit 13
};
static_assert(offsetof(PwrRegisters, CR3) == 0x0C);
static_assert(offsetof(PwrRegisters, D3CR) == 0x18);
inline constexpr std::uintptr_t kPwrAddress = 0x58024800U;

namespace pwr {
inline constexpr std::uint32_t kCr3Bypass = bit(0);
inline constexpr std::uint32_t kCr3LdoEn = bit(1);
inline constexpr std::uint32_t kCr3ScuEn = bit(2);
inline constexpr std::uint32_t kCsr1ActVosRdy = bit(13);
inline constexpr Field kD3crVos{14, 2};  // 0b11 = scale 1 (VOS0 = scale 1 + SYSCFG_PWRCR.ODEN)
inline constexpr std::uint32_t kD3crVosRdy = bit(13);
inline constexpr std::uint32_t kVosScale1 = 0b11U;
}  // namespace pwr

struct SyscfgPwrcrRegister {
  Reg32 PWRCR;  // SYSCFG + 0x2C: ODEN bit 0 (overdrive: VOS0, needed above 400 MHz)
};
inline constexpr std::uintptr_t kSyscfgPwrcrAddress = 0x58000400U + 0x2CU;
inline constexpr std::uint32_t kSyscfgPwrcrOden = bit(0);

struct FlashAcrRegister {
  Reg32 ACR;  // LATENCY bits 3:0 (wait states), WRHIGHFREQ bits 5:4 (programming delay)
};
inline constexpr std::uintptr_t kFlashAcrAddress = 0x52002000U;
namespace flash {
inline constexpr Field kAcrLatency{0, 4};
inline constexpr Field kAcrWrHighFreq{4, 2};
}  // namespace flash

}  // namespace windhover::boards::stm32h743
