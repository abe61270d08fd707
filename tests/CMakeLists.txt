include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/host_sharing.cmake)
# Tests in one executable per directory: unit_tests (tests/unit), sim_tests (tests/sim),
# runtime_tests (tests/runtime), node_tests (tests/dds). Run some tests with --gtest_filter, e.g.
# `build/tests/unit_tests --gtest_filter='Rk4*'`. Each is built in unity batches of
# TELEOP_UNITY_TESTS_BATCH files: the headers (GoogleTest, Eigen, the core) are parsed and their
# templates compiled once per batch, not once per file (the unit tests' compile time about halves).
# In a batch the files' anonymous namespaces are one namespace, so no two files of a directory may
# define the same name there: what several need is in tests/unit/unit_shared.hpp or arm_fixture.hpp.
# Configure with -DTELEOP_UNITY_TESTS=OFF to build them file by file (quicker while editing one file).
option(TELEOP_UNITY_TESTS "build the test executables of several files in unity batches" ON)
set(TELEOP_UNITY_TESTS_BATCH 8 CACHE STRING "test files per unity batch")
# teleop_gtest_bundle(TARGET LABEL FILES... [PROPERTIES k v ...]): one GoogleTest executable of FILES,
# its tests labelled LABEL (and PROPERTIES), linked against the core.
function(teleop_gtest_bundle target label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "FILES;PROPERTIES")
  add_executable(${target} ${arg_FILES})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${TELEOP_UNITY_TESTS}
                                             UNITY_BUILD_BATCH_SIZE ${TELEOP_UNITY_TESTS_BATCH})
  # A fixture in an anonymous namespace used by a TYPED_TEST warns when its file is #included (as in
  # a unity batch) rather than compiled: harmless in one executable.
  target_compile_options(${target} PRIVATE
                         $<$<AND:$<BOOL:${TELEOP_UNITY_TESTS}>,$<CXX_COMPILER_ID:GNU>>:-Wno-subobject-linkage>)
  target_compile_definitions(${target} PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TELEOP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
  target_link_libraries(${target} PRIVATE teleop_sim_lib GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} ${arg_PROPERTIES})
endfunction()
file(GLOB TELEOP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
# Each of these replaces the global operator new to count allocations: an executable of its own.
set(TELEOP_UNIT_TESTS_OWN_NEW ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_chain_properties.cpp
                              ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_delay_line.cpp)
list(REMOVE_ITEM TELEOP_UNIT_TESTS ${TELEOP_UNIT_TESTS_OWN_NEW})
foreach(src ${TELEOP_UNIT_TESTS_OWN_NEW})
  get_filename_component(name ${src} NAME_WE)
  teleop_gtest_bundle(${name} unit FILES ${src})
endforeach()
teleop_gtest_bundle(unit_tests unit FILES ${TELEOP_UNIT_TESTS})
# Orocos KDL and kdl_parser: the independent oracle of the serial-chain dynamics, test-only
# (the code under test, teleop/model/serial_chain.hpp, never uses KDL; test_chain_kdl.cpp).
find_package(orocos_kdl CONFIG REQUIRED)
find_library(TELEOP_KDL_PARSER_LIB kdl_parser REQUIRED)
# teleop_arm_gains: the gain procedure of tools/arm_gains (tools/arm_gains_src; test_arm_gains.cpp).
target_link_libraries(unit_tests PRIVATE teleop_arm_gains ${TELEOP_KDL_PARSER_LIB} ${orocos_kdl_LIBRARIES})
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
