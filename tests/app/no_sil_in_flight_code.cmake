# The flight code includes nothing from sil/ (the plant, the simulators, the scripted test
# missions): firmware/ and the STM32H743 image's sources fly what they are given through the
# setpoint contract (docs/pilot.md, "Modes and the setpoint contract"). Fails naming each file
# and line that includes a sil/ header.
# Usage: cmake -DSOURCE_DIR=<repo> -P no_sil_in_flight_code.cmake
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "no_sil_in_flight_code.cmake: pass -DSOURCE_DIR=<the repository's root>")
endif()
file(GLOB_RECURSE files
  ${SOURCE_DIR}/firmware/*.hpp ${SOURCE_DIR}/firmware/*.cpp
  ${SOURCE_DIR}/boards/stm32h743/*.hpp ${SOURCE_DIR}/boards/stm32h743/*.cpp)
list(LENGTH files count)
if(count LESS 20)
  message(FATAL_ERROR "no_sil_in_flight_code.cmake: only ${count} sources found under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
set(found "")
foreach(f IN LISTS files)
  file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]sil/")
  foreach(l IN LISTS lines)
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    string(APPEND found "\n  ${rel}: ${l}")
  endforeach()
endforeach()
if(found)
  message(FATAL_ERROR "flight code includes host-only sil/ code (move it behind the setpoint contract):${found}")
endif()
message(STATUS "no sil/ include in ${count} flight sources")
