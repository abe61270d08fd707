include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/host_sharing.cmake)
# One GoogleTest executable per source file, linked against the core, its tests labelled `label`.
function(teleop_gtests label)
  foreach(src ${ARGN})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE teleop_sim_lib GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TELEOP_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
  endforeach()
endfunction()
# Every tests/unit/test_*.cpp (tests/sim/test_sim_*.cpp: the same, label sim).
file(GLOB TELEOP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
teleop_gtests(unit ${TELEOP_UNIT_TESTS})
# Orocos KDL and kdl_parser: the independent oracle of the serial-chain dynamics, test-only
# (the code under test, teleop/model/serial_chain.hpp, never uses KDL).
find_package(orocos_kdl CONFIG REQUIRED)
find_library(TELEOP_KDL_PARSER_LIB kdl_parser REQUIRED)
target_link_libraries(test_chain_kdl PRIVATE ${TELEOP_KDL_PARSER_LIB} ${orocos_kdl_LIBRARIES})
# The gain procedure of tools/arm_gains (tools/arm_gains_src).
target_link_libraries(test_arm_gains PRIVATE teleop_arm_gains)
set(TELEOP_TEST_DIRS sim tools cli)
if(TELEOP_BUILD_DDS)
  list(APPEND TELEOP_TEST_DIRS dds runtime e2e)
endif()
foreach(dir ${TELEOP_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
# A bounded libFuzzer run of the config loader, the CSV reader and the wire-sample check
# (tests/fuzz/run_fuzz.sh builds them with clang into build/fuzz and runs each for 20 s).
find_program(TELEOP_CLANGXX clang++)
if(TELEOP_CLANGXX)
  add_test(NAME fuzz.short_run
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzz.sh --seconds 20 --jobs 1 --build-dir ${PROJECT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz.short_run PROPERTIES LABELS fuzz TIMEOUT 900)
  # One CPU throughout (the clang build with --jobs 1, then one fuzzer at a time), like a unit test,
  # started first: it is the longest test that is not an experiment (~150-190 s from nothing).
  set_tests_properties(fuzz.short_run PROPERTIES COST 150)
endif()
