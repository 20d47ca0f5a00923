# Fails if the linked image IMAGE defines anything of the heap, exceptions, RTTI or stdio
# (run with cmake -P; writes STAMP on success). The firmware rule: nothing allocates, nothing
# throws (architecture.md). `nm` lists the symbols the image defines.
cmake_minimum_required(VERSION 3.25)
if(NOT IMAGE OR NOT NM OR NOT STAMP)
  message(FATAL_ERROR "usage: cmake -DIMAGE=app.elf -DNM=nm -DSTAMP=file -P check_image.cmake")
endif()
file(REMOVE ${STAMP})
execute_process(COMMAND ${NM} -C --defined-only ${IMAGE} OUTPUT_VARIABLE defined RESULT_VARIABLE status)
execute_process(COMMAND ${NM} --defined-only ${IMAGE} OUTPUT_VARIABLE mangled)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${IMAGE}")
endif()
set(forbidden
  malloc calloc realloc free _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r sbrk
  __cxa_allocate_exception __cxa_throw __cxa_begin_catch __gxx_personality_v0 _Unwind_Resume
  __cxa_guard_acquire printf _printf_r vfprintf _vfprintf_r puts fopen _fopen_r)
set(forbidden_mangled
  _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZnwjRKSt9nothrow_t _ZnwjSt11align_val_t
  _ZTVN10__cxxabiv117__class_type_infoE _ZTVN10__cxxabiv120__si_class_type_infoE __dynamic_cast)
set(found "")
foreach(text IN ITEMS "${defined}" "${mangled}")
  string(REPLACE "\n" ";" lines "${text}")
  foreach(line IN LISTS lines)
    if(line MATCHES "^[0-9a-fA-F]+ [A-Za-z] (.+)$")
      set(symbol "${CMAKE_MATCH_1}")
      if(symbol IN_LIST forbidden OR symbol IN_LIST forbidden_mangled)
        list(APPEND found "${symbol}")
      endif()
    endif()
  endforeach()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  message(FATAL_ERROR "${IMAGE} contains forbidden symbols (heap, exceptions, RTTI or stdio): ${found}\n"
                      "See the map file next to it for who pulled them in.")
endif()
file(WRITE ${STAMP} "no heap, no exceptions, no RTTI, no stdio\n")
message(STATUS "${IMAGE}: no heap, no exceptions, no RTTI, no stdio")
