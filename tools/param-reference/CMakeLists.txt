# windhover-param-reference: the parameter reference (docs/parameters-reference.md) from the nodes'
# own parameter tables. `cmake --build <build> --target param-reference` rewrites the committed
# file; app.param_reference_current (tests/app) fails when it is out of date.
add_library(windhover_param_reference STATIC reference.cpp)
target_include_directories(windhover_param_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_param_reference PUBLIC windhover_fc_options windhover_app windhover_plant_params
  windhover_dronecan)
windhover_strict_warnings(windhover_param_reference)

add_executable(windhover-param-reference main.cpp)
target_link_libraries(windhover-param-reference PRIVATE windhover_param_reference)
windhover_strict_warnings(windhover-param-reference)

add_custom_target(param-reference
  COMMAND windhover-param-reference --output ${PROJECT_SOURCE_DIR}/docs/parameters-reference.md
  COMMENT "Writing docs/parameters-reference.md"
  VERBATIM)
