// TDK InvenSense ICM-42688-P (datasheet DS-000347): the user bank 0 registers, bits and timings
// the driver uses (boards/stm32h743/drivers/icm42688.hpp).
//
// Sources. The datasheet's own register pages were not reachable from here (only its first pages
// and table of contents). Every address and bit below was instead checked against three
// independent public drivers that agree with each other:
//   [L] TDK InvenSense's own Linux driver, drivers/iio/imu/inv_icm42600/inv_icm42600.h and
//       inv_icm42600_buffer.h (copyright InvenSense; written by TDK's engineers from DS-000347),
//   [P] PX4's InvenSense_ICM42688P_registers.hpp,
//   [Z] Zephyr's drivers/sensor/tdk/icm42688/icm42688_reg.h.
// Each value says which of them confirm it. A value none of them gives is marked UNCONFIRMED.
#pragma once

#include <cstdint>

namespace windhover::boards::stm32h743::icm42688 {

// SPI: the first byte is bit 7 = read (1) / write (0), bits 6:0 the register address; the
// address increments after each data byte of a burst [L][P][Z], except FIFO_DATA, which is a
// "continuous read register" [L]: a burst from it pops FIFO bytes.
inline constexpr std::uint8_t kSpiRead = 0x80U;

// ---- User bank 0 addresses [L][P][Z] ----
inline constexpr std::uint8_t kDeviceConfig = 0x11U;
inline constexpr std::uint8_t kIntConfig = 0x14U;
inline constexpr std::uint8_t kFifoConfig = 0x16U;
inline constexpr std::uint8_t kTempData1 = 0x1DU;  // TEMP, ACCEL X/Y/Z, GYRO X/Y/Z to 0x2A, big endian
inline constexpr std::uint8_t kIntStatus = 0x2DU;
inline constexpr std::uint8_t kFifoCountH = 0x2EU;
inline constexpr std::uint8_t kFifoCountL = 0x2FU;
inline constexpr std::uint8_t kFifoData = 0x30U;
inline constexpr std::uint8_t kSignalPathReset = 0x4BU;
inline constexpr std::uint8_t kIntfConfig0 = 0x4CU;
inline constexpr std::uint8_t kPwrMgmt0 = 0x4EU;
inline constexpr std::uint8_t kGyroConfig0 = 0x4FU;
inline constexpr std::uint8_t kAccelConfig0 = 0x50U;
inline constexpr std::uint8_t kGyroAccelConfig0 = 0x52U;
inline constexpr std::uint8_t kFifoConfig1 = 0x5FU;
inline constexpr std::uint8_t kFifoConfig2 = 0x60U;  // FIFO_WM[7:0] [L][Z]
inline constexpr std::uint8_t kFifoConfig3 = 0x61U;  // FIFO_WM[11:8] in bits 3:0 [L][Z]
inline constexpr std::uint8_t kIntConfig0 = 0x63U;
inline constexpr std::uint8_t kIntConfig1 = 0x64U;
inline constexpr std::uint8_t kIntSource0 = 0x65U;
inline constexpr std::uint8_t kWhoAmI = 0x75U;
inline constexpr std::uint8_t kRegBankSel = 0x76U;  // in every bank; BANK_SEL bits 2:0

inline constexpr std::uint8_t kWhoAmIValue = 0x47U;  // ICM-42688-P [L][P]

// DEVICE_CONFIG: SOFT_RESET_CONFIG bit 0 [L][P][Z]; SPI_MODE bit 4 (0: modes 0 and 3) [Z].
inline constexpr std::uint8_t kSoftReset = 0x01U;

// INT_CONFIG: INT1_POLARITY bit 0 (1 active high), INT1_DRIVE_CIRCUIT bit 1 (1 push-pull),
// INT1_MODE bit 2 (1 latched, 0 pulsed) [L][P][Z].
inline constexpr std::uint8_t kInt1ActiveHigh = 0x01U;
inline constexpr std::uint8_t kInt1PushPull = 0x02U;
inline constexpr std::uint8_t kInt1Latched = 0x04U;

// FIFO_CONFIG: FIFO_MODE bits 7:6, 0 bypass, 1 stream-to-FIFO, 2 stop-on-full [L][P].
inline constexpr std::uint8_t kFifoModeStream = 0x40U;

// INT_STATUS (clears on read): RESET_DONE bit 4, DATA_RDY bit 3, FIFO_THS bit 2, FIFO_FULL bit 1
// [L][P][Z].
inline constexpr std::uint8_t kIntStatusResetDone = 0x10U;
inline constexpr std::uint8_t kIntStatusDataReady = 0x08U;
inline constexpr std::uint8_t kIntStatusFifoThreshold = 0x04U;
inline constexpr std::uint8_t kIntStatusFifoFull = 0x02U;

// SIGNAL_PATH_RESET: FIFO_FLUSH bit 1 (self-clearing) [L][P][Z].
inline constexpr std::uint8_t kFifoFlush = 0x02U;

// INTF_CONFIG0: FIFO_COUNT_REC bit 6 (count in records, not bytes), FIFO_COUNT_ENDIAN bit 5 and
// SENSOR_DATA_ENDIAN bit 4 (1 big endian, the reset state [L]), UI_SIFS_CFG bits 1:0 (3: I2C
// disabled, SPI only) [L][P].
inline constexpr std::uint8_t kFifoCountRecords = 0x40U;
inline constexpr std::uint8_t kFifoCountBigEndian = 0x20U;
inline constexpr std::uint8_t kSensorDataBigEndian = 0x10U;
inline constexpr std::uint8_t kUiSifsI2cDisabled = 0x03U;

// PWR_MGMT0: GYRO_MODE bits 3:2 and ACCEL_MODE bits 1:0, 3 = low-noise mode; TEMP_DIS bit 5,
// IDLE bit 4 [L][P][Z].
inline constexpr std::uint8_t kGyroLowNoise = 0x0CU;
inline constexpr std::uint8_t kAccelLowNoise = 0x03U;

// GYRO_CONFIG0 / ACCEL_CONFIG0: FS_SEL bits 7:5 (0 = +-2000 dps / +-16 g), ODR bits 3:0
// (3 = 8 kHz, 4 = 4 kHz, 5 = 2 kHz, 6 = 1 kHz) [P][Z], [L] for the field positions.
inline constexpr std::uint8_t kFsSelShift = 5U;
inline constexpr std::uint8_t kGyroFs2000Dps = 0U;
inline constexpr std::uint8_t kAccelFs16G = 0U;

// GYRO_ACCEL_CONFIG0: ACCEL_UI_FILT_BW bits 7:4, GYRO_UI_FILT_BW bits 3:0 [L][P][Z]; the codes
// (0: ODR/2, 1: max(400 Hz, ODR)/4 (reset), 2: /5, 3: /8, 4: /10, 5: /16, 6: /20, 7: /40,
// 14: low latency max(400 Hz, ODR), 15: low latency max(200 Hz, 8 ODR)) [Z].
inline constexpr std::uint8_t kAccelFiltShift = 4U;

// FIFO_CONFIG1: FIFO_WM_GT_TH bit 5 (threshold interrupt at every ODR while the count is at or
// above the watermark), FIFO_HIRES_EN bit 4 (20-bit packet 4), FIFO_TMST_FSYNC_EN bit 3,
// FIFO_TEMP_EN bit 2, FIFO_GYRO_EN bit 1, FIFO_ACCEL_EN bit 0 [L][P][Z].
inline constexpr std::uint8_t kFifoWmGtTh = 0x20U;
inline constexpr std::uint8_t kFifoHires = 0x10U;
inline constexpr std::uint8_t kFifoTmstFsync = 0x08U;
inline constexpr std::uint8_t kFifoTempEn = 0x04U;
inline constexpr std::uint8_t kFifoGyroEn = 0x02U;
inline constexpr std::uint8_t kFifoAccelEn = 0x01U;

// INT_CONFIG0: FIFO_THS_INT_CLEAR bits 3:2, 2 = cleared by the first FIFO byte read [P][Z].
inline constexpr std::uint8_t kFifoThsClearOnFifoRead = 0x08U;

// INT_CONFIG1: INT_TPULSE_DURATION bit 6 (1: 8 us pulse), INT_TDEASSERT_DISABLE bit 5,
// INT_ASYNC_RESET bit 4 (resets to 1; PX4 quotes the datasheet: "User should change setting to 0
// from default setting of 1, for proper INT1 and INT2 pin operation") [L][P][Z]. The 8 us pulse
// with the de-assertion minimum disabled is what the ODRs of 4 kHz and above need (quoted from
// the datasheet's section 14.50 by a fourth public driver; not confirmed here from its text).
inline constexpr std::uint8_t kIntTpulse8us = 0x40U;
inline constexpr std::uint8_t kIntTdeassertDisable = 0x20U;

// INT_SOURCE0: FIFO_THS_INT1_EN bit 2, UI_DRDY_INT1_EN bit 3, RESET_DONE_INT1_EN bit 4 [L][P][Z].
inline constexpr std::uint8_t kFifoThsInt1 = 0x04U;

// ---- FIFO packet 3 (accel + gyro, 16 bytes) [L][P] ----
// header, ACCEL X/Y/Z (big endian int16), GYRO X/Y/Z (big endian int16), TEMP (int8), TIMESTAMP
// (big endian uint16).
inline constexpr std::uint32_t kPacket3Bytes = 16U;
// Header: HEADER_MSG bit 7 (1: FIFO empty), HEADER_ACCEL bit 6, HEADER_GYRO bit 5, HEADER_20
// bit 4 (20-bit data), HEADER_TIMESTAMP_FSYNC bits 3:2 (2: ODR timestamp), HEADER_ODR_ACCEL
// bit 1 and HEADER_ODR_GYRO bit 0 (ODR changed since the previous packet) [L][P].
inline constexpr std::uint8_t kHeaderMsg = 0x80U;
inline constexpr std::uint8_t kHeaderAccel = 0x40U;
inline constexpr std::uint8_t kHeaderGyro = 0x20U;
inline constexpr std::uint8_t kHeader20 = 0x10U;
inline constexpr std::uint8_t kHeaderTimestampOdr = 0x08U;  // bits 3:2 = 10
inline constexpr std::uint8_t kHeaderOdrChanged = 0x03U;
// A sensor that is off or has no valid sample yet writes -32768 [L].
inline constexpr std::int16_t kInvalidSample = -32768;

// ---- Sensitivity at the chosen full scales (16-bit data) [P]: 32768 / 2000 dps = 16.384, which
// the datasheet rounds to 16.4 LSB/(deg/s); 32768 / 16 g = 2048 LSB/g. The driver uses the
// datasheet's nominal 16.4 and 2048.
inline constexpr float kGyroLsbPerDps = 16.4F;
inline constexpr float kAccelLsbPerG = 2048.0F;

// ---- Timing ----
// "wait 1ms for soft reset to be effective, before attempting any other register access"
// (DS-000347 14.1 as quoted by a public driver; [L] waits 1 ms too).
inline constexpr std::uint32_t kSoftResetWaitUs = 1000U;
// From off to another mode, "do not issue any register writes for 200us" (DS-000347 PWR_MGMT0,
// as quoted by a public driver).
inline constexpr std::uint32_t kModeChangeWaitUs = 200U;
// Gyroscope start-up: 45 ms as the task states it (the datasheet asks the gyro to stay on for
// 45 ms at least); [L] waits 60 ms for gyro and 20 ms for accel. UNCONFIRMED from the datasheet
// text: taken as 45 ms; samples before then are marked -32768 and dropped anyway.
inline constexpr std::uint32_t kGyroStartupUs = 45'000U;

}  // namespace windhover::boards::stm32h743::icm42688
