# windhover_board_image(<target> LINKER_SCRIPT <file> [STACK_ROOTS <fn>...] [EXTRA_STACK <name=bytes>...]
#                       [FLASH_REGIONS <name:start:size>...] [RAM_REGIONS <name:start:size>...]
#                       [FLASH_BUDGET <bytes>] [RAM_BUDGET <bytes>])
#
# Turns a bare-metal executable into a board image:
#   <target>.elf, <target>.bin, <target>.hex, <target>.map
#   <target>.checked     stamp of check_image.cmake: the build FAILS if the image contains the
#                        heap (malloc, free, _sbrk, operator new), exceptions or RTTI, or printf
#   <target>.size.txt    flash and RAM per memory region (image_report.py), against the budgets
#   <target>.stack.txt   the worst stack depth from each STACK_ROOTS function (stack_report.py,
#                        from the -fstack-usage/-fcallgraph-info=su files of the objects the
#                        map says the image links)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

function(windhover_board_image target)
  cmake_parse_arguments(ARG "" "LINKER_SCRIPT;FLASH_BUDGET;RAM_BUDGET"
                        "STACK_ROOTS;FLASH_REGIONS;RAM_REGIONS;EXTRA_STACK" ${ARGN})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf")
  get_filename_component(script_dir ${ARG_LINKER_SCRIPT} DIRECTORY)
  target_link_options(${target} PRIVATE
    -T${ARG_LINKER_SCRIPT}
    -L${PROJECT_SOURCE_DIR}/boards/common/cortex_m
    -Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map
    -Wl,--print-memory-usage)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${ARG_LINKER_SCRIPT}
               ${PROJECT_SOURCE_DIR}/boards/common/cortex_m/heap_forbidden.ld)

  set(elf $<TARGET_FILE:${target}>)
  set(dir ${CMAKE_CURRENT_BINARY_DIR})
  add_custom_command(OUTPUT ${dir}/${target}.bin ${dir}/${target}.hex
    COMMAND ${CMAKE_OBJCOPY} -O binary ${elf} ${dir}/${target}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex ${elf} ${dir}/${target}.hex
    DEPENDS ${target}
    COMMENT "${target}: .bin and .hex" VERBATIM)
  add_custom_command(OUTPUT ${dir}/${target}.checked
    COMMAND ${CMAKE_COMMAND} -DIMAGE=${elf} -DNM=${CMAKE_NM} -DSTAMP=${dir}/${target}.checked
            -P ${PROJECT_SOURCE_DIR}/boards/cmake/check_image.cmake
    DEPENDS ${target} ${PROJECT_SOURCE_DIR}/boards/cmake/check_image.cmake
    COMMENT "${target}: no heap, no exceptions, no RTTI, no stdio" VERBATIM)
  set(size_args --objdump ${CMAKE_OBJDUMP} --elf ${elf} --out ${dir}/${target}.size.txt)
  foreach(r IN LISTS ARG_FLASH_REGIONS)
    list(APPEND size_args --flash ${r})
  endforeach()
  foreach(r IN LISTS ARG_RAM_REGIONS)
    list(APPEND size_args --ram ${r})
  endforeach()
  if(ARG_FLASH_BUDGET)
    list(APPEND size_args --flash-budget ${ARG_FLASH_BUDGET})
  endif()
  if(ARG_RAM_BUDGET)
    list(APPEND size_args --ram-budget ${ARG_RAM_BUDGET})
  endif()
  add_custom_command(OUTPUT ${dir}/${target}.size.txt
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/boards/cmake/image_report.py ${size_args}
    DEPENDS ${target} ${PROJECT_SOURCE_DIR}/boards/cmake/image_report.py
    COMMENT "${target}: flash and RAM" VERBATIM)
  set(outputs ${dir}/${target}.bin ${dir}/${target}.hex ${dir}/${target}.checked ${dir}/${target}.size.txt)
  if(ARG_STACK_ROOTS)
    set(stack_args --objdump ${CMAKE_OBJDUMP} --elf ${elf} --ci-root ${CMAKE_BINARY_DIR}
                   --map $<TARGET_FILE_DIR:${target}>/${target}.map --link-dir ${dir}
                   --out ${dir}/${target}.stack.txt)
    foreach(r IN LISTS ARG_STACK_ROOTS)
      list(APPEND stack_args --root ${r})
    endforeach()
    foreach(r IN LISTS ARG_EXTRA_STACK)
      list(APPEND stack_args --extra ${r})
    endforeach()
    add_custom_command(OUTPUT ${dir}/${target}.stack.txt
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/boards/cmake/stack_report.py ${stack_args}
      DEPENDS ${target} ${PROJECT_SOURCE_DIR}/boards/cmake/stack_report.py
      COMMENT "${target}: worst stack depth" VERBATIM)
    list(APPEND outputs ${dir}/${target}.stack.txt)
  endif()
  add_custom_target(${target}_image ALL DEPENDS ${outputs})
endfunction()
