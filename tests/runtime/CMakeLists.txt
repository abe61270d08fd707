# Unit tests of teleop_runtime (no DDS) and of the merge tool's library: every
# tests/runtime/test_runtime_*.cpp, in one GoogleTest executable. Included from tests/CMakeLists.txt
# (add `runtime` to its subdirectory list). Adds the libraries it needs when the DDS build is off.
get_filename_component(TELEOP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
foreach(dep runtime tools/merge_summaries_src)
  string(REPLACE "/" "_" dep_bin ${dep})
  add_subdirectory(${TELEOP_ROOT}/${dep} ${CMAKE_CURRENT_BINARY_DIR}/_deps/${dep_bin})
endforeach()

file(GLOB TELEOP_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_runtime_*.cpp)
# In one executable, runtime_tests (tests/CMakeLists.txt: teleop_gtest_bundle). teleop_runtime
# brings the counting operator new the nodes use (alloc_counter.hpp), which the alloc tests read.
teleop_gtest_bundle(runtime_tests unit FILES ${TELEOP_RUNTIME_TESTS} PROPERTIES TIMEOUT 60)
target_link_libraries(runtime_tests PRIVATE teleop_runtime teleop_merge)

# The equivalence test (test_runtime_equivalence.cpp) drives the cores through the nodes' wire
# traits (pack, unpack, checks).
if(TARGET teleop_node)
  target_link_libraries(runtime_tests PRIVATE teleop_node)
  target_include_directories(runtime_tests PRIVATE ${TELEOP_ROOT}/master_node ${TELEOP_ROOT}/slave_node)
endif()
