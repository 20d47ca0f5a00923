# The plant node's parameter table and services (docs/parameters.md, the plant node's parameters).
add_library(windhover_plant_params STATIC plant_params.cpp)
target_link_libraries(windhover_plant_params PUBLIC windhover_plant windhover_app windhover_dronecan
  windhover_hal_linux_params)
windhover_strict_warnings(windhover_plant_params)

# The plant as a DroneCAN node on SocketCAN: windhover-plant (ESCs and state sensors of the SIL).
# The plant node's CSV log and the ULog file beside it (docs/ulog.md, "The plant's file").
add_library(windhover_plant_ulog STATIC plant_ulog.cpp)
target_link_libraries(windhover_plant_ulog PUBLIC windhover_sim windhover_plant_params windhover_hal_linux_ulog
  windhover_dronecan)
windhover_strict_warnings(windhover_plant_ulog)

add_executable(windhover-plant plant_main.cpp plant_dna.cpp)
target_link_libraries(windhover-plant PRIVATE windhover_sim windhover_app windhover_hal_linux_can windhover_hal_linux
  windhover_dronecan windhover_build_revision windhover_plant_params windhover_plant_ulog)
windhover_strict_warnings(windhover-plant)
install(TARGETS windhover-plant)

# Joins the two nodes' logs of a SIL flight into windhover-sim's log.csv and summary.json.
add_executable(windhover-sil-report report_main.cpp)
target_link_libraries(windhover-sil-report PRIVATE windhover_sim)
windhover_strict_warnings(windhover-sil-report)
