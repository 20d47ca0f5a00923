// Controller area network with flexible data rate (FDCAN), RM0433 section 56 (56.5 "FDCAN
// registers", 56.4.17-56.4.22 message RAM elements). FDCAN1 at 0x4000A000, FDCAN2 at 0x4000A400;
// the 10 KiB message RAM both share at 0x4000AC00 (RM0433 table 8; 56.4.11 "Message RAM").
// Classic CAN only here: CCCR.FDOE stays 0, so only the nominal bit timing (NBTP) is used.
#pragma once

#include <cstddef>

#include "boards/stm32h743/registers/reg.hpp"

namespace windhover::boards::stm32h743 {

struct FdcanRegisters {
  Reg32 CREL;  // 0x000 core release
  Reg32 ENDN;  // 0x004 endian (reads 0x87654321)
  Reg32 reserved0;
  Reg32 DBTP;  // 0x00C data bit timing (CAN FD only)
  Reg32 TEST;  // 0x010
  Reg32 RWD;   // 0x014
  Reg32 CCCR;  // 0x018 CC control (56.5.6)
  Reg32 NBTP;  // 0x01C nominal bit timing and prescaler (56.5.7)
  Reg32 TSCC;  // 0x020 timestamp counter configuration
  Reg32 TSCV;  // 0x024
  Reg32 TOCC;  // 0x028
  Reg32 TOCV;  // 0x02C
  Reg32 reserved1[4];
  Reg32 ECR;   // 0x040 error counters (56.5.13)
  Reg32 PSR;   // 0x044 protocol status (56.5.14)
  Reg32 TDCR;  // 0x048
  Reg32 reserved2;
  Reg32 IR;   // 0x050 interrupt flags, write 1 to clear (56.5.17)
  Reg32 IE;   // 0x054
  Reg32 ILS;  // 0x058
  Reg32 ILE;  // 0x05C
  Reg32 reserved3[8];
  Reg32 GFC;    // 0x080 global filter configuration (56.5.21)
  Reg32 SIDFC;  // 0x084 standard ID filter configuration (56.5.22)
  Reg32 XIDFC;  // 0x088 extended ID filter configuration (56.5.23)
  Reg32 reserved4;
  Reg32 XIDAM;   // 0x090 extended ID AND mask (56.5.24)
  Reg32 HPMS;    // 0x094
  Reg32 NDAT1;   // 0x098
  Reg32 NDAT2;   // 0x09C
  Reg32 RXF0C;   // 0x0A0 Rx FIFO 0 configuration (56.5.29)
  Reg32 RXF0S;   // 0x0A4 Rx FIFO 0 status (56.5.30)
  Reg32 RXF0A;   // 0x0A8 Rx FIFO 0 acknowledge (56.5.31)
  Reg32 RXBC;    // 0x0AC
  Reg32 RXF1C;   // 0x0B0
  Reg32 RXF1S;   // 0x0B4
  Reg32 RXF1A;   // 0x0B8
  Reg32 RXESC;   // 0x0BC Rx buffer/FIFO element size configuration (56.5.36)
  Reg32 TXBC;    // 0x0C0 Tx buffer configuration (56.5.37)
  Reg32 TXFQS;   // 0x0C4 Tx FIFO/queue status (56.5.38)
  Reg32 TXESC;   // 0x0C8 Tx buffer element size configuration (56.5.39)
  Reg32 TXBRP;   // 0x0CC Tx buffer request pending
  Reg32 TXBAR;   // 0x0D0 Tx buffer add request (56.5.41)
  Reg32 TXBCR;   // 0x0D4 Tx buffer cancellation request
  Reg32 TXBTO;   // 0x0D8 Tx buffer transmission occurred
  Reg32 TXBCF;   // 0x0DC Tx buffer cancellation finished
  Reg32 TXBTIE;  // 0x0E0
  Reg32 TXBCIE;  // 0x0E4
  Reg32 reserved5[2];
  Reg32 TXEFC;  // 0x0F0 Tx event FIFO configuration
  Reg32 TXEFS;  // 0x0F4
  Reg32 TXEFA;  // 0x0F8
};
static_assert(offsetof(FdcanRegisters, CCCR) == 0x018);
static_assert(offsetof(FdcanRegisters, NBTP) == 0x01C);
static_assert(offsetof(FdcanRegisters, ECR) == 0x040);
static_assert(offsetof(FdcanRegisters, PSR) == 0x044);
static_assert(offsetof(FdcanRegisters, IR) == 0x050);
static_assert(offsetof(FdcanRegisters, GFC) == 0x080);
static_assert(offsetof(FdcanRegisters, XIDAM) == 0x090);
static_assert(offsetof(FdcanRegisters, RXF0C) == 0x0A0);
static_assert(offsetof(FdcanRegisters, RXESC) == 0x0BC);
static_assert(offsetof(FdcanRegisters, TXBC) == 0x0C0);
static_assert(offsetof(FdcanRegisters, TXBAR) == 0x0D0);
static_assert(offsetof(FdcanRegisters, TXEFC) == 0x0F0);

inline constexpr std::uintptr_t kFdcan1Address = 0x4000A000U;
inline constexpr std::uintptr_t kFdcan2Address = 0x4000A400U;
inline constexpr std::uintptr_t kFdcanMessageRamAddress = 0x4000AC00U;
inline constexpr std::size_t kFdcanMessageRamWords = 2560U;  // 10 KiB, shared by FDCAN1 and FDCAN2

namespace fdcan {
// CCCR
inline constexpr std::uint32_t kCccrInit = bit(0);  // initialization: the core is off the bus
inline constexpr std::uint32_t kCccrCce = bit(1);   // configuration change enable (with INIT)
inline constexpr std::uint32_t kCccrDar = bit(6);   // disable automatic retransmission
inline constexpr std::uint32_t kCccrFdoe = bit(8);  // FD operation enable
inline constexpr std::uint32_t kCccrBrse = bit(9);  // bit rate switching enable
inline constexpr std::uint32_t kCccrTxp = bit(14);  // transmit pause
// NBTP: every field holds its value minus one
inline constexpr Field kNbtpNtseg2{0, 7};  // 1..128 tq after the sample point
inline constexpr Field kNbtpNtseg1{8, 8};  // 2..256 tq before it (prop + phase 1)
inline constexpr Field kNbtpNbrp{16, 9};   // prescaler 1..512
inline constexpr Field kNbtpNsjw{25, 7};   // resynchronization jump width 1..128 tq
// ECR
inline constexpr Field kEcrTec{0, 8};             // transmit error counter
inline constexpr Field kEcrRec{8, 7};             // receive error counter
inline constexpr std::uint32_t kEcrRp = bit(15);  // receive error passive
inline constexpr Field kEcrCel{16, 8};            // CAN error logging (counts to 255, cleared on read)
// PSR
inline constexpr Field kPsrLec{0, 3};            // last error code: 0 none, 7 no change
inline constexpr std::uint32_t kPsrEp = bit(5);  // error passive
inline constexpr std::uint32_t kPsrEw = bit(6);  // warning
inline constexpr std::uint32_t kPsrBo = bit(7);  // bus off
// IR
inline constexpr std::uint32_t kIrRf0n = bit(0);  // Rx FIFO 0 new message
inline constexpr std::uint32_t kIrRf0f = bit(2);  // Rx FIFO 0 full
inline constexpr std::uint32_t kIrRf0l = bit(3);  // Rx FIFO 0 message lost
inline constexpr std::uint32_t kIrTc = bit(9);    // transmission completed
inline constexpr std::uint32_t kIrTfe = bit(11);  // Tx FIFO empty
inline constexpr std::uint32_t kIrBo = bit(25);   // bus off status changed
// GFC: what happens to frames no filter element matches
inline constexpr std::uint32_t kGfcRrfe = bit(0);  // reject remote frames, extended
inline constexpr std::uint32_t kGfcRrfs = bit(1);  // reject remote frames, standard
inline constexpr Field kGfcAnfe{2, 2};             // non-matching extended: 0 = FIFO 0, 1 = FIFO 1, 2/3 = reject
inline constexpr Field kGfcAnfs{4, 2};             // non-matching standard
inline constexpr std::uint32_t kGfcAcceptFifo0 = 0U;
inline constexpr std::uint32_t kGfcReject = 2U;
// SIDFC / XIDFC / RXF0C / TXBC: start addresses are word offsets in the message RAM in bits 15:2
inline constexpr Field kStartAddress{2, 14};
inline constexpr Field kSidfcLss{16, 8};  // standard filter elements 0..128
inline constexpr Field kXidfcLse{16, 8};  // extended filter elements 0..64
inline constexpr Field kXidamEidm{0, 29};
inline constexpr Field kRxf0cF0s{16, 7};  // Rx FIFO 0 elements 0..64
inline constexpr Field kRxf0cF0wm{24, 7};
inline constexpr std::uint32_t kRxf0cF0om = bit(31);  // 0 = blocking (new frames lost when full)
// RXF0S
inline constexpr Field kRxf0sF0fl{0, 7};   // fill level
inline constexpr Field kRxf0sF0gi{8, 6};   // get index
inline constexpr Field kRxf0sF0pi{16, 6};  // put index
inline constexpr std::uint32_t kRxf0sF0f = bit(24);
inline constexpr std::uint32_t kRxf0sRf0l = bit(25);
inline constexpr Field kRxf0aF0ai{0, 6};
// RXESC / TXESC: data field size, 0 = 8 bytes
inline constexpr Field kRxescF0ds{0, 3};
inline constexpr Field kTxescTbds{0, 3};
// TXBC
inline constexpr Field kTxbcNdtb{16, 6};             // dedicated Tx buffers
inline constexpr Field kTxbcTfqs{24, 6};             // Tx FIFO/queue elements 0..32
inline constexpr std::uint32_t kTxbcTfqm = bit(30);  // 0 = FIFO
// TXFQS
inline constexpr Field kTxfqsTffl{0, 6};              // Tx FIFO free level
inline constexpr Field kTxfqsTfgi{8, 5};              // get index
inline constexpr Field kTxfqsTfqpi{16, 5};            // put index
inline constexpr std::uint32_t kTxfqsTfqf = bit(21);  // Tx FIFO full

// Message RAM elements (RM0433 56.4.17-56.4.22)
// Rx element word R0 and Tx element word T0
inline constexpr std::uint32_t kElementEsi = bit(31);
inline constexpr std::uint32_t kElementXtd = bit(30);  // extended identifier
inline constexpr std::uint32_t kElementRtr = bit(29);  // remote frame
inline constexpr Field kElementExtendedId{0, 29};
inline constexpr Field kElementStandardId{18, 11};
// Rx element word R1
inline constexpr Field kRxR1Rxts{0, 16};
inline constexpr Field kRxR1Dlc{16, 4};
inline constexpr std::uint32_t kRxR1Brs = bit(20);
inline constexpr std::uint32_t kRxR1Fdf = bit(21);
inline constexpr Field kRxR1Fidx{24, 7};
inline constexpr std::uint32_t kRxR1Anmf = bit(31);
// Tx element word T1
inline constexpr Field kTxT1Dlc{16, 4};
inline constexpr std::uint32_t kTxT1Brs = bit(20);
inline constexpr std::uint32_t kTxT1Fdf = bit(21);
inline constexpr std::uint32_t kTxT1Efc = bit(23);  // store a Tx event
inline constexpr Field kTxT1Mm{24, 8};
// Standard filter element (one word)
inline constexpr Field kSfeSft{30, 2};   // 0 range, 1 dual, 2 classic (id/mask), 3 disabled
inline constexpr Field kSfeSfec{27, 3};  // 0 disable, 1 FIFO 0, 2 FIFO 1, 3 reject, ...
inline constexpr Field kSfeSfid1{16, 11};
inline constexpr Field kSfeSfid2{0, 11};
// Extended filter element (two words F0, F1)
inline constexpr Field kXfeF0Efec{29, 3};  // 0 disable, 1 FIFO 0, 2 FIFO 1, 3 reject, ...
inline constexpr Field kXfeF0Efid1{0, 29};
inline constexpr Field kXfeF1Eft{30, 2};  // 0 range with XIDAM, 1 dual, 2 classic (id/mask), 3 range
inline constexpr Field kXfeF1Efid2{0, 29};
inline constexpr std::uint32_t kFilterConfigFifo0 = 1U;
inline constexpr std::uint32_t kFilterConfigReject = 3U;
inline constexpr std::uint32_t kFilterTypeClassic = 2U;
}  // namespace fdcan

}  // namespace windhover::boards::stm32h743
