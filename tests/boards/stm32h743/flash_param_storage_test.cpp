// BasicFlashParamStorage (boards/stm32h743/drivers/flash_param_storage.hpp) on the flash controller
// model (flash_controller_model.hpp): the hal::ParamStorage contract on a sector pair, the
// alternation and sequence numbers, corrupted copies, the erased marker, every power cut of a
// save and of an erase, the non-blocking job (one status read per poll, no read of the bank while
// it is busy, timeouts by time), refusals from the controller. The board's use of it (the table,
// SAVE/ERASE through the node) is board_params_test.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "boards/stm32h743/drivers/flash_param_storage.hpp"
#include "tests/boards/stm32h743/flash_controller_model.hpp"

namespace {

namespace h7 = windhover::boards::stm32h743;
using h7::testing::FlashControllerModel;
using h7::testing::FlashModelBus;
using h7::testing::ModelFlashStorage;
using h7::testing::Tear;
using windhover::hal::StorageResult;

constexpr h7::FlashPairLayout kLayout{};  // bank 2, sectors 6 and 7

std::vector<std::uint8_t> record_of(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = static_cast<std::uint8_t>(seed + 7U * i + (i >> 5U));
  }
  return r;
}

ModelFlashStorage storage_on(FlashControllerModel& m) { return ModelFlashStorage(FlashModelBus{&m}, kLayout); }

// What a fresh boot loads.
struct Loaded {
  StorageResult result;
  std::vector<std::uint8_t> bytes;
};
Loaded boot_and_load(FlashControllerModel& m) {
  m.power_on();
  ModelFlashStorage s = storage_on(m);
  std::array<std::uint8_t, h7::kFlashMaxRecordBytes> buffer{};
  std::size_t size = 0;
  Loaded l{s.load(buffer, size), {}};
  l.bytes.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(size));
  return l;
}

void save_ok(FlashControllerModel& m, const std::vector<std::uint8_t>& r) {
  ModelFlashStorage s = storage_on(m);
  ASSERT_EQ(s.save(r), StorageResult::kOk) << h7::to_string(s.fault());
}

// A copy written by hand (the layout of flash_param_storage.hpp), to seed sequence numbers.
void put_copy(FlashControllerModel& m, unsigned sector, std::uint32_t sequence, const std::vector<std::uint8_t>& r) {
  auto le = [](std::span<std::uint8_t> out, std::size_t at, std::uint64_t v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      out[at + i] = static_cast<std::uint8_t>(v >> (8U * i));
    }
  };
  auto crc = [](std::span<const std::uint8_t> b) {
    windhover::dronecan::Crc64We c;
    c.add(b);
    return c.value();
  };
  std::span<std::uint8_t> s = m.bytes(m.sector_address(sector), h7::kFlashSectorBytes);
  std::fill(s.begin(), s.end(), std::uint8_t{0xFF});
  std::copy(h7::kFlashCopyMagic.begin(), h7::kFlashCopyMagic.end(), s.begin());
  le(s, 4, sequence, 4);
  le(s, 8, r.size(), 4);
  le(s, 12, h7::kFlashLayoutVersion, 4);
  le(s, 16, crc(r), 8);
  le(s, 24, crc(s.first(24)), 8);
  std::copy(r.begin(), r.end(), s.begin() + 32);
}

TEST(Stm32FlashParamStorage, BlankFlashLoadsEmpty) {
  FlashControllerModel m;
  const Loaded l = boot_and_load(m);
  EXPECT_EQ(l.result, StorageResult::kEmpty);
  EXPECT_EQ(m.violations().total(), 0U);
}

TEST(Stm32FlashParamStorage, RoundTripAcrossAPowerCycle) {
  FlashControllerModel m;
  const auto r = record_of(788, 3);  // the parameter record's size for 191 parameters
  save_ok(m, r);
  const Loaded l = boot_and_load(m);
  ASSERT_EQ(l.result, StorageResult::kOk);
  EXPECT_EQ(l.bytes, r);
  EXPECT_EQ(m.violations().total(), 0U);
  EXPECT_TRUE(m.locked()) << "the bank is locked again after the save";
}

TEST(Stm32FlashParamStorage, RecordsOfEveryTailLengthRoundTrip) {
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{31}, std::size_t{32}, std::size_t{33}, h7::kFlashMaxRecordBytes}) {
    FlashControllerModel m;
    const auto r = record_of(n, static_cast<std::uint8_t>(n));
    save_ok(m, r);
    const Loaded l = boot_and_load(m);
    ASSERT_EQ(l.result, StorageResult::kOk) << n;
    EXPECT_EQ(l.bytes, r) << n;
    EXPECT_EQ(m.violations().total(), 0U) << n;
  }
}

TEST(Stm32FlashParamStorage, SavesAlternateBetweenTheSectorsWithRisingSequence) {
  FlashControllerModel m;
  ModelFlashStorage s = storage_on(m);
  for (std::uint32_t i = 0; i < 6; ++i) {
    const auto r = record_of(100 + i, static_cast<std::uint8_t>(i));
    ASSERT_EQ(s.save(r), StorageResult::kOk);
    const std::size_t written = i % 2U;  // sector 6 first (neither valid), then the other each time
    EXPECT_EQ(s.copy_state(written), h7::FlashCopyState::kValid) << i;
    EXPECT_EQ(s.copy_sequence(written), i + 1U) << i;
    if (i > 0) {
      EXPECT_EQ(s.copy_state(1U - written), h7::FlashCopyState::kValid) << "the previous copy stays";
      EXPECT_EQ(s.copy_sequence(1U - written), i) << i;
    }
    EXPECT_EQ(boot_and_load(m).bytes, r) << i;
  }
  EXPECT_EQ(m.erases_completed(), 6U) << "one sector erase per save";
  EXPECT_EQ(m.violations().total(), 0U);
}

TEST(Stm32FlashParamStorage, SequenceNumbersWrap) {
  FlashControllerModel m;
  const auto a = record_of(64, 1);
  put_copy(m, 6, 0xFFFFFFFEU, record_of(64, 9));
  put_copy(m, 7, 0xFFFFFFFFU, a);
  EXPECT_EQ(boot_and_load(m).bytes, a) << "0xFFFFFFFF is newer than 0xFFFFFFFE";
  const auto b = record_of(64, 2);
  save_ok(m, b);  // into sector 6 with sequence 0
  EXPECT_EQ(boot_and_load(m).bytes, b) << "0 is newer than 0xFFFFFFFF";
  const auto c = record_of(64, 3);
  save_ok(m, c);  // into sector 7 with sequence 1
  ModelFlashStorage s = storage_on(m);
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  ASSERT_EQ(s.load(buf, n), StorageResult::kOk);
  EXPECT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.end()), c);
  EXPECT_EQ(s.copy_sequence(0), 0U);
  EXPECT_EQ(s.copy_sequence(1), 1U);
}

TEST(Stm32FlashParamStorage, CorruptedNewestCopyFallsBackToTheOther) {
  const auto a = record_of(300, 1);
  const auto b = record_of(300, 2);
  for (const std::size_t at : {std::size_t{0}, std::size_t{5}, std::size_t{9}, std::size_t{13}, std::size_t{20},
                               std::size_t{28}, std::size_t{32}, std::size_t{32 + 299}}) {
    FlashControllerModel m;
    save_ok(m, a);                                     // sector 6
    save_ok(m, b);                                     // sector 7: the newest
    m.bytes(m.sector_address(7) + at, 1)[0] ^= 0x10U;  // one bit of its header or record
    const Loaded l = boot_and_load(m);
    ASSERT_EQ(l.result, StorageResult::kOk) << at;
    EXPECT_EQ(l.bytes, a) << "a damaged byte " << at << " of the newest copy: the older one is loaded";
  }
}

TEST(Stm32FlashParamStorage, BothCopiesCorruptedLoadsEmpty) {
  FlashControllerModel m;
  save_ok(m, record_of(50, 1));
  save_ok(m, record_of(50, 2));
  m.bytes(m.sector_address(6) + 40, 1)[0] ^= 1U;
  m.bytes(m.sector_address(7) + 2, 1)[0] ^= 1U;
  EXPECT_EQ(boot_and_load(m).result, StorageResult::kEmpty);
  ModelFlashStorage s = storage_on(m);
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  (void)s.load(buf, n);
  EXPECT_EQ(s.copy_state(0), h7::FlashCopyState::kInvalid);
  EXPECT_EQ(s.copy_state(1), h7::FlashCopyState::kInvalid);
  // The next save goes over one of them and is loaded.
  const auto c = record_of(50, 3);
  save_ok(m, c);
  EXPECT_EQ(boot_and_load(m).bytes, c);
}

TEST(Stm32FlashParamStorage, EraseMakesLoadEmptyAndTheNextSaveWins) {
  FlashControllerModel m;
  save_ok(m, record_of(200, 1));
  save_ok(m, record_of(200, 2));
  {
    ModelFlashStorage s = storage_on(m);
    ASSERT_EQ(s.erase(), StorageResult::kOk);
    EXPECT_EQ(s.copy_state(0), h7::FlashCopyState::kErasedMarker) << "the marker goes over the older copy";
    EXPECT_EQ(s.copy_sequence(0), 3U);
  }
  EXPECT_EQ(boot_and_load(m).result, StorageResult::kEmpty);
  EXPECT_EQ(m.erases_completed(), 3U) << "an erase costs one sector erase, like a save";
  const auto c = record_of(200, 3);
  save_ok(m, c);
  EXPECT_EQ(boot_and_load(m).bytes, c);
  // Erasing blank flash is fine too.
  FlashControllerModel blank;
  ModelFlashStorage s = storage_on(blank);
  EXPECT_EQ(s.erase(), StorageResult::kOk);
  EXPECT_EQ(boot_and_load(blank).result, StorageResult::kEmpty);
  EXPECT_EQ(m.violations().total() + blank.violations().total(), 0U);
}

// Runs a started job on the model until it ends or the chip dies; the polls it took.
std::uint32_t run_job(ModelFlashStorage& s, FlashControllerModel& m) {
  std::uint32_t polls = 0;
  while (!m.dead() && s.poll(polls) && polls < 1'000'000U) {
    ++polls;
  }
  return polls;
}

// The number of operations (sector erase + flash words) a save of `r` makes.
std::uint32_t operations_of_save(const std::vector<std::uint8_t>& old_record, const std::vector<std::uint8_t>& r) {
  FlashControllerModel m;
  save_ok(m, old_record);
  const std::uint32_t before = m.operations_completed();
  save_ok(m, r);
  return m.operations_completed() - before;
}

// Every power cut of a save, with every way of tearing the operation it hits: the next boot loads
// the whole old record or the whole new one; the old until the header word (the last operation)
// starts, the new once it has completed.
TEST(Stm32FlashParamStorage, PowerCutAtEveryStepOfASaveKeepsOldOrNew) {
  const auto old_record = record_of(788, 1);
  const auto new_record = record_of(700, 2);
  const std::uint32_t ops = operations_of_save(old_record, new_record);
  ASSERT_EQ(ops, 1U + (700U + 31U) / 32U + 1U) << "erase, 22 record words, the header";
  std::uint32_t old_seen = 0;
  std::uint32_t new_seen = 0;
  for (const Tear tear : h7::testing::kAllTears) {
    for (std::uint32_t cut = 0; cut <= ops; ++cut) {
      FlashControllerModel m;
      save_ok(m, record_of(500, 7));  // an older copy in the other sector too
      save_ok(m, old_record);
      ModelFlashStorage s = storage_on(m);
      m.cut_after(cut, tear);
      ASSERT_EQ(s.start_save(new_record), StorageResult::kOk);
      (void)run_job(s, m);
      EXPECT_EQ(m.dead(), cut < ops) << cut;
      const Loaded l = boot_and_load(m);
      ASSERT_EQ(l.result, StorageResult::kOk) << "cut " << cut << " tear " << static_cast<int>(tear);
      if (cut + 1U < ops) {
        EXPECT_EQ(l.bytes, old_record) << "cut before the header word: the old record, cut " << cut;
      } else if (cut == ops) {
        EXPECT_EQ(l.bytes, new_record);
      } else {
        EXPECT_TRUE(l.bytes == old_record || l.bytes == new_record) << "the torn header: old or new, whole";
      }
      old_seen += l.bytes == old_record ? 1U : 0U;
      new_seen += l.bytes == new_record ? 1U : 0U;
      EXPECT_EQ(m.violations().reprograms + m.violations().reads_while_busy, 0U);
    }
  }
  EXPECT_EQ(old_seen + new_seen, static_cast<std::uint32_t>(h7::testing::kAllTears.size()) * (ops + 1U));
}

// A second cut during the save that follows a cut one: still the last good record.
TEST(Stm32FlashParamStorage, PowerCutDuringTheSaveAfterACutSaveKeepsTheLastGood) {
  const auto old_record = record_of(256, 1);
  const auto first = record_of(256, 2);
  const auto second = record_of(256, 3);
  const std::uint32_t ops = operations_of_save(old_record, first);
  for (std::uint32_t cut1 = 0; cut1 < ops; ++cut1) {
    for (std::uint32_t cut2 = 0; cut2 <= ops; ++cut2) {
      FlashControllerModel m;
      save_ok(m, old_record);
      {
        ModelFlashStorage s = storage_on(m);
        m.cut_after(cut1, Tear::kProgramFirstHalf);
        ASSERT_EQ(s.start_save(first), StorageResult::kOk);
        (void)run_job(s, m);
      }
      const Loaded after_first = boot_and_load(m);
      ModelFlashStorage s = storage_on(m);
      m.cut_after(cut2, cut2 == 0 ? Tear::kEraseSecondHalf : Tear::kProgramScattered);
      ASSERT_EQ(s.start_save(second), StorageResult::kOk);
      (void)run_job(s, m);
      const Loaded l = boot_and_load(m);
      ASSERT_EQ(l.result, StorageResult::kOk);
      EXPECT_TRUE(l.bytes == after_first.bytes || l.bytes == second) << cut1 << " " << cut2;
      if (cut2 == ops) {
        EXPECT_EQ(l.bytes, second);
      }
    }
  }
}

// ERASE cut at every step: the stored record, or nothing; never the older copy it replaced.
TEST(Stm32FlashParamStorage, PowerCutAtEveryStepOfAnEraseKeepsTheRecordOrNothing) {
  const auto older = record_of(300, 1);
  const auto newest = record_of(300, 2);
  for (const Tear tear : h7::testing::kAllTears) {
    for (std::uint32_t cut = 0; cut <= 2U; ++cut) {  // the sector erase, the marker's header
      FlashControllerModel m;
      save_ok(m, older);
      save_ok(m, newest);
      ModelFlashStorage s = storage_on(m);
      m.cut_after(cut, tear);
      ASSERT_EQ(s.start_erase(), StorageResult::kOk);
      (void)run_job(s, m);
      const Loaded l = boot_and_load(m);
      if (cut < 1U) {
        ASSERT_EQ(l.result, StorageResult::kOk);
        EXPECT_EQ(l.bytes, newest);
      } else if (cut == 2U) {
        EXPECT_EQ(l.result, StorageResult::kEmpty);
      } else {
        EXPECT_TRUE(l.result == StorageResult::kEmpty || l.bytes == newest) << static_cast<int>(tear);
      }
      EXPECT_NE(l.bytes, older);
    }
  }
}

// The loop's view: start_save returns at once, each poll reads SR once and returns, the job takes
// as many polls as the erase keeps the bank busy, and the bank is never read while busy.
TEST(Stm32FlashParamStorage, SaveIsAJobOfShortPollsNeverAWait) {
  FlashControllerModel::Config c;
  c.erase_polls = 2000;
  FlashControllerModel m(c);
  ModelFlashStorage s = storage_on(m);
  const auto r = record_of(788, 5);
  ASSERT_EQ(s.start_save(r), StorageResult::kOk);
  EXPECT_TRUE(s.busy());
  std::uint32_t polls = 0;
  std::uint64_t max_reads_per_poll = 0;
  for (std::uint64_t t_us = 0; s.busy() && polls < 100'000U; t_us += 1000U) {  // 1 kHz
    const std::uint64_t before = m.status_reads();
    (void)s.poll(t_us);
    max_reads_per_poll = std::max(max_reads_per_poll, m.status_reads() - before);
    ++polls;
  }
  EXPECT_EQ(s.result(), StorageResult::kOk);
  EXPECT_LE(max_reads_per_poll, 1U) << "one SR read per poll";
  EXPECT_GE(polls, 2000U) << "the erase's 2000 busy reads were 2000 polls, not a spin";
  EXPECT_LE(polls, 2000U + 26U * c.program_polls + 4U) << "then 26 flash words of program_polls each";
  EXPECT_EQ(m.violations().total(), 0U) << "no read of the bank while busy, no store while busy";
  EXPECT_EQ(boot_and_load(m).bytes, r);
}

TEST(Stm32FlashParamStorage, StartWhileBusyIsRefusedAndLoadToo) {
  FlashControllerModel m;
  ModelFlashStorage s = storage_on(m);
  ASSERT_EQ(s.start_save(record_of(40, 1)), StorageResult::kOk);
  EXPECT_EQ(s.start_save(record_of(40, 2)), StorageResult::kIoError);
  EXPECT_EQ(s.start_erase(), StorageResult::kIoError);
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  EXPECT_EQ(s.load(buf, n), StorageResult::kIoError);
  (void)run_job(s, m);
  EXPECT_EQ(s.result(), StorageResult::kOk);
  EXPECT_EQ(m.violations().total(), 0U);
}

TEST(Stm32FlashParamStorage, EraseThatNeverEndsTimesOutAfterFourSecondsNotBefore) {
  FlashControllerModel m;
  m.hang();
  ModelFlashStorage s = storage_on(m);
  ASSERT_EQ(s.start_save(record_of(40, 1)), StorageResult::kOk);
  (void)s.poll(0);  // starts the erase
  std::uint64_t t_us = 1000;
  for (; t_us <= h7::kFlashEraseTimeoutUs + 1000U && s.poll(t_us); t_us += 1000U) {
  }
  EXPECT_FALSE(s.busy());
  EXPECT_EQ(s.result(), StorageResult::kIoError);
  EXPECT_EQ(s.fault(), h7::FlashFault::kTimeout);
  EXPECT_GT(t_us, h7::kFlashEraseTimeoutUs) << "not before the erase's time";
  EXPECT_LE(t_us, h7::kFlashEraseTimeoutUs + 2000U);
  EXPECT_TRUE(m.locked());
}

TEST(Stm32FlashParamStorage, RefusedKeysFailTheJobAndLeaveTheRecord) {
  FlashControllerModel m;
  const auto a = record_of(40, 1);
  save_ok(m, a);
  m.power_on();
  m.refuse_keys();
  ModelFlashStorage s = storage_on(m);
  EXPECT_EQ(s.save(record_of(40, 2)), StorageResult::kIoError);
  EXPECT_EQ(s.fault(), h7::FlashFault::kLocked);
  EXPECT_EQ(boot_and_load(m).bytes, a);
}

TEST(Stm32FlashParamStorage, WriteProtectedSectorFailsWithItsFlag) {
  FlashControllerModel m;
  const auto a = record_of(40, 1);
  save_ok(m, a);  // sector 6; the next save goes to 7
  m.protect(7);
  ModelFlashStorage s = storage_on(m);
  EXPECT_EQ(s.save(record_of(40, 2)), StorageResult::kIoError);
  EXPECT_EQ(s.fault(), h7::FlashFault::kEraseError);
  EXPECT_NE(s.error_flags() & h7::flash::kSrWrpErr, 0U);
  EXPECT_TRUE(m.locked());
  EXPECT_EQ(boot_and_load(m).bytes, a);
}

TEST(Stm32FlashParamStorage, SizesOutsideTheBufferAreRefused) {
  FlashControllerModel m;
  ModelFlashStorage s = storage_on(m);
  EXPECT_EQ(s.save(record_of(h7::kFlashMaxRecordBytes + 1U, 1)), StorageResult::kTooLarge);
  EXPECT_EQ(s.save(std::vector<std::uint8_t>{}), StorageResult::kEmpty);
  ASSERT_EQ(s.save(record_of(100, 1)), StorageResult::kOk);
  std::array<std::uint8_t, 99> small{};
  std::size_t n = 1;
  EXPECT_EQ(s.load(small, n), StorageResult::kTooLarge);
  EXPECT_EQ(n, 0U);
  EXPECT_EQ(m.operations_completed(), 1U + 4U + 1U) << "the refused saves touched nothing";
}

// The model's own rules: what the driver must not do is seen.
TEST(Stm32FlashControllerModel, EnforcesLockKeysAndProgramOnce) {
  FlashControllerModel m;
  const std::uintptr_t a = m.sector_address(6);
  m.write_control(h7::flash::kCrPg);
  EXPECT_EQ(m.violations().writes_while_locked, 1U);
  m.write_key(h7::flash::kKey1);
  m.write_key(h7::flash::kKey2);
  ASSERT_FALSE(m.locked());
  m.store(a, 0x12345678U);
  EXPECT_EQ(m.violations().stores_without_pg, 1U);
  m.write_control(h7::flash::kCrPg);
  for (std::uint32_t w = 0; w < 8; ++w) {
    m.store(a + 4U * w, 0U);
  }
  EXPECT_TRUE(m.busy());
  m.store(a + 32U, 0U);
  EXPECT_EQ(m.violations().stores_while_busy, 1U);
  while (m.busy()) {
    (void)m.status();
  }
  for (std::uint32_t w = 0; w < 8; ++w) {
    m.store(a + 4U * w, 0U);  // the same flash word again
  }
  while (m.busy()) {
    (void)m.status();
  }
  EXPECT_EQ(m.violations().reprograms, 1U);
  m.store(a + 64U, 1U);
  m.store(a + 96U, 1U);
  EXPECT_EQ(m.violations().inconsistent_stores, 1U);
  EXPECT_NE(m.status() & h7::flash::kSrIncErr, 0U);
  m.write_key(h7::flash::kKey1);  // a key while unlocked: locked until the next power-on
  EXPECT_TRUE(m.locked());
  m.write_key(h7::flash::kKey1);
  m.write_key(h7::flash::kKey2);
  EXPECT_TRUE(m.locked());
}

TEST(Stm32FlashControllerModel, EraseSetsTheSectorTo0xFFAfterItsBusyTime) {
  FlashControllerModel m;
  const std::uintptr_t a = m.sector_address(7);
  m.bytes(a + 1000U, 1)[0] = 0x00U;
  m.write_key(h7::flash::kKey1);
  m.write_key(h7::flash::kKey2);
  m.write_control(h7::flash::kCrSer | h7::flash::kCrSnb(7));
  m.write_control(h7::flash::kCrSer | h7::flash::kCrSnb(7) | h7::flash::kCrStart);
  std::uint32_t busy_reads = 0;
  while ((m.status() & h7::flash::kSrQw) != 0U) {
    ++busy_reads;
  }
  EXPECT_EQ(busy_reads, FlashControllerModel::Config{}.erase_polls - 1U);
  EXPECT_EQ(m.bytes(a + 1000U, 1)[0], 0xFFU);
  EXPECT_NE(m.status() & h7::flash::kSrEop, 0U);
}

}  // namespace
