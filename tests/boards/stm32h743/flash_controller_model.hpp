// A model of one bank of the STM32H7 embedded flash and its controller (RM0433 chapter 4: FLASH_KEYRx,
// FLASH_CRx, FLASH_SRx, FLASH_CCRx), for the host tests of BasicFlashParamStorage: FlashModelBus is
// the driver's `Bus` (FlashBus in flash_param_storage.hpp), so every register access, store and
// read of the driver is answered the way the controller would, stepped by the driver's own status
// reads (no thread, no time).
//
// Modelled rules (each break is counted; a test keeps the counts at zero):
//   * CR is locked after reset: writes are ignored until KEY1 then KEY2 go to KEYR; a wrong key (or
//     a key while unlocked) locks it until the next power-on. Writing LOCK = 1 locks it again.
//   * A store needs CR.PG, 32-bit alignment and no operation running (else PGSERR, dropped). The
//     write buffer is one 256-bit flash word: a store into another flash word while it holds part
//     of one is INCERR (the buffer is dropped), the same 4 bytes twice STRBERR. The eighth store
//     (or CR.FW with the rest left 0xFF) queues the programming: QW and BSY for `program_polls`
//     status reads, then the word is programmed (NOR: bits only go 1 -> 0) and EOP set.
//   * A flash word can be programmed once after an erase: programming one not all 0xFF is counted
//     (reprograms) and leaves the AND of both, as a real word would have a wrong ECC.
//   * SER + START erases sector SNB: QW and BSY for `erase_polls` status reads, then 0xFF.
//   * CR writes while busy are ignored and counted (setting LOCK is allowed); reads of the bank while an operation runs
//   are
//     counted (the real bank stalls the read: the loop would wait).
//   * Write-protected sectors (protect()): an erase or program there ends with WRPERR.
// Power loss: cut_after(n) lets n operations (erases and flash words) complete; the next one is
// torn as `tear` says and the chip goes dead (stores, register writes ignored, SR reads busy).
// power_on() is the next boot: registers at reset, the array as it was left.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "boards/stm32h743/drivers/flash_param_storage.hpp"

namespace windhover::boards::stm32h743::testing {

// How an interrupted operation leaves its bytes.
enum class Tear : std::uint8_t {
  kEraseFirstHalf,     // erase: the first half of the sector 0xFF, the rest as it was
  kEraseSecondHalf,    // erase: the header and the start as they were, the second half 0xFF
  kEraseScattered,     // erase: every third byte 0xFF
  kProgramFirstHalf,   // program: the flash word's first 16 bytes programmed, the rest still 0xFF
  kProgramSecondHalf,  // program: the last 16 bytes programmed
  kProgramScattered,   // program: every other byte programmed
};
inline constexpr std::array<Tear, 6> kAllTears{Tear::kEraseFirstHalf,    Tear::kEraseSecondHalf,
                                               Tear::kEraseScattered,    Tear::kProgramFirstHalf,
                                               Tear::kProgramSecondHalf, Tear::kProgramScattered};

struct FlashModelViolations {
  std::uint32_t writes_while_locked{0};
  std::uint32_t bad_keys{0};
  std::uint32_t cr_writes_while_busy{0};
  std::uint32_t stores_without_pg{0};
  std::uint32_t stores_while_busy{0};
  std::uint32_t unaligned_or_outside{0};
  std::uint32_t inconsistent_stores{0};
  std::uint32_t repeated_stores{0};
  std::uint32_t reprograms{0};
  std::uint32_t reads_while_busy{0};
  [[nodiscard]] std::uint32_t total() const {
    return writes_while_locked + bad_keys + cr_writes_while_busy + stores_without_pg + stores_while_busy +
           unaligned_or_outside + inconsistent_stores + repeated_stores + reprograms + reads_while_busy;
  }
};

class FlashControllerModel {
 public:
  struct Config {
    std::uintptr_t bank_address{kFlashBank2Address};
    unsigned first_sector{6};  // the sectors modelled (the others are outside)
    unsigned sectors{2};
    std::uint32_t erase_polls{40};
    std::uint32_t program_polls{3};
  };

  FlashControllerModel() : FlashControllerModel(Config{}) {}
  explicit FlashControllerModel(Config c) : config_(c), array_(std::size_t{c.sectors} * kFlashSectorBytes, 0xFFU) {
    power_on();
  }

  // ---- The bus side (FlashModelBus forwards here).
  std::uint32_t status() {
    ++status_reads_;
    if (dead_) {
      return flash::kSrBsy | flash::kSrQw;
    }
    if (op_ != Op::kNone && --remaining_ == 0U) {
      complete();
    }
    return sr_;
  }
  [[nodiscard]] std::uint32_t control() const { return cr_; }
  void write_control(std::uint32_t v) {
    if (dead_) {
      return;
    }
    if (locked()) {
      ++violations_.writes_while_locked;
      return;
    }
    if (busy()) {
      if ((v & flash::kCrLock) != 0U) {
        cr_ |= flash::kCrLock;  // LOCK may be set at any time; the operation runs on
      } else {
        ++violations_.cr_writes_while_busy;
      }
      return;
    }
    cr_ = v;
    if ((v & flash::kCrFw) != 0U && buffer_filled_ != 0U) {
      cr_ &= ~flash::kCrFw;  // FW clears itself
      queue_program();
      return;
    }
    if ((v & flash::kCrSer) != 0U && (v & flash::kCrStart) != 0U) {
      cr_ &= ~flash::kCrStart;
      start_erase(flash::kCrSnb.get(v));
    }
  }
  void write_key(std::uint32_t v) {
    if (dead_) {
      return;
    }
    if (!locked() || keys_refused_) {
      ++violations_.bad_keys;
      keys_refused_ = true;
      cr_ |= flash::kCrLock;
      return;
    }
    if (key_step_ == 0U && v == flash::kKey1) {
      key_step_ = 1U;
    } else if (key_step_ == 1U && v == flash::kKey2) {
      cr_ &= ~flash::kCrLock;
      key_step_ = 0U;
    } else {
      ++violations_.bad_keys;
      keys_refused_ = true;
    }
  }
  void write_clear(std::uint32_t v) {
    if (!dead_) {
      sr_ &= ~(v & flash::kCcrAll);
    }
  }
  void store(std::uintptr_t address, std::uint32_t value) {
    if (dead_) {
      return;
    }
    if ((address & 3U) != 0U || !inside(address, 4)) {
      ++violations_.unaligned_or_outside;
      return;
    }
    if ((cr_ & flash::kCrPg) == 0U) {
      ++violations_.stores_without_pg;
      sr_ |= flash::kSrPgsErr;
      return;
    }
    if (busy()) {
      ++violations_.stores_while_busy;
      sr_ |= flash::kSrPgsErr;
      return;
    }
    const std::uintptr_t word = address & ~std::uintptr_t{kFlashWordBytes - 1U};
    if (buffer_filled_ != 0U && word != buffer_address_) {
      ++violations_.inconsistent_stores;
      sr_ |= flash::kSrIncErr;
      buffer_filled_ = 0;
      sr_ &= ~flash::kSrWbne;
      return;
    }
    const unsigned slot = static_cast<unsigned>((address - word) / 4U);
    if ((buffer_filled_ & (1U << slot)) != 0U) {
      ++violations_.repeated_stores;
      sr_ |= flash::kSrStrbErr;
      return;
    }
    if (buffer_filled_ == 0U) {
      buffer_.fill(0xFFU);
      buffer_address_ = word;
    }
    for (unsigned b = 0; b < 4; ++b) {
      buffer_[4U * slot + b] = static_cast<std::uint8_t>(value >> (8U * b));
    }
    buffer_filled_ |= 1U << slot;
    sr_ |= flash::kSrWbne;
    if (buffer_filled_ == 0xFFU) {
      queue_program();
    }
  }
  void read(std::uintptr_t address, std::span<std::uint8_t> out) {
    if (busy()) {
      ++violations_.reads_while_busy;
    }
    if (!inside(address, out.size())) {
      ++violations_.unaligned_or_outside;
      std::fill(out.begin(), out.end(), std::uint8_t{0});
      return;
    }
    std::copy_n(array_.begin() + static_cast<std::ptrdiff_t>(address - base()), out.size(), out.begin());
  }

  // ---- The test side.
  void power_on() {
    cr_ = flash::kCrLock;
    sr_ = 0;
    key_step_ = 0;
    keys_refused_ = false;
    buffer_filled_ = 0;
    op_ = Op::kNone;
    dead_ = false;
    cut_after_.reset();
  }
  void cut_after(std::uint32_t operations, Tear tear) {
    cut_after_ = operations_started_ + operations;
    tear_ = tear;
  }
  void refuse_keys() { keys_refused_ = true; }  // as after a wrong key sequence
  void protect(unsigned sector) { protected_.push_back(sector); }
  void hang() { hang_ = true; }  // operations never end (a controller that stays busy)
  [[nodiscard]] bool dead() const { return dead_; }
  [[nodiscard]] bool locked() const { return (cr_ & flash::kCrLock) != 0U; }
  [[nodiscard]] bool busy() const { return op_ != Op::kNone; }
  [[nodiscard]] const FlashModelViolations& violations() const { return violations_; }
  [[nodiscard]] std::uint32_t operations_completed() const { return operations_completed_; }
  [[nodiscard]] std::uint32_t erases_completed() const { return erases_completed_; }
  [[nodiscard]] std::uint64_t status_reads() const { return status_reads_; }
  // The bytes of the array at `address` (a test corrupts or inspects them directly).
  [[nodiscard]] std::span<std::uint8_t> bytes(std::uintptr_t address, std::size_t n) {
    return {array_.data() + (address - base()), n};
  }
  [[nodiscard]] std::uintptr_t sector_address(unsigned sector) const {
    return config_.bank_address + std::uintptr_t{sector} * kFlashSectorBytes;
  }

 private:
  enum class Op : std::uint8_t { kNone, kErase, kProgram };

  [[nodiscard]] std::uintptr_t base() const { return sector_address(config_.first_sector); }
  [[nodiscard]] bool inside(std::uintptr_t address, std::size_t n) const {
    return address >= base() && address + n <= base() + array_.size();
  }
  [[nodiscard]] bool is_protected(std::uintptr_t address) const {
    const auto sector = static_cast<unsigned>((address - config_.bank_address) / kFlashSectorBytes);
    return std::find(protected_.begin(), protected_.end(), sector) != protected_.end();
  }

  // A new operation: torn if the cut is due (the chip dies with it), else queued.
  bool begin(Op op, std::uint32_t polls) {
    const bool torn = cut_after_ && operations_started_ >= *cut_after_;
    ++operations_started_;
    if (torn) {
      op_ = op;
      apply_torn();
      op_ = Op::kNone;
      dead_ = true;
      return false;
    }
    op_ = op;
    remaining_ = hang_ ? 0xFFFFFFFFU : polls;
    sr_ |= flash::kSrBsy | flash::kSrQw;
    return true;
  }
  void start_erase(std::uint32_t snb) {
    if (snb < config_.first_sector || snb >= config_.first_sector + config_.sectors) {
      ++violations_.unaligned_or_outside;
      return;
    }
    erase_address_ = sector_address(snb);
    (void)begin(Op::kErase, config_.erase_polls);
  }
  void queue_program() {
    sr_ &= ~flash::kSrWbne;
    (void)begin(Op::kProgram, config_.program_polls);
  }
  void complete() {
    sr_ &= ~(flash::kSrBsy | flash::kSrQw);
    if (op_ == Op::kErase) {
      if (is_protected(erase_address_)) {
        sr_ |= flash::kSrWrpErr;
      } else {
        std::span<std::uint8_t> s = bytes(erase_address_, kFlashSectorBytes);
        std::fill(s.begin(), s.end(), std::uint8_t{0xFF});
        ++erases_completed_;
      }
    } else if (op_ == Op::kProgram) {
      if (is_protected(buffer_address_)) {
        sr_ |= flash::kSrWrpErr;
      } else {
        program_bytes(0, kFlashWordBytes, 1);
      }
      buffer_filled_ = 0;
    }
    op_ = Op::kNone;
    sr_ |= flash::kSrEop;
    ++operations_completed_;
  }
  // Programs buffer bytes [from, to) step `every` into the word (NOR: AND); a word not erased is
  // counted as a reprogram.
  void program_bytes(std::size_t from, std::size_t to, std::size_t every) {
    std::span<std::uint8_t> w = bytes(buffer_address_, kFlashWordBytes);
    if (!std::all_of(w.begin(), w.end(), [](std::uint8_t b) { return b == 0xFFU; })) {
      ++violations_.reprograms;
    }
    for (std::size_t i = from; i < to; i += every) {
      w[i] &= buffer_[i];
    }
  }
  void apply_torn() {
    if (op_ == Op::kErase) {
      std::span<std::uint8_t> s = bytes(erase_address_, kFlashSectorBytes);
      const std::size_t half = s.size() / 2U;
      switch (tear_) {
        case Tear::kEraseFirstHalf:
          std::fill(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(half), 0xFFU);
          break;
        case Tear::kEraseSecondHalf:
          std::fill(s.begin() + static_cast<std::ptrdiff_t>(half), s.end(), 0xFFU);
          break;
        default:
          for (std::size_t i = 0; i < s.size(); i += 3U) {
            s[i] = 0xFFU;
          }
      }
      return;
    }
    switch (tear_) {
      case Tear::kProgramFirstHalf:
        program_bytes(0, kFlashWordBytes / 2U, 1);
        break;
      case Tear::kProgramSecondHalf:
        program_bytes(kFlashWordBytes / 2U, kFlashWordBytes, 1);
        break;
      default:
        program_bytes(0, kFlashWordBytes, 2);
    }
  }

  Config config_;
  std::vector<std::uint8_t> array_;
  std::uint32_t cr_{flash::kCrLock};
  std::uint32_t sr_{0};
  std::uint32_t key_step_{0};
  bool keys_refused_{false};
  std::array<std::uint8_t, kFlashWordBytes> buffer_{};
  std::uintptr_t buffer_address_{0};
  std::uint32_t buffer_filled_{0};  // one bit per 32-bit slot
  Op op_{Op::kNone};
  std::uint32_t remaining_{0};
  std::uintptr_t erase_address_{0};
  std::optional<std::uint32_t> cut_after_;
  Tear tear_{Tear::kProgramFirstHalf};
  bool dead_{false};
  bool hang_{false};
  std::vector<unsigned> protected_;
  std::uint32_t operations_started_{0};
  std::uint32_t operations_completed_{0};
  std::uint32_t erases_completed_{0};
  std::uint64_t status_reads_{0};
  FlashModelViolations violations_{};
};

// The driver's bus on the model.
struct FlashModelBus {
  FlashControllerModel* model;
  [[nodiscard]] std::uint32_t status() const { return model->status(); }
  [[nodiscard]] std::uint32_t control() const { return model->control(); }
  void write_control(std::uint32_t v) const { model->write_control(v); }
  void write_key(std::uint32_t v) const { model->write_key(v); }
  void write_clear(std::uint32_t v) const { model->write_clear(v); }
  void store(std::uintptr_t address, std::uint32_t value) const { model->store(address, value); }
  void read(std::uintptr_t address, std::span<std::uint8_t> out) const { model->read(address, out); }
};
static_assert(FlashBus<FlashModelBus>);

using ModelFlashStorage = BasicFlashParamStorage<FlashModelBus>;
static_assert(hal::ParamStorage<ModelFlashStorage>);

}  // namespace windhover::boards::stm32h743::testing
