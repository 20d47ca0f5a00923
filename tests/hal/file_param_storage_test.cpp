// hal/linux/file_param_storage: load/save/erase, and the atomic replacement: a process killed
// (SIGKILL) at random points while it saves in a loop always leaves a file that loads as one
// complete parameter record, the old one or the new one (docs/parameters.md, "Atomic write").
#include "hal/linux/file_param_storage.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "firmware/app/param_record.hpp"
#include "sil/config/airframe.hpp"
#include "sil/sim/gain_file.hpp"

namespace windhover::hal::posix {
namespace {

app::ParamSet os4() {
  app::ParamSet s;
  s.airframe = sil::load_airframe_by_name("os4").params.cast<float>();
  s.controller = sil::load_gains(sil::find_gains("os4")).config;
  return s;
}

class FileParamStorageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/windhover-param-test.XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/params.bin";
  }
  void TearDown() override {
    std::remove(path_.c_str());
    std::remove((path_ + ".tmp").c_str());
    ::rmdir(dir_.c_str());
  }
  std::string dir_;
  std::string path_;
};

TEST_F(FileParamStorageTest, SaveLoadErase) {
  FileParamStorage s(path_);
  std::array<std::uint8_t, 16> buf{};
  std::size_t n = 0;
  EXPECT_EQ(s.load(buf, n), StorageResult::kEmpty);
  const std::array<std::uint8_t, 5> rec{1, 2, 3, 4, 5};
  ASSERT_EQ(s.save(rec), StorageResult::kOk);
  ASSERT_EQ(s.load(buf, n), StorageResult::kOk);
  EXPECT_EQ(n, 5U);
  EXPECT_EQ(buf[4], 5U);
  std::array<std::uint8_t, 4> small{};
  EXPECT_EQ(s.load(small, n), StorageResult::kTooLarge);
  EXPECT_EQ(s.erase(), StorageResult::kOk);
  EXPECT_EQ(s.load(buf, n), StorageResult::kEmpty);
  EXPECT_EQ(s.erase(), StorageResult::kOk) << "erasing nothing is not an error";
  FileParamStorage bad("/nonexistent-windhover-dir/params.bin");
  EXPECT_EQ(bad.save(rec), StorageResult::kIoError);
  EXPECT_STREQ(bad.last_step(), "create the temporary file");
}

TEST_F(FileParamStorageTest, KilledDuringSaveLeavesTheOldOrTheNewRecordWhole) {
  // Two valid records that differ (a gain), saved alternately by a child until it is killed.
  app::ParamTable a(os4());
  app::ParamTable b(os4());
  ASSERT_TRUE(b.set(*b.find("ctrl.roll.c1"), {app::ParamKind::kReal, 11.0}).ok());
  std::array<std::uint8_t, app::kParamRecordMaxBytes> rec_a{};
  std::array<std::uint8_t, app::kParamRecordMaxBytes> rec_b{};
  const std::size_t n = app::encode_param_record(a, a.staged(), rec_a);
  ASSERT_EQ(app::encode_param_record(b, b.staged(), rec_b), n);
  FileParamStorage storage(path_);
  ASSERT_EQ(storage.save(std::span<const std::uint8_t>(rec_a.data(), n)), StorageResult::kOk);

  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> delay_us(0, 12000);
  constexpr int kKills = 200;
  int old_or_new[2] = {0, 0};
  int saves_seen = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < kKills; ++k) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      FileParamStorage s(path_);
      for (unsigned i = 0;; ++i) {
        const auto& r = (i % 2 == 0) ? rec_b : rec_a;
        if (s.save(std::span<const std::uint8_t>(r.data(), n)) != StorageResult::kOk) {
          ::_exit(3);
        }
      }
    }
    ::usleep(static_cast<useconds_t>(delay_us(rng)));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child stopped by itself: " << status;
    app::ParamTable fresh(os4());
    app::ParamRecordCounters counters;
    const app::ParamLoadResult r = app::load_params(fresh, storage, counters);
    ASSERT_TRUE(r.applied()) << "kill " << k << ": storage " << to_string(r.storage) << ", record "
                             << app::to_string(r.record.status);
    const double c1 = fresh.value(*fresh.find("ctrl.roll.c1"));
    ASSERT_TRUE(c1 == 11.0 || c1 == a.value(*a.find("ctrl.roll.c1"))) << c1;
    ++old_or_new[c1 == 11.0 ? 1 : 0];
    struct stat st {};
    saves_seen += ::stat((path_ + ".tmp").c_str(), &st) == 0 ? 1 : 0;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%d kills in %.2f s: file held record A %d times, B %d times; a temporary file was left %d times\n",
              kKills, s, old_or_new[0], old_or_new[1], saves_seen);
  // The kills landed at different points of the loop (both records seen).
  EXPECT_GT(old_or_new[0], 0);
  EXPECT_GT(old_or_new[1], 0);
}

}  // namespace
}  // namespace windhover::hal::posix
