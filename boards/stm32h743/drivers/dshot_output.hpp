// ESC output as DShot600 (the HAL EscOutput contract, hal/esc_output.hpp) on TIM1 channels 1-4,
// the four ESCs' frames sent together, one frame per loop step.
//
// Frame (normal, non-inverted DShot): 16 bits, MSB first: 11-bit throttle, 1 telemetry-request
// bit (always 0 here), 4-bit CRC = (v ^ v >> 4 ^ v >> 8) & 0xF over the 12 bits v. Throttle 0 is
// "disarmed/stop", 1..47 are ESC commands (never sent by the loop), 48..2047 the throttle range:
//   armed and raw > 0:  48 + round(raw * 1999 / 8191)   (raw clamped to 8191, so 1 -> 48, 8191 -> 2047)
//   otherwise:          0
// Bit: one timer period (DShot600: 1.667 us); the line high for 75 % of it for a 1, 37.5 % for a
// 0. At the 240 MHz TIM1 clock: PSC 0, ARR + 1 = 400 counts, compare 300 / 150.
//
// Path: TIM1 in PWM mode 1 with preloaded compare registers (as pwm_output.hpp), UDE set, the
// burst DCR = DBA CCR1, DBL 4 transfers (RM0433 38.3.26): each update event makes four DMA
// requests whose words TIMx_DMAR sends to CCR1..CCR4. A DMA stream (DMAMUX1 request tim1_up,
// registers/dma.hpp) moves the burst table, memory to peripheral, word to word, direct mode,
// normal (not circular) mode: per frame 16 bit slots + 2 zero slots, 4 compare values per slot,
// table layout [slot][channel]. A slot written at update k is in force from update k + 1
// (preload), so bit 15 is on the line until the update at which the last zero slot is taken: the
// stream is complete (EN reads 0) only once the whole frame is out and the line is low.
// 18 slots = 30 us per frame, so at the 1 kHz loop the stream is idle at every step; if it is not
// (a late step), write() skips the frame and counts it: the ESCs keep the last one, nothing waits.
//
// The table is read by DMA1/2, which cannot reach the DTCM: it lives in AXI SRAM (.axi_bss,
// stm32h743.ld), which the core's data cache holds write-back (Armv7-M default memory map), so
// write() cleans its lines to memory (Cache::clean) before the stream starts. Templated on that
// cache operation so that the host tests run the driver on register blocks in RAM
// (tests/boards/stm32h743/dshot_output_test.cpp); the image uses DshotOutput below.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "boards/stm32h743/registers/dma.hpp"
#include "boards/stm32h743/registers/tim.hpp"
#include "hal/esc_output.hpp"

namespace windhover::boards::stm32h743 {

// ---- frame --------------------------------------------------------------------------------------

inline constexpr std::uint16_t kDshotStop = 0U;
inline constexpr std::uint16_t kDshotMinThrottle = 48U;
inline constexpr std::uint16_t kDshotMaxThrottle = 2047U;

// CRC of the 12 bits (throttle << 1 | telemetry).
[[nodiscard]] constexpr std::uint16_t dshot_crc(std::uint16_t value12) {
  const std::uint32_t v = value12;
  return static_cast<std::uint16_t>((v ^ (v >> 4U) ^ (v >> 8U)) & 0xFU);
}

// The 16-bit frame of an 11-bit throttle (higher bits are dropped).
[[nodiscard]] constexpr std::uint16_t dshot_frame(std::uint16_t throttle, bool telemetry) {
  const auto value = static_cast<std::uint16_t>(((std::uint32_t{throttle} & 0x7FFU) << 1U) | (telemetry ? 1U : 0U));
  return static_cast<std::uint16_t>((std::uint32_t{value} << 4U) | dshot_crc(value));
}

// HAL command (RawCommand units, 0..8191) to a DShot throttle: 48..2047 when armed and raw > 0,
// 0 otherwise. Never 1..47: those are ESC commands (spin direction, beeps, settings save).
[[nodiscard]] constexpr std::uint16_t dshot_throttle(std::int16_t raw, bool armed) {
  if (!armed || raw <= 0) {
    return kDshotStop;
  }
  const std::uint32_t clamped = raw > 8191 ? 8191U : static_cast<std::uint32_t>(raw);
  constexpr std::uint32_t kSpan = kDshotMaxThrottle - kDshotMinThrottle;  // 1999
  return static_cast<std::uint16_t>(kDshotMinThrottle + (clamped * kSpan + 8191U / 2U) / 8191U);
}

// ---- bit timing ---------------------------------------------------------------------------------

struct DshotConfig {
  std::uint32_t timer_clock_hz{240'000'000U};  // TIM1 kernel clock (2 x APB2)
  std::uint32_t bit_rate_hz{600'000U};         // DShot600
  std::uint32_t one_high_permille{750U};       // high time of a 1, of the bit period
  std::uint32_t zero_high_permille{375U};      // high time of a 0
};

struct DshotTiming {
  std::uint32_t prescaler{0};      // PSC: counter clock = timer clock / (PSC + 1)
  std::uint32_t period_counts{0};  // ARR + 1: one bit
  std::uint32_t one_counts{0};     // CCRx of a 1
  std::uint32_t zero_counts{0};    // CCRx of a 0
};

// This driver's limits, not ones taken from a DShot document. The bit period
// within 1 % of 1 / bit_rate_hz, and at least 20 counts, so that rounding a high time moves it by
// at most 2.5 % of the bit.
inline constexpr std::uint32_t kDshotMaxRateErrorPpm = 10'000U;
inline constexpr std::uint32_t kDshotMinPeriodCounts = 20U;

// The finest counter clock (smallest PSC) whose bit period fits the 16-bit auto-reload register,
// if that period is within kDshotMaxRateErrorPpm of 1 / bit_rate_hz and has kDshotMinPeriodCounts;
// nullopt otherwise, and for a zero clock or rate, or high times not 0 < zero < one < 1000
// permille (after rounding to counts: 0 < zero < one < period).
[[nodiscard]] constexpr std::optional<DshotTiming> dshot_timing(const DshotConfig& c) {
  if (c.timer_clock_hz == 0U || c.bit_rate_hz == 0U || c.zero_high_permille == 0U ||
      c.zero_high_permille >= c.one_high_permille || c.one_high_permille >= 1000U) {
    return std::nullopt;
  }
  const std::uint64_t clock = c.timer_clock_hz;
  const std::uint64_t longest = std::uint64_t{c.bit_rate_hz} * 65536U;
  const std::uint64_t divider = (clock + longest - 1U) / longest;  // PSC + 1: period <= 65536 counts
  if (divider > 65536U) {
    return std::nullopt;
  }
  const std::uint64_t counts_hz = divider * c.bit_rate_hz;  // timer clock per count of one bit
  const std::uint64_t period = (clock + counts_hz / 2U) / counts_hz;
  const std::uint64_t exact = period * counts_hz;  // the timer clock that would make the rate exactly
  const std::uint64_t error = exact > clock ? exact - clock : clock - exact;
  if (period < kDshotMinPeriodCounts || error * 1'000'000U > clock * kDshotMaxRateErrorPpm) {
    return std::nullopt;
  }
  const auto p = static_cast<std::uint32_t>(period);
  const DshotTiming t{static_cast<std::uint32_t>(divider - 1U), p, (p * c.one_high_permille + 500U) / 1000U,
                      (p * c.zero_high_permille + 500U) / 1000U};
  if (t.zero_counts == 0U || t.zero_counts >= t.one_counts || t.one_counts >= p) {
    return std::nullopt;
  }
  return t;
}

// ---- burst table --------------------------------------------------------------------------------

inline constexpr std::size_t kDshotBitSlots = 16;
inline constexpr std::size_t kDshotGapSlots = 2;  // line low after the frame (see above)
inline constexpr std::size_t kDshotSlots = kDshotBitSlots + kDshotGapSlots;
inline constexpr std::uint32_t kDshotBurstWords = static_cast<std::uint32_t>(kDshotSlots * hal::kEscCount);

// [slot][channel]: the four words one update's burst writes into CCR1..CCR4. Aligned to and a
// whole number of the M7's 32-byte cache lines, so cleaning it touches nothing else.
struct alignas(32) DshotBurstTable {
  std::array<std::array<std::uint32_t, hal::kEscCount>, kDshotSlots> slot{};
};
static_assert(sizeof(DshotBurstTable) == kDshotBurstWords * 4U && sizeof(DshotBurstTable) % 32U == 0U);

// Slot i < 16 of channel c: bit 15 - i of frame c (MSB first) as its compare value; slots 16, 17: 0.
constexpr void fill_dshot_table(DshotBurstTable& table, const DshotTiming& t,
                                const std::array<std::uint16_t, hal::kEscCount>& frames) {
  for (std::size_t i = 0; i < kDshotSlots; ++i) {
    for (std::size_t c = 0; c < hal::kEscCount; ++c) {
      const bool one = i < kDshotBitSlots && ((std::uint32_t{frames[c]} >> (kDshotBitSlots - 1U - i)) & 1U) != 0U;
      table.slot[i][c] = i < kDshotBitSlots ? (one ? t.one_counts : t.zero_counts) : 0U;
    }
  }
}

// ---- driver -------------------------------------------------------------------------------------

// Which stream: DMA1 or DMA2 (controller 1 or 2), stream 0..7; its DMAMUX1 channel follows.
struct DshotDma {
  unsigned controller{1U};
  unsigned stream{0U};
};

struct DshotCounters {
  std::uint64_t frames_started{0};
  std::uint64_t frames_skipped{0};  // write() while the previous frame's stream was still enabled
  std::uint64_t dma_errors{0};      // a frame whose stream ended with TEIF or DMEIF
};

// What the driver needs of the data cache: write the lines of [address, address + bytes) back to
// memory, and have that done (DSB) before it returns.
template <typename T>
concept DataCacheClean = requires(const T& cache, const volatile void* address, std::size_t bytes) {
  cache.clean(address, bytes);
};

template <DataCacheClean Cache>
class BasicDshotOutput {
 public:
  // The DMA controller's block (DMA1 or DMA2, as `which` says), DMAMUX1's, and the table (in
  // .axi_bss on the chip), all by reference.
  BasicDshotOutput(AdvancedTimerRegisters& timer, DmaRegisters& dma_block, DmamuxRegisters& dmamux, DshotDma which,
                   DshotBurstTable& table, Cache cache = {})
      : tim_(timer),
        dma_(dma_block),
        mux_(dmamux),
        stream_(dma_block.S[which.stream % 8U]),
        which_(which),
        table_(table),
        cache_(cache) {}

  // Configures the stream, DMAMUX1 and TIM1, starts the counter with every line low. False if
  // the clock cannot make the timing (dshot_timing), the stream is not 0..7 of DMA1/2, or the
  // stream is still enabled (someone else's transfer: nothing is touched then).
  [[nodiscard]] bool start(const DshotConfig& config);
  // One frame of the four channels, when the previous one is complete; else counted, skipped.
  void write(const hal::EscCommand& command);

  [[nodiscard]] const DshotCounters& counters() const { return counters_; }
  [[nodiscard]] const DshotTiming& timing() const { return timing_; }
  [[nodiscard]] const std::array<std::uint16_t, hal::kEscCount>& last_frames() const { return frames_; }

  // DMA_SxCR without EN: memory to peripheral, memory increment, words, high priority, normal mode.
  static constexpr std::uint32_t kStreamConfig = dma::kCrDir(dma::kDirMemoryToPeripheral) | dma::kCrMinc |
                                                 dma::kCrPsize(dma::kSizeWord) | dma::kCrMsize(dma::kSizeWord) |
                                                 dma::kCrPl(dma::kPriorityHigh);
  // TIMx_DCR: burst from CCR1 (register 13 from CR1), 4 transfers.
  static constexpr std::uint32_t kBurstControl =
      tim::kDcrDba(static_cast<std::uint32_t>(offsetof(AdvancedTimerRegisters, CCR) / 4U)) | tim::kDcrDbl(3U);

 private:
  [[nodiscard]] volatile std::uint32_t& status() const { return which_.stream < 4U ? dma_.LISR : dma_.HISR; }
  [[nodiscard]] volatile std::uint32_t& flag_clear() const { return which_.stream < 4U ? dma_.LIFCR : dma_.HIFCR; }
  [[nodiscard]] static std::uint32_t bus_address(const volatile void* p) {
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p));  // 32-bit bus addresses on the chip
  }

  AdvancedTimerRegisters& tim_;
  DmaRegisters& dma_;
  DmamuxRegisters& mux_;
  DmaStreamRegisters& stream_;
  DshotDma which_;
  DshotBurstTable& table_;
  Cache cache_;
  DshotTiming timing_{};
  std::array<std::uint16_t, hal::kEscCount> frames_{};
  DshotCounters counters_{};
  bool started_{false};
};

template <DataCacheClean Cache>
bool BasicDshotOutput<Cache>::start(const DshotConfig& config) {
  const std::optional<DshotTiming> timing = dshot_timing(config);
  if (!timing || (which_.controller != 1U && which_.controller != 2U) || which_.stream > 7U ||
      (stream_.CR & dma::kCrEn) != 0U) {
    return false;
  }
  timing_ = *timing;
  table_ = DshotBurstTable{};  // .axi_bss is not zeroed at start-up
  cache_.clean(&table_, sizeof(table_));

  // The stream: configured once; write() sets NDTR and EN per frame.
  stream_.CR = kStreamConfig;
  stream_.FCR = 0U;  // direct mode
  stream_.PAR = bus_address(&tim_.DMAR);
  stream_.M0AR = bus_address(&table_);
  flag_clear() = dma::kFlagsAll << dma::flag_shift(which_.stream);
  mux_.CCR[dma::dmamux1_channel(which_.controller, which_.stream)] = dma::kMuxCcrDmareqId(dma::kRequestTim1Up);

  // The timer: set up as TimerPwmOutput::start does, every compare value 0 (line low), no DMA
  // request until the first frame.
  tim_.DIER = tim_.DIER & ~tim::kDierUde;
  tim_.DCR = kBurstControl;
  tim::configure_tim1_pwm_mode1(tim_, {timing_.prescaler, timing_.period_counts}, {});
  started_ = true;
  return true;
}

template <DataCacheClean Cache>
void BasicDshotOutput<Cache>::write(const hal::EscCommand& command) {
  if (!started_) {
    return;
  }
  if ((stream_.CR & dma::kCrEn) != 0U) {
    ++counters_.frames_skipped;  // the table is the running transfer's source: left alone
    return;
  }
  const unsigned shift = dma::flag_shift(which_.stream);
  if (((status() >> shift) & (dma::kFlagTe | dma::kFlagDme)) != 0U) {
    ++counters_.dma_errors;  // the stream stopped itself; this frame starts it again
  }
  // No update request while the stream is reprogrammed: one left pending would start the next
  // burst mid-period, before the stream is set up.
  tim_.DIER = tim_.DIER & ~tim::kDierUde;
  flag_clear() = dma::kFlagsAll << shift;  // every flag cleared before EN (RM0433, DMA_SxCR EN)

  for (std::size_t i = 0; i < hal::kEscCount; ++i) {
    frames_[i] = dshot_frame(dshot_throttle(command.raw[i], command.armed), false);
  }
  fill_dshot_table(table_, timing_, frames_);
  cache_.clean(&table_, sizeof(table_));

  stream_.NDTR = kDshotBurstWords;
  stream_.CR = kStreamConfig | dma::kCrEn;
  tim_.DIER = tim_.DIER | tim::kDierUde;  // the next update event starts the first burst
  ++counters_.frames_started;
}

// The chip's data cache: DCCMVAC per 32-byte line, then DSB (Armv7-M B2.2.7; Cortex-M7 TRM 4.3).
struct CortexM7DataCache {
  void clean(const volatile void* address, std::size_t bytes) const;
};

using DshotOutput = BasicDshotOutput<CortexM7DataCache>;
extern template class BasicDshotOutput<CortexM7DataCache>;

static_assert(hal::EscOutput<DshotOutput>);

}  // namespace windhover::boards::stm32h743
