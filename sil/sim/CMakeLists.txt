# The in-process closed loop (scenarios, metrics, log and summary) and windhover-sim.
add_library(windhover_sim
  closed_loop.cpp
  gain_file.cpp
  scenario.cpp
  sim_options.cpp
  summary_json.cpp)
target_include_directories(windhover_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_sim PUBLIC windhover_control windhover_plant windhover_sil_config nlohmann_json::nlohmann_json)
windhover_strict_warnings(windhover_sim)

add_executable(windhover-sim main.cpp)
target_link_libraries(windhover-sim PRIVATE windhover_sim)
windhover_strict_warnings(windhover-sim)
