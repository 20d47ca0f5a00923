# Timing tools for the CAN setup (they print figures; they are not tests):
#   windhover-canping   CAN round-trip benchmark (responder + pinger) over SocketCAN
#   windhover-looptime  period error of a 1 ms clock_nanosleep loop
# Where this machine has no CAN, run them in user-mode Linux with tools/vcan-run, e.g.
#   tools/vcan-run -- build/tools/canping/windhover-canping --count 10000
add_executable(windhover-canping canping.cpp)
windhover_strict_warnings(windhover-canping)
target_link_libraries(windhover-canping PRIVATE windhover_hal_linux_can)

add_executable(windhover-looptime looptime.cpp)
windhover_strict_warnings(windhover-looptime)
