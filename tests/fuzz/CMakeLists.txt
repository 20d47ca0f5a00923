# libFuzzer targets, built only with -DWINDHOVER_FUZZ=ON and clang, in a build of their
# own (every object is instrumented for coverage, ASan and UBSan; cmake/WindhoverOptions.cmake):
#
#   cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
#         -DCMAKE_C_COMPILER=clang -DWINDHOVER_FUZZ=ON -DWINDHOVER_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz -j2 --target windhover_fuzzers
#   ctest --test-dir build-fuzz -L fuzz -j2 --output-on-failure
#
# Each ctest runs one target for WINDHOVER_FUZZ_RUNS inputs (default 200000) from its seeds in
# tests/fuzz/corpus/<target>/ (the seeds are read, never written: new inputs go to the build tree).
# A crash, a sanitizer report or a broken invariant fails the test and leaves the input in
# build-fuzz/tests/fuzz/work/<target>/crash-*; replay it with: build-fuzz/tests/fuzz/<target> FILE
if(NOT WINDHOVER_FUZZ)
  return()
endif()

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles("
  #include <cstddef>
  #include <cstdint>
  extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  WINDHOVER_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT WINDHOVER_HAVE_LIBFUZZER)
  message(FATAL_ERROR "clang cannot link libFuzzer (-fsanitize=fuzzer); on Debian 12: apt-get install -y clang libclang-rt-14-dev")
endif()

set(WINDHOVER_FUZZ_RUNS 200000 CACHE STRING "Inputs each fuzz test runs")
set(WINDHOVER_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the fuzz tests (0: a new one each run)")
add_custom_target(windhover_fuzzers)

# windhover_add_fuzzer(NAME SOURCES... LIBS... [DEFINITIONS...] [MAX_LEN N] [CORPUS dir])
function(windhover_add_fuzzer name)
  cmake_parse_arguments(ARG "" "MAX_LEN;CORPUS" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  windhover_strict_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(ARG_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  endif()
  add_dependencies(windhover_fuzzers ${name})
  if(NOT ARG_CORPUS)
    set(ARG_CORPUS ${name})
  endif()
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 4096)
  endif()
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${ARG_CORPUS} ${CMAKE_CURRENT_BINARY_DIR}/work/${name}
            ${WINDHOVER_FUZZ_RUNS} ${WINDHOVER_FUZZ_SEED} ${ARG_MAX_LEN})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()

# The DroneCAN receiver against a shadow model, and the flight controller's node on top of it.
windhover_add_fuzzer(fuzz_receiver SOURCES fuzz_receiver.cpp LIBS windhover_dronecan windhover_hal_contracts windhover_app)
windhover_add_fuzzer(fuzz_fc_node SOURCES fuzz_fc_node.cpp LIBS windhover_dronecan windhover_hal_contracts windhover_app)

# Every message decoder, with round trips.
foreach(message NodeStatus GetNodeInfoRequest GetNodeInfoResponse EscRawCommand EscStatus ArmingStatus AhrsSolution
        VehicleState RawImu StaticPressure StaticTemperature MagneticFieldStrength2 GnssFix2 ExternalPose
        ParamGetSetRequest ParamGetSetResponse ParamExecuteOpcodeRequest ParamExecuteOpcodeResponse
        RestartNodeRequest RestartNodeResponse GetTransportStatsRequest GetTransportStatsResponse RcInput
        DynamicNodeIdAllocation)
  string(TOLOWER ${message} lower)
  windhover_add_fuzzer(fuzz_msg_${lower} SOURCES fuzz_message.cpp LIBS windhover_dronecan
    DEFINITIONS WINDHOVER_FUZZ_MESSAGE=${message} MAX_LEN 600)
endforeach()

# windhover-candump's line parser and decoder.
windhover_add_fuzzer(fuzz_candump SOURCES fuzz_candump.cpp LIBS windhover_candump)

# The JSON config loaders: they throw ConfigError on bad input; anything else is a bug.
windhover_add_fuzzer(fuzz_config_airframe SOURCES fuzz_config.cpp LIBS windhover_sil_config
  DEFINITIONS WINDHOVER_FUZZ_CONFIG_AIRFRAME MAX_LEN 8192)
windhover_add_fuzzer(fuzz_config_gains SOURCES fuzz_config.cpp LIBS windhover_sim_gains
  DEFINITIONS WINDHOVER_FUZZ_CONFIG_GAINS MAX_LEN 8192)
# The PID gain loader of windhover-compare (its one source, not the whole comparison library).
windhover_add_fuzzer(fuzz_config_pid SOURCES fuzz_config.cpp ${PROJECT_SOURCE_DIR}/sil/compare/pid_gains.cpp
  LIBS windhover_sil_config windhover_control DEFINITIONS WINDHOVER_FUZZ_CONFIG_PID MAX_LEN 8192)

# Writes the message seeds (not a test): windhover_fuzz_make_seeds tests/fuzz/corpus
add_executable(windhover_fuzz_make_seeds make_seeds.cpp)
windhover_strict_warnings(windhover_fuzz_make_seeds)
target_link_libraries(windhover_fuzz_make_seeds PRIVATE windhover_dronecan)
