# The ULog writer (firmware/log) and its Linux file sink (hal/linux/ulog_file_sink), and files
# they write read by @foxglove/ulog, a reader no one here wrote (docs/ulog.md).
#   ulog_writer_test     every message type byte for byte, the topic table and its size checks
#   ulog_file_sink_test  order and wholeness through the ring, drops and the dropout on a stalled file
windhover_add_gtest(ulog_writer_test SOURCES ulog_writer_test.cpp LIBS windhover_log LABELS ulog)
windhover_add_gtest(ulog_file_sink_test SOURCES ulog_file_sink_test.cpp LIBS windhover_hal_linux_ulog LABELS ulog)
#   ulog_reader_install  (set-up) npm ci of @foxglove/ulog into the build tree (package-lock.json)
#   sim_ulog_foxglove    windhover-sim's log.ulg read by @foxglove/ulog equals its log.csv
# Scripts that run the programs themselves: host builds only (a cross build's programs need the
# emulator, which ctest adds to gtest executables, not to what a script starts).
if(WINDHOVER_BUILD_SIL AND NOT CMAKE_CROSSCOMPILING)
  set(WINDHOVER_ULOG_READER_DIR ${CMAKE_BINARY_DIR}/npm-ulog-reader)
  add_test(NAME ulog_reader_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_reader.sh ${WINDHOVER_ULOG_READER_DIR})
  set_tests_properties(ulog_reader_install PROPERTIES FIXTURES_SETUP ulog_reader LABELS ulog TIMEOUT 300)
  add_test(NAME sim_ulog_foxglove
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sim_ulog_test.sh $<TARGET_FILE:windhover-sim> ${WINDHOVER_ULOG_READER_DIR})
  set_tests_properties(sim_ulog_foxglove PROPERTIES FIXTURES_REQUIRED ulog_reader LABELS ulog TIMEOUT 300)
endif()
