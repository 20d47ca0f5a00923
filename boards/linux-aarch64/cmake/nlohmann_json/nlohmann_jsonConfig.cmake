# nlohmann-json (header-only) for the linux-aarch64 build: its headers copied into the build tree,
# so that the target's include directory is not the host's /usr/include (whose glibc headers
# would shadow the cross toolchain's).
if(NOT TARGET nlohmann_json::nlohmann_json)
  set(WINDHOVER_NLOHMANN_JSON_HEADERS /usr/include/nlohmann CACHE PATH "nlohmann-json headers")
  if(NOT EXISTS ${WINDHOVER_NLOHMANN_JSON_HEADERS}/json.hpp)
    message(FATAL_ERROR "nlohmann/json.hpp not found in ${WINDHOVER_NLOHMANN_JSON_HEADERS} (apt-get install nlohmann-json3-dev)")
  endif()
  file(COPY ${WINDHOVER_NLOHMANN_JSON_HEADERS} DESTINATION ${CMAKE_BINARY_DIR}/_nlohmann_json/include)
  add_library(nlohmann_json::nlohmann_json INTERFACE IMPORTED)
  set_target_properties(nlohmann_json::nlohmann_json PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/_nlohmann_json/include)
endif()
set(nlohmann_json_FOUND TRUE)
set(nlohmann_json_VERSION 3.11.2)
