// The allocator's table and its stored form (firmware/app/dna_table.hpp, docs/dna.md
// "Persistence"): round trips through memory and through the Linux file storage, and every kind
// of bad record refused whole, leaving an empty table and saying why.
#include "firmware/app/dna_table.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/app/dna_server.hpp"
#include "hal/linux/file_param_storage.hpp"
#include "hal/memory/memory_param_storage.hpp"

namespace windhover::app {
namespace {

UniqueId uid(std::uint8_t seed) {
  UniqueId id{};
  for (std::size_t i = 0; i < id.size(); ++i) {
    id[i] = static_cast<std::uint8_t>(seed * 31U + i + 1U);
  }
  return id;
}

DnaTable table_of(int n) {
  DnaTable t;
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(t.add(DnaEntry{uid(static_cast<std::uint8_t>(i)), static_cast<std::uint8_t>(125 - i)}));
  }
  return t;
}

std::vector<std::uint8_t> record_of(const DnaTable& t) {
  std::vector<std::uint8_t> bytes(kDnaRecordMaxBytes);
  bytes.resize(encode_dna_record(t, bytes));
  return bytes;
}

// Rewrites the CRC after an edit, so that only the edit is wrong.
void fix_crc(std::vector<std::uint8_t>& r) {
  const std::size_t body = r.size() - kDnaRecordCrcBytes;
  detail::put_le(r, body, detail::record_crc(std::span<const std::uint8_t>(r.data(), body)), 8);
}

TEST(DnaTable, RefusesDuplicatesInvalidEntriesAndAFullTable) {
  DnaTable t;
  EXPECT_TRUE(t.add({uid(1), 20}));
  EXPECT_FALSE(t.add({uid(1), 21}));  // the same unique_id
  EXPECT_FALSE(t.add({uid(2), 20}));  // the same node ID
  EXPECT_FALSE(t.add({uid(2), 0}));
  EXPECT_FALSE(t.add({uid(2), 126}));
  EXPECT_FALSE(t.add({UniqueId{}, 30}));
  EXPECT_EQ(t.size(), 1U);
  const DnaTable full = table_of(125);
  EXPECT_TRUE(full.full());
  DnaTable more = full;
  EXPECT_FALSE(more.add({uid(200), 1}));
}

TEST(DnaRecord, LayoutIsMagicVersionCountEntriesCrc) {
  const std::vector<std::uint8_t> r = record_of(table_of(2));
  ASSERT_EQ(r.size(), 8U + 2U * 17U + 8U);
  EXPECT_EQ(std::string(r.begin(), r.begin() + 4), "WHDN");
  EXPECT_EQ(r[4], 1);  // version 1, little-endian
  EXPECT_EQ(r[5], 0);
  EXPECT_EQ(r[6], 2);  // two entries
  EXPECT_EQ(r[7], 0);
  EXPECT_EQ(r[8], uid(0)[0]);
  EXPECT_EQ(r[8 + 16], 125);  // the first entry's node ID after its 16 unique_id bytes
  EXPECT_EQ(r[8 + 17 + 16], 124);
  EXPECT_EQ(kDnaRecordMaxBytes, 8U + 125U * 17U + 8U);
}

TEST(DnaRecord, RoundTripsEmptyPartAndFullTablesThroughMemory) {
  for (int n : {0, 1, 37, 125}) {
    hal::memory::MemoryParamStorage<4096> storage;
    const DnaTable t = table_of(n);
    ASSERT_EQ(save_dna_table(t, storage), hal::StorageResult::kOk);
    DnaTable back = table_of(3);  // overwritten by the load
    const DnaLoadResult r = load_dna_table(back, storage);
    EXPECT_TRUE(r.applied()) << n;
    EXPECT_EQ(back, t) << n;
  }
}

TEST(DnaRecord, RoundTripsThroughTheLinuxFileAndAServerGivesTheSameIdsAfterARestart) {
  char folder[] = "/tmp/windhover-dna-test.XXXXXX";
  ASSERT_NE(::mkdtemp(folder), nullptr);
  const std::string path = std::string(folder) + "/dna.bin";
  auto server = std::make_unique<DnaServer>(10);
  DnaTable t;
  ASSERT_TRUE(t.add({uid(9), 20}));
  ASSERT_TRUE(t.add({uid(8), 33}));
  {
    hal::posix::FileParamStorage storage(path);
    ASSERT_EQ(save_dna_table(t, storage), hal::StorageResult::kOk);
  }
  hal::posix::FileParamStorage storage(path);
  DnaTable loaded;
  ASSERT_TRUE(load_dna_table(loaded, storage).applied());
  server->replace_table(loaded);
  EXPECT_TRUE(server->taken(33));
  EXPECT_FALSE(server->taken(34));
  EXPECT_EQ(server->table().node_id_of(uid(8)), std::optional<std::uint8_t>(33));
  EXPECT_EQ(::access((path + ".tmp").c_str(), F_OK), -1);  // the atomic write left no temporary
  ASSERT_EQ(storage.erase(), hal::StorageResult::kOk);
  EXPECT_EQ(load_dna_table(loaded, storage).storage, hal::StorageResult::kEmpty);
  EXPECT_EQ(loaded.size(), 0U);
  ::rmdir(folder);
}

// Each bad record: its status, and the table is empty afterwards (the allocator starts empty).
void expect_refused(const std::vector<std::uint8_t>& bytes, DnaRecordStatus want) {
  hal::memory::MemoryParamStorage<4096> storage;
  ASSERT_EQ(storage.save(bytes), hal::StorageResult::kOk);
  DnaTable t = table_of(4);
  const DnaLoadResult r = load_dna_table(t, storage);
  EXPECT_EQ(r.storage, hal::StorageResult::kOk);
  EXPECT_EQ(r.record, want) << to_string(r.record);
  EXPECT_FALSE(r.applied());
  EXPECT_EQ(t.size(), 0U);
}

TEST(DnaRecord, EveryKindOfBadRecordIsRefusedWholeAndNamed) {
  const std::vector<std::uint8_t> good = record_of(table_of(3));
  std::vector<std::uint8_t> r = good;
  r[8 + 5] ^= 0x10U;  // a flipped bit in a unique_id
  expect_refused(r, DnaRecordStatus::kCrcMismatch);
  r = good;
  r.pop_back();
  expect_refused(r, DnaRecordStatus::kTruncated);
  r = good;
  r.push_back(0);
  expect_refused(r, DnaRecordStatus::kOversized);
  expect_refused({'W', 'H', 'D'}, DnaRecordStatus::kTruncated);
  r = good;
  r[0] = 'X';
  expect_refused(r, DnaRecordStatus::kNotADnaRecord);
  expect_refused(std::vector<std::uint8_t>(40, 0x20), DnaRecordStatus::kNotADnaRecord);  // a text file
  r = good;
  r[4] = 2;
  expect_refused(r, DnaRecordStatus::kUnsupportedVersion);
  r = good;
  r[8 + 16] = 0;  // node ID 0
  fix_crc(r);
  expect_refused(r, DnaRecordStatus::kBadEntry);
  r = good;
  r[8 + 16] = 127;
  fix_crc(r);
  expect_refused(r, DnaRecordStatus::kBadEntry);
  r = good;
  r[8 + 17 + 16] = r[8 + 16];  // two entries with one node ID
  fix_crc(r);
  expect_refused(r, DnaRecordStatus::kBadEntry);
  r = good;
  std::fill(r.begin() + 8, r.begin() + 8 + 16, 0);  // an all-zero unique_id
  fix_crc(r);
  expect_refused(r, DnaRecordStatus::kBadEntry);
  // A count above 125 with a matching size and CRC.
  std::vector<std::uint8_t> big(dna_record_bytes(126), 0);
  std::copy(kDnaRecordMagic.begin(), kDnaRecordMagic.end(), big.begin());
  big[4] = 1;
  big[6] = 126;
  fix_crc(big);
  hal::memory::MemoryParamStorage<4096> storage;
  ASSERT_EQ(storage.save(big), hal::StorageResult::kOk);
  DnaTable t;
  EXPECT_EQ(load_dna_table(t, storage).record, DnaRecordStatus::kOversized);  // more than a table's bytes
  DnaTable u;
  EXPECT_EQ(decode_dna_record(big, u), DnaRecordStatus::kTooManyEntries);
}

TEST(DnaRecord, MessagesSayWhatIsWrong) {
  EXPECT_STREQ(to_string(DnaRecordStatus::kCrcMismatch), "corrupted (CRC mismatch)");
  EXPECT_STREQ(to_string(DnaRecordStatus::kNotADnaRecord), "not a Windhover allocation table (no WHDN magic)");
}

}  // namespace
}  // namespace windhover::app
