# windhover-candump: decodes `candump -L` logs of a DroneCAN bus (host only).
# windhover-dsdl-signature: data type signatures and sizes from .uavcan files (host only).
# The logic of both lives in libraries so tests/protocol can drive it.

add_library(windhover_candump STATIC
  candump_line.cpp
  message_table.cpp
  candump_decoder.cpp)
target_include_directories(windhover_candump PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_candump PUBLIC windhover_dronecan)
windhover_strict_warnings(windhover_candump)

add_executable(windhover-candump main.cpp)
target_link_libraries(windhover-candump PRIVATE windhover_candump)
windhover_strict_warnings(windhover-candump)

add_library(windhover_dsdl_signature STATIC dsdl_signature.cpp)
target_include_directories(windhover_dsdl_signature PUBLIC ${PROJECT_SOURCE_DIR})
# Only the header-only CRCs of the firmware library are used.
target_link_libraries(windhover_dsdl_signature PUBLIC windhover_dronecan)
windhover_strict_warnings(windhover_dsdl_signature)

add_executable(windhover-dsdl-signature dsdl_signature_main.cpp)
target_link_libraries(windhover-dsdl-signature PRIVATE windhover_dsdl_signature)
target_compile_definitions(windhover-dsdl-signature PRIVATE
  WINDHOVER_DEFAULT_DSDL_DIR="${PROJECT_SOURCE_DIR}/firmware/protocol/dsdl")
windhover_strict_warnings(windhover-dsdl-signature)
