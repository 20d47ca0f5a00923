# windhover-replay (tools/replay, docs/ulog.md "Replay"): a logged flight of the loop on the plant
# replays bit for bit; one changed input or parameter is reported at its step; bad files refused.
windhover_add_gtest(replay_test SOURCES replay_test.cpp
  LIBS windhover_replay windhover_hal_linux_ulog windhover_sim LABELS replay)
