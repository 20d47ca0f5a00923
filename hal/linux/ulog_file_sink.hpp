// A ULog byte sink (firmware/log/ulog.hpp) that writes a file without ever making the loop wait
// (docs/ulog.md, "The file sink"): write() copies a whole message into a single-producer,
// single-consumer ring and returns; a thread of its own drains the ring into the file. When the
// ring has no room for a message, the message is dropped whole and counted; once there is room
// again, the next write() first puts a dropout message ('O', the gap's length in ms) into the
// ring, so a reader sees where and how long data are missing. The ring is allocated once, at
// open(); nothing allocates after that.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>

namespace windhover::hal::posix {

struct UlogSinkCounters {
  std::uint64_t messages{0};          // taken into the ring
  std::uint64_t dropped_messages{0};  // refused for want of room
  std::uint64_t dropped_bytes{0};
  std::uint64_t dropouts{0};       // dropout messages written (one per gap)
  std::uint64_t bytes_written{0};  // by the writer thread, into the file
};

class UlogFileSink {
 public:
  // Opens (creates or truncates) path with a ring of capacity_bytes (a power of two, at least
  // 4 KiB), starts the writer thread. On failure: nullptr, and error says what and why.
  static std::unique_ptr<UlogFileSink> open(const std::string& path, std::size_t capacity_bytes, std::string& error);

  UlogFileSink(const UlogFileSink&) = delete;
  UlogFileSink& operator=(const UlogFileSink&) = delete;
  ~UlogFileSink();

  // The ULog ByteSink contract: one whole message or nothing. Producer side; one thread only.
  bool write(std::span<const std::uint8_t> message);

  // Drains the ring into the file, stops the thread, fsyncs and closes. false (and error) when a
  // write or the sync failed; what was written before stays.
  bool close(std::string& error);

  // Counters so far (the writer thread's bytes_written is read atomically).
  [[nodiscard]] UlogSinkCounters counters() const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  UlogFileSink(int fd, std::string path, std::size_t capacity_bytes);
  void drain_loop();
  [[nodiscard]] std::size_t free_bytes() const;
  void push(std::span<const std::uint8_t> bytes);

  int fd_;
  std::string path_;
  std::size_t capacity_;
  std::unique_ptr<std::uint8_t[]> ring_;
  std::atomic<std::uint64_t> head_{0};  // bytes ever pushed (producer)
  std::atomic<std::uint64_t> tail_{0};  // bytes ever written to the file (writer thread)
  std::atomic<bool> stop_{false};
  std::atomic<int> write_errno_{0};
  std::atomic<std::uint64_t> bytes_written_{0};
  UlogSinkCounters counters_{};
  std::optional<std::chrono::steady_clock::time_point> dropping_since_;
  std::thread writer_;
  bool closed_{false};
};

}  // namespace windhover::hal::posix
