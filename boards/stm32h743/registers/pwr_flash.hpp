// Power control (PWR, RM0433 section 6.8, base 0x58024800), the system configuration controller's
// power register (SYSCFG_PWRCR, RM0433 12.3.7, SYSCFG base 0x58000400), the embedded flash
// access control register (FLASH_ACR, RM0433 4.9.1, base 0x52002000) and the flash controller's
// per-bank program/erase registers (FLASH_KEYRx, FLASH_CRx, FLASH_SRx, FLASH_CCRx, RM0433 4.9.2,
// 4.9.4-4.9.6 for bank 1 at 0x52002000; the bank 2 copies are the same registers 0x100 higher,
// RM0433 4.9 register map). Offsets and bits checked against ST's CMSIS device header
// stm32h743xx.h (FLASH_TypeDef: KEYR1 0x04, CR1 0x0C, SR1 0x10, CCR1 0x14, KEYR2 0x104, CR2 0x10C,
// SR2 0x110, CCR2 0x114; the FLASH_CR_/FLASH_SR_/FLASH_CCR_ bit definitions).
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct PwrRegisters {
  Reg32 CR1;        // 0x00
  Reg32 CSR1;       // 0x04 ACTVOSRDY bit 13
  Reg32 CR2;        // 0x08
  Reg32 CR3;        // 0x0C supply configuration: BYPASS bit 0, LDOEN bit 1, SCUEN bit 2
  Reg32 CPUCR;      // 0x10
  Reg32 reserved0;  // 0x14
  Reg32 D3CR;       // 0x18 VOS bits 15:14, VOSRDY bit 13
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

// One bank's program/erase registers, from the bank's base (bank 1: kFlashAcrAddress; bank 2:
// 0x100 higher, where offset 0x00 reads as an alias of FLASH_ACR). Each bank has its own keys,
// lock, busy and error flags, so bank 2 can be erased while bank 1 (the code) is read.
struct FlashBankRegisters {
  Reg32 ACR;      // 0x00 FLASH_ACR (bank 2: its alias)
  Reg32 KEYR;     // 0x04 FLASH_KEYRx: KEY1 then KEY2 clears CR.LOCK; any other write locks until reset
  Reg32 OPTKEYR;  // 0x08 (bank 2: alias)
  Reg32 CR;       // 0x0C FLASH_CRx: write-protected while LOCK = 1
  Reg32 SR;       // 0x10 FLASH_SRx: busy and error flags, read only
  Reg32 CCR;      // 0x14 FLASH_CCRx: write 1 to clear the SR flag at the same position
};
static_assert(offsetof(FlashBankRegisters, KEYR) == 0x04);
static_assert(offsetof(FlashBankRegisters, CR) == 0x0C);
static_assert(offsetof(FlashBankRegisters, SR) == 0x10);
static_assert(offsetof(FlashBankRegisters, CCR) == 0x14);
inline constexpr std::uintptr_t kFlashBank1RegistersAddress = kFlashAcrAddress;
inline constexpr std::uintptr_t kFlashBank2RegistersAddress = kFlashAcrAddress + 0x100U;

// The flash array (RM0433 chapter 4, "Flash memory organization"): two
// banks of eight 128 KiB sectors; bank 1 from 0x08000000, bank 2 from 0x08100000. The unit of
// programming is the 256-bit flash word (32 bytes) with its 10 ECC bits: a flash word can be
// programmed once after an erase (a second program of the same word makes its ECC wrong).
inline constexpr std::uintptr_t kFlashBank1Address = 0x08000000U;
inline constexpr std::uintptr_t kFlashBank2Address = 0x08100000U;
inline constexpr std::uint32_t kFlashSectorBytes = 128U * 1024U;
inline constexpr unsigned kFlashSectorsPerBank = 8;
inline constexpr std::uint32_t kFlashWordBytes = 32;
inline constexpr std::uint32_t kFlashWordWords = kFlashWordBytes / 4U;  // 32-bit stores per flash word

namespace flash {
// KEYR: the unlock sequence (RM0433 chapter 4, "FLASH configuration protection"; FLASH_KEYR1 4.9.2).
inline constexpr std::uint32_t kKey1 = 0x45670123U;
inline constexpr std::uint32_t kKey2 = 0xCDEF89ABU;
// CR
inline constexpr std::uint32_t kCrLock = bit(0);  // set: CR write-protected (set by software, cleared by the keys)
inline constexpr std::uint32_t kCrPg = bit(1);    // program: stores to the bank go to the write buffer
inline constexpr std::uint32_t kCrSer = bit(2);   // sector erase (with START and SNB)
inline constexpr std::uint32_t kCrBer = bit(3);   // bank erase
inline constexpr Field kCrPsize{4, 2};            // program/erase parallelism: 0b10 x32 (2.7-3.6 V supply)
inline constexpr std::uint32_t kPsizeX32 = 0b10U;
inline constexpr std::uint32_t kCrFw = bit(6);     // force write: program a partly filled write buffer (the rest 0xFF)
inline constexpr std::uint32_t kCrStart = bit(7);  // start the erase SER/BER selects
inline constexpr Field kCrSnb{8, 3};               // sector number in the bank, 0..7
// SR
inline constexpr std::uint32_t kSrBsy = bit(0);   // an operation is running
inline constexpr std::uint32_t kSrWbne = bit(1);  // write buffer not empty (a flash word partly written)
inline constexpr std::uint32_t kSrQw = bit(2);    // an operation is queued or running (wait for it to clear)
inline constexpr std::uint32_t kSrCrcBusy = bit(3);
inline constexpr std::uint32_t kSrEop = bit(16);      // end of operation
inline constexpr std::uint32_t kSrWrpErr = bit(17);   // write protection: the sector is protected
inline constexpr std::uint32_t kSrPgsErr = bit(18);   // sequence: a store without PG, or while busy
inline constexpr std::uint32_t kSrStrbErr = bit(19);  // strobe: the same bytes of the write buffer written twice
inline constexpr std::uint32_t kSrIncErr = bit(21);   // inconsistency: a store to another flash word than the buffer's
inline constexpr std::uint32_t kSrOpErr = bit(22);    // an erase or program failed
inline constexpr std::uint32_t kSrRdpErr = bit(23);
inline constexpr std::uint32_t kSrRdsErr = bit(24);
inline constexpr std::uint32_t kSrSneccErr = bit(25);  // single ECC error corrected on a read
inline constexpr std::uint32_t kSrDbeccErr = bit(26);  // double ECC error detected on a read
inline constexpr std::uint32_t kSrCrcEnd = bit(27);
// The flags a program or erase can fail with, and everything CCR clears.
inline constexpr std::uint32_t kSrProgramErrors = kSrWrpErr | kSrPgsErr | kSrStrbErr | kSrIncErr | kSrOpErr;
inline constexpr std::uint32_t kCcrAll =
    kSrEop | kSrProgramErrors | kSrRdpErr | kSrRdsErr | kSrSneccErr | kSrDbeccErr | kSrCrcEnd;
}  // namespace flash

}  // namespace windhover::boards::stm32h743
