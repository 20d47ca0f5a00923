# Programs people run next to the flight code: the candump decoder and friends.
add_subdirectory(candump)
add_subdirectory(canping)
add_subdirectory(jitter)
add_subdirectory(faultbridge)
add_subdirectory(param)
add_subdirectory(param-reference)
add_subdirectory(pilot)
add_subdirectory(replay)
