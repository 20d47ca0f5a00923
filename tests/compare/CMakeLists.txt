# Tests of the comparison (sil/compare) and of the PID cascade it flies (firmware/control).
#   compare_pid_test        control::PidCascade: loop signs, anti-windup, tilt limit, configuration
#   compare_pid_no_alloc    PidCascade::step allocates nothing (own binary: replaces operator new)
#   compare_campaign_test   jobs, draws, bit-exact reproduction, sharding and merging, CSV, options
#   compare_flight_test     every controller flies hover on both airframes within its bound
#   compare_estimate_test   the campaign on the estimate: bit-exact, shards merge, no failsafe in
#                           hover, and docs/comparison.md's finding "On the estimate" within its bounds
#   compare_cli             windhover-compare itself: exit status 2 and messages, shard + merge
windhover_add_gtest(compare_pid_test
  SOURCES pid_cascade_test.cpp
  LIBS windhover_control
  LABELS compare)
windhover_add_gtest(compare_pid_no_alloc
  SOURCES pid_no_alloc_test.cpp
  LIBS windhover_control
  LABELS compare)
windhover_add_gtest(compare_campaign_test
  SOURCES campaign_test.cpp options_test.cpp results_csv_test.cpp
  LIBS windhover_compare
  LABELS compare)
windhover_add_gtest(compare_flight_test
  SOURCES hover_flight_test.cpp
  LIBS windhover_compare
  LABELS compare closed_loop)
windhover_add_gtest(compare_estimate_test
  SOURCES estimate_campaign_test.cpp
  LIBS windhover_compare
  LABELS compare closed_loop)

add_test(NAME compare_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:windhover-compare>)
set_tests_properties(compare_cli PROPERTIES LABELS compare TIMEOUT 120)

# A campaign on Slurm (a one-node cluster brought up by the test, root only) and on GNU parallel,
# merged equal to one run (tools/campaign, docs/campaigns.md).
add_test(NAME compare_cluster_campaign
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_campaign_test.sh $<TARGET_FILE:windhover-compare>)
set_tests_properties(compare_cluster_campaign PROPERTIES LABELS "compare;cluster" TIMEOUT 300
  SKIP_RETURN_CODE 77 RESOURCE_LOCK slurm)
