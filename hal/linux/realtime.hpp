// Real-time set-up of a Linux flight process: SCHED_FIFO at a given priority and mlockall, when
// the process is allowed to (root or CAP_SYS_NICE / CAP_IPC_LOCK, or rtprio/memlock limits). When
// it is not, the loop still runs with the normal scheduler; the result says why, once.
#pragma once

#include <string>

namespace windhover::hal::posix {

struct RealtimeResult {
  bool fifo{false};     // SCHED_FIFO in effect
  bool locked{false};   // all memory locked (mlockall MCL_CURRENT | MCL_FUTURE)
  std::string message;  // one line for the log: what was set, or what was refused and how to allow it
};

// Call once at start-up, before the loop, from the thread that runs it.
[[nodiscard]] RealtimeResult enter_realtime(int fifo_priority);

}  // namespace windhover::hal::posix
