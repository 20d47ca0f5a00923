// A telemetry sink for Linux processes: the loop hands records and log lines to a fixed ring
// (single producer, single consumer, lock-free) and a background thread formats and writes them
// to a stream. publish() never blocks and never allocates; when the ring is full the record is
// dropped and counted.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <thread>

#include "hal/telemetry.hpp"

namespace windhover::hal::posix {

template <typename Record, std::size_t kCapacity = 1024>
class StreamTelemetry {
  static_assert((kCapacity & (kCapacity - 1)) == 0, "capacity must be a power of two");

 public:
  // format(record, FILE*) writes one record as text; called on the writer thread only.
  using Formatter = void (*)(const Record&, std::FILE*);

  StreamTelemetry(std::FILE* out, Formatter format) : out_(out), format_(format) {
    writer_ = std::thread([this] { drain_loop(); });
  }
  StreamTelemetry(const StreamTelemetry&) = delete;
  StreamTelemetry& operator=(const StreamTelemetry&) = delete;
  StreamTelemetry(StreamTelemetry&&) = delete;
  StreamTelemetry& operator=(StreamTelemetry&&) = delete;
  ~StreamTelemetry() {
    stop_.store(true, std::memory_order_release);
    writer_.join();
  }

  bool publish(const Record& r) {
    Entry e;
    e.is_record = true;
    e.record = r;
    return push(e);
  }

  bool log(LogLevel level, const char* text) {
    Entry e;
    e.is_record = false;
    e.level = level;
    std::size_t n = 0;
    for (; text[n] != '\0' && n + 1 < e.text.size(); ++n) {
      e.text[n] = text[n];
    }
    e.text[n] = '\0';
    return push(e);
  }

  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Entry {
    bool is_record{true};
    LogLevel level{LogLevel::kInfo};
    Record record{};
    std::array<char, 120> text{};
  };

  bool push(const Entry& e) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kCapacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    ring_[head & (kCapacity - 1)] = e;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  void drain_loop() {
    for (;;) {
      const bool stopping = stop_.load(std::memory_order_acquire);
      std::size_t tail = tail_.load(std::memory_order_relaxed);
      const std::size_t head = head_.load(std::memory_order_acquire);
      for (; tail != head; ++tail) {
        const Entry& e = ring_[tail & (kCapacity - 1)];
        if (e.is_record) {
          format_(e.record, out_);
        } else {
          static constexpr const char* kLevel[] = {"debug", "info", "warning", "error"};
          std::fprintf(out_, "%s: %s\n", kLevel[static_cast<int>(e.level)], e.text.data());
        }
        tail_.store(tail + 1, std::memory_order_release);
      }
      std::fflush(out_);
      if (stopping) {
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::FILE* out_;
  Formatter format_;
  std::array<Entry, kCapacity> ring_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

}  // namespace windhover::hal::posix
