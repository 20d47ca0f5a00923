// SocketCan on a real (virtual) CAN bus. ctest runs each test case through tools/vcan-run, so
// here they run inside user-mode Linux with a private vcan0; WINDHOVER_VCAN_IFACE names the
// interface. Without one they skip with the commands that make one, except under CI=true,
// where they fail.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hal/linux/socketcan_can.hpp"

namespace {

using windhover::hal::CanFrame;
using windhover::hal::posix::CanOpenResult;
using windhover::hal::posix::CanOpenStatus;
using windhover::hal::posix::describe;
using windhover::hal::posix::SocketCan;
using windhover::hal::posix::SocketCanOptions;

constexpr std::int64_t kOneSecondUs = 1'000'000;
constexpr std::uint64_t kStampToleranceUs = 1'000;

std::string interface_name() {
  const char* name = std::getenv("WINDHOVER_VCAN_IFACE");
  return name != nullptr && name[0] != '\0' ? name : "vcan0";
}

bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

std::uint64_t monotonic_us() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000U + static_cast<std::uint64_t>(t.tv_nsec) / 1'000U;
}

// Runs a shell command; true when it exits 0.
bool shell(const std::string& command) { return std::system(command.c_str()) == 0; }

CanFrame make_frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t first_byte = 0x10) {
  CanFrame frame;
  frame.id = id;
  frame.dlc = dlc;
  for (std::uint8_t i = 0; i < dlc; ++i) frame.data[i] = static_cast<std::uint8_t>(first_byte + i);
  return frame;
}

// A plain raw CAN socket, for writing what SocketCan refuses to send and reading the wire.
class RawSocket {
 public:
  explicit RawSocket(const std::string& iface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd_ < 0) return;
    const int on = 1;
    (void)setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(if_nametoindex(iface.c_str()));
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  [[nodiscard]] bool ok() const { return fd_ >= 0; }
  bool write_classic(canid_t id, std::uint8_t len) {
    can_frame frame{};
    frame.can_id = id;
    frame.len = len;
    return ::write(fd_, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame);
  }
  bool write_fd(canid_t id, std::uint8_t len) {
    canfd_frame frame{};
    frame.can_id = id;
    frame.len = len;
    return ::write(fd_, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame);
  }
  // Waits up to a second for one classic frame.
  bool read_classic(can_frame& frame) {
    for (int i = 0; i < 1000; ++i) {
      if (::read(fd_, &frame, sizeof frame) == static_cast<ssize_t>(sizeof frame)) return true;
      usleep(1000);
    }
    return false;
  }

 private:
  int fd_{-1};
};

class SocketCanBus : public ::testing::Test {
 protected:
  void SetUp() override {
    iface_ = interface_name();
    const CanOpenResult result = a_.open(iface_.c_str());
    if (!result.ok()) {
      const std::string why = describe(result, iface_);
      if (under_ci()) FAIL() << "CI=true and no CAN bus: " << why;
      GTEST_SKIP() << "no CAN bus, skipped: " << why;
    }
    ASSERT_TRUE(b_.open(iface_.c_str()).ok());
  }

  // Fails unless `sock` receives a frame within a second.
  static void receive_within_a_second(SocketCan& sock, CanFrame& frame) {
    ASSERT_TRUE(sock.wait_readable(kOneSecondUs)) << "no frame within 1 s";
    ASSERT_TRUE(sock.receive(frame));
  }

  // Skips (fails under CI) unless we may reconfigure the interface (root).
  void require_root(const char* what) {
    if (geteuid() == 0) return;
    if (under_ci()) FAIL() << what << " needs root";
    GTEST_SKIP() << what << " needs root (tools/vcan-run gives root inside user-mode Linux)";
  }

  std::string iface_;
  SocketCan a_;
  SocketCan b_;
};

TEST_F(SocketCanBus, FrameArrivesIntactWithKernelTimestamp) {
  EXPECT_TRUE(b_.kernel_timestamps());
  for (const CanFrame& sent : {make_frame(0x1ABCDEF, 8), make_frame(CanFrame::kExtendedIdMask, 3), make_frame(0x0, 0),
                               make_frame(0x15, 1, 0xFE)}) {
    const std::uint64_t before = monotonic_us();
    ASSERT_TRUE(a_.send(sent));
    CanFrame got;
    got.data.fill(0xAA);
    ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));
    const std::uint64_t after = monotonic_us();
    EXPECT_EQ(got.id, sent.id);
    EXPECT_TRUE(got.extended);
    EXPECT_EQ(got.dlc, sent.dlc);
    EXPECT_EQ(got.data, sent.data);  // bytes past dlc are zero on both sides
    // Between sending and reading, give or take the error of the clock offset (see
    // StampToMonotonic; tens of us in user-mode Linux, where a clock read is a system call).
    EXPECT_GE(got.timestamp_us + kStampToleranceUs, before);
    EXPECT_LE(got.timestamp_us, after + kStampToleranceUs);
  }
  EXPECT_EQ(a_.counters().tx_ok, 4U);
  EXPECT_EQ(b_.counters().rx_ok, 4U);
  EXPECT_EQ(b_.counters().rx_malformed, 0U);
}

TEST_F(SocketCanBus, TimestampIsTheArrivalNotTheRead) {
  const std::uint64_t before = monotonic_us();
  ASSERT_TRUE(a_.send(make_frame(0x77, 1)));
  const timespec pause{0, 50'000'000};
  nanosleep(&pause, nullptr);
  const std::uint64_t read_at = monotonic_us();
  CanFrame got;
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));
  EXPECT_GE(got.timestamp_us + kStampToleranceUs, before);
  EXPECT_LE(got.timestamp_us + 40'000, read_at) << "the stamp is the time of the read";
}

TEST_F(SocketCanBus, FramesGoOutWithTheExtendedIdFlag) {
  RawSocket wire(iface_);
  ASSERT_TRUE(wire.ok());
  ASSERT_TRUE(a_.send(make_frame(0x7F, 2)));  // small enough to pass for an 11-bit id
  can_frame raw{};
  ASSERT_TRUE(wire.read_classic(raw));
  EXPECT_EQ(raw.can_id, 0x7FU | CAN_EFF_FLAG);
  EXPECT_EQ(raw.len, 2U);

  CanFrame got;
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));
  EXPECT_EQ(got.id, 0x7FU);
  EXPECT_TRUE(got.extended);
}

TEST_F(SocketCanBus, ReceiveOnAnEmptyQueueReturnsAtOnce) {
  CanFrame frame;
  const std::uint64_t start = monotonic_us();
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(b_.receive(frame));
  const std::uint64_t elapsed = monotonic_us() - start;
  EXPECT_LT(elapsed, 100'000U) << "100 empty receive() calls took " << elapsed << " us";

  const std::uint64_t wait_start = monotonic_us();
  EXPECT_FALSE(b_.wait_readable(20'000));
  const std::uint64_t waited = monotonic_us() - wait_start;
  EXPECT_GE(waited, 20'000U);
  EXPECT_LT(waited, 500'000U);
}

// A plug qdisc holds every frame on the interface, as a bus that cannot get a frame out
// would: the send buffer fills, and send() must count and drop instead of blocking.
TEST_F(SocketCanBus, FloodCountsWouldBlockWithoutBlocking) {
  ASSERT_NO_FATAL_FAILURE(require_root("plugging the interface's queue"));
  if (IsSkipped()) return;
  ASSERT_TRUE(shell("tc qdisc add dev " + iface_ + " root plug"))
      << "cannot add a plug qdisc (kernel module sch_plug; vcan-run --module sch_plug loads it)";
  struct Unplug {
    std::string iface;
    ~Unplug() { (void)shell("tc qdisc del dev " + iface + " root"); }
  } unplug{iface_};

  SocketCan sender;
  SocketCanOptions small;
  small.send_buffer_bytes = 4096;  // the kernel's minimum, a few frames
  ASSERT_TRUE(sender.open(iface_.c_str(), small).ok());
  constexpr int kFrames = 2000;
  const std::uint64_t start = monotonic_us();
  for (int i = 0; i < kFrames; ++i) {
    (void)sender.send(make_frame(0x100000U + static_cast<std::uint32_t>(i), 8));
  }
  const std::uint64_t elapsed = monotonic_us() - start;
  const auto& sent = sender.counters();
  EXPECT_GT(sent.tx_ok, 0U);
  EXPECT_GT(sent.tx_would_block, 0U);
  EXPECT_EQ(sent.tx_ok + sent.tx_would_block, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(sent.tx_errors, 0U);
  EXPECT_LT(elapsed, 5 * static_cast<std::uint64_t>(kOneSecondUs));

  // Unplugged, exactly the accepted frames come out, in order.
  ASSERT_TRUE(shell("tc qdisc change dev " + iface_ + " root plug release_indefinite"));
  std::uint64_t received = 0;
  CanFrame got;
  std::uint32_t last_id = 0;
  while (b_.wait_readable(200'000) && b_.receive(got)) {
    EXPECT_GT(got.id, last_id);
    last_id = got.id;
    ++received;
  }
  EXPECT_EQ(received, sent.tx_ok);
  EXPECT_EQ(b_.counters().rx_kernel_dropped, 0U);
}

TEST_F(SocketCanBus, MalformedFramesAreCountedAndDropped) {
  RawSocket wire(iface_);
  ASSERT_TRUE(wire.ok());
  ASSERT_TRUE(wire.write_classic(0x123, 2));                                     // standard id
  ASSERT_TRUE(wire.write_classic(0x1234567U | CAN_EFF_FLAG | CAN_RTR_FLAG, 4));  // remote request
  ASSERT_TRUE(wire.write_fd(0x1234567U | CAN_EFF_FLAG, 12));                     // CAN FD
  ASSERT_TRUE(a_.send(make_frame(0x1234567, 1)));                                // the good one

  CanFrame got;
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));
  EXPECT_EQ(got.id, 0x1234567U);
  EXPECT_EQ(got.dlc, 1U);
  EXPECT_EQ(b_.counters().rx_malformed, 3U);
  EXPECT_EQ(b_.counters().rx_ok, 1U);
  EXPECT_FALSE(b_.receive(got));
}

TEST_F(SocketCanBus, OwnFramesOnlyWhenAsked) {
  ASSERT_TRUE(a_.send(make_frame(0x42, 1)));
  CanFrame got;
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));  // loopback: b sees a's frame
  EXPECT_FALSE(a_.wait_readable(50'000));                     // a does not see it
  EXPECT_FALSE(a_.receive(got));

  SocketCan own;
  SocketCanOptions options;
  options.receive_own_frames = true;
  ASSERT_TRUE(own.open(iface_.c_str(), options).ok());
  ASSERT_TRUE(own.send(make_frame(0x43, 1)));
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(own, got));
  EXPECT_EQ(got.id, 0x43U);
}

TEST_F(SocketCanBus, KernelDropsShowWithTheNextFrame) {
  SocketCan slow;
  SocketCanOptions tiny;
  tiny.receive_buffer_bytes = 1024;  // the kernel's minimum, a few frames
  ASSERT_TRUE(slow.open(iface_.c_str(), tiny).ok());
  constexpr std::uint64_t kBurst = 200;
  for (std::uint32_t i = 0; i < kBurst; ++i) ASSERT_TRUE(a_.send(make_frame(0x200 + i, 8)));
  std::uint64_t queued = 0;
  CanFrame got;
  while (slow.wait_readable(100'000) && slow.receive(got)) ++queued;
  ASSERT_LT(queued, kBurst);
  ASSERT_TRUE(a_.send(make_frame(0x300, 8)));
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(slow, got));
  EXPECT_EQ(got.id, 0x300U);
  EXPECT_EQ(slow.counters().rx_kernel_dropped, kBurst - queued);
}

TEST_F(SocketCanBus, ErrorFramesAreCountedOnlyWhenEnabled) {
  SocketCan watcher;
  SocketCanOptions errors;
  errors.receive_error_frames = true;
  ASSERT_TRUE(watcher.open(iface_.c_str(), errors).ok());
  RawSocket wire(iface_);
  ASSERT_TRUE(wire.ok());
  ASSERT_TRUE(wire.write_classic(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC));
  ASSERT_TRUE(a_.send(make_frame(0x500, 0)));

  CanFrame got;
  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(watcher, got));
  EXPECT_EQ(got.id, 0x500U);
  EXPECT_EQ(watcher.counters().rx_bus_errors, 1U);
  EXPECT_EQ(watcher.counters().rx_malformed, 0U);

  ASSERT_NO_FATAL_FAILURE(receive_within_a_second(b_, got));  // b has no error mask
  EXPECT_EQ(got.id, 0x500U);
  EXPECT_EQ(b_.counters().rx_bus_errors, 0U);
  EXPECT_EQ(b_.counters().rx_malformed, 0U);
}

TEST_F(SocketCanBus, OpenNamesMissingNonCanAndDownInterfaces) {
  SocketCan can;
  EXPECT_EQ(can.open("whv_nonesuch").status, CanOpenStatus::kNoSuchInterface);
  EXPECT_EQ(can.open("lo").status, CanOpenStatus::kNotCanInterface);
  EXPECT_EQ(can.open(iface_.c_str()).status, CanOpenStatus::kOk);
  EXPECT_EQ(can.open(iface_.c_str()).status, CanOpenStatus::kAlreadyOpen);
  can.close();

  ASSERT_NO_FATAL_FAILURE(require_root("creating a second interface"));
  if (IsSkipped()) return;
  const std::string down = "whvdown" + std::to_string(getpid() % 100000);
  ASSERT_TRUE(shell("ip link add dev " + down + " type vcan"));
  const CanOpenResult result = can.open(down.c_str());
  (void)shell("ip link del dev " + down);
  EXPECT_EQ(result.status, CanOpenStatus::kInterfaceDown) << describe(result, down);
  EXPECT_FALSE(can.is_open());
}

}  // namespace
