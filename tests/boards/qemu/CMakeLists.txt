# The Cortex-M7 images of the cross-target tests, built by the mps2-an500 board and run in
# qemu-system-arm -M mps2-an500 by ctest.
add_executable(windhover_m7_equivalence equivalence_main.cpp)
target_link_libraries(windhover_m7_equivalence PRIVATE windhover_board_mps2 windhover_control windhover_app
  windhover_missions)
windhover_firmware_target(windhover_m7_equivalence)
windhover_board_image(windhover_m7_equivalence
  LINKER_SCRIPT ${WINDHOVER_MPS2_LINKER_SCRIPT}
  FLASH_REGIONS SSRAM1:0x00000000:0x400000
  RAM_REGIONS SSRAM23:0x20000000:0x400000
  STACK_ROOTS main)

# qemu: -icount shift=0 makes virtual time 1 ns per instruction (deterministic, so the
# instruction count per step is exact up to the 40-instruction tick of the 25 MHz timer).
set(qemu_command ${WINDHOVER_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic -monitor none -serial none
    -icount shift=0
    -semihosting-config enable=on,target=native,arg=windhover_m7_equivalence.elf,arg=${WINDHOVER_STIMULUS_FILE}
    -kernel $<TARGET_FILE:windhover_m7_equivalence>)
add_test(NAME board.mps2.cascade_equivalence COMMAND ${qemu_command})
set_tests_properties(board.mps2.cascade_equivalence PROPERTIES
  LABELS "board;qemu" TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL|trap:")

# The estimator on the M7: replays the host-recorded estimator stimulus (a synthetic flight with
# 1 kHz IMU, 50 Hz baro and magnetometer, 10 Hz GNSS 110 ms late) through estimation::Eskf,
# compares the estimate with the host's and the truth, and counts instructions per add_*() call
# and per 1 ms step against a budget (estimator_main.cpp). Its .stack.txt gives the stack depth of
# the estimator's entry points; its .size.txt the image (the estimator is most of it).
add_executable(windhover_m7_estimator estimator_main.cpp)
target_link_libraries(windhover_m7_estimator PRIVATE windhover_board_mps2 windhover_estimation)
windhover_firmware_target(windhover_m7_estimator)
windhover_board_image(windhover_m7_estimator
  LINKER_SCRIPT ${WINDHOVER_MPS2_LINKER_SCRIPT}
  FLASH_REGIONS SSRAM1:0x00000000:0x400000
  RAM_REGIONS SSRAM23:0x20000000:0x400000
  STACK_ROOTS main
    "windhover::estimation::Eskf::add_imu\\(.*"
    "windhover::estimation::Eskf::add_gnss\\(.*"
    "windhover::estimation::Eskf::add_baro\\(.*"
    "windhover::estimation::Eskf::add_mag\\(.*")
add_test(NAME board.mps2.estimator_equivalence COMMAND ${WINDHOVER_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic
  -monitor none -serial none -icount shift=0
  -semihosting-config enable=on,target=native,arg=windhover_m7_estimator.elf,arg=${WINDHOVER_ESTIMATOR_STIMULUS_FILE}
  -kernel $<TARGET_FILE:windhover_m7_estimator>)
set_tests_properties(board.mps2.estimator_equivalence PROPERTIES
  LABELS "board;qemu" TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL|trap:")

# The no-heap rule itself: an image calling malloc must fail to link, naming the rule.
add_executable(windhover_m7_heap_canary EXCLUDE_FROM_ALL heap_canary.cpp)
target_link_libraries(windhover_m7_heap_canary PRIVATE windhover_board_mps2)
target_link_options(windhover_m7_heap_canary PRIVATE -T${WINDHOVER_MPS2_LINKER_SCRIPT}
                    -L${PROJECT_SOURCE_DIR}/boards/common/cortex_m)
add_test(NAME board.mps2.heap_is_a_link_error
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target windhover_m7_heap_canary)
set_tests_properties(board.mps2.heap_is_a_link_error PROPERTIES LABELS "board"
  PASS_REGULAR_EXPRESSION "__windhover_rule_no_heap__sbrk_or_malloc_was_linked")
