#include "hal/linux/ulog_file_sink.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "firmware/log/ulog.hpp"

namespace windhover::hal::posix {

namespace {
constexpr std::size_t kMinCapacity = 4096;
// How long the writer thread sleeps when the ring is empty: at most this much of the log is
// in memory only, and it costs one wake-up per period (not per message).
constexpr auto kIdlePeriod = std::chrono::milliseconds(2);
}  // namespace

std::unique_ptr<UlogFileSink> UlogFileSink::open(const std::string& path, std::size_t capacity_bytes,
                                                 std::string& error) {
  if (capacity_bytes < kMinCapacity || (capacity_bytes & (capacity_bytes - 1)) != 0) {
    error = "ring capacity " + std::to_string(capacity_bytes) + " bytes: must be a power of two of at least 4096";
    return nullptr;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot create " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  return std::unique_ptr<UlogFileSink>(new UlogFileSink(fd, path, capacity_bytes));
}

UlogFileSink::UlogFileSink(int fd, std::string path, std::size_t capacity_bytes)
    : fd_(fd), path_(std::move(path)), capacity_(capacity_bytes), ring_(new std::uint8_t[capacity_bytes]) {
  writer_ = std::thread([this] { drain_loop(); });
}

UlogFileSink::~UlogFileSink() {
  std::string ignored;
  close(ignored);
}

std::size_t UlogFileSink::free_bytes() const {
  const std::uint64_t used = head_.load(std::memory_order_relaxed) - tail_.load(std::memory_order_acquire);
  return capacity_ - static_cast<std::size_t>(used);
}

void UlogFileSink::push(std::span<const std::uint8_t> bytes) {
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  const std::size_t at = static_cast<std::size_t>(head & (capacity_ - 1));
  const std::size_t first = std::min(bytes.size(), capacity_ - at);
  std::memcpy(ring_.get() + at, bytes.data(), first);
  std::memcpy(ring_.get(), bytes.data() + first, bytes.size() - first);
  head_.store(head + bytes.size(), std::memory_order_release);
}

bool UlogFileSink::write(std::span<const std::uint8_t> message) {
  if (closed_) return false;
  const std::size_t needed = message.size() + (dropping_since_ ? ulog::kDropoutMessageBytes : 0);
  if (needed > free_bytes()) {
    if (!dropping_since_) dropping_since_ = std::chrono::steady_clock::now();
    ++counters_.dropped_messages;
    counters_.dropped_bytes += message.size();
    return false;
  }
  if (dropping_since_) {
    const auto gap = std::chrono::steady_clock::now() - *dropping_since_;
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(gap).count();
    // A gap shorter than 1 ms is still a gap: it says 1.
    push(ulog::dropout_message(static_cast<std::uint64_t>(std::max<std::int64_t>(ms, 1))));
    ++counters_.dropouts;
    dropping_since_.reset();
  }
  push(message);
  ++counters_.messages;
  return true;
}

void UlogFileSink::drain_loop() {
  for (;;) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (head == tail) {
      if (stopping) return;
      std::this_thread::sleep_for(kIdlePeriod);
      continue;
    }
    const std::size_t at = static_cast<std::size_t>(tail & (capacity_ - 1));
    const std::size_t chunk = std::min(static_cast<std::size_t>(head - tail), capacity_ - at);
    const ssize_t n = write_errno_.load() == 0 ? ::write(fd_, ring_.get() + at, chunk) : static_cast<ssize_t>(chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      // The file refuses (disk full, I/O error): keep draining so the loop is not held up, and
      // let close() report it.
      write_errno_.store(errno);
      continue;
    }
    if (write_errno_.load() == 0) bytes_written_.fetch_add(static_cast<std::uint64_t>(n), std::memory_order_relaxed);
    tail_.store(tail + static_cast<std::uint64_t>(n), std::memory_order_release);
  }
}

bool UlogFileSink::close(std::string& error) {
  if (closed_) return true;
  closed_ = true;
  stop_.store(true, std::memory_order_release);
  writer_.join();
  bool ok = true;
  if (const int e = write_errno_.load(); e != 0) {
    error = "writing " + path_ + ": " + std::strerror(e);
    ok = false;
  } else if (::fsync(fd_) != 0 && errno != EINVAL) {  // EINVAL: a pipe or a terminal, nothing to sync
    error = "fsync " + path_ + ": " + std::strerror(errno);
    ok = false;
  }
  if (::close(fd_) != 0 && ok) {
    error = "close " + path_ + ": " + std::strerror(errno);
    ok = false;
  }
  return ok;
}

UlogSinkCounters UlogFileSink::counters() const {
  UlogSinkCounters c = counters_;
  c.bytes_written = bytes_written_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace windhover::hal::posix
