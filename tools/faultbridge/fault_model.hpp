// The fault model of windhover-faultbridge: what happens to each CAN frame on its way from one
// interface to the other. Pure logic (no sockets, no clock), so that tests drive it with frames and
// times (tests/faults/fault_model_test.cpp) and the program only adds the I/O.
//
// For every frame of a direction the faults apply to (--dir) that the selector matches (data type
// ids, source node, time window), the model draws eight uniform numbers from that direction's own
// seeded generator, always eight and always in the same order, so that the same seed and the same
// frame sequence give the same faults whatever the outcome of each draw. In that order:
//   loss       the frame is dropped with probability `loss`
//   burst      a burst starts with probability `burst_start`: this frame and the next
//              burst_length - 1 matching ones are dropped. Bursts neither overlap nor touch: the
//              frame after a burst never starts one, so no burst rule drops more than
//              burst_length in a row (--loss still may)
//   duplicate  the frame goes out twice, back to back
//   reorder    the frame is held back and sent after the next frame of its direction (or after
//              kMaxHoldUs if none comes)
//   corrupt    the frame is altered, one of `corrupt_kinds` chosen by the next draw:
//                payload   one bit flipped in a data byte before the tail byte (a multi-frame
//                          transfer then fails its transfer CRC; a single-frame one has no CRC,
//                          docs/dronecan.md, and arrives wrong: classic CAN's own CRC is not modelled)
//                toggle    the tail byte's toggle bit flipped
//                truncate  1..dlc-1 data bytes cut from the end, the tail byte kept last
//                tid       the tail byte's transfer id changed
//   (the seventh picks the payload bit or the cut length, the eighth the jitter)
// With per_transfer, loss and bursts are decided at a transfer's first frame and apply to every
// frame of that transfer (all or none of it arrives), counting transfers instead of frames.
// A matched frame leaves at arrival + delay + jitter * u, any other frame at once, but never
// before the frame forwarded before it: delay and jitter never reorder frames by themselves (a CAN
// link is first in, first out), so an unmatched frame behind a delayed one waits for it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hal/can_frame.hpp"

namespace windhover::tools::faultbridge {

enum class Direction : std::uint8_t { kAToB = 0, kBToA = 1 };

enum class CorruptKind : std::uint8_t { kPayload = 0, kToggle = 1, kTruncate = 2, kTransferId = 3 };
inline constexpr std::array<const char*, 4> kCorruptKindNames{"payload", "toggle", "truncate", "tid"};

struct FaultSpec {
  double loss{0.0};         // probability, 0..1
  double burst_start{0.0};  // probability that a burst starts, 0..1
  std::uint32_t burst_length{0};
  double duplicate{0.0};
  double reorder{0.0};
  double corrupt{0.0};
  std::vector<CorruptKind> corrupt_kinds{CorruptKind::kPayload, CorruptKind::kToggle, CorruptKind::kTruncate,
                                         CorruptKind::kTransferId};
  std::uint64_t delay_us{0};
  std::uint64_t jitter_us{0};
  bool per_transfer{false};
};

struct Selector {
  bool a_to_b{true};
  bool b_to_a{true};
  std::vector<std::uint16_t> data_type_ids;  // empty: every frame
  int source_node_id{-1};                    // -1: any
  std::uint64_t start_us{0};                 // the window, in microseconds since the bridge started
  std::uint64_t end_us{UINT64_MAX};
};

struct DirectionCounters {
  std::uint64_t received{0};
  std::uint64_t matched{0};  // received frames the faults applied to
  std::uint64_t forwarded{0};
  std::uint64_t lost{0};
  std::uint64_t lost_in_bursts{0};
  std::uint64_t bursts{0};
  std::uint64_t transfers_lost{0};  // per_transfer: transfers dropped whole
  std::uint64_t duplicated{0};
  std::uint64_t reordered{0};
  std::array<std::uint64_t, 4> corrupted{};  // by CorruptKind
};

struct Scheduled {
  hal::CanFrame frame;
  std::uint64_t release_us{0};
};

// DroneCAN data type id of an extended identifier (messages: 16 bits, services: 8 bits;
// anonymous messages: the 2 bits they carry).
[[nodiscard]] std::uint16_t data_type_id_of(std::uint32_t can_id);
[[nodiscard]] std::uint8_t source_node_of(std::uint32_t can_id);

class FaultModel {
 public:
  static constexpr std::uint64_t kMaxHoldUs = 20'000;  // a reordered frame waits at most this long

  FaultModel(const FaultSpec& spec, const Selector& selector, std::uint64_t seed);

  // A frame that arrived from `from` at `t_us` (since the bridge started): appends what to send
  // to the other side, with release times, to `out`.
  void on_frame(Direction from, const hal::CanFrame& frame, std::uint64_t t_us, std::vector<Scheduled>& out);
  // Time passes: a frame held for reordering too long is released.
  void on_time(Direction from, std::uint64_t t_us, std::vector<Scheduled>& out);
  // The bridge stops: whatever is held goes out now.
  void flush(Direction from, std::uint64_t t_us, std::vector<Scheduled>& out);

  [[nodiscard]] const DirectionCounters& counters(Direction d) const { return state_[index(d)].counters; }
  [[nodiscard]] const FaultSpec& spec() const { return spec_; }
  [[nodiscard]] const Selector& selector() const { return selector_; }

  // One line per fault applied ("t_us dir kind id#data"), when enabled (--events).
  void record_events(bool on) { record_events_ = on; }
  [[nodiscard]] std::vector<std::string> take_events();

 private:
  struct State {
    std::mt19937_64 rng;
    std::uint32_t burst_left{0};
    bool after_burst{false};
    std::optional<Scheduled> held;
    std::uint64_t held_since_us{0};
    std::uint64_t last_release_us{0};
    std::map<std::uint32_t, bool> transfer_dropped;  // per_transfer: decision of the transfer in progress per id
    DirectionCounters counters;
  };
  static constexpr std::size_t index(Direction d) { return static_cast<std::size_t>(d); }
  [[nodiscard]] bool matches(Direction from, const hal::CanFrame& frame, std::uint64_t t_us) const;
  void emit(State& s, const hal::CanFrame& frame, std::uint64_t release_us, std::vector<Scheduled>& out);
  void event(std::uint64_t t_us, Direction d, const char* what, const hal::CanFrame& frame);
  static double uniform(std::mt19937_64& rng);

  FaultSpec spec_;
  Selector selector_;
  std::array<State, 2> state_;
  bool record_events_{false};
  std::vector<std::string> events_;
};

}  // namespace windhover::tools::faultbridge
