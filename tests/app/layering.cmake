# What may include what (docs/architecture.md, "Layers"): every project include ("dir/...") of
# each layer's sources must start with one of the prefixes its rule allows. System and library
# headers (<...>) are not looked at. Fails naming each file, line and the rule it breaks.
# Usage: cmake -DSOURCE_DIR=<repo> -P layering.cmake
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "layering.cmake: pass -DSOURCE_DIR=<the repository's root>")
endif()

# "hal/[^/]+$" is a HAL contract (hal/*.hpp); hal/linux and hal/memory are implementations.
set(contracts "hal/[a-z_0-9]+\\.hpp")
# "layer folder|the include paths it may use" (regular expressions anchored at the start, comma
# separated)
set(rules
  "firmware/control|firmware/control/"
  "firmware/protocol|firmware/protocol/,hal/can_frame\\.hpp"
  "firmware/estimation|firmware/estimation/,firmware/control/,${contracts}"
  "firmware/app|firmware/,${contracts}"
  "firmware/log|firmware/log/,firmware/app/"
  "hal|${contracts}"
  "boards/stm32h743|boards/stm32h743/,boards/common/,firmware/,${contracts},windhover/")

set(found "")
set(checked 0)
foreach(rule IN LISTS rules)
  string(REGEX REPLACE "\\|.*" "" layer "${rule}")
  string(REGEX REPLACE "^[^|]*\\|" "" allowed "${rule}")
  string(REPLACE "," ";" allowed "${allowed}")
  if(layer STREQUAL "hal")
    file(GLOB files ${SOURCE_DIR}/hal/*.hpp)  # the contracts only
  else()
    file(GLOB_RECURSE files ${SOURCE_DIR}/${layer}/*.hpp ${SOURCE_DIR}/${layer}/*.cpp ${SOURCE_DIR}/${layer}/*.h)
  endif()
  list(LENGTH files n)
  if(n EQUAL 0)
    message(FATAL_ERROR "layering.cmake: no sources under ${SOURCE_DIR}/${layer}: wrong SOURCE_DIR, or a rule for a folder that is gone")
  endif()
  math(EXPR checked "${checked} + ${n}")
  foreach(f IN LISTS files)
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(l IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" path "${l}")
      if(NOT path MATCHES "/")
        continue()  # a header beside the source (generated or local), not a layer
      endif()
      set(ok FALSE)
      foreach(a IN LISTS allowed)
        if(path MATCHES "^${a}")
          set(ok TRUE)
        endif()
      endforeach()
      if(NOT ok)
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
        string(APPEND found "\n  ${rel}: ${path} (${layer} may include: ${allowed})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(found)
  message(FATAL_ERROR "includes across the layers (docs/architecture.md, \"Layers\"):${found}")
endif()
message(STATUS "layering: ${checked} sources follow their layer's rule")
