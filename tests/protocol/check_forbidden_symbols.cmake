# Fails if the static library LIBRARY references a forbidden symbol (run with cmake -P).
# Firmware rule (architecture.md, firmware/protocol/CMakeLists.txt): no heap, no exceptions, no
# RTTI, no IO, no clock. `nm -u` lists what the objects need from elsewhere.
cmake_minimum_required(VERSION 3.25)
if(NOT LIBRARY OR NOT NM)
  message(FATAL_ERROR "usage: cmake -DLIBRARY=lib.a -DNM=nm -P check_forbidden_symbols.cmake")
endif()
execute_process(COMMAND ${NM} -u ${LIBRARY} OUTPUT_VARIABLE undefined RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${LIBRARY}")
endif()
set(forbidden
  malloc calloc realloc free aligned_alloc posix_memalign
  _Znwm _Znam _ZdlPv _ZdaPv _ZdlPvm _ZdaPvm _ZnwmRKSt9nothrow_t _ZnwmSt11align_val_t
  __cxa_allocate_exception __cxa_throw __cxa_begin_catch __gxx_personality_v0
  __dynamic_cast _ZTVN10__cxxabiv117__class_type_infoE
  printf fprintf puts fopen fwrite write read open
  clock_gettime gettimeofday time)
set(found "")
string(REPLACE "\n" ";" lines "${undefined}")
foreach(line IN LISTS lines)
  string(STRIP "${line}" line)
  if(line MATCHES "^U (.+)$")
    set(symbol "${CMAKE_MATCH_1}")
    if(symbol IN_LIST forbidden OR symbol MATCHES "^_ZSt.*(throw|bad_alloc)")
      list(APPEND found "${symbol}")
    endif()
  endif()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  message(FATAL_ERROR "${LIBRARY} references forbidden symbols: ${found}")
endif()
message(STATUS "${LIBRARY}: no forbidden symbols")
