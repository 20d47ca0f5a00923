# The style that .clang-format and .clang-tidy configure, enforced (label style; docs/style.md):
#   style.clang_format  every C++ source of firmware/, hal/, boards/, sil/, tools/ and tests/ is as
#                       clang-format leaves it (tools/format.sh --check; tools/format.sh fixes it)
#   style.clang_tidy    no clang-tidy finding in firmware/, hal/ and boards/linux, with this build's
#                       compile_commands.json (tools/tidy.sh; two clang-tidy runs at a time)
# Each skips (77) when its tool is not installed, except under CI=true, where that fails.
# Once per tree: the host build registers them; a cross build's compile commands are for another
# target, and the sanitizer build would only repeat the host build's run.
if(CMAKE_CROSSCOMPILING OR WINDHOVER_SANITIZE OR WINDHOVER_FUZZ)
  return()
endif()
add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/format.sh --check)
set_tests_properties(style.clang_format PROPERTIES LABELS style TIMEOUT 120 SKIP_RETURN_CODE 77)
# PROCESSORS 2: it runs two clang-tidy processes, so under ctest -j2 nothing else runs beside it.
add_test(NAME style.clang_tidy COMMAND ${PROJECT_SOURCE_DIR}/tools/tidy.sh ${PROJECT_BINARY_DIR})
set_tests_properties(style.clang_tidy PROPERTIES LABELS style TIMEOUT 600 SKIP_RETURN_CODE 77 PROCESSORS 2
  ENVIRONMENT WINDHOVER_TIDY_JOBS=2)
