# Regression baselines (tools/baselines; the JSON files next to this one are its baselines).
#   baselines.check   flies every run of tools/baselines again (windhover-sim, tools/rate-sweep, the whole
#                     default windhover-compare campaign) and compares each metric with its baseline
#                     within its band; about 35 s on one core here
#   baselines.readme  the generated blocks those runs fill (README.md, docs/*.md) are what tools/baselines readme writes
# The baselines are of an optimised native build: a cross build would need the emulator for every
# run, and under ASan + UBSan the campaign takes many minutes and tests nothing the release check
# does not (the sanitizers run the closed-loop suites instead).
if(CMAKE_CROSSCOMPILING)
  return()
endif()
add_test(NAME baselines.readme COMMAND ${PROJECT_SOURCE_DIR}/tools/baselines readme --check)
set_tests_properties(baselines.readme PROPERTIES LABELS baselines TIMEOUT 60)

if(WINDHOVER_SANITIZE OR WINDHOVER_FUZZ OR NOT CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
  return()
endif()
# One compare thread (PROCESSORS 1): under ctest -j2 the other core runs the rest of the suite.
add_test(NAME baselines.check
  COMMAND ${PROJECT_SOURCE_DIR}/tools/baselines check --build ${PROJECT_BINARY_DIR} --jobs 1 --failures-only)
set_tests_properties(baselines.check PROPERTIES LABELS baselines TIMEOUT 300 PROCESSORS 1)
