# The in-process closed loop (scenarios, metrics, log and summary) and windhover-sim.
# Gain files: header-only use of the control library (the gain list and its validation), so
# that tests which compile the control sources themselves can link it.
add_library(windhover_sim_gains gain_file.cpp)
target_include_directories(windhover_sim_gains PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_sim_gains PUBLIC windhover_sil_config Eigen3::Eigen)
windhover_strict_warnings(windhover_sim_gains)

add_library(windhover_sim
  closed_loop.cpp
  estimated_flight.cpp
  plant_harness.cpp
  scenario.cpp
  step_record.cpp
  step_ulog.cpp
  sim_options.cpp
  summary_json.cpp)
target_include_directories(windhover_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_sim PUBLIC windhover_control windhover_missions windhover_estimation windhover_plant windhover_sim_gains windhover_sil_config
  windhover_app windhover_log windhover_hal_linux_ulog nlohmann_json::nlohmann_json)
windhover_strict_warnings(windhover_sim)

add_executable(windhover-sim main.cpp)
target_link_libraries(windhover-sim PRIVATE windhover_sim windhover_build_revision)
windhover_strict_warnings(windhover-sim)
