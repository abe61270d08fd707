# Python tests of tools/plot_run (Debian's /usr/bin/python3 with matplotlib and numpy).
add_test(NAME plot_run_unittest
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
set_tests_properties(plot_run_unittest PROPERTIES LABELS tools TIMEOUT 600)
