# SIL configuration: the strict generic JSON loader, the airframe files (airframes/*.json) and
# the controller gain files (gains/*.json, read with the same loader).
include(GNUInstallDirs)

add_library(windhover_sil_config
  airframe.cpp
  json_fields.cpp)
target_include_directories(windhover_sil_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_sil_config PUBLIC nlohmann_json::nlohmann_json)
target_compile_features(windhover_sil_config PUBLIC cxx_std_20)
# Where find_airframe() looks: the source tree (for builds and tests) and the install prefix.
target_compile_definitions(windhover_sil_config PRIVATE
  WINDHOVER_SIL_CONFIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}/sil/config"
  WINDHOVER_SIL_CONFIG_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/windhover/config")
windhover_strict_warnings(windhover_sil_config)

install(DIRECTORY airframes gains DESTINATION ${CMAKE_INSTALL_DATADIR}/windhover/config
        FILES_MATCHING PATTERN "*.json")
