# windhover-compare: the paper's ASMC-DOB against its ablations and a PX4-style PID cascade over a
# Monte Carlo campaign (scenarios x airframes x control rates), sharded and merged reproducibly.
find_package(Threads REQUIRED)

add_library(windhover_compare
  campaign.cpp
  controllers.cpp
  executor.cpp
  options.cpp
  outputs.cpp
  pid_gains.cpp
  report.cpp
  results_csv.cpp
  scenarios.cpp)
target_include_directories(windhover_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_compare PUBLIC windhover_sim Threads::Threads)
target_compile_definitions(windhover_compare PRIVATE
  WINDHOVER_COMPARE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/compare/plot_compare.py")
windhover_strict_warnings(windhover_compare)

add_executable(windhover-compare main.cpp)
target_link_libraries(windhover-compare PRIVATE windhover_compare)
windhover_strict_warnings(windhover-compare)

# The PID gain files next to the airframes and the cascade's gain sets.
include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sil/config/pid DESTINATION ${CMAKE_INSTALL_DATADIR}/windhover/config
        FILES_MATCHING PATTERN "*.json")
