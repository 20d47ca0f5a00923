// The ULog file sink (hal/linux/ulog_file_sink.hpp): what write() takes reaches the file in order
// and whole; when the file does not keep up, whole messages are dropped, write() never waits, and
// one dropout message marks each gap.
#include "hal/linux/ulog_file_sink.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "firmware/log/ulog.hpp"

namespace windhover::hal::posix {
namespace {

std::string temp_path(const char* name) {
  return (::testing::TempDir().empty() ? std::string("/tmp/") : ::testing::TempDir()) + name +
         std::to_string(::getpid());
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A logged-text message whose text is the sequence number, padded to `bytes` in all.
std::vector<std::uint8_t> numbered(std::uint32_t seq, std::size_t bytes) {
  std::vector<std::uint8_t> m(bytes, '.');
  const auto body = static_cast<std::uint16_t>(bytes - ulog::kMessageHeaderBytes);
  std::memcpy(m.data(), &body, 2);
  m[2] = 'L';
  m[3] = '6';
  std::memcpy(m.data() + 4, &seq, 4);
  return m;
}

struct Parsed {
  char type;
  std::uint32_t seq;         // 'L': the number
  std::uint16_t dropout_ms;  // 'O': the gap
};

std::vector<Parsed> parse(const std::vector<std::uint8_t>& bytes) {
  std::vector<Parsed> out;
  std::size_t at = 0;
  while (at + 3 <= bytes.size()) {
    std::uint16_t body = 0;
    std::memcpy(&body, bytes.data() + at, 2);
    const char type = static_cast<char>(bytes[at + 2]);
    EXPECT_LE(at + 3 + body, bytes.size()) << "a message cut short at byte " << at;
    Parsed p{type, 0, 0};
    if (type == 'L') std::memcpy(&p.seq, bytes.data() + at + 4, 4);
    if (type == 'O') std::memcpy(&p.dropout_ms, bytes.data() + at + 3, 2);
    out.push_back(p);
    at += 3 + body;
  }
  EXPECT_EQ(at, bytes.size());
  return out;
}

TEST(UlogFileSink, EveryMessageTakenReachesTheFileInOrderAndWhole) {
  const std::string path = temp_path("sink_round_trip.ulg");
  std::string error;
  auto sink = UlogFileSink::open(path, 1 << 16, error);
  ASSERT_TRUE(sink) << error;
  // 20,000 messages of 100 bytes through a 64 KiB ring: it wraps 30 times. A refused message is
  // offered again until taken (a test's choice: the loop would move on), so every number must
  // arrive, in order, with a dropout message before each retaken one.
  std::uint64_t refusals = 0;
  for (std::uint32_t i = 0; i < 20000; ++i) {
    const auto m = numbered(i, 100);
    while (!sink->write(m)) ++refusals;
  }
  ASSERT_TRUE(sink->close(error)) << error;
  const std::vector<std::uint8_t> bytes = read_file(path);
  const UlogSinkCounters c = sink->counters();
  EXPECT_EQ(c.messages, 20000U);
  EXPECT_EQ(c.dropped_messages, refusals);
  EXPECT_EQ(c.bytes_written, bytes.size());
  EXPECT_EQ(bytes.size(), 20000U * 100U + c.dropouts * ulog::kDropoutMessageBytes);
  std::uint32_t next = 0;
  std::uint64_t dropouts = 0;
  for (const Parsed& p : parse(bytes)) {
    if (p.type == 'O') {
      ++dropouts;
    } else {
      EXPECT_EQ(p.seq, next);
      ++next;
    }
  }
  EXPECT_EQ(next, 20000U);
  EXPECT_EQ(dropouts, c.dropouts);
  std::remove(path.c_str());
}

TEST(UlogFileSink, AFileThatStallsDropsWholeMessagesAndMarksTheGapWithOneDropout) {
  // A FIFO no one reads yet: once the pipe's buffer is full the writer thread blocks in write(2),
  // the ring fills, and the sink must refuse rather than wait.
  const std::string path = temp_path("sink_fifo");
  std::remove(path.c_str());
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0) << std::strerror(errno);
  const int reader = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  std::string error;
  auto sink = UlogFileSink::open(path, 4096, error);
  ASSERT_TRUE(sink) << error;

  std::uint32_t seq = 0;
  std::uint32_t refused = 0;
  std::vector<std::uint32_t> accepted;
  const auto started = std::chrono::steady_clock::now();
  std::chrono::steady_clock::duration longest_write{};
  // Until 50 messages in a row were refused (the pipe holds 64 KiB; about 700 messages fit).
  for (std::uint32_t refused_in_a_row = 0; refused_in_a_row < 50; ++seq) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = sink->write(numbered(seq, 100));
    longest_write = std::max(longest_write, std::chrono::steady_clock::now() - t0);
    if (ok) {
      accepted.push_back(seq);
      refused_in_a_row = 0;
    } else {
      ++refused;
      ++refused_in_a_row;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(20)) << "the ring never filled";
  }
  // write() copied or refused; it never waited for the stalled file.
  EXPECT_LT(longest_write, std::chrono::milliseconds(50));

  // Read the pipe until the sink takes a message again, then once more after closing.
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 4096> chunk{};
  const std::uint32_t after_gap = seq;
  for (;;) {
    const ssize_t n = ::read(reader, chunk.data(), chunk.size());
    if (n > 0) got.insert(got.end(), chunk.begin(), chunk.begin() + n);
    if (sink->write(numbered(after_gap, 100))) break;
    ++refused;
    ASSERT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(20)) << "the ring never drained";
  }
  accepted.push_back(after_gap);
  ASSERT_TRUE(sink->close(error)) << error;
  for (ssize_t n; (n = ::read(reader, chunk.data(), chunk.size())) != 0;) {
    if (n > 0) got.insert(got.end(), chunk.begin(), chunk.begin() + n);
  }
  ::close(reader);
  std::remove(path.c_str());

  const std::vector<Parsed> messages = parse(got);
  std::vector<std::uint32_t> logged;
  std::size_t dropouts = 0;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i].type == 'O') {
      ++dropouts;
      EXPECT_GE(messages[i].dropout_ms, 1U);
      ASSERT_LT(i + 1, messages.size());
      EXPECT_EQ(messages[i + 1].seq, after_gap) << "the dropout must come right before the first message after the gap";
    } else {
      ASSERT_EQ(messages[i].type, 'L');
      logged.push_back(messages[i].seq);
    }
  }
  EXPECT_EQ(dropouts, 1U);
  EXPECT_EQ(logged, accepted);
  const UlogSinkCounters c = sink->counters();
  EXPECT_EQ(c.dropped_messages, refused);
  EXPECT_EQ(c.dropped_bytes, 100U * refused);
  EXPECT_EQ(c.dropouts, 1U);
  EXPECT_GE(refused, 50U);
}

TEST(UlogFileSink, BadCapacityOrPathIsAClearError) {
  std::string error;
  EXPECT_FALSE(UlogFileSink::open(temp_path("x.ulg"), 5000, error));
  EXPECT_NE(error.find("power of two of at least 4096"), std::string::npos) << error;
  EXPECT_FALSE(UlogFileSink::open("/nonexistent-dir/x.ulg", 4096, error));
  EXPECT_NE(error.find("cannot create /nonexistent-dir/x.ulg: No such file or directory"), std::string::npos) << error;
}

}  // namespace
}  // namespace windhover::hal::posix
