// SocketCan without a CAN bus: errno -> status -> message, timestamp conversion, and what
// send()/receive()/open() do when no socket can be had. Runs on any Linux machine.
#include <gtest/gtest.h>

#include <cerrno>
#include <ctime>
#include <string>

#include "hal/linux/socketcan_can.hpp"

namespace {

using windhover::hal::CanFrame;
using windhover::hal::posix::CanOpenResult;
using windhover::hal::posix::CanOpenStatus;
using windhover::hal::posix::CanOpenStep;
using windhover::hal::posix::classify_open_error;
using windhover::hal::posix::describe;
using windhover::hal::posix::SocketCan;
using windhover::hal::posix::StampToMonotonic;
using windhover::hal::posix::to_string;

constexpr const char* kCreateVcan0 =
    "sudo modprobe vcan && sudo ip link add dev vcan0 type vcan && sudo ip link set up vcan0";

TEST(SocketCanStatus, SocketErrorsMapToKernelSupportOrPermission) {
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, EAFNOSUPPORT), CanOpenStatus::kNoKernelCanSupport);
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, EPROTONOSUPPORT), CanOpenStatus::kNoKernelCanSupport);
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, EPERM), CanOpenStatus::kPermissionDenied);
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, EACCES), CanOpenStatus::kPermissionDenied);
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, EMFILE), CanOpenStatus::kSystemError);
  // ENODEV means "no such interface" only once there is an interface to look up.
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocket, ENODEV), CanOpenStatus::kSystemError);
}

TEST(SocketCanStatus, InterfaceErrorsMapToMissingDownOrPermission) {
  EXPECT_EQ(classify_open_error(CanOpenStep::kInterfaceIndex, ENODEV), CanOpenStatus::kNoSuchInterface);
  EXPECT_EQ(classify_open_error(CanOpenStep::kInterfaceFlags, ENODEV), CanOpenStatus::kNoSuchInterface);
  EXPECT_EQ(classify_open_error(CanOpenStep::kBind, ENODEV), CanOpenStatus::kNoSuchInterface);
  EXPECT_EQ(classify_open_error(CanOpenStep::kBind, ENETDOWN), CanOpenStatus::kInterfaceDown);
  EXPECT_EQ(classify_open_error(CanOpenStep::kBind, EPERM), CanOpenStatus::kPermissionDenied);
  EXPECT_EQ(classify_open_error(CanOpenStep::kSocketOption, ENOPROTOOPT), CanOpenStatus::kSystemError);
}

TEST(SocketCanStatus, NoKernelCanMessageNamesTheErrorAndBothFixes) {
  const std::string text = describe({CanOpenStatus::kNoKernelCanSupport, CanOpenStep::kSocket, EAFNOSUPPORT}, "vcan0");
  EXPECT_NE(text.find("vcan0"), std::string::npos) << text;
  EXPECT_NE(text.find("no CAN support"), std::string::npos) << text;
  EXPECT_NE(text.find("socket(PF_CAN, SOCK_RAW, CAN_RAW)"), std::string::npos) << text;
  EXPECT_NE(text.find("Address family not supported"), std::string::npos) << text;
  EXPECT_NE(text.find(kCreateVcan0), std::string::npos) << text;
  EXPECT_NE(text.find("tools/vcan-run --"), std::string::npos) << text;
  EXPECT_NE(text.find("apt-get install -y user-mode-linux qemu-system-x86 busybox-static cpio kmod can-utils iproute2"),
            std::string::npos)
      << text;
}

TEST(SocketCanStatus, MissingInterfaceMessageSaysHowToCreateIt) {
  const std::string text = describe({CanOpenStatus::kNoSuchInterface, CanOpenStep::kInterfaceIndex, ENODEV}, "vcan0");
  EXPECT_NE(text.find("does not exist"), std::string::npos) << text;
  EXPECT_NE(text.find("No such device"), std::string::npos) << text;
  EXPECT_NE(text.find(kCreateVcan0), std::string::npos) << text;
  EXPECT_NE(text.find("tools/vcan-run"), std::string::npos) << text;

  // The commands use the name asked for, and real adapters get a hint about hardware.
  const std::string can1 = describe({CanOpenStatus::kNoSuchInterface, CanOpenStep::kInterfaceIndex, ENODEV}, "can1");
  EXPECT_NE(can1.find("sudo ip link add dev can1 type vcan"), std::string::npos) << can1;
  EXPECT_NE(can1.find("plugged in"), std::string::npos) << can1;
}

TEST(SocketCanStatus, DownInterfaceMessageSaysHowToBringItUp) {
  const CanOpenResult down{CanOpenStatus::kInterfaceDown, CanOpenStep::kInterfaceFlags, 0};
  const std::string vcan = describe(down, "vcan0");
  EXPECT_NE(vcan.find("is down"), std::string::npos) << vcan;
  EXPECT_NE(vcan.find("sudo ip link set up vcan0"), std::string::npos) << vcan;
  const std::string can = describe(down, "can0");
  EXPECT_NE(can.find("sudo ip link set can0 up type can bitrate"), std::string::npos) << can;
}

TEST(SocketCanStatus, OtherStatusesHaveActionableMessages) {
  const std::string permission = describe({CanOpenStatus::kPermissionDenied, CanOpenStep::kSocket, EPERM}, "vcan0");
  EXPECT_NE(permission.find("permission denied"), std::string::npos) << permission;
  EXPECT_NE(permission.find("Operation not permitted"), std::string::npos) << permission;
  EXPECT_NE(permission.find("security policy"), std::string::npos) << permission;

  const std::string not_can = describe({CanOpenStatus::kNotCanInterface, CanOpenStep::kInterfaceType, 0}, "eth0");
  EXPECT_NE(not_can.find("not a CAN interface"), std::string::npos) << not_can;
  EXPECT_NE(not_can.find("ip -details link show eth0"), std::string::npos) << not_can;

  const std::string name = describe({CanOpenStatus::kInvalidInterfaceName, CanOpenStep::kNone, 0}, "");
  EXPECT_NE(name.find("invalid interface name"), std::string::npos) << name;
  EXPECT_NE(name.find("1 to 15 characters"), std::string::npos) << name;

  const std::string system = describe({CanOpenStatus::kSystemError, CanOpenStep::kBind, EADDRINUSE}, "vcan0");
  EXPECT_NE(system.find("bind"), std::string::npos) << system;
  EXPECT_NE(system.find("dmesg"), std::string::npos) << system;
}

TEST(SocketCanStatus, EveryStatusAndStepHasAName) {
  for (int s = 0; s <= static_cast<int>(CanOpenStatus::kSystemError); ++s) {
    const std::string name = to_string(static_cast<CanOpenStatus>(s));
    EXPECT_FALSE(name.empty());
    EXPECT_NE(name, "unknown status") << s;
  }
  for (int s = 0; s <= static_cast<int>(CanOpenStep::kBind); ++s) {
    EXPECT_NE(std::string(to_string(static_cast<CanOpenStep>(s))), "unknown step") << s;
  }
}

TEST(SocketCanTimestamp, StampsMoveToTheMonotonicClockByTheMeasuredOffset) {
  StampToMonotonic clock;
  constexpr std::int64_t kReal = 1'700'000'000'000'000'000;  // ns of CLOCK_REALTIME
  constexpr std::int64_t kMono = 42'000'000'000;             // ns of CLOCK_MONOTONIC
  EXPECT_TRUE(clock.stale(kReal));                           // nothing measured yet
  clock.measure(kReal, kMono);
  EXPECT_FALSE(clock.stale(kReal - 2'500'000));
  EXPECT_EQ(clock.to_monotonic_us(kReal - 2'500'000), 42'000'000U - 2'500U);
  EXPECT_EQ(clock.to_monotonic_us(kReal + 1'234'000), 42'001'234U);
  EXPECT_EQ(clock.to_monotonic_us(kReal - kMono - 1), 0U);  // before the monotonic epoch
}

TEST(SocketCanTimestamp, OffsetIsDueForRefreshByMonotonicTimeNotByOldStamps) {
  // A backlog of frames stamped long before the measurement must not force a measurement per
  // frame (nine clock reads each); the refresh follows monotonic time, checked once per batch.
  StampToMonotonic clock;
  EXPECT_TRUE(clock.due(1'000'000'000));  // nothing measured yet
  clock.measure(1'700'000'000'000'000'000, 5'000'000'000);
  EXPECT_FALSE(clock.due(5'000'000'000 + StampToMonotonic::kRefreshNs));
  EXPECT_TRUE(clock.due(5'000'000'000 + StampToMonotonic::kRefreshNs + 1));
}

TEST(SocketCanTimestamp, OffsetIsMeasuredAgainWhenStampsMoveAway) {
  StampToMonotonic clock;
  constexpr std::int64_t kReal = 1'700'000'000'000'000'000;
  clock.measure(kReal, 5'000'000'000);
  EXPECT_FALSE(clock.stale(kReal + StampToMonotonic::kRefreshNs));
  EXPECT_TRUE(clock.stale(kReal + StampToMonotonic::kRefreshNs + 1));
  EXPECT_TRUE(clock.stale(kReal - StampToMonotonic::kRefreshNs - 1));  // wall clock stepped back

  // measure_now() uses the real clocks: a stamp taken now converts to about now.
  clock.measure_now();
  timespec real{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &real);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  const auto stamp_ns = static_cast<std::int64_t>(real.tv_sec) * 1'000'000'000 + real.tv_nsec;
  const auto mono_us = static_cast<std::int64_t>(mono.tv_sec) * 1'000'000 + mono.tv_nsec / 1000;
  EXPECT_FALSE(clock.stale(stamp_ns));
  EXPECT_NEAR(static_cast<double>(clock.to_monotonic_us(stamp_ns)), static_cast<double>(mono_us), 5'000.0);
}

TEST(SocketCanClosed, SendCountsAndReceiveReturnsFalse) {
  SocketCan can;
  EXPECT_FALSE(can.is_open());
  EXPECT_EQ(can.fd(), -1);
  CanFrame frame;
  frame.id = 0x123456;
  frame.dlc = 2;
  EXPECT_FALSE(can.send(frame));
  EXPECT_EQ(can.counters().tx_errors, 1U);
  EXPECT_EQ(can.last_error(), EBADF);
  EXPECT_FALSE(can.receive(frame));
  EXPECT_FALSE(can.wait_readable(0));
}

TEST(SocketCanClosed, InvalidFramesAreRefusedBeforeAnyIo) {
  SocketCan can;
  CanFrame standard;
  standard.extended = false;
  standard.id = 0x123;
  CanFrame wide_id;
  wide_id.id = CanFrame::kExtendedIdMask + 1U;
  CanFrame long_frame;
  long_frame.dlc = windhover::hal::kClassicMaxDataBytes + 1U;  // a classic frame of 9 bytes
  EXPECT_FALSE(can.send(standard));
  EXPECT_FALSE(can.send(wide_id));
  EXPECT_FALSE(can.send(long_frame));
  EXPECT_EQ(can.counters().tx_invalid, 3U);
  EXPECT_EQ(can.counters().tx_errors, 0U);
}

TEST(SocketCanOpen, RejectsBadNamesWithoutTouchingTheKernel) {
  SocketCan can;
  EXPECT_EQ(can.open(nullptr).status, CanOpenStatus::kInvalidInterfaceName);
  EXPECT_EQ(can.open("").status, CanOpenStatus::kInvalidInterfaceName);
  EXPECT_EQ(can.open("a_name_of_16_chr").status, CanOpenStatus::kInvalidInterfaceName);
  EXPECT_FALSE(can.is_open());
}

// Real system calls: on a kernel without CAN the socket fails, on one with CAN the interface
// lookup does; either way the status names the cause and nothing stays open.
TEST(SocketCanOpen, MissingInterfaceOrMissingKernelSupportIsReported) {
  SocketCan can;
  const CanOpenResult result = can.open("whv_nonesuch");
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(can.is_open());
  if (result.status == CanOpenStatus::kNoKernelCanSupport) {
    EXPECT_EQ(result.step, CanOpenStep::kSocket);
    EXPECT_EQ(result.error_number, EAFNOSUPPORT);
  } else {
    EXPECT_EQ(result.status, CanOpenStatus::kNoSuchInterface) << describe(result, "whv_nonesuch");
    EXPECT_EQ(result.step, CanOpenStep::kInterfaceIndex);
    EXPECT_EQ(result.error_number, ENODEV);
  }
  EXPECT_NE(describe(result, "whv_nonesuch").find("ip link add dev whv_nonesuch type vcan"), std::string::npos);
}

}  // namespace
