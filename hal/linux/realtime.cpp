#include "hal/linux/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace windhover::hal::posix {

RealtimeResult enter_realtime(int fifo_priority) {
  RealtimeResult r;
  sched_param param{};
  param.sched_priority = fifo_priority;
  std::string refused;
  if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    r.fifo = true;
  } else {
    refused += std::string("SCHED_FIFO refused (") + std::strerror(errno) + ")";
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
  } else {
    refused += std::string(refused.empty() ? "" : ", ") + "mlockall refused (" + std::strerror(errno) + ")";
  }
  if (refused.empty()) {
    r.message = "real-time: SCHED_FIFO priority " + std::to_string(fifo_priority) + ", memory locked";
  } else {
    r.message = "real-time: " + refused +
                "; running with the normal scheduler. To allow it run as root, or grant the binary "
                "CAP_SYS_NICE and CAP_IPC_LOCK (sudo setcap cap_sys_nice,cap_ipc_lock+ep <binary>), or raise "
                "rtprio and memlock in /etc/security/limits.conf";
  }
  return r;
}

}  // namespace windhover::hal::posix
