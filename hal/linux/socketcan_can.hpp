// Linux SocketCAN driver: a raw CAN socket (PF_CAN, SOCK_RAW, CAN_RAW) bound to one interface
// (vcan0, can0, ...), moving classic CAN 2.0B frames with 29-bit identifiers.
//
// Non-blocking throughout: send() never waits (a full send buffer or device queue counts the
// frame as "would block" and drops it), receive() returns false when nothing is queued, and
// wait_readable() is the one call that sleeps (poll on fd(), e.g. for a lockstep loop).
// Nothing allocates after open() and nothing throws; failures are counted in counters().
//
// Frames that are not what the flight code speaks (standard 11-bit identifiers, remote
// requests, bad lengths, and CAN FD frames unless SocketCanOptions::can_fd) are counted as
// malformed and dropped by receive(). With can_fd (CAN_RAW_FD_FRAMES, struct canfd_frame) the
// socket sends FD frames (CanFrame::fd) and receives both kinds: a classic frame on the bus still
// arrives as one (docs/canfd.md). open() then refuses an interface whose MTU is not CANFD_MTU
// (72): `sudo ip link set vcan0 mtu 72` makes a vcan FD-capable.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hal/can_frame.hpp"

namespace windhover::hal::posix {

/// Outcome of SocketCan::open().
enum class CanOpenStatus : std::uint8_t {
  kOk,
  kInvalidInterfaceName,  ///< null, empty or longer than 15 characters
  kNoKernelCanSupport,    ///< the kernel has no CAN sockets (socket(): EAFNOSUPPORT, ...)
  kNoSuchInterface,       ///< no interface of that name (SIOCGIFINDEX: ENODEV)
  kNotCanInterface,       ///< the interface exists but is not a CAN device (e.g. eth0)
  kInterfaceDown,         ///< the CAN interface exists but is not up
  kPermissionDenied,      ///< EPERM / EACCES from the kernel or a security policy
  kAlreadyOpen,           ///< open() on a SocketCan that is open; close() it first
  kNotFdCapable,          ///< SocketCanOptions::can_fd on an interface whose MTU is not 72
  kSystemError,           ///< any other failure; see CanOpenResult::error_number
};

/// The step of open() that failed, for messages.
enum class CanOpenStep : std::uint8_t {
  kNone,
  kSocket,          ///< socket(PF_CAN, SOCK_RAW, CAN_RAW)
  kInterfaceIndex,  ///< ioctl(SIOCGIFINDEX)
  kInterfaceType,   ///< ioctl(SIOCGIFHWADDR)
  kInterfaceFlags,  ///< ioctl(SIOCGIFFLAGS)
  kInterfaceMtu,    ///< ioctl(SIOCGIFMTU), for SocketCanOptions::can_fd
  kSocketOption,    ///< setsockopt()
  kBind,            ///< bind()
};

struct CanOpenResult {
  CanOpenStatus status{CanOpenStatus::kOk};
  CanOpenStep step{CanOpenStep::kNone};
  int error_number{0};  ///< errno of the failed call; 0 when the failure is not an errno

  [[nodiscard]] bool ok() const { return status == CanOpenStatus::kOk; }
};

/// Maps the errno of a failed step of open() to a status (the part of open() that has no I/O).
[[nodiscard]] CanOpenStatus classify_open_error(CanOpenStep step, int error_number);

/// Short name of a status, e.g. "interface does not exist".
[[nodiscard]] const char* to_string(CanOpenStatus status);

/// Name of a step, e.g. "socket(PF_CAN, SOCK_RAW, CAN_RAW)".
[[nodiscard]] const char* to_string(CanOpenStep step);

/// A message for people: what went wrong on `iface` and the commands that fix it, e.g.
///   cannot open CAN interface vcan0: interface does not exist (ioctl(SIOCGIFINDEX): No such
///   device). Create it: sudo modprobe vcan && sudo ip link add dev vcan0 type vcan && ...
/// Allocates; meant for the error path of start-up, not for the control loop.
[[nodiscard]] std::string describe(const CanOpenResult& result, std::string_view iface);

/// Turns kernel receive stamps (CLOCK_REALTIME: all that SO_TIMESTAMPNS gives) into
/// CLOCK_MONOTONIC by adding the offset between the two clocks. The offset is measured when the
/// first stamps come and again once kRefreshNs of monotonic time has passed (SocketCan checks
/// that once per batch of frames read, due()), so most frames cost no clock read (in user-mode Linux a clock read is a
/// system call of tens of microseconds). A step of the wall clock can show in the timestamps for at most kRefreshNs;
/// NTP slewing (at most 500 ppm) moves them by at most 50 us.
class StampToMonotonic {
 public:
  static constexpr std::int64_t kRefreshNs = 100'000'000;

  /// True when the offset must be measured before converting `stamp_ns`.
  [[nodiscard]] bool stale(std::int64_t stamp_ns) const;
  /// True when the last measurement is more than kRefreshNs of monotonic time old.
  [[nodiscard]] bool due(std::int64_t monotonic_now_ns) const;
  /// Records the offset from both clocks, read back to back.
  void measure(std::int64_t realtime_ns, std::int64_t monotonic_ns);
  /// Reads the clocks (monotonic, wall, monotonic; best of three) and measure()s.
  void measure_now();
  /// `stamp_ns` (CLOCK_REALTIME) in microseconds of CLOCK_MONOTONIC, 0 if before its epoch.
  [[nodiscard]] std::uint64_t to_monotonic_us(std::int64_t stamp_ns) const;

 private:
  bool measured_{false};
  std::int64_t measured_at_ns_{0};         // CLOCK_REALTIME of the last measurement
  std::int64_t offset_ns_{0};              // CLOCK_MONOTONIC - CLOCK_REALTIME
  std::int64_t measured_monotonic_ns_{0};  // CLOCK_MONOTONIC of the last measurement
};

struct SocketCanOptions {
  bool receive_own_frames{false};    ///< CAN_RAW_RECV_OWN_MSGS: see this socket's own frames
  bool loopback{true};               ///< CAN_RAW_LOOPBACK: other sockets on this host see ours
  bool receive_error_frames{false};  ///< CAN_RAW_ERR_FILTER = all: count bus error frames
  bool kernel_timestamps{true};      ///< SO_TIMESTAMPNS; else CLOCK_MONOTONIC when read
  int send_buffer_bytes{0};          ///< SO_SNDBUF, 0 = kernel default
  int receive_buffer_bytes{0};       ///< SO_RCVBUF, 0 = kernel default
  bool can_fd{false};                ///< CAN_RAW_FD_FRAMES: send and receive CAN FD frames (MTU 72)
};

struct SocketCanCounters {
  std::uint64_t tx_ok{0};
  std::uint64_t tx_would_block{0};  ///< send buffer or device queue full (EAGAIN, ENOBUFS): dropped
  std::uint64_t tx_errors{0};       ///< other send failures (interface down, closed, ...): dropped
  std::uint64_t tx_invalid{0};  ///< refused unsent: standard id, id above 29 bits, bad length, FD when not open for FD
  std::uint64_t rx_ok{0};
  /// Frames the kernel dropped because this socket's receive queue was full, since open()
  /// (SO_RXQ_OVFL; updated with each frame read, so drops show with the next frame).
  std::uint64_t rx_kernel_dropped{0};
  std::uint64_t rx_malformed{0};   ///< read and dropped: standard id, RTR, CAN FD, bad length
  std::uint64_t rx_bus_errors{0};  ///< error frames (with SocketCanOptions::receive_error_frames)
  std::uint64_t rx_errors{0};      ///< failed reads other than "queue empty" (e.g. ENETDOWN)
};

class SocketCan {
 public:
  /// At most this many malformed or error frames are dropped by one receive() call before it
  /// returns false, so that a flood of junk cannot hold the caller.
  static constexpr int kMaxDiscardsPerReceive = 64;

  SocketCan() = default;
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;
  SocketCan(SocketCan&& other) noexcept;
  SocketCan& operator=(SocketCan&& other) noexcept;

  /// Opens a raw CAN socket on `iface` and resets the counters. On failure nothing stays open;
  /// describe(result, iface) says why and how to fix it.
  [[nodiscard]] CanOpenResult open(const char* iface, const SocketCanOptions& options = {});
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  /// Queues one extended-id frame; never blocks. False when refused or dropped (see counters).
  bool send(const CanFrame& frame);

  /// Takes the next valid frame off the queue; never blocks. False when none is queued (or
  /// only junk, or the read failed). frame.timestamp_us is the kernel's receive time when
  /// available (see StampToMonotonic), else the time of the read, in microseconds of
  /// CLOCK_MONOTONIC. One system call per frame (recvmsg) when stamped.
  bool receive(CanFrame& frame);

  /// Sends frames[0..n) with as few system calls as the kernel allows (sendmmsg); returns how
  /// many were queued. The ones after the first refused are counted like send() counts them.
  std::size_t send_batch(std::span<const CanFrame> frames);

  /// Sleeps until receive() has something to report (a frame or an error) or `timeout_us`
  /// passes; a negative timeout waits forever, 0 only polls. True when readable; false on
  /// timeout and, as with poll(), when a signal handler ran (so the caller can react to it).
  /// One system call (ppoll, for microsecond timeouts), no clock read.
  [[nodiscard]] bool wait_readable(std::int64_t timeout_us) const;

  /// The socket, for poll()/epoll; -1 when closed.
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] const SocketCanCounters& counters() const { return counters_; }
  /// Whether the socket was opened for CAN FD (SocketCanOptions::can_fd).
  [[nodiscard]] bool can_fd() const { return can_fd_; }
  /// Whether receive timestamps come from the kernel (SO_TIMESTAMPNS accepted).
  [[nodiscard]] bool kernel_timestamps() const { return kernel_timestamps_; }
  /// errno of the last failed send or read, 0 if none since open().
  [[nodiscard]] int last_error() const { return last_error_; }

 private:
  [[nodiscard]] bool sendable(const CanFrame& frame) const;

  int fd_{-1};
  bool can_fd_{false};
  bool kernel_timestamps_{false};
  StampToMonotonic stamp_clock_{};
  int last_error_{0};
  SocketCanCounters counters_{};
  // receive() reads up to kReceiveBatch frames per system call (recvmmsg) and hands them out one
  // by one: inside user-mode Linux every system call costs tens of microseconds.
  static constexpr std::size_t kReceiveBatch = 32;
  bool refill();
  std::array<CanFrame, kReceiveBatch> rx_batch_{};
  std::size_t rx_next_{0};
  std::size_t rx_count_{0};
};

}  // namespace windhover::hal::posix
