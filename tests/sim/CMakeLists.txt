# Closed-loop tests: the whole cascade on the simulated plant (paper scenario, tuned flights,
# the discrete-time limits of equations.md section 7), and the command-line and gain-file errors.
windhover_add_gtest(sim_closed_loop_test
  SOURCES closed_loop_test.cpp
  LIBS windhover_sim
  LABELS closed_loop)
windhover_add_gtest(sim_input_test
  SOURCES sim_input_test.cpp
  LIBS windhover_sim)
