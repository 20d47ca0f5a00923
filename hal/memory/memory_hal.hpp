// In-memory implementations of the HAL contracts: a clock that only moves when told (or when
// slept on), a state input the caller sets, an ESC output that keeps what it was given, an arming
// input fed from a queue, a telemetry sink that counts, a pilot input the caller sets. For tests and benchmarks of the
// flight loop on the host, with nothing but memory behind them. No allocation.
#pragma once

#include <array>
#include <cstdint>

#include "hal/arming_input.hpp"
#include "hal/can.hpp"
#include "hal/esc_output.hpp"
#include "hal/pilot_input.hpp"
#include "hal/state_input.hpp"
#include "hal/telemetry.hpp"

namespace windhover::hal::memory {

class ManualClock {
 public:
  [[nodiscard]] std::uint64_t now_ns() const { return now_ns_; }
  void sleep_until_ns(std::uint64_t deadline_ns) {
    if (deadline_ns > now_ns_) {
      now_ns_ = deadline_ns;  // sleeping is instant: time jumps to the deadline
    }
  }
  void advance_ns(std::uint64_t dt_ns) { now_ns_ += dt_ns; }
  void set_ns(std::uint64_t t_ns) { now_ns_ = t_ns; }

 private:
  std::uint64_t now_ns_{1'000'000'000ULL};
};

class MemoryStateInput {
 public:
  [[nodiscard]] bool latest(StateSample& out) const {
    if (!has_) {
      return false;
    }
    out = sample_;
    return true;
  }
  // Publishes a new sample (sequence increments, like an estimator's output).
  void publish(StateSample sample) {
    sample.sequence = ++sequence_;
    sample_ = sample;
    has_ = true;
  }
  void clear() { has_ = false; }

 private:
  StateSample sample_{};
  std::uint32_t sequence_{0};
  bool has_{false};
};

class MemoryEsc {
 public:
  void write(const EscCommand& command) {
    last_ = command;
    ++writes_;
  }
  [[nodiscard]] const EscCommand& last() const { return last_; }
  [[nodiscard]] std::uint64_t writes() const { return writes_; }

 private:
  EscCommand last_{};
  std::uint64_t writes_{0};
};

class MemoryArming {
 public:
  [[nodiscard]] ArmRequest poll() {
    const ArmRequest r = pending_;
    pending_ = ArmRequest::kNone;
    return r;
  }
  void request(ArmRequest r) { pending_ = r; }

 private:
  ArmRequest pending_{ArmRequest::kNone};
};

// The pilot's sticks and switches as the caller sets them (hal/pilot_input.hpp).
class MemoryPilotInput {
 public:
  [[nodiscard]] bool latest(PilotSample& out) const {
    if (!has_) {
      return false;
    }
    out = sample_;
    return true;
  }
  void publish(PilotSample sample) {
    sample.sequence = ++sequence_;
    sample_ = sample;
    has_ = true;
  }
  void clear() { has_ = false; }

 private:
  PilotSample sample_{};
  std::uint32_t sequence_{0};
  bool has_{false};
};

template <typename Record>
class MemoryTelemetry {
 public:
  bool publish(const Record& r) {
    last_ = r;
    ++records_;
    return true;
  }
  bool log(LogLevel /*level*/, const char* /*text*/) {
    ++lines_;
    return true;
  }
  [[nodiscard]] const Record& last() const { return last_; }
  [[nodiscard]] std::uint64_t records() const { return records_; }

 private:
  Record last_{};
  std::uint64_t records_{0};
  std::uint64_t lines_{0};
};

// A complete board of memory parts.
template <typename Record>
struct MemoryBoard {
  ManualClock clock;
  MemoryStateInput state;
  MemoryEsc esc;
  MemoryArming arming;
  MemoryTelemetry<Record> telemetry;
  MemoryPilotInput pilot;  // read only when LoopConfig::pilot.enabled
  void service(std::uint64_t /*now_us*/) {}
};

}  // namespace windhover::hal::memory

namespace windhover::hal::memory {

// A CAN port backed by two fixed queues: what the code under test sends, and what it will receive.
template <std::size_t kCapacity = 4096>
class MemoryCanPort {
 public:
  bool send(const CanFrame& frame) {
    if (sent_count_ == kCapacity) {
      ++counters_.tx_dropped;
      return false;
    }
    sent_[sent_count_++] = frame;
    ++counters_.tx_ok;
    return true;
  }
  bool receive(CanFrame& frame) {
    if (rx_head_ == rx_count_) {
      return false;
    }
    frame = rx_[rx_head_++];
    ++counters_.rx_ok;
    return true;
  }
  [[nodiscard]] CanErrorCounters error_counters() const { return counters_; }

  // Test side.
  bool inject(const CanFrame& frame) {
    if (rx_count_ == kCapacity) {
      return false;
    }
    rx_[rx_count_++] = frame;
    return true;
  }
  [[nodiscard]] std::size_t sent_count() const { return sent_count_; }
  [[nodiscard]] const CanFrame& sent(std::size_t i) const { return sent_[i]; }
  void clear_sent() { sent_count_ = 0; }
  void clear_received() { rx_head_ = rx_count_ = 0; }

 private:
  std::array<CanFrame, kCapacity> sent_{};
  std::size_t sent_count_{0};
  std::array<CanFrame, kCapacity> rx_{};
  std::size_t rx_head_{0};
  std::size_t rx_count_{0};
  CanErrorCounters counters_{};
};

}  // namespace windhover::hal::memory
