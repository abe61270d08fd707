# Python tests of the tools (Debian's /usr/bin/python3 with matplotlib and numpy), one CTest test per
# module so that `ctest -j` runs them side by side (the plot tests take ~30 s each). TELEOP_SIM lets
# the replay and figure tests run the simulator.
file(GLOB TELEOP_TOOLS_TEST_MODULES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(module_path IN LISTS TELEOP_TOOLS_TEST_MODULES)
  get_filename_component(module ${module_path} NAME_WE)
  string(REGEX REPLACE "^test_" "tools_" test_name ${module})
  add_test(NAME ${test_name}
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p ${module}.py -v)
  set_tests_properties(${test_name} PROPERTIES LABELS tools TIMEOUT 600
                       ENVIRONMENT "TELEOP_SIM=$<TARGET_FILE:teleop_sim>")
endforeach()
# The figure tests take 25-40 s: started early, beside the short tests (host_sharing.cmake).
set_tests_properties(tools_plot_run tools_thesis_figures PROPERTIES COST 30)

# tools/teleop_study every study with --quick, and tools/make_reproduction_report (under ~90 s on 2 cores).
add_test(NAME teleop_study_quick
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study_smoke.py -v)
set_tests_properties(teleop_study_quick PROPERTIES LABELS tools TIMEOUT 600
                     ENVIRONMENT "TELEOP_SIM=$<TARGET_FILE:teleop_sim>")
teleop_busy_test(teleop_study_quick COST 17)  # teleop_sim runs, one per CPU
