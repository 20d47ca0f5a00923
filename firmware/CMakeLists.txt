# Flight code: pure libraries that build for every board (host and bare metal).
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(protocol)

# The ULog writer (header-only, allocation-free: firmware/log/ulog.hpp, docs/ulog.md).
add_library(windhover_log INTERFACE)
target_link_libraries(windhover_log INTERFACE windhover_hal_contracts)

# The flight loop (header-only templates over a board: firmware/app/flight_loop.hpp).
add_library(windhover_app INTERFACE)
target_link_libraries(windhover_app INTERFACE windhover_control windhover_hal_contracts)

# The git revision of the tree (GetNodeInfo's vcs_commit): windhover/build_revision.hpp, written at
# configure time and again whenever HEAD moves (cmake/WindhoverBuildRevision.cmake). Only the
# programs' mains include it, so a new commit recompiles those files alone.
include(WindhoverBuildRevision)
set(WINDHOVER_BUILD_REVISION_HEADER ${PROJECT_BINARY_DIR}/generated/windhover/build_revision.hpp)
set(WINDHOVER_BUILD_REVISION_HEADER ${WINDHOVER_BUILD_REVISION_HEADER} PARENT_SCOPE)  # for tests/app
windhover_write_build_revision(${WINDHOVER_BUILD_REVISION_HEADER})
add_library(windhover_build_revision INTERFACE)
target_include_directories(windhover_build_revision INTERFACE ${PROJECT_BINARY_DIR}/generated)

# Settings compiled into firmware images (firmware/app/settings.hpp): generated at build time from
# the airframe and gain files by tools/gen_settings.py (standard-library Python), so that boards
# carry no JSON parser.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(WINDHOVER_SETTINGS_HEADER ${PROJECT_BINARY_DIR}/generated/windhover/compiled_settings.hpp)
file(GLOB WINDHOVER_CONFIG_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/sil/config/airframes/*.json ${PROJECT_SOURCE_DIR}/sil/config/gains/*.json)
add_custom_command(OUTPUT ${WINDHOVER_SETTINGS_HEADER}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/gen_settings.py ${WINDHOVER_SETTINGS_HEADER}
          ${PROJECT_SOURCE_DIR}/sil/config
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/gen_settings.py ${WINDHOVER_CONFIG_FILES}
  COMMENT "Compiling airframe and gain files into compiled_settings.hpp")
add_custom_target(windhover_settings_header DEPENDS ${WINDHOVER_SETTINGS_HEADER})
add_library(windhover_compiled_settings INTERFACE)
target_include_directories(windhover_compiled_settings INTERFACE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(windhover_compiled_settings INTERFACE windhover_app)
add_dependencies(windhover_compiled_settings windhover_settings_header)
