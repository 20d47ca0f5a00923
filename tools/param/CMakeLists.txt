# windhover-param: an operator's parameter tool over SocketCAN (list/get/set/save/erase/restart/stats).
add_executable(windhover-param main.cpp)
windhover_strict_warnings(windhover-param)
target_include_directories(windhover-param PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover-param PRIVATE windhover_hal_linux_can windhover_dronecan)
install(TARGETS windhover-param)
