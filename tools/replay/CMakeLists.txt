# windhover-replay: a windhover-fc ULog file's inputs fed back through the flight loop, its outputs
# compared bit for bit (docs/ulog.md, "Replay"). The library is what the program and its test run.
add_library(windhover_replay STATIC ulog_reader.cpp replay.cpp)
target_include_directories(windhover_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_replay PUBLIC windhover_fc_options windhover_app windhover_hal_memory windhover_log windhover_missions)
windhover_strict_warnings(windhover_replay)

add_executable(windhover-replay main.cpp)
target_link_libraries(windhover-replay PRIVATE windhover_replay)
windhover_strict_warnings(windhover-replay)
install(TARGETS windhover-replay)
