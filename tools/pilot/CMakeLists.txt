# windhover-pilot: a simulated RC receiver node (dronecan.sensors.rc.RCInput from a script) for SIL
# flights with a pilot (docs/pilot.md).
add_library(windhover_pilot_script STATIC pilot_script.cpp)
target_include_directories(windhover_pilot_script PUBLIC ${PROJECT_SOURCE_DIR})
windhover_strict_warnings(windhover_pilot_script)

add_executable(windhover-pilot main.cpp)
target_link_libraries(windhover-pilot PRIVATE windhover_pilot_script windhover_app windhover_hal_linux_can windhover_hal_linux
  windhover_dronecan windhover_build_revision)
windhover_strict_warnings(windhover-pilot)
install(TARGETS windhover-pilot)
