// DMA controllers DMA1/DMA2 (RM0433 section 15 "Direct memory access controller", its "DMA
// registers") and the request multiplexer DMAMUX1 (RM0433 section 17, "DMAMUX registers"). DMA1 at
// 0x40020000, DMA2 at 0x40020400, DMAMUX1 at 0x40020800 (RM0433 table 8), all on AHB1 in D2. Each
// DMA has 8 streams; stream s of DMA1 takes its request from DMAMUX1 channel s, stream s of DMA2
// from channel 8 + s ("DMAMUX implementation"). DMA1/2 reach the AXI SRAM and the D2 SRAMs, not
// the DTCM (RM0433 2.1 "System architecture"): buffers they read live in .axi_bss (stm32h743.ld).
// Offsets and bit positions checked against ST's CMSIS stm32h743xx.h.
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct DmaStreamRegisters {
  Reg32 CR;    // +0x00 configuration
  Reg32 NDTR;  // +0x04 number of data items to transfer, 16 bits
  Reg32 PAR;   // +0x08 peripheral address
  Reg32 M0AR;  // +0x0C memory 0 address
  Reg32 M1AR;  // +0x10 memory 1 address (double-buffer mode only)
  Reg32 FCR;   // +0x14 FIFO control
};
static_assert(sizeof(DmaStreamRegisters) == 0x18);

struct DmaRegisters {
  Reg32 LISR;               // 0x00 interrupt status, streams 0-3
  Reg32 HISR;               // 0x04 streams 4-7
  Reg32 LIFCR;              // 0x08 interrupt flag clear, streams 0-3: write 1 to clear
  Reg32 HIFCR;              // 0x0C streams 4-7
  DmaStreamRegisters S[8];  // 0x10 + 0x18 * stream
};
static_assert(offsetof(DmaRegisters, LIFCR) == 0x08);
static_assert(offsetof(DmaRegisters, S) == 0x10);
static_assert(offsetof(DmaRegisters, S[5]) == 0x88);
static_assert(offsetof(DmaRegisters, S[7].FCR) == 0xCC);

// DMAMUX1: one request-line multiplexer channel per DMA stream (DMAMUX_CxCR); the
// request generator and status registers above 0x40 are not used.
struct DmamuxRegisters {
  Reg32 CCR[16];  // 0x00 + 4 * channel
};
static_assert(offsetof(DmamuxRegisters, CCR[8]) == 0x20);

inline constexpr std::uintptr_t kDma1Address = 0x40020000U;
inline constexpr std::uintptr_t kDma2Address = 0x40020400U;
inline constexpr std::uintptr_t kDmamux1Address = 0x40020800U;

namespace dma {
// DMA_SxCR
inline constexpr std::uint32_t kCrEn = bit(0);  // stream enable; reads 0 once the transfer is complete
inline constexpr std::uint32_t kCrTcie = bit(4);
inline constexpr Field kCrDir{6, 2};  // 0b01 = memory to peripheral
inline constexpr std::uint32_t kCrCirc = bit(8);
inline constexpr std::uint32_t kCrPinc = bit(9);
inline constexpr std::uint32_t kCrMinc = bit(10);
inline constexpr Field kCrPsize{11, 2};  // 0b10 = 32 bits
inline constexpr Field kCrMsize{13, 2};
inline constexpr Field kCrPl{16, 2};  // priority: 0b10 = high
inline constexpr std::uint32_t kCrDbm = bit(18);
inline constexpr std::uint32_t kCrTrbuff = bit(20);
inline constexpr std::uint32_t kDirMemoryToPeripheral = 0b01U;
inline constexpr std::uint32_t kSizeWord = 0b10U;
inline constexpr std::uint32_t kPriorityHigh = 0b10U;
// DMA_SxFCR: DMDIS = 0 is direct mode (each request moves one item, PSIZE = MSIZE).
inline constexpr std::uint32_t kFcrDmdis = bit(2);
// DMA_LISR/HISR and LIFCR/HIFCR: per stream FEIF (bit 0), DMEIF (2), TEIF (3), HTIF (4), TCIF (5),
// at offset 0, 6, 16, 22 of the low (streams 0-3) or high (4-7) register.
inline constexpr std::uint32_t kFlagFe = bit(0);
inline constexpr std::uint32_t kFlagDme = bit(2);
inline constexpr std::uint32_t kFlagTe = bit(3);
inline constexpr std::uint32_t kFlagHt = bit(4);
inline constexpr std::uint32_t kFlagTc = bit(5);
inline constexpr std::uint32_t kFlagsAll = kFlagFe | kFlagDme | kFlagTe | kFlagHt | kFlagTc;
[[nodiscard]] constexpr unsigned flag_shift(unsigned stream) {
  constexpr unsigned kShift[4] = {0U, 6U, 16U, 22U};
  return kShift[stream % 4U];
}
// DMAMUX_CxCR: DMAREQ_ID bits 7:0.
inline constexpr Field kMuxCcrDmareqId{0, 8};
// DMAMUX1 request input of TIM1's update event: RM0433 table 121 "DMAMUX1: assignment of
// multiplexer inputs to resources", input 15 = tim1_up_dma (11-14 are tim1_ch1..ch4).
inline constexpr std::uint32_t kRequestTim1Up = 15U;
// The DMAMUX1 channel that drives stream `stream` (0..7) of DMA `controller` (1 or 2).
[[nodiscard]] constexpr unsigned dmamux1_channel(unsigned controller, unsigned stream) {
  return (controller == 2U ? 8U : 0U) + stream;
}
}  // namespace dma

}  // namespace windhover::boards::stm32h743
