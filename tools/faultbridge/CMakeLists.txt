# windhover-faultbridge: forwards frames between two CAN interfaces with seeded faults (loss,
# bursts, delay and jitter, duplicates, reordering, corruption, silence). The model is a library so
# tests/faults can drive it without a bus.
add_library(windhover_fault_model STATIC fault_model.cpp)
target_include_directories(windhover_fault_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_fault_model PUBLIC windhover_hal_contracts)
windhover_strict_warnings(windhover_fault_model)

find_package(nlohmann_json 3 REQUIRED)  # the --stats file
add_executable(windhover-faultbridge main.cpp)
target_link_libraries(windhover-faultbridge PRIVATE windhover_fault_model windhover_hal_linux_can
  nlohmann_json::nlohmann_json)
windhover_strict_warnings(windhover-faultbridge)
