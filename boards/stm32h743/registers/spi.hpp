// Serial peripheral interface (SPI/I2S), RM0433 chapter 50 "Serial peripheral interface (SPI)",
// register descriptions "SPI/I2S registers". SPI1 at 0x40013000, SPI2 0x40003800, SPI3 0x40003C00, SPI4
// 0x40013400, SPI5 0x40015000 (RM0433 table 8), SPI6 0x58001400 (D3 APB4).
// Offsets and bit positions checked against ST's CMSIS device header stm32h743xx.h
// (STM32CubeH7, SPI_TypeDef and the SPI_CR1_/SPI_CFG1_/SPI_CFG2_/SPI_SR_/SPI_IFCR_ definitions)
// and the SPI*_BASE addresses there (APB2PERIPH_BASE + 0x3000 / 0x3400 / 0x5000, APB1PERIPH_BASE
// + 0x3800 / 0x3C00, D3_APB1PERIPH_BASE + 0x1400). The RCC bits for SPI1 are here, not in rcc.hpp
// (shared): RCC_APB2ENR.SPI1EN bit 12 and RCC_D2CCIP1R.SPI123SEL bits 14:12 (RM0433 8.7.48,
// 8.7.20 as rcc.hpp numbers them; CMSIS RCC_APB2ENR_SPI1EN_Pos = 12, RCC_D2CCIP1R_SPI123SEL_Pos = 12).
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct SpiRegisters {
  Reg32 CR1;        // 0x00 control 1: SPE, CSTART, SSI
  Reg32 CR2;        // 0x04 control 2: TSIZE
  Reg32 CFG1;       // 0x08 configuration 1: DSIZE, FTHLV, MBR; write-protected while SPE = 1
  Reg32 CFG2;       // 0x0C configuration 2: mode, master, CPOL/CPHA, SSM; write-protected while SPE = 1
  Reg32 IER;        // 0x10 interrupt enable
  Reg32 SR;         // 0x14 status, read only
  Reg32 IFCR;       // 0x18 interrupt/status flags clear, write 1 to clear
  Reg32 reserved0;  // 0x1C
  Reg32 TXDR;       // 0x20 transmit data: the access size is the number of frames pushed
  Reg32 reserved1[3];
  Reg32 RXDR;  // 0x30 receive data: the access size is the number of frames popped
  Reg32 reserved2[3];
  Reg32 CRCPOLY;  // 0x40
  Reg32 TXCRC;    // 0x44
  Reg32 RXCRC;    // 0x48
  Reg32 UDRDR;    // 0x4C underrun data (slave only)
  Reg32 I2SCFGR;  // 0x50 I2S configuration; 0 = SPI mode
};
static_assert(offsetof(SpiRegisters, CR2) == 0x04);
static_assert(offsetof(SpiRegisters, CFG1) == 0x08);
static_assert(offsetof(SpiRegisters, CFG2) == 0x0C);
static_assert(offsetof(SpiRegisters, IER) == 0x10);
static_assert(offsetof(SpiRegisters, SR) == 0x14);
static_assert(offsetof(SpiRegisters, IFCR) == 0x18);
static_assert(offsetof(SpiRegisters, TXDR) == 0x20);
static_assert(offsetof(SpiRegisters, RXDR) == 0x30);
static_assert(offsetof(SpiRegisters, CRCPOLY) == 0x40);
static_assert(offsetof(SpiRegisters, UDRDR) == 0x4C);
static_assert(offsetof(SpiRegisters, I2SCFGR) == 0x50);

inline constexpr std::uintptr_t kSpi1Address = 0x40013000U;
inline constexpr std::uintptr_t kSpi2Address = 0x40003800U;
inline constexpr std::uintptr_t kSpi3Address = 0x40003C00U;
inline constexpr std::uintptr_t kSpi4Address = 0x40013400U;
inline constexpr std::uintptr_t kSpi5Address = 0x40015000U;
inline constexpr std::uintptr_t kSpi6Address = 0x58001400U;

namespace spi {
// CR1
inline constexpr std::uint32_t kCr1Spe = bit(0);  // peripheral enable; 0 flushes the FIFOs and resets the state machine
inline constexpr std::uint32_t kCr1Masrx = bit(8);   // master automatic suspend in receive mode
inline constexpr std::uint32_t kCr1Cstart = bit(9);  // master transfer start (cleared by hardware at EOT)
inline constexpr std::uint32_t kCr1Csusp = bit(10);  // master suspend request
inline constexpr std::uint32_t kCr1Ssi = bit(12);    // internal SS level when SSM = 1
inline constexpr std::uint32_t kCr1Iolock = bit(16);
// CR2
inline constexpr Field kCr2Tsize{0, 16};  // frames in the transfer; EOT after that many
inline constexpr std::uint32_t kMaxTransferFrames = 0xFFFFU;
// CFG1 (reset value 0x00070007: DSIZE and CRCSIZE 8 bits)
inline constexpr Field kCfg1Dsize{0, 5};  // frame size - 1: 7 = 8 bits
inline constexpr Field kCfg1Fthlv{5, 4};  // FIFO threshold - 1 frames: 0 = RXP/TXP per frame
inline constexpr Field kCfg1Udrcfg{9, 2};
inline constexpr Field kCfg1Udrdet{11, 2};
inline constexpr std::uint32_t kCfg1Rxdmaen = bit(14);
inline constexpr std::uint32_t kCfg1Txdmaen = bit(15);
inline constexpr Field kCfg1Crcsize{16, 5};  // kept at its reset value 7 with CRC off
inline constexpr std::uint32_t kCfg1Crcen = bit(22);
inline constexpr Field kCfg1Mbr{28, 3};  // master baud rate: SCK = spi_ker_ck / 2^(MBR + 1)
// CFG2
inline constexpr Field kCfg2Mssi{0, 4};  // master SS idleness (SCK periods after SS)
inline constexpr Field kCfg2Midi{4, 4};  // master inter-data idleness
inline constexpr std::uint32_t kCfg2Ioswp = bit(15);
inline constexpr Field kCfg2Comm{17, 2};  // 0 = full duplex
inline constexpr Field kCfg2Sp{19, 3};    // 0 = Motorola
inline constexpr std::uint32_t kCfg2Master = bit(22);
inline constexpr std::uint32_t kCfg2Lsbfrst = bit(23);
inline constexpr std::uint32_t kCfg2Cpha = bit(24);
inline constexpr std::uint32_t kCfg2Cpol = bit(25);
inline constexpr std::uint32_t kCfg2Ssm = bit(26);  // software slave management: SS input = CR1.SSI
inline constexpr std::uint32_t kCfg2Ssiop = bit(28);
inline constexpr std::uint32_t kCfg2Ssoe = bit(29);
inline constexpr std::uint32_t kCfg2Ssom = bit(30);
inline constexpr std::uint32_t kCfg2Afcntr = bit(31);  // keep the pins driven (SCK at its idle level) while SPE = 0
// SR
inline constexpr std::uint32_t kSrRxp = bit(0);  // RxFIFO holds at least FTHLV + 1 frames
inline constexpr std::uint32_t kSrTxp = bit(1);  // TxFIFO has room for FTHLV + 1 frames
inline constexpr std::uint32_t kSrDxp = bit(2);
inline constexpr std::uint32_t kSrEot = bit(3);   // end of transfer: TSIZE frames sent and received
inline constexpr std::uint32_t kSrTxtf = bit(4);  // TSIZE frames written to TXDR
inline constexpr std::uint32_t kSrUdr = bit(5);
inline constexpr std::uint32_t kSrOvr = bit(6);  // RxFIFO full when a frame arrived: the frame is lost
inline constexpr std::uint32_t kSrCrce = bit(7);
inline constexpr std::uint32_t kSrTifre = bit(8);
inline constexpr std::uint32_t kSrModf = bit(9);  // mode fault (SS low in master mode)
inline constexpr std::uint32_t kSrTserf = bit(10);
inline constexpr std::uint32_t kSrSusp = bit(11);
inline constexpr std::uint32_t kSrTxc = bit(12);
inline constexpr Field kSrRxplvl{13, 2};
inline constexpr std::uint32_t kSrRxwne = bit(15);
inline constexpr Field kSrCtsize{16, 16};
// IFCR: the same positions as the SR flags they clear
inline constexpr std::uint32_t kIfcrEotc = bit(3);
inline constexpr std::uint32_t kIfcrTxtfc = bit(4);
inline constexpr std::uint32_t kIfcrUdrc = bit(5);
inline constexpr std::uint32_t kIfcrOvrc = bit(6);
inline constexpr std::uint32_t kIfcrCrcec = bit(7);
inline constexpr std::uint32_t kIfcrTifrec = bit(8);
inline constexpr std::uint32_t kIfcrModfc = bit(9);
inline constexpr std::uint32_t kIfcrTserfc = bit(10);
inline constexpr std::uint32_t kIfcrSuspc = bit(11);
inline constexpr std::uint32_t kIfcrAll = 0xFF8U;  // bits 3..11
// RCC (see the header comment)
inline constexpr std::uint32_t kRccApb2enrSpi1En = bit(12);
inline constexpr Field kRccD2ccip1rSpi123sel{12, 3};  // 0 = pll1_q_ck (reset), 1 = pll2_p_ck, 2 = pll3_p_ck, 4 = per_ck
}  // namespace spi

}  // namespace windhover::boards::stm32h743
