# The scripted test missions and their player (mission.hpp, mission_player.hpp): header-only, for
# the host programs (windhover-sim, windhover-fc, windhover-compare, the SIL report), the tests and
# the Cortex-M7 equivalence replay. Never linked into a flight image: the flight loop takes its
# mission source as a template parameter (firmware/app/flight_loop.hpp, docs/pilot.md).
add_library(windhover_missions INTERFACE)
target_include_directories(windhover_missions INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_missions INTERFACE windhover_app)
