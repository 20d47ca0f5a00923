# The control library: observer, sliding-mode channels, references, mixer, ESC map, cascade.
# Pure computation in float: no IO, no clock, no HAL, no heap.
add_library(windhover_control
  cascade.cpp
  mixer.cpp
  pid_cascade.cpp
  sliding_mode_channel.cpp)
target_include_directories(windhover_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_control PUBLIC Eigen3::Eigen)
windhover_firmware_target(windhover_control)
