windhover_add_gtest(control_tests
  SOURCES
    cascade_test.cpp
    disturbance_observer_test.cpp
    esc_map_test.cpp
    mixer_test.cpp
    references_test.cpp
    sliding_mode_channel_test.cpp
  LIBS windhover_control)
target_compile_options(control_tests PRIVATE -Wno-double-promotion)
