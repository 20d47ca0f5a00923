#include "hal/linux/socketcan_can.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <limits>
#include <system_error>
#include <utility>

namespace windhover::hal::posix {
namespace {

constexpr std::int64_t kNsPerUs = 1000;
constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t to_ns(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + static_cast<std::int64_t>(t.tv_nsec);
}

timespec now(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return t;
}

std::uint64_t monotonic_now_us() { return static_cast<std::uint64_t>(to_ns(now(CLOCK_MONOTONIC)) / kNsPerUs); }

bool set_option(int fd, int level, int name, int value) {
  return setsockopt(fd, level, name, &value, sizeof value) == 0;
}

bool is_would_block(int error_number) {
  // ENOBUFS is how SocketCAN reports a full device queue (qdisc); EAGAIN a full send buffer.
  return error_number == EAGAIN || error_number == EWOULDBLOCK || error_number == ENOBUFS;
}

bool looks_virtual(std::string_view iface) { return iface.starts_with("vcan"); }

}  // namespace

CanOpenStatus classify_open_error(CanOpenStep step, int error_number) {
  if (error_number == EPERM || error_number == EACCES) return CanOpenStatus::kPermissionDenied;
  switch (step) {
    case CanOpenStep::kSocket:
      // EAFNOSUPPORT: no PF_CAN (can.ko); EPROTONOSUPPORT: PF_CAN without CAN_RAW (can-raw.ko).
      if (error_number == EAFNOSUPPORT || error_number == EPROTONOSUPPORT || error_number == ESOCKTNOSUPPORT) {
        return CanOpenStatus::kNoKernelCanSupport;
      }
      break;
    case CanOpenStep::kInterfaceIndex:
    case CanOpenStep::kInterfaceType:
    case CanOpenStep::kInterfaceFlags:
    case CanOpenStep::kInterfaceMtu:
      if (error_number == ENODEV || error_number == ENXIO) return CanOpenStatus::kNoSuchInterface;
      break;
    case CanOpenStep::kBind:
      // The index was found just before, so ENODEV here means the interface went away.
      if (error_number == ENODEV || error_number == ENXIO) return CanOpenStatus::kNoSuchInterface;
      if (error_number == ENETDOWN) return CanOpenStatus::kInterfaceDown;
      break;
    case CanOpenStep::kSocketOption:
    case CanOpenStep::kNone:
      break;
  }
  return CanOpenStatus::kSystemError;
}

const char* to_string(CanOpenStatus status) {
  switch (status) {
    case CanOpenStatus::kOk:
      return "ok";
    case CanOpenStatus::kInvalidInterfaceName:
      return "invalid interface name";
    case CanOpenStatus::kNoKernelCanSupport:
      return "this kernel has no CAN support";
    case CanOpenStatus::kNoSuchInterface:
      return "interface does not exist";
    case CanOpenStatus::kNotCanInterface:
      return "not a CAN interface";
    case CanOpenStatus::kInterfaceDown:
      return "interface is down";
    case CanOpenStatus::kPermissionDenied:
      return "permission denied";
    case CanOpenStatus::kAlreadyOpen:
      return "already open";
    case CanOpenStatus::kNotFdCapable:
      return "interface is not CAN FD capable (its MTU is not 72)";
    case CanOpenStatus::kSystemError:
      return "system error";
  }
  return "unknown status";
}

const char* to_string(CanOpenStep step) {
  switch (step) {
    case CanOpenStep::kNone:
      return "open";
    case CanOpenStep::kSocket:
      return "socket(PF_CAN, SOCK_RAW, CAN_RAW)";
    case CanOpenStep::kInterfaceIndex:
      return "ioctl(SIOCGIFINDEX)";
    case CanOpenStep::kInterfaceType:
      return "ioctl(SIOCGIFHWADDR)";
    case CanOpenStep::kInterfaceFlags:
      return "ioctl(SIOCGIFFLAGS)";
    case CanOpenStep::kInterfaceMtu:
      return "ioctl(SIOCGIFMTU)";
    case CanOpenStep::kSocketOption:
      return "setsockopt";
    case CanOpenStep::kBind:
      return "bind";
  }
  return "unknown step";
}

std::string describe(const CanOpenResult& result, std::string_view iface) {
  const std::string name = iface.empty() ? std::string("(none)") : std::string(iface);
  const std::string create =
      "sudo modprobe vcan && sudo ip link add dev " + name + " type vcan && sudo ip link set up " + name;
  const std::string uml =
      "run the program inside an emulated kernel that has CAN: tools/vcan-run -- PROGRAM [ARGS] "
      "(user-mode Linux, or a qemu guest where it does not boot; install them with: sudo apt-get "
      "install -y user-mode-linux qemu-system-x86 busybox-static cpio kmod can-utils iproute2)";

  std::string text = "cannot open CAN interface " + name + ": " + to_string(result.status);
  if (result.error_number != 0) {
    text += " (";
    text += to_string(result.step);
    text += ": " + std::generic_category().message(result.error_number) + ")";
  }
  text += ". ";
  switch (result.status) {
    case CanOpenStatus::kOk:
      return "CAN interface " + name + " is open";
    case CanOpenStatus::kInvalidInterfaceName:
      text +=
          "Pass the name of a CAN interface as 'ip link' lists it (1 to 15 characters), "
          "e.g. vcan0 or can0.";
      break;
    case CanOpenStatus::kNoKernelCanSupport:
      text += "Load the kernel's CAN modules and create a virtual bus: sudo modprobe can-raw && " + create +
              ". If this kernel has no CAN modules (common in containers and cloud "
              "VMs), " +
              uml + ".";
      break;
    case CanOpenStatus::kNoSuchInterface:
      if (!looks_virtual(name)) {
        text +=
            "'ip link' lists the interfaces; for a CAN adapter check that it is plugged in "
            "and its driver is loaded. For a virtual bus instead: ";
      } else {
        text += "Create it: ";
      }
      text += create + ". If this kernel has no vcan, " + uml + ".";
      break;
    case CanOpenStatus::kNotCanInterface:
      text += "'ip -details link show " + name + "' shows its type; pass a CAN interface instead, e.g. vcan0 (" +
              create + ").";
      break;
    case CanOpenStatus::kInterfaceDown:
      if (looks_virtual(name)) {
        text += "Bring it up: sudo ip link set up " + name + ".";
      } else {
        text += "Bring it up with its bit rate, e.g.: sudo ip link set " + name + " up type can bitrate 1000000.";
      }
      break;
    case CanOpenStatus::kPermissionDenied:
      text +=
          "Raw CAN sockets need no privilege, so a security policy is in the way (seccomp, "
          "AppArmor/SELinux, or a container without network rights): run the program "
          "outside it or as root, or " +
          uml + ".";
      break;
    case CanOpenStatus::kAlreadyOpen:
      text += "close() this SocketCan before opening it again.";
      break;
    case CanOpenStatus::kNotFdCapable:
      if (looks_virtual(name)) {
        text += "Make it CAN FD capable (a vcan takes a new MTU only while down): sudo ip link set down " + name +
                " && sudo ip link set " + name + " mtu 72 && sudo ip link set up " + name + ".";
      } else {
        text += "Bring it up with a data bit rate and fd on, e.g.: sudo ip link set " + name +
                " up type can bitrate 1000000 dbitrate 5000000 fd on.";
      }
      text += " Or run without --can-fd: every node on the bus must use the same frame format.";
      break;
    case CanOpenStatus::kSystemError:
      text += "Check the interface with 'ip -details -statistics link show " + name +
              "' and the kernel log with 'sudo dmesg | tail'.";
      break;
  }
  return text;
}

bool StampToMonotonic::stale(std::int64_t stamp_ns) const {
  const std::int64_t distance = stamp_ns - measured_at_ns_;
  return !measured_ || distance > kRefreshNs || distance < -kRefreshNs;
}

bool StampToMonotonic::due(std::int64_t monotonic_now_ns) const {
  return !measured_ || monotonic_now_ns - measured_monotonic_ns_ > kRefreshNs;
}

void StampToMonotonic::measure(std::int64_t realtime_ns, std::int64_t monotonic_ns) {
  measured_ = true;
  measured_at_ns_ = realtime_ns;
  measured_monotonic_ns_ = monotonic_ns;
  offset_ns_ = monotonic_ns - realtime_ns;
}

void StampToMonotonic::measure_now() {
  // The wall clock read between two monotonic reads, whose midpoint is taken as the time of the
  // wall clock read; of three tries the one with the shortest window wins (a preemption between
  // the reads would make the midpoint wrong by up to half the window).
  std::int64_t best_window = std::numeric_limits<std::int64_t>::max();
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::int64_t mono_before = to_ns(now(CLOCK_MONOTONIC));
    const std::int64_t real = to_ns(now(CLOCK_REALTIME));
    const std::int64_t mono_after = to_ns(now(CLOCK_MONOTONIC));
    if (mono_after - mono_before < best_window) {
      best_window = mono_after - mono_before;
      measure(real, mono_before + best_window / 2);
    }
  }
}

std::uint64_t StampToMonotonic::to_monotonic_us(std::int64_t stamp_ns) const {
  const std::int64_t mono_ns = stamp_ns + offset_ns_;
  return mono_ns <= 0 ? 0U : static_cast<std::uint64_t>(mono_ns / kNsPerUs);
}

SocketCan::~SocketCan() { close(); }

SocketCan::SocketCan(SocketCan&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      can_fd_(other.can_fd_),
      kernel_timestamps_(other.kernel_timestamps_),
      stamp_clock_(other.stamp_clock_),
      last_error_(other.last_error_),
      counters_(other.counters_),
      rx_batch_(other.rx_batch_),
      rx_next_(std::exchange(other.rx_next_, 0)),
      rx_count_(std::exchange(other.rx_count_, 0)) {}

SocketCan& SocketCan::operator=(SocketCan&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    can_fd_ = other.can_fd_;
    kernel_timestamps_ = other.kernel_timestamps_;
    stamp_clock_ = other.stamp_clock_;
    last_error_ = other.last_error_;
    counters_ = other.counters_;
    rx_batch_ = other.rx_batch_;
    rx_next_ = std::exchange(other.rx_next_, 0);
    rx_count_ = std::exchange(other.rx_count_, 0);
  }
  return *this;
}

void SocketCan::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

CanOpenResult SocketCan::open(const char* iface, const SocketCanOptions& options) {
  if (is_open()) return {CanOpenStatus::kAlreadyOpen, CanOpenStep::kNone, 0};
  if (iface == nullptr || iface[0] == '\0' || std::strlen(iface) >= IFNAMSIZ) {
    return {CanOpenStatus::kInvalidInterfaceName, CanOpenStep::kNone, 0};
  }

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    return {classify_open_error(CanOpenStep::kSocket, e), CanOpenStep::kSocket, e};
  }
  // Every failure below closes the socket.
  const auto fail = [fd](CanOpenStep step, int e) {
    ::close(fd);
    return CanOpenResult{classify_open_error(step, e), step, e};
  };

  ifreq request{};
  std::strncpy(request.ifr_name, iface, IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &request) != 0) return fail(CanOpenStep::kInterfaceIndex, errno);
  const int index = request.ifr_ifindex;
  if (ioctl(fd, SIOCGIFHWADDR, &request) != 0) return fail(CanOpenStep::kInterfaceType, errno);
  if (request.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    ::close(fd);
    return {CanOpenStatus::kNotCanInterface, CanOpenStep::kInterfaceType, 0};
  }
  if (ioctl(fd, SIOCGIFFLAGS, &request) != 0) return fail(CanOpenStep::kInterfaceFlags, errno);
  if ((request.ifr_flags & IFF_UP) == 0) {
    ::close(fd);
    return {CanOpenStatus::kInterfaceDown, CanOpenStep::kInterfaceFlags, 0};
  }
  if (options.can_fd) {
    // An interface with the classic MTU (16) would refuse every FD frame at send time; say so now.
    if (ioctl(fd, SIOCGIFMTU, &request) != 0) return fail(CanOpenStep::kInterfaceMtu, errno);
    if (request.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      ::close(fd);
      return {CanOpenStatus::kNotFdCapable, CanOpenStep::kInterfaceMtu, 0};
    }
  }

  if (!set_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, options.loopback ? 1 : 0) ||
      !set_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own_frames ? 1 : 0) ||
      !set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, 1)) {
    return fail(CanOpenStep::kSocketOption, errno);
  }
  // Let CAN FD frames in: with options.can_fd they are delivered, else counted as malformed
  // instead of vanishing unseen. Kernels without CAN FD simply never deliver any; an FD socket
  // needs the option, so there its failure is an error.
  if (!set_option(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1) && options.can_fd) {
    return fail(CanOpenStep::kSocketOption, errno);
  }
  if (options.receive_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) {
      return fail(CanOpenStep::kSocketOption, errno);
    }
  }
  if ((options.send_buffer_bytes > 0 && !set_option(fd, SOL_SOCKET, SO_SNDBUF, options.send_buffer_bytes)) ||
      (options.receive_buffer_bytes > 0 && !set_option(fd, SOL_SOCKET, SO_RCVBUF, options.receive_buffer_bytes))) {
    return fail(CanOpenStep::kSocketOption, errno);
  }
  const bool stamps = options.kernel_timestamps && set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1);

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = index;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    return fail(CanOpenStep::kBind, errno);
  }

  fd_ = fd;
  can_fd_ = options.can_fd;
  kernel_timestamps_ = stamps;
  stamp_clock_ = {};
  last_error_ = 0;
  counters_ = {};
  return {};
}

bool SocketCan::sendable(const CanFrame& frame) const {
  if (!frame.extended || frame.id > CanFrame::kExtendedIdMask) {
    return false;
  }
  if (!frame.fd) {
    return frame.dlc <= kClassicMaxDataBytes;
  }
  return can_fd_ && frame.dlc <= kFdMaxDataBytes && is_valid_fd_length(frame.dlc);
}

namespace {

// The frame as the kernel takes it: a canfd_frame, of which a classic frame uses the first
// CAN_MTU bytes (struct can_frame has the same layout there). Returns the bytes to write.
std::size_t to_raw(const CanFrame& frame, canfd_frame& raw) {
  raw = canfd_frame{};
  raw.can_id = frame.id | CAN_EFF_FLAG;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  return frame.fd ? CANFD_MTU : CAN_MTU;
}

}  // namespace

bool SocketCan::send(const CanFrame& frame) {
  if (!sendable(frame)) {
    ++counters_.tx_invalid;
    return false;
  }
  if (fd_ < 0) {
    ++counters_.tx_errors;
    last_error_ = EBADF;
    return false;
  }
  canfd_frame raw{};
  const std::size_t size = to_raw(frame, raw);
  const ssize_t written = ::send(fd_, &raw, size, MSG_DONTWAIT);
  if (written == static_cast<ssize_t>(size)) {
    ++counters_.tx_ok;
    return true;
  }
  const int e = written < 0 ? errno : EIO;  // a short write of a CAN frame should not happen
  last_error_ = e;
  if (is_would_block(e)) {
    ++counters_.tx_would_block;
  } else {
    ++counters_.tx_errors;
  }
  return false;
}

std::size_t SocketCan::send_batch(std::span<const CanFrame> frames) {
  constexpr std::size_t kBatch = 64;
  std::size_t queued = 0;
  while (queued < frames.size()) {
    std::array<canfd_frame, kBatch> raw{};
    std::array<iovec, kBatch> vectors{};
    std::array<mmsghdr, kBatch> messages{};
    std::size_t n = 0;
    for (; n < kBatch && queued + n < frames.size(); ++n) {
      const CanFrame& f = frames[queued + n];
      if (!sendable(f)) {
        break;  // refused below, one by one, with its counter
      }
      vectors[n] = iovec{&raw[n], to_raw(f, raw[n])};
      messages[n].msg_hdr.msg_iov = &vectors[n];
      messages[n].msg_hdr.msg_iovlen = 1;
    }
    if (n == 0) {
      if (!send(frames[queued])) {
        return queued;
      }
      ++queued;
      continue;
    }
    if (fd_ < 0) {
      counters_.tx_errors += frames.size() - queued;
      last_error_ = EBADF;
      return queued;
    }
    const int sent = sendmmsg(fd_, messages.data(), static_cast<unsigned>(n), MSG_DONTWAIT);
    if (sent < 0) {
      const int e = errno;
      last_error_ = e;
      if (is_would_block(e)) {
        counters_.tx_would_block += frames.size() - queued;
      } else {
        counters_.tx_errors += frames.size() - queued;
      }
      return queued;
    }
    counters_.tx_ok += static_cast<std::uint64_t>(sent);
    queued += static_cast<std::size_t>(sent);
    if (static_cast<std::size_t>(sent) < n) {
      counters_.tx_would_block += frames.size() - queued;  // the queue filled up mid-batch
      return queued;
    }
  }
  return queued;
}

bool SocketCan::receive(CanFrame& frame) {
  if (rx_next_ == rx_count_ && !refill()) {
    return false;
  }
  frame = rx_batch_[rx_next_++];
  return true;
}

// One recvmmsg; keeps the good frames, counts and drops the rest. False when nothing good came
// (after at most a few reads, so that a flood of junk cannot hold the caller).
bool SocketCan::refill() {
  rx_next_ = 0;
  rx_count_ = 0;
  if (fd_ < 0) return false;
  constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));
  for (int attempt = 0; attempt * static_cast<int>(kReceiveBatch) <= kMaxDiscardsPerReceive; ++attempt) {
    std::array<canfd_frame, kReceiveBatch> raw{};  // CAN FD sized: such a frame is read whole and recognised
    std::array<iovec, kReceiveBatch> vectors{};
    std::array<mmsghdr, kReceiveBatch> messages{};
    alignas(cmsghdr) std::array<std::array<unsigned char, kControlBytes>, kReceiveBatch> control{};
    for (std::size_t i = 0; i < kReceiveBatch; ++i) {
      vectors[i] = iovec{&raw[i], sizeof(canfd_frame)};
      messages[i].msg_hdr.msg_iov = &vectors[i];
      messages[i].msg_hdr.msg_iovlen = 1;
      messages[i].msg_hdr.msg_control = control[i].data();
      messages[i].msg_hdr.msg_controllen = kControlBytes;
    }
    const int got = recvmmsg(fd_, messages.data(), kReceiveBatch, MSG_DONTWAIT, nullptr);
    if (got < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      if (e != EAGAIN && e != EWOULDBLOCK) {
        ++counters_.rx_errors;
        last_error_ = e;
      }
      return false;
    }
    // The offset between the clocks is refreshed every kRefreshNs of monotonic time, checked once
    // per batch: per frame would cost clock reads for every frame of a backlog read late.
    if (got > 0 && kernel_timestamps_ && stamp_clock_.due(to_ns(now(CLOCK_MONOTONIC)))) {
      stamp_clock_.measure_now();
    }
    for (std::size_t m = 0; m < static_cast<std::size_t>(got); ++m) {
      msghdr& message = messages[m].msg_hdr;
      const auto length = static_cast<ssize_t>(messages[m].msg_len);
      const canfd_frame& r = raw[m];
      bool stamped = false;
      timespec stamp{};
      for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof stamp)) {
          std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
          stamped = true;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
          std::uint32_t dropped = 0;
          std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
          counters_.rx_kernel_dropped = dropped;
        }
      }
      if ((r.can_id & CAN_ERR_FLAG) != 0 && length == static_cast<ssize_t>(CAN_MTU)) {
        ++counters_.rx_bus_errors;
        continue;
      }
      // A classic frame is CAN_MTU bytes long; an FD one CANFD_MTU, taken only on an FD socket.
      const bool fd = length == static_cast<ssize_t>(CANFD_MTU);
      const bool malformed = (message.msg_flags & MSG_TRUNC) != 0 ||
                             (length != static_cast<ssize_t>(CAN_MTU) && !(fd && can_fd_)) ||  // FD or short
                             (r.can_id & CAN_RTR_FLAG) != 0 || (r.can_id & CAN_EFF_FLAG) == 0 ||
                             r.len > (fd ? kFdMaxDataBytes : kClassicMaxDataBytes) || r.len > CanFrame::kMaxDataBytes;
      if (malformed) {
        ++counters_.rx_malformed;
        continue;
      }
      CanFrame& frame = rx_batch_[rx_count_++];
      frame.id = r.can_id & CAN_EFF_MASK;
      frame.extended = true;
      frame.fd = fd;
      frame.dlc = r.len;
      frame.data = {};
      std::memcpy(frame.data.data(), r.data, r.len);
      if (stamped) {
        frame.timestamp_us = stamp_clock_.to_monotonic_us(to_ns(stamp));
      } else {
        frame.timestamp_us = monotonic_now_us();
      }
      ++counters_.rx_ok;
    }
    if (rx_count_ > 0) {
      return true;
    }
    if (static_cast<std::size_t>(got) < kReceiveBatch) {
      return false;  // the queue is empty and held only junk
    }
  }
  return false;
}

bool SocketCan::wait_readable(std::int64_t timeout_us) const {
  if (rx_next_ < rx_count_) return true;  // frames already read, not yet handed out
  if (fd_ < 0) return false;
  pollfd entry{fd_, POLLIN, 0};
  timespec wait{};
  if (timeout_us > 0) {
    wait.tv_sec = static_cast<time_t>(timeout_us / 1'000'000);
    wait.tv_nsec = static_cast<long>((timeout_us % 1'000'000) * kNsPerUs);
  }
  return ppoll(&entry, 1, timeout_us < 0 ? nullptr : &wait, nullptr) > 0;
}

}  // namespace windhover::hal::posix
