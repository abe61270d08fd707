# Python tests of tools/plot_run and tools/delays_to_trace (Debian's /usr/bin/python3 with
# matplotlib and numpy). TELEOP_SIM lets the replay test run the simulator.
add_test(NAME tools_unittest
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
set_tests_properties(tools_unittest PROPERTIES LABELS tools TIMEOUT 600
                     ENVIRONMENT "TELEOP_SIM=$<TARGET_FILE:teleop_sim>")
