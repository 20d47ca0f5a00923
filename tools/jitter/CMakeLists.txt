# windhover-jitter: loop timing of the Linux flight loop against a bare clock_nanosleep loop.
add_executable(windhover-jitter main.cpp)
windhover_strict_warnings(windhover-jitter)
target_link_libraries(windhover-jitter PRIVATE windhover_app windhover_hal_linux windhover_hal_memory windhover_sim_gains
  windhover_missions)
