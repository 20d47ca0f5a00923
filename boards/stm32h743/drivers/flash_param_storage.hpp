// hal::ParamStorage (hal/param_storage.hpp) in a pair of flash sectors of bank 2 (docs/parameters.md,
// "Storage"; PX4 keeps its parameters in dedicated flash sectors the same way on FMUv6X).
//
// Each sector holds at most one copy: a header flash word (32 bytes at the sector's start) and the
// record after it, padded with 0xFF to whole flash words:
//   offset  size  field
//   0       4     magic "WHFS"
//   4       4     sequence number (serial arithmetic: newer = (int32_t)(a - b) > 0, so it wraps)
//   8       4     record length in bytes; 0 = the erased marker (load answers kEmpty)
//   12      4     layout version (kFlashLayoutVersion)
//   16      8     CRC-64-WE of the record's bytes
//   24      8     CRC-64-WE of header bytes 0..23
//   32      n     the record
// save() writes the sector NOT holding the newest valid copy: erase it, program the record's flash
// words, then the header word last with sequence = newest + 1. Until that last flash word is
// programmed whole, the sector has no valid header, so a power loss at any point leaves the newest
// copy as it was (the other sector is never touched); once it is, the new copy is the newest. A
// torn header word fails its CRC, a torn record word the record's, a half-done erase either.
// erase() is a save of the erased marker (a header with length 0): one sector erase like a save,
// with the same power-loss argument, where erasing both sectors would take two erases (~4 s) and,
// cut between them, could bring back the older copy.
//
// Never waiting: erasing a 128 KiB sector takes up to ~2 s on the H7 (DS12110 gives the sector
// erase time), programming a flash word some tens of microseconds. start_save()/start_erase() only
// take the record; poll(now_us), once per loop period, does one step (reads SR once; if the bank
// is idle, starts the erase or writes the next flash word's eight 32-bit stores) and returns. The
// bank is 2, the code runs from bank 1, so an erase in progress does not stall instruction fetch,
// and nothing reads bank 2 while an operation is running. load() only reads (at start-up); the
// blocking save()/erase() of the contract poll until done (tests, or a board without a loop).
// Templated on the bus (FlashBus) so that the host tests run it on a model of the controller
// (tests/boards/stm32h743/flash_controller_model.hpp); the image uses FlashMmio below.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "boards/stm32h743/registers/pwr_flash.hpp"
#include "firmware/protocol/crc.hpp"
#include "hal/param_storage.hpp"

namespace windhover::boards::stm32h743 {

// What BasicFlashParamStorage needs from the hardware: one bank's registers, 32-bit stores into
// the flash array and reads of it.
template <typename T>
concept FlashBus = requires(T& bus, std::uint32_t value, std::uintptr_t address, std::span<std::uint8_t> out) {
  { bus.status() } -> std::same_as<std::uint32_t>;   // SR
  { bus.control() } -> std::same_as<std::uint32_t>;  // CR
  bus.write_control(value);                          // CR
  bus.write_key(value);                              // KEYR
  bus.write_clear(value);                            // CCR
  bus.store(address, value);                         // one 32-bit store into the array (PG set)
  bus.read(address, out);                            // bytes of the array (after the cache is made coherent)
};

// The chip: one bank's register block. Stores and reads go to the array itself; the core's data
// cache holds flash lines (the code region is write-through cacheable), so read() invalidates the
// lines it reads first (a line cached before an erase or program would show the old bytes).
class FlashMmio {
 public:
  explicit FlashMmio(FlashBankRegisters& bank) : bank_(&bank) {}
  [[nodiscard]] std::uint32_t status() const { return bank_->SR; }
  [[nodiscard]] std::uint32_t control() const { return bank_->CR; }
  void write_control(std::uint32_t v);  // with a DSB: the write has reached the controller after it
  void write_key(std::uint32_t v) { bank_->KEYR = v; }
  void write_clear(std::uint32_t v) { bank_->CCR = v; }
  void store(std::uintptr_t address, std::uint32_t value);
  void read(std::uintptr_t address, std::span<std::uint8_t> out) const;

 private:
  FlashBankRegisters* bank_;
};

// Where the pair is: the bank's first address and the two sectors (numbers in the bank).
struct FlashPairLayout {
  std::uintptr_t bank_address{kFlashBank2Address};
  std::array<std::uint8_t, 2> sectors{6, 7};
  [[nodiscard]] constexpr std::uintptr_t sector_address(std::size_t copy) const {
    return bank_address + static_cast<std::uintptr_t>(sectors[copy]) * kFlashSectorBytes;
  }
};

inline constexpr std::uint32_t kFlashLayoutVersion = 1;
inline constexpr std::array<std::uint8_t, 4> kFlashCopyMagic{'W', 'H', 'F', 'S'};
inline constexpr std::size_t kFlashHeaderBytes = kFlashWordBytes;
// The largest record kept: RAM for the copy being written (the parameter record is 788 bytes).
inline constexpr std::size_t kFlashMaxRecordBytes = 1024;
// An erase takes up to ~2 s, a flash word tens of microseconds: beyond these the bank is taken to
// have failed (the job ends with kIoError and the bank is locked again).
inline constexpr std::uint64_t kFlashEraseTimeoutUs = 4'000'000U;
inline constexpr std::uint64_t kFlashProgramTimeoutUs = 10'000U;
// The blocking save()/erase() have no clock: they give up after this many polls.
inline constexpr std::uint32_t kFlashBlockingPollLimit = 100'000'000U;

// Why the last job failed (kNone after a success).
enum class FlashFault : std::uint8_t {
  kNone = 0,
  kLocked,        // the key sequence did not unlock CR (a wrong key earlier locks it until reset)
  kEraseError,    // SR error flags after the erase (error_flags() has them)
  kProgramError,  // SR error flags after a flash word
  kTimeout,       // the bank stayed busy past the timeout
  kVerify,        // the copy read back is not the one written
};

[[nodiscard]] inline const char* to_string(FlashFault f) {
  switch (f) {
    case FlashFault::kNone:
      return "none";
    case FlashFault::kLocked:
      return "flash bank stays locked (key sequence refused)";
    case FlashFault::kEraseError:
      return "sector erase failed";
    case FlashFault::kProgramError:
      return "flash word programming failed";
    case FlashFault::kTimeout:
      return "flash bank busy past its timeout";
    case FlashFault::kVerify:
      return "copy read back differs";
  }
  return "?";
}

// What load() found in each sector (for the board's status and the tests).
enum class FlashCopyState : std::uint8_t { kBlank = 0, kInvalid, kValid, kErasedMarker };

struct FlashStorageCounters {
  std::uint32_t saves{0};             // jobs finished ok (saves and erases)
  std::uint32_t failures{0};          // jobs finished with kIoError
  std::uint32_t sector_erases{0};     // erases started
  std::uint32_t words_programmed{0};  // flash words started
  std::uint32_t busy_polls{0};        // polls that found the bank busy
};

template <FlashBus Bus>
class BasicFlashParamStorage {
 public:
  BasicFlashParamStorage(Bus bus, FlashPairLayout layout) : bus_(bus), layout_(layout) {}

  // ---- hal::ParamStorage
  hal::StorageResult load(std::span<std::uint8_t> buffer, std::size_t& size) {
    size = 0;
    if (busy()) {
      return hal::StorageResult::kIoError;  // never read the bank while it is programmed
    }
    const int newest = scan();
    if (newest < 0 || copies_[static_cast<std::size_t>(newest)].length == 0) {
      return hal::StorageResult::kEmpty;
    }
    const Copy& c = copies_[static_cast<std::size_t>(newest)];
    if (c.length > buffer.size()) {
      return hal::StorageResult::kTooLarge;
    }
    bus_.read(layout_.sector_address(static_cast<std::size_t>(newest)) + kFlashHeaderBytes, buffer.first(c.length));
    size = c.length;
    return hal::StorageResult::kOk;
  }
  hal::StorageResult save(std::span<const std::uint8_t> record) {
    const hal::StorageResult r = start_save(record);
    return r == hal::StorageResult::kOk ? finish_blocking() : r;
  }
  hal::StorageResult erase() {
    const hal::StorageResult r = start_erase();
    return r == hal::StorageResult::kOk ? finish_blocking() : r;
  }

  // ---- Non-blocking: start a job, then poll() until it returns false; result() is its outcome.
  // kIoError if a job is already running (busy()), kTooLarge above kFlashMaxRecordBytes, kEmpty
  // for an empty record (the length 0 means the erased marker).
  hal::StorageResult start_save(std::span<const std::uint8_t> record) {
    if (record.empty()) {
      return hal::StorageResult::kEmpty;
    }
    if (record.size() > kFlashMaxRecordBytes) {
      return hal::StorageResult::kTooLarge;
    }
    return start_with([&record](std::span<std::uint8_t> out) {
      std::copy(record.begin(), record.end(), out.begin());
      return record.size();
    });
  }
  // The record written straight into the job's buffer: encode(span) -> bytes used (0: nothing to
  // save, kTooLarge). Saves a second 1 KiB copy on the caller's stack.
  template <typename Encode>
  hal::StorageResult start_save_with(Encode&& encode) {
    return start_with(encode);
  }
  hal::StorageResult start_erase() {
    return start_with([](std::span<std::uint8_t> /*out*/) { return std::size_t{0}; }, true);
  }

  // One step of the job; true while it is still running. At most one SR read and, when the bank
  // is idle, one command or one flash word's eight stores; never a wait.
  bool poll(std::uint64_t now_us) {
    if (phase_ == Phase::kIdle) {
      return false;
    }
    if (!step_started_) {
      step_started_ = true;
      step_start_us_ = now_us;
    }
    switch (phase_) {
      case Phase::kStartErase:
        return start_erase_step(now_us);
      case Phase::kErasing:
        return wait_step(now_us, kFlashEraseTimeoutUs, FlashFault::kEraseError);
      case Phase::kProgramming:
        return wait_step(now_us, kFlashProgramTimeoutUs, FlashFault::kProgramError);
      case Phase::kIdle:
        break;
    }
    return false;
  }
  [[nodiscard]] bool busy() const { return phase_ != Phase::kIdle; }
  [[nodiscard]] hal::StorageResult result() const { return result_; }
  [[nodiscard]] bool last_job_was_erase() const { return job_is_erase_; }
  [[nodiscard]] FlashFault fault() const { return fault_; }
  [[nodiscard]] std::uint32_t error_flags() const { return error_flags_; }  // SR at the failure
  [[nodiscard]] const FlashStorageCounters& counters() const { return counters_; }

  // After load() (or a scan): what each sector held and the newest sequence number.
  [[nodiscard]] FlashCopyState copy_state(std::size_t copy) const { return copies_[copy].state; }
  [[nodiscard]] std::uint32_t copy_sequence(std::size_t copy) const { return copies_[copy].sequence; }
  [[nodiscard]] const FlashPairLayout& layout() const { return layout_; }
  [[nodiscard]] Bus& bus() { return bus_; }

 private:
  enum class Phase : std::uint8_t { kIdle = 0, kStartErase, kErasing, kProgramming };
  struct Copy {
    FlashCopyState state{FlashCopyState::kBlank};
    std::uint32_t sequence{0};
    std::uint32_t length{0};
  };

  static void put_le(std::span<std::uint8_t> out, std::size_t at, std::uint64_t v, std::size_t bytes) {
    for (std::size_t i = 0; i < bytes; ++i) {
      out[at + i] = static_cast<std::uint8_t>(v >> (8U * i));
    }
  }
  [[nodiscard]] static std::uint64_t get_le(std::span<const std::uint8_t> in, std::size_t at, std::size_t bytes) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) {
      v |= static_cast<std::uint64_t>(in[at + i]) << (8U * i);
    }
    return v;
  }
  [[nodiscard]] static std::uint64_t crc64(std::span<const std::uint8_t> bytes) {
    dronecan::Crc64We crc;
    crc.add(bytes);
    return crc.value();
  }
  [[nodiscard]] static bool newer(std::uint32_t a, std::uint32_t b) { return static_cast<std::int32_t>(a - b) > 0; }

  // Reads both headers (and checks each record's CRC): the index of the newest valid copy, -1 if
  // neither is valid.
  int scan() {
    int newest = -1;
    for (std::size_t i = 0; i < 2; ++i) {
      copies_[i] = read_copy(i);
      const bool valid =
          copies_[i].state == FlashCopyState::kValid || copies_[i].state == FlashCopyState::kErasedMarker;
      if (valid && (newest < 0 || newer(copies_[i].sequence, copies_[static_cast<std::size_t>(newest)].sequence))) {
        newest = static_cast<int>(i);
      }
    }
    return newest;
  }

  Copy read_copy(std::size_t copy) {
    Copy c;
    std::array<std::uint8_t, kFlashHeaderBytes> h{};
    const std::uintptr_t base = layout_.sector_address(copy);
    bus_.read(base, h);
    if (std::all_of(h.begin(), h.end(), [](std::uint8_t b) { return b == 0xFFU; })) {
      return c;  // blank (erased, never written, or a save cut before its header)
    }
    c.state = FlashCopyState::kInvalid;
    const std::span<const std::uint8_t> hs(h);
    if (!std::equal(kFlashCopyMagic.begin(), kFlashCopyMagic.end(), h.begin()) ||
        get_le(hs, 24, 8) != crc64(hs.first(24)) || get_le(hs, 12, 4) != kFlashLayoutVersion) {
      return c;
    }
    const auto length = static_cast<std::uint32_t>(get_le(hs, 8, 4));
    if (length > kFlashSectorBytes - kFlashHeaderBytes) {
      return c;
    }
    // The record's CRC, read in pieces of the job buffer's size (no second buffer). Not while a
    // job owns the buffer: scan() runs only when idle.
    dronecan::Crc64We crc;
    for (std::uint32_t at = 0; at < length;) {
      const std::size_t n = std::min<std::size_t>(buffer_.size(), length - at);
      const std::span<std::uint8_t> piece(buffer_.data(), n);
      bus_.read(base + kFlashHeaderBytes + at, piece);
      crc.add(std::span<const std::uint8_t>(piece));
      at += static_cast<std::uint32_t>(n);
    }
    if (crc.value() != get_le(hs, 16, 8)) {
      return c;
    }
    c.state = length == 0 ? FlashCopyState::kErasedMarker : FlashCopyState::kValid;
    c.sequence = static_cast<std::uint32_t>(get_le(hs, 4, 4));
    c.length = length;
    return c;
  }

  template <typename Encode>
  hal::StorageResult start_with(Encode&& encode, bool erase_marker = false) {
    if (busy()) {
      return hal::StorageResult::kIoError;
    }
    // Where and with which sequence: the sector not holding the newest valid copy.
    const int newest = scan();
    target_ = newest < 0 ? 0U : static_cast<std::size_t>(1 - newest);
    const std::uint32_t sequence =
        newest < 0 ? copies_[0].sequence + 1U : copies_[static_cast<std::size_t>(newest)].sequence + 1U;
    const std::size_t length = encode(std::span<std::uint8_t>(buffer_));
    if (!erase_marker && (length == 0 || length > buffer_.size())) {
      return hal::StorageResult::kTooLarge;  // the encoder found the buffer too small
    }
    record_length_ = length;
    std::fill(buffer_.begin() + static_cast<std::ptrdiff_t>(length), buffer_.end(), std::uint8_t{0xFF});
    std::copy(kFlashCopyMagic.begin(), kFlashCopyMagic.end(), header_.begin());
    put_le(header_, 4, sequence, 4);
    put_le(header_, 8, length, 4);
    put_le(header_, 12, kFlashLayoutVersion, 4);
    put_le(header_, 16, crc64(std::span<const std::uint8_t>(buffer_.data(), length)), 8);
    put_le(header_, 24, crc64(std::span<const std::uint8_t>(header_.data(), 24)), 8);
    words_ = (length + kFlashWordBytes - 1U) / kFlashWordBytes;  // the record's flash words; then the header
    next_word_ = 0;
    job_is_erase_ = erase_marker;
    fault_ = FlashFault::kNone;
    error_flags_ = 0;
    result_ = hal::StorageResult::kOk;
    step_started_ = false;
    phase_ = Phase::kStartErase;
    return hal::StorageResult::kOk;
  }

  bool start_erase_step(std::uint64_t now_us) {
    if ((bus_.status() & (flash::kSrBsy | flash::kSrQw)) != 0U) {
      return still_busy(now_us, kFlashProgramTimeoutUs);  // someone else's operation: wait for it
    }
    if ((bus_.control() & flash::kCrLock) != 0U) {
      bus_.write_key(flash::kKey1);
      bus_.write_key(flash::kKey2);
      if ((bus_.control() & flash::kCrLock) != 0U) {
        return fail(FlashFault::kLocked, 0);
      }
    }
    bus_.write_clear(flash::kCcrAll);
    const std::uint32_t cr =
        flash::kCrSer | flash::kCrPsize(flash::kPsizeX32) | flash::kCrSnb(layout_.sectors[target_]);
    bus_.write_control(cr);
    bus_.write_control(cr | flash::kCrStart);
    ++counters_.sector_erases;
    next_phase(Phase::kErasing, now_us);
    return true;
  }

  // Erasing or programming: wait for the bank (one SR read), check the operation's flags, then
  // the next flash word (record words first, the header last) or the end.
  bool wait_step(std::uint64_t now_us, std::uint64_t timeout_us, FlashFault on_error) {
    const std::uint32_t sr = bus_.status();
    if ((sr & (flash::kSrBsy | flash::kSrQw)) != 0U) {
      return still_busy(now_us, timeout_us);
    }
    if ((sr & flash::kSrProgramErrors) != 0U || (sr & flash::kSrWbne) != 0U) {
      return fail(on_error, sr);
    }
    bus_.write_clear(flash::kCcrAll);
    if (next_word_ > words_) {
      return finish();
    }
    // The header (word index words_) last: it is the commit.
    const bool header = next_word_ == words_;
    const std::uintptr_t sector = layout_.sector_address(target_);
    const std::uintptr_t address =
        header ? sector : sector + kFlashHeaderBytes + static_cast<std::uintptr_t>(next_word_) * kFlashWordBytes;
    const std::uint8_t* bytes = header ? header_.data() : buffer_.data() + next_word_ * kFlashWordBytes;
    bus_.write_control(flash::kCrPg | flash::kCrPsize(flash::kPsizeX32));
    for (std::uint32_t w = 0; w < kFlashWordWords; ++w) {
      const std::uint32_t value =
          static_cast<std::uint32_t>(bytes[4 * w]) | (static_cast<std::uint32_t>(bytes[4 * w + 1]) << 8U) |
          (static_cast<std::uint32_t>(bytes[4 * w + 2]) << 16U) | (static_cast<std::uint32_t>(bytes[4 * w + 3]) << 24U);
      bus_.store(address + 4U * w, value);
    }
    ++next_word_;
    ++counters_.words_programmed;
    next_phase(Phase::kProgramming, now_us);
    return true;
  }

  bool still_busy(std::uint64_t now_us, std::uint64_t timeout_us) {
    ++counters_.busy_polls;
    if (now_us - step_start_us_ > timeout_us) {
      return fail(FlashFault::kTimeout, bus_.status());
    }
    return true;
  }
  void next_phase(Phase p, std::uint64_t now_us) {
    phase_ = p;
    step_start_us_ = now_us;  // the command's time starts its timeout
  }

  bool finish() {
    lock();
    phase_ = Phase::kIdle;
    // Read back what was written (the bank is idle now): the new copy must be the newest valid one.
    const int newest = scan();
    if (newest != static_cast<int>(target_) || copies_[target_].length != record_length_) {
      return fail(FlashFault::kVerify, 0);
    }
    ++counters_.saves;
    result_ = hal::StorageResult::kOk;
    return false;
  }
  bool fail(FlashFault f, std::uint32_t sr) {
    fault_ = f;
    error_flags_ = sr;
    if (f != FlashFault::kTimeout) {
      bus_.write_clear(flash::kCcrAll);
    }
    lock();
    phase_ = Phase::kIdle;
    ++counters_.failures;
    result_ = hal::StorageResult::kIoError;
    return false;
  }
  void lock() { bus_.write_control(flash::kCrLock); }

  hal::StorageResult finish_blocking() {
    for (std::uint32_t i = 0; i < kFlashBlockingPollLimit && poll(0); ++i) {
    }
    if (busy()) {
      (void)fail(FlashFault::kTimeout, bus_.status());
    }
    return result_;
  }

  Bus bus_;
  FlashPairLayout layout_;
  std::array<Copy, 2> copies_{};
  alignas(4) std::array<std::uint8_t, kFlashMaxRecordBytes> buffer_{};
  std::array<std::uint8_t, kFlashHeaderBytes> header_{};
  std::size_t record_length_{0};
  std::size_t target_{0};
  std::size_t words_{0};
  std::size_t next_word_{0};
  Phase phase_{Phase::kIdle};
  bool job_is_erase_{false};
  bool step_started_{false};
  std::uint64_t step_start_us_{0};
  FlashFault fault_{FlashFault::kNone};
  std::uint32_t error_flags_{0};
  hal::StorageResult result_{hal::StorageResult::kOk};
  FlashStorageCounters counters_{};
};

using FlashParamStorage = BasicFlashParamStorage<FlashMmio>;
extern template class BasicFlashParamStorage<FlashMmio>;

}  // namespace windhover::boards::stm32h743
